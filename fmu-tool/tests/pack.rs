//! The registry and the packer (`fmu-tool list`, `fmu-tool pack`).
//!
//! - every registry entry is a workspace member with a `cdylib` and an `export` feature, and
//!   no model identifier or crate appears twice;
//! - repacking the binaries of the packed `dist/<id>.fmu` and `dist/fmi3/<id>.fmu` (made by
//!   `scripts/build_fmus.sh`,
//!   which scripts/test.sh runs before this test; a missing FMU fails it) gives the same
//!   archive byte for byte: the layout, the order, the timestamps and the modes are fixed;
//! - a binary of the wrong format, without the FMI 2.0 exports, or not a binary at all is
//!   refused with a message saying so, and no archive is left behind.

use std::io::Read;
use std::path::{Path, PathBuf};

use fmi_cs::Face;
use fmu_tool::{
    check_binary, fmus, out_dir_for, pack, root, Platform, FACES, FMI2_CS_FUNCTIONS, FMI3_FUNCTIONS,
};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fmu-tool-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The entries of a zip archive: (name, bytes, unix mode, DOS timestamp).
fn entries(path: &Path) -> Vec<(String, Vec<u8>, Option<u32>, zip::DateTime)> {
    let file = std::fs::File::open(path)
        .unwrap_or_else(|e| panic!("{}: {e} (run scripts/build_fmus.sh)", path.display()));
    let mut z = zip::ZipArchive::new(file).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            let modified = f.last_modified().unwrap_or_default();
            (f.name().to_string(), bytes, f.unix_mode(), modified)
        })
        .collect()
}

#[test]
fn every_registry_entry_is_a_workspace_member_with_an_export_feature() {
    let workspace = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let fs = fmus();
    assert!(!fs.is_empty());
    for (i, f) in fs.iter().enumerate() {
        assert!(
            workspace.contains(&format!("\"{}\"", f.crate_name)),
            "{} is not a workspace member",
            f.crate_name
        );
        let manifest =
            std::fs::read_to_string(root().join(f.crate_name).join("Cargo.toml")).unwrap();
        assert!(
            manifest.contains("\"cdylib\""),
            "{}: no cdylib",
            f.crate_name
        );
        assert!(
            manifest.contains("\nexport = []"),
            "{}: no export feature",
            f.crate_name
        );
        for g in &fs[i + 1..] {
            assert_ne!(f.id, g.id, "model identifier listed twice");
            assert_ne!(f.crate_name, g.crate_name, "crate listed twice");
        }
    }
}

#[test]
fn repacking_the_packed_binaries_gives_the_same_archive_byte_for_byte() {
    let out = scratch("repack");
    for (f, face) in fmus()
        .into_iter()
        .flat_map(|f| FACES.map(|face| (f.clone(), face)))
    {
        let packed = out_dir_for(face, &root().join("dist")).join(format!("{}.fmu", f.id));
        let es = entries(&packed);
        let names: Vec<&str> = es.iter().map(|e| e.0.as_str()).collect();
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted, "{}: entries not sorted", f.id);
        assert!(
            names.contains(&"modelDescription.xml") && names.contains(&"documentation/index.html")
        );
        let mut bins = Vec::new();
        for (name, bytes, mode, modified) in &es {
            assert_eq!(*modified, zip::DateTime::default(), "{name}: timestamp");
            if let Some(rest) = name.strip_prefix("binaries/") {
                let (plat, file) = rest.split_once('/').unwrap();
                let p = Platform::ALL
                    .into_iter()
                    .find(|p| p.dir_for(face) == plat)
                    .unwrap_or_else(|| panic!("platform {plat} in an FMI {} FMU", face.version()));
                assert_eq!(file, p.fmu_lib_name(f.id));
                assert_eq!(mode.map(|m| m & 0o777), Some(0o755), "{name}: mode");
                bins.push((p, bytes.clone()));
            } else {
                assert_eq!(mode.map(|m| m & 0o777), Some(0o644), "{name}: mode");
            }
        }
        assert!(
            bins.iter().any(|(p, _)| *p == Platform::Linux64),
            "{}: no linux64 binary",
            f.id
        );
        let again = pack(&f, face, &bins, &out_dir_for(face, &out)).unwrap();
        assert_eq!(
            std::fs::read(&again).unwrap(),
            std::fs::read(&packed).unwrap(),
            "{}: packing the same inputs again gave other bytes",
            f.id
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_binary_of_the_wrong_kind_is_refused_and_no_archive_is_left() {
    let f = &fmus()[0];
    let packed = root().join("dist").join(format!("{}.fmu", f.id));
    let so = entries(&packed)
        .into_iter()
        .find(|e| e.0 == format!("binaries/linux64/{}.so", f.id))
        .expect("a linux64 binary")
        .1;
    assert_eq!(check_binary(Platform::Linux64, &so), Ok(()));

    // an ELF shared library offered as the win64 DLL
    let e = check_binary(Platform::Win64, &so).unwrap_err();
    assert!(e.contains("Elf64") && e.contains("Pe"), "{e}");
    // the x86-64 library offered as the aarch64 one, and the aarch64 one as linux64
    let e = check_binary(Platform::Aarch64Linux, &so).unwrap_err();
    assert!(
        e.contains("built for X86_64") && e.contains("needs Aarch64"),
        "{e}"
    );
    let arm = entries(&packed)
        .into_iter()
        .find(|e| e.0 == format!("binaries/aarch64-linux/{}.so", f.id));
    match arm {
        Some((_, arm, _, _)) => {
            assert_eq!(check_binary(Platform::Aarch64Linux, &arm), Ok(()));
            let e = check_binary(Platform::Linux64, &arm).unwrap_err();
            assert!(
                e.contains("built for Aarch64") && e.contains("needs X86_64"),
                "{e}"
            );
        }
        None => assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "dist/{}.fmu has no aarch64-linux binary (CI builds every platform)",
            f.id
        ),
    }
    // an ELF file without the FMI 2.0 exports (this test program)
    let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
    let e = check_binary(Platform::Linux64, &exe).unwrap_err();
    assert!(
        e.contains(&format!(
            "of the {} FMI 2.0 functions",
            FMI2_CS_FUNCTIONS.len()
        )),
        "{e}"
    );
    // a library with the FMI 2.0 exports only is not enough: one binary serves both FMUs
    assert!(FMI3_FUNCTIONS.iter().all(|f| f.starts_with("fmi3")));
    // not a binary
    let e = check_binary(Platform::Linux64, b"not a library").unwrap_err();
    assert!(e.starts_with("is not a shared library"), "{e}");

    let out = scratch("refused");
    let e = pack(
        f,
        Face::Fmi2,
        &[(Platform::Linux64, so.clone()), (Platform::Win64, so)],
        &out,
    )
    .unwrap_err();
    assert!(e.contains("win64"), "{e}");
    let e = pack(f, Face::Fmi3, &[], &out).unwrap_err();
    assert!(e.contains("no binary"), "{e}");
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert!(left.is_empty(), "a refused pack left {left:?}");
    let _ = std::fs::remove_dir_all(&out);
}
