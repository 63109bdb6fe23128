//! The checks on a real ELF file (this test program) and on copies of it damaged each way.

use fmu_binary::{check, Architecture, BinaryFormat, FmiVersion, Target};

fn this_program() -> Vec<u8> {
    std::fs::read(std::env::current_exe().unwrap()).unwrap()
}

fn host() -> Target {
    Target::host().expect("a platform with FMU binaries")
}

#[test]
fn a_whole_library_of_this_platform_passes_all_but_the_exports() {
    let me = this_program();
    // no versions asked: format, instruction set, size and kind pass
    assert_eq!(check(&me, host(), &[]), Ok(()));
    let e = check(&me, host(), &[FmiVersion::V2]).unwrap_err();
    assert!(
        e.starts_with("does not export 34 of the 34 FMI 2.0 functions (fmi2"),
        "{e}"
    );
    let e = check(&me, host(), &[FmiVersion::V3]).unwrap_err();
    assert!(
        e.starts_with("does not export 75 of the 75 FMI 3.0 functions"),
        "{e}"
    );
}

#[test]
fn a_file_cut_short_anywhere_is_truncated_never_accepted() {
    let me = this_program();
    let n = me.len();
    // the section header table is at the end of an ELF file: one byte less already shows
    for cut in [n - 1, n - 4096, n / 2, n / 3, 4096, 200] {
        let e = check(&me[..cut], host(), &[]).unwrap_err();
        assert!(
            e.starts_with("is truncated: its own headers describe ")
                && e.ends_with(&format!("the file has {cut}")),
            "cut at {cut} of {n}: {e}"
        );
    }
    // shorter than the ELF header itself
    let e = check(&me[..40], host(), &[]).unwrap_err();
    assert!(
        e.starts_with("is damaged") || e.starts_with("is not a shared library"),
        "{e}"
    );
}

#[test]
fn empty_or_foreign_bytes_and_other_platforms_are_named() {
    assert_eq!(check(b"", host(), &[]), Err("is empty".into()));
    let e = check(b"PK\x03\x04 a zip, not a library", host(), &[]).unwrap_err();
    assert_eq!(
        e,
        "is not a shared library (no object format starts with the bytes 50 4b 03 04)"
    );
    let me = this_program();
    let other_arch = Target {
        arch: if host().arch == Architecture::Aarch64 {
            Architecture::X86_64
        } else {
            Architecture::Aarch64
        },
        ..host()
    };
    let e = check(&me, other_arch, &[]).unwrap_err();
    assert_eq!(
        e,
        format!(
            "is built for {:?}, but this platform needs {:?}",
            host().arch,
            other_arch.arch
        )
    );
    let pe = Target {
        format: BinaryFormat::Pe,
        ..host()
    };
    let e = check(&me, pe, &[]).unwrap_err();
    assert_eq!(
        e,
        "is Elf64, but this platform needs a 64-bit Pe shared library"
    );
}

#[test]
fn versions_are_read_from_fmi_version_and_files_are_checked_whole() {
    assert_eq!(FmiVersion::of("2.0"), Some(FmiVersion::V2));
    assert_eq!(FmiVersion::of("3.0"), Some(FmiVersion::V3));
    assert_eq!(FmiVersion::of("3.0.1"), Some(FmiVersion::V3));
    assert_eq!(FmiVersion::of("1.0"), None);
    assert_eq!(FmiVersion::of(""), None);
    let e = fmu_binary::check_file(std::path::Path::new("/nonexistent/x.so"), FmiVersion::V2)
        .unwrap_err();
    assert!(e.starts_with("cannot be read: "), "{e}");
    // this program, as a file: passes all but the exports, as its bytes do
    let e = fmu_binary::check_file(&std::env::current_exe().unwrap(), FmiVersion::V2).unwrap_err();
    assert!(e.starts_with("does not export 34 of the 34"), "{e}");
}
