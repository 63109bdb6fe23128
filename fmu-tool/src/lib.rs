//! The workspace's FMUs, listed once, and what is made from them: modelDescription.xml,
//! documentation/index.html and the `.fmu` archives (used by the `fmu-tool` binary, by
//! `scripts/build_fmus.sh` through `fmu-tool list`, and by the drift test).
//!
//! Adding a model: its crate (a `cdylib` with an `export` feature, implementing
//! `fmi_cs::Model`), its member line in the workspace `Cargo.toml`, a dependency here and one
//! line in [`fmus`].

use std::io::Write;
use std::path::{Path, PathBuf};

use fmi_cs::{Face, Model};

/// One FMU of the workspace: identifier, crate, XML and documentation generators.
#[derive(Clone)]
pub struct Fmu {
    /// The FMI model identifier (the archive's and the binary's name).
    pub id: &'static str,
    /// The crate that builds its shared library (`cargo build -p <crate> --features <crate>/export`).
    pub crate_name: &'static str,
    pub xml: fn() -> String,
    pub html: fn() -> String,
    /// The FMI 3.0 modelDescription.xml and documentation, from the same table.
    pub xml3: fn() -> String,
    pub html3: fn() -> String,
}

impl Fmu {
    /// The modelDescription.xml of this FMU for FMI version `face`.
    pub fn xml_for(&self, face: Face) -> String {
        match face {
            Face::Fmi2 => (self.xml)(),
            Face::Fmi3 => (self.xml3)(),
        }
    }

    /// The documentation/index.html of this FMU for FMI version `face`.
    pub fn html_for(&self, face: Face) -> String {
        match face {
            Face::Fmi2 => (self.html)(),
            Face::Fmi3 => (self.html3)(),
        }
    }
}

/// The FMI versions every FMU is packed for.
pub const FACES: [Face; 2] = [Face::Fmi2, Face::Fmi3];

fn fmu<M: Model>(crate_name: &'static str) -> Fmu {
    Fmu {
        id: M::INFO.model_identifier,
        crate_name,
        xml: fmi_cs::xml::model_description::<M>,
        html: fmi_cs::html::documentation::<M>,
        xml3: fmi_cs::xml3::model_description::<M>,
        html3: || fmi_cs::html::documentation_for::<M>(Face::Fmi3),
    }
}

/// Every FMU of the workspace: the model registry.
pub fn fmus() -> Vec<Fmu> {
    vec![
        fmu::<fmu_plant::Plant>("fmu-plant"),
        fmu::<fmu_controller::Controller>("fmu-controller"),
        fmu::<fmu_wind::Wind>("fmu-wind"),
    ]
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Where the checked-in FMI 2.0 modelDescription of `id` lives.
pub fn xml_path(id: &str) -> PathBuf {
    xml_path_for(Face::Fmi2, id)
}

/// Where the checked-in modelDescription of `id` for FMI version `face` lives:
/// `modelDescription/<id>.xml` (2.0), `modelDescription/fmi3/<id>.xml` (3.0).
pub fn xml_path_for(face: Face, id: &str) -> PathBuf {
    let dir = root().join("modelDescription");
    match face {
        Face::Fmi2 => dir.join(format!("{id}.xml")),
        Face::Fmi3 => dir.join("fmi3").join(format!("{id}.xml")),
    }
}

/// Where `fmu-tool pack --out DIR` writes the FMU of version `face`: `DIR` (2.0),
/// `DIR/fmi3` (3.0).
pub fn out_dir_for(face: Face, out: &Path) -> PathBuf {
    match face {
        Face::Fmi2 => out.to_path_buf(),
        Face::Fmi3 => out.join("fmi3"),
    }
}

/// A platform an FMU can carry a binary for (FMI 2.0 section 2.3: `binaries/<platform>/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
    /// 64-bit ARM Linux (Raspberry Pi OS 64-bit, Jetson, Graviton): `binaries/aarch64-linux/`
    /// in both versions (docs/platforms.md "The folder name").
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 4] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Darwin64,
        Platform::Aarch64Linux,
    ];

    /// The folder name under `binaries/` of an FMI 3.0 FMU (FMI 3.0 section 2.5.1.1).
    pub fn fmi3_name(self) -> &'static str {
        match self {
            Platform::Linux64 => "x86_64-linux",
            Platform::Win64 => "x86_64-windows",
            Platform::Darwin64 => "x86_64-darwin",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The folder name under `binaries/` for FMI version `face`.
    pub fn dir_for(self, face: Face) -> &'static str {
        match face {
            Face::Fmi2 => self.name(),
            Face::Fmi3 => self.fmi3_name(),
        }
    }

    /// The folder name under `binaries/` (FMI 2.0; the name `fmu-tool pack` takes). FMI 2.0.4
    /// section 2.3 standardizes `linux64`, `win64`, `darwin64` for 64-bit x86 only and says that
    /// "for any other platforms" the FMI 3.0 platform tuple should be used: `aarch64-linux`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    pub fn from_name(s: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == s)
    }

    /// The file name cargo gives the `cdylib` of `crate_name` on this platform.
    pub fn cargo_lib_name(self, crate_name: &str) -> String {
        let c = crate_name.replace('-', "_");
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => format!("lib{c}.so"),
            Platform::Win64 => format!("{c}.dll"),
            Platform::Darwin64 => format!("lib{c}.dylib"),
        }
    }

    /// The binary's name inside the FMU: `<modelIdentifier>.<ext>`.
    pub fn fmu_lib_name(self, id: &str) -> String {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => format!("{id}.so"),
            Platform::Win64 => format!("{id}.dll"),
            Platform::Darwin64 => format!("{id}.dylib"),
        }
    }

    /// The object format and instruction set a binary for this platform must have.
    pub fn target(self) -> fmu_binary::Target {
        use fmu_binary::{Architecture, BinaryFormat, Target};
        let (format, arch) = match self {
            Platform::Linux64 => (BinaryFormat::Elf, Architecture::X86_64),
            Platform::Win64 => (BinaryFormat::Pe, Architecture::X86_64),
            Platform::Darwin64 => (BinaryFormat::MachO, Architecture::X86_64),
            Platform::Aarch64Linux => (BinaryFormat::Elf, Architecture::Aarch64),
        };
        Target { format, arch }
    }
}

