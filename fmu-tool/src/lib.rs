//! The workspace's FMUs, listed once, and what is made from them: modelDescription.xml,
//! documentation/index.html and the `.fmu` archives (used by the `fmu-tool` binary, by
//! `scripts/build_fmus.sh` through `fmu-tool list`, and by the drift test).
//!
//! Adding a model: its crate (a `cdylib` with an `export` feature, implementing
//! `fmi_cs::Model`), its member line in the workspace `Cargo.toml`, a dependency here and one
//! line in [`fmus`].

use std::io::Write;
use std::path::{Path, PathBuf};

use fmi_cs::Model;

/// One FMU of the workspace: identifier, crate, XML and documentation generators.
pub struct Fmu {
    /// The FMI model identifier (the archive's and the binary's name).
    pub id: &'static str,
    /// The crate that builds its shared library (`cargo build -p <crate> --features <crate>/export`).
    pub crate_name: &'static str,
    pub xml: fn() -> String,
    pub html: fn() -> String,
}

fn fmu<M: Model>(crate_name: &'static str) -> Fmu {
    Fmu {
        id: M::INFO.model_identifier,
        crate_name,
        xml: fmi_cs::xml::model_description::<M>,
        html: fmi_cs::html::documentation::<M>,
    }
}

/// Every FMU of the workspace: the model registry.
pub fn fmus() -> Vec<Fmu> {
    vec![
        fmu::<fmu_plant::Plant>("fmu-plant"),
        fmu::<fmu_controller::Controller>("fmu-controller"),
    ]
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Where the checked-in modelDescription of `id` lives.
pub fn xml_path(id: &str) -> PathBuf {
    root().join("modelDescription").join(format!("{id}.xml"))
}

/// A platform an FMU can carry a binary for (FMI 2.0 section 2.3: `binaries/<platform>/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder name under `binaries/`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    pub fn from_name(s: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == s)
    }

    /// The file name cargo gives the `cdylib` of `crate_name` on this platform.
    pub fn cargo_lib_name(self, crate_name: &str) -> String {
        let c = crate_name.replace('-', "_");
        match self {
            Platform::Linux64 => format!("lib{c}.so"),
            Platform::Win64 => format!("{c}.dll"),
            Platform::Darwin64 => format!("lib{c}.dylib"),
        }
    }

    /// The binary's name inside the FMU: `<modelIdentifier>.<ext>`.
    pub fn fmu_lib_name(self, id: &str) -> String {
        match self {
            Platform::Linux64 => format!("{id}.so"),
            Platform::Win64 => format!("{id}.dll"),
            Platform::Darwin64 => format!("{id}.dylib"),
        }
    }

    /// The object format a binary for this platform must have.
    fn format(self) -> object::BinaryFormat {
        match self {
            Platform::Linux64 => object::BinaryFormat::Elf,
            Platform::Win64 => object::BinaryFormat::Pe,
            Platform::Darwin64 => object::BinaryFormat::MachO,
        }
    }
}

/// Every function an FMI 2.0 co-simulation FMU must export (FMI 2.0.x, sections 2.1 and 4.2).
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Check that `bytes` is a 64-bit x86 shared library of `platform`'s format that exports all
/// [`FMI2_CS_FUNCTIONS`]; the error names what is wrong.
pub fn check_binary(platform: Platform, bytes: &[u8]) -> Result<(), String> {
    use object::{Object, ObjectSymbol};
    let file = object::File::parse(bytes).map_err(|e| format!("not a shared library: {e}"))?;
    if file.format() != platform.format() {
        return Err(format!(
            "is {:?}, but {} needs {:?}",
            file.format(),
            platform.name(),
            platform.format()
        ));
    }
    if file.architecture() != object::Architecture::X86_64 {
        return Err(format!("is {:?}, not x86-64", file.architecture()));
    }
    let mut names: Vec<String> = match platform {
        Platform::Linux64 => file
            .dynamic_symbols()
            .filter(|s| s.is_definition() && s.is_global())
            .filter_map(|s| s.name().ok().map(str::to_string))
            .collect(),
        // PE export table; Mach-O exports carry a leading underscore
        _ => file
            .exports()
            .map_err(|e| format!("cannot read its exports: {e}"))?
            .iter()
            .filter_map(|e| std::str::from_utf8(e.name()).ok())
            .map(|n| n.strip_prefix('_').unwrap_or(n).to_string())
            .collect(),
    };
    names.sort();
    let missing: Vec<&str> = FMI2_CS_FUNCTIONS
        .iter()
        .copied()
        .filter(|f| names.binary_search_by(|n| n.as_str().cmp(f)).is_err())
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "does not export {} of the {} FMI 2.0 functions ({}{}): build it with the crate's \
             `export` feature",
            missing.len(),
            FMI2_CS_FUNCTIONS.len(),
            missing[..missing.len().min(4)].join(", "),
            if missing.len() > 4 { ", ..." } else { "" }
        ))
    }
}

/// Write `<out>/<id>.fmu` with `modelDescription.xml`, `documentation/index.html` and one
/// binary per `(platform, bytes)`. The archive is deterministic: entries sorted by name, the
/// DOS epoch 1980-01-01 as every timestamp, fixed permissions, deflate level 9 (the same
/// inputs give the same bytes). The binaries are checked with [`check_binary`] first; the
/// file is written to a temporary name and renamed, so a failed pack leaves no archive.
pub fn pack(f: &Fmu, binaries: &[(Platform, Vec<u8>)], out: &Path) -> Result<PathBuf, String> {
    if binaries.is_empty() {
        return Err(format!("{}: no binary to pack", f.id));
    }
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        ("modelDescription.xml".into(), (f.xml)().into_bytes(), 0o644),
        (
            "documentation/index.html".into(),
            (f.html)().into_bytes(),
            0o644,
        ),
    ];
    for (p, bytes) in binaries {
        check_binary(*p, bytes).map_err(|e| format!("{} {}: {e}", f.id, p.name()))?;
        let name = format!("binaries/{}/{}", p.name(), p.fmu_lib_name(f.id));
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
