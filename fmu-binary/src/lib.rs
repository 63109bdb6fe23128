//! An FMU's shared library checked before anyone loads it.
//!
//! `dlopen` of a damaged library does not fail cleanly: a file cut short inside a segment the
//! loader maps kills the process with SIGBUS when the code is touched, and a library of another
//! instruction set fails with the loader's terse message. [`check`] reads the bytes instead:
//! the object format and word size, the instruction set, the file's size against what its own
//! headers describe (program and section header tables, every segment and section), that it
//! is a shared library, and that it exports every function its FMI version requires. Used by
//! `fmu-tool pack` (before an FMU is written) and by the masters (before an FMU is loaded).

use object::read::elf::FileHeader;
use object::{Object, ObjectSection, ObjectSegment, ObjectSymbol};

pub use object::{Architecture, BinaryFormat};

/// What a library must be to run here: its object format and instruction set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Target {
    pub format: BinaryFormat,
    pub arch: Architecture,
}

impl Target {
    /// The platform this program runs on (None where no FMU platform matches it).
    pub fn host() -> Option<Target> {
        let format = if cfg!(target_os = "windows") {
            BinaryFormat::Pe
        } else if cfg!(target_os = "macos") {
            BinaryFormat::MachO
        } else if cfg!(target_os = "linux") {
            BinaryFormat::Elf
        } else {
            return None;
        };
        let arch = if cfg!(target_arch = "x86_64") {
            Architecture::X86_64
        } else if cfg!(target_arch = "aarch64") {
            Architecture::Aarch64
        } else {
            return None;
        };
        Some(Target { format, arch })
    }
}

/// An FMI version, for the functions its binary must export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl FmiVersion {
    /// The version a modelDescription's `fmiVersion` names ("2.0", "3.0", "3.0.1"), if one of
    /// these two.
    pub fn of(fmi_version: &str) -> Option<FmiVersion> {
        match fmi_version.split('.').next() {
            Some("2") => Some(FmiVersion::V2),
            Some("3") => Some(FmiVersion::V3),
            _ => None,
        }
    }

    /// "2.0" or "3.0".
    pub fn label(self) -> &'static str {
        match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        }
    }

    /// The functions a co-simulation binary of this version must export.
    pub fn functions(self) -> &'static [&'static str] {
        match self {
            FmiVersion::V2 => &FMI2_CS_FUNCTIONS,
            FmiVersion::V3 => &FMI3_FUNCTIONS,
        }
    }
}

/// The functions an FMI 2.0 Model Exchange FMU exports beyond the common ones of
/// [`FMI2_CS_FUNCTIONS`] (FMI 2.0.x, section 3.2).
pub const FMI2_ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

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

/// Every function of `fmi3Functions.h` (FMI 3.0.x): an FMI 3.0 binary exports them all (the
/// ones of interfaces it does not support refuse with a message).
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Check `bytes` as a shared library for `target` that exports every function of each of
/// `versions`; the error says what is wrong in words (it follows the library's path).
pub fn check(bytes: &[u8], target: Target, versions: &[FmiVersion]) -> Result<(), String> {
    let wanted: Vec<(&str, &[&str])> = versions
        .iter()
        .map(|v| (v.label(), v.functions()))
        .collect();
    check_exports(bytes, target, &wanted)
}

/// [`check`] with the function lists given: `(label, functions)`, each list wholly exported
/// (the label names it in the error: "FMI 2.0", "FMI 2.0 Model Exchange").
pub fn check_exports(
    bytes: &[u8],
    target: Target,
    wanted: &[(&str, &[&str])],
) -> Result<(), String> {
    if bytes.is_empty() {
        return Err("is empty".into());
    }
    let kind = object::FileKind::parse(bytes).map_err(|_| {
        let head: Vec<String> = bytes.iter().take(4).map(|b| format!("{b:02x}")).collect();
        format!(
            "is not a shared library (no object format starts with the bytes {})",
            head.join(" ")
        )
    })?;
    let want64 = match target.format {
        BinaryFormat::Elf => object::FileKind::Elf64,
        BinaryFormat::Pe => object::FileKind::Pe64,
        BinaryFormat::MachO => object::FileKind::MachO64,
        f => return Err(format!("cannot check a {f:?} binary")),
    };
    if kind != want64 {
        return Err(format!(
            "is {kind:?}, but this platform needs a 64-bit {:?} shared library",
            target.format
        ));
    }
    if kind == object::FileKind::Elf64 {
        elf_headers_fit(bytes)?;
    }
    let file = object::File::parse(bytes).map_err(|e| format!("is damaged: {e}"))?;
    if file.architecture() != target.arch {
        return Err(format!(
            "is built for {:?}, but this platform needs {:?}",
            file.architecture(),
            target.arch
        ));
    }
    if file.kind() != object::ObjectKind::Dynamic {
        return Err(format!(
            "is not a shared library (object kind {:?})",
            file.kind()
        ));
    }
    let len = bytes.len() as u64;
    let ranges = file
        .segments()
        .filter_map(|s| {
            let (offset, size) = s.file_range();
            offset.checked_add(size)
        })
        .chain(
            file.sections()
                .filter_map(|s| s.file_range().and_then(|(o, n)| o.checked_add(n))),
        );
    if let Some(end) = ranges.max().filter(|&end| end > len) {
        return Err(truncated(end, len));
    }
    let mut names: Vec<String> = match target.format {
        BinaryFormat::Elf => file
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
    for (label, wanted) in wanted {
        let missing: Vec<&str> = wanted
            .iter()
            .copied()
            .filter(|f| names.binary_search_by(|n| n.as_str().cmp(f)).is_err())
            .collect();
        if !missing.is_empty() {
            return Err(format!(
                "does not export {} of the {} FMI {} functions ({}{})",
                missing.len(),
                wanted.len(),
                label,
                missing[..missing.len().min(4)].join(", "),
                if missing.len() > 4 { ", ..." } else { "" }
            ));
        }
    }
    Ok(())
}

/// [`check`] of the library file at `path` for this platform ([`Target::host`]), as the
/// masters do before they load it; the error says what is wrong in words.
pub fn check_file(path: &std::path::Path, version: FmiVersion) -> Result<(), String> {
    let target = Target::host().ok_or("this platform has no FMI binary folder")?;
    let bytes = std::fs::read(path).map_err(|e| format!("cannot be read: {e}"))?;
    check(&bytes, target, &[version])
}

fn truncated(need: u64, len: u64) -> String {
    format!("is truncated: its own headers describe {need} bytes, the file has {len}")
}

/// The ELF header's program and section header tables lie inside the file (object's full
/// parse would only say "invalid offset" for a file cut short).
fn elf_headers_fit(bytes: &[u8]) -> Result<(), String> {
    let h = object::elf::FileHeader64::<object::Endianness>::parse(bytes)
        .map_err(|e| format!("is damaged: {e}"))?;
    let e = h.endian().map_err(|e| format!("is damaged: {e}"))?;
    let table = |off: u64, n: u16, size: u16| off.saturating_add(u64::from(n) * u64::from(size));
    let need = table(h.e_phoff(e), h.e_phnum(e), h.e_phentsize(e)).max(table(
        h.e_shoff(e),
        h.e_shnum(e),
        h.e_shentsize(e),
    ));
    let len = bytes.len() as u64;
    if need > len {
        return Err(truncated(need, len));
    }
    Ok(())
}