pub use fmu_binary::{FMI2_CS_FUNCTIONS, FMI2_ME_FUNCTIONS, FMI3_FUNCTIONS};

/// Check that `bytes` is a shared library of `platform`'s format and instruction set, whole
/// (its size against its own headers), that exports all [`FMI2_CS_FUNCTIONS`],
/// [`FMI2_ME_FUNCTIONS`] (`export_fmi2!` emits them for every model: a co-simulation one
/// refuses them) and [`FMI3_FUNCTIONS`] (one binary serves both FMUs); the error names what is
/// wrong.
pub fn check_binary(platform: Platform, bytes: &[u8]) -> Result<(), String> {
    let mut wanted: Vec<(&str, &[&str])> = FACES
        .iter()
        .map(|f| {
            let v = fmu_binary::FmiVersion::of(f.version()).expect("a face is FMI 2.0 or 3.0");
            (v.label(), v.functions())
        })
        .collect();
    wanted.push(("2.0 Model Exchange", &FMI2_ME_FUNCTIONS));
    fmu_binary::check_exports(bytes, platform.target(), &wanted).map_err(|e| {
        if e.starts_with("does not export") {
            format!("{e}: build it with the crate's `export` feature")
        } else {
            e
        }
    })
}

/// Write `<out>/<id>.fmu` (FMI version `face`) with `modelDescription.xml`,
/// `documentation/index.html` and one binary per `(platform, bytes)` under
/// `binaries/<platform>/` (`linux64` / `x86_64-linux` ...). The archive is deterministic: entries sorted by name, the
/// DOS epoch 1980-01-01 as every timestamp, fixed permissions, deflate level 9 (the same
/// inputs give the same bytes). The binaries are checked with [`check_binary`] first; the
/// file is written to a temporary name and renamed, so a failed pack leaves no archive.
pub fn pack(
    f: &Fmu,
    face: Face,
    binaries: &[(Platform, Vec<u8>)],
    out: &Path,
) -> Result<PathBuf, String> {
    if binaries.is_empty() {
        return Err(format!("{}: no binary to pack", f.id));
    }
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        (
            "modelDescription.xml".into(),
            f.xml_for(face).into_bytes(),
            0o644,
        ),
        (
            "documentation/index.html".into(),
            f.html_for(face).into_bytes(),
            0o644,
        ),
    ];
    for (p, bytes) in binaries {
        check_binary(*p, bytes).map_err(|e| format!("{} {}: {e}", f.id, p.name()))?;
        let name = format!("binaries/{}/{}", p.dir_for(face), p.fmu_lib_name(f.id));
        if entries.iter().any(|e| e.0 == name) {
            return Err(format!("{}: {} given twice", f.id, p.name()));
        }
        entries.push((name, bytes.clone(), 0o755));
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));

    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let fmu = out.join(format!("{}.fmu", f.id));
    let tmp = out.join(format!(".{}.fmu.tmp", f.id));
    let write = || -> Result<(), String> {
        let file = std::fs::File::create(&tmp).map_err(|e| e.to_string())?;
        let mut zip = zip::ZipWriter::new(file);
        for (name, bytes, mode) in &entries {
            let opts = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .compression_level(Some(9))
                .last_modified_time(zip::DateTime::default())
                .unix_permissions(*mode);
            zip.start_file(name.as_str(), opts)
                .map_err(|e| e.to_string())?;
            zip.write_all(bytes).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        Ok(())
    };
    match write() {
        Ok(()) => std::fs::rename(&tmp, &fmu).map_err(|e| format!("{}: {e}", fmu.display()))?,
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            return Err(format!("{}: {e}", fmu.display()));
        }
    }
    Ok(fmu)
}
