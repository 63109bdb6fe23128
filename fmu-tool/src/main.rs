//! `fmu-tool`: the workspace's FMUs (the registry in lib.rs) and their generated files.
//!
//! ```text
//! fmu-tool gen            write modelDescription/<id>.xml and target/fmu-docs/<id>/index.html
//! fmu-tool check          exit 1 when a checked-in modelDescription/<id>.xml differs from the code
//! fmu-tool docs           write target/fmu-docs/<id>/index.html only
//! fmu-tool list           print "<model identifier> <crate>" per FMU
//! fmu-tool pack --out DIR PLATFORM=LIBDIR...
//!                         write DIR/<id>.fmu for every FMU with binaries/<PLATFORM>/<id>.<ext>
//!                         from LIBDIR/<cargo's name of the crate's cdylib> (PLATFORM: linux64,
//!                         win64, darwin64); checks the XML against the checked-in one and each
//!                         binary's format and its 34 FMI 2.0 exports first
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmu_tool::{fmus, pack, root, xml_path, Fmu, Platform};

const USAGE: &str = "usage: fmu-tool gen|check|docs|list\n       fmu-tool pack --out DIR PLATFORM=LIBDIR... (PLATFORM: linux64, win64, darwin64)";

fn write(path: &Path, text: &str) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, text)
}

fn doc_path(f: &Fmu) -> PathBuf {
    root()
        .join("target")
        .join("fmu-docs")
        .join(f.id)
        .join("index.html")
}

/// Whether the checked-in XML of `f` is what the code generates (explains when not).
fn up_to_date(f: &Fmu) -> bool {
    let xml_path = xml_path(f.id);
    match std::fs::read_to_string(&xml_path) {
        Ok(s) if s == (f.xml)() => true,
        Ok(_) => {
            eprintln!(
                "{} is out of date with the variable table: run scripts/gen_model_description.sh",
                xml_path.display()
            );
            false
        }
        Err(e) => {
            eprintln!(
                "{}: {e}: run scripts/gen_model_description.sh",
                xml_path.display()
            );
            false
        }
    }
}

fn pack_all(args: &[String]) -> Result<(), String> {
    let mut out: Option<PathBuf> = None;
    let mut dirs: Vec<(Platform, PathBuf)> = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--out" {
            out = Some(it.next().ok_or("--out needs a folder")?.into());
        } else if let Some((p, d)) = a.split_once('=') {
            let p = Platform::from_name(p).ok_or(format!("unknown platform {p:?}"))?;
            if dirs.iter().any(|(q, _)| *q == p) {
                return Err(format!("{} given twice", p.name()));
            }
            dirs.push((p, d.into()));
        } else {
            return Err(format!("unexpected argument {a:?}"));
        }
    }
    let out = out.ok_or("--out DIR is required")?;
    if dirs.is_empty() {
        return Err("no PLATFORM=LIBDIR given".into());
    }
    let mut stale = false;
    for f in fmus() {
        stale |= !up_to_date(&f);
    }
    if stale {
        return Err("not packing: a modelDescription/<id>.xml is out of date".into());
    }
    for f in fmus() {
        let mut bins = Vec::new();
        for (p, dir) in &dirs {
            let lib = dir.join(p.cargo_lib_name(f.crate_name));
            let bytes = std::fs::read(&lib).map_err(|e| {
                format!(
                    "{}: {e} (build it: cargo build --release -p {c} --features {c}/export)",
                    lib.display(),
                    c = f.crate_name
                )
            })?;
            bins.push((*p, bytes));
        }
        let fmu = pack(&f, &bins, &out)?;
        let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
        let plats: Vec<&str> = bins.iter().map(|(p, _)| p.name()).collect();
        println!(
            "wrote {} ({} KiB; {})",
            fmu.display(),
            size / 1024,
            plats.join(", ")
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cmd = args.first().map(String::as_str).unwrap_or_default();
    let mut failed = false;
    match cmd {
        "pack" => {
            return match pack_all(&args[1..]) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("fmu-tool pack: error: {e}");
                    if e.starts_with("unexpected") || e.contains("required") {
                        eprintln!("{USAGE}");
                    }
                    ExitCode::FAILURE
                }
            };
        }
        "gen" | "docs" | "check" | "list" => {}
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    }
    for f in fmus() {
        let xml_path = xml_path(f.id);
        let doc_path = doc_path(&f);
        let r = match cmd {
            "gen" => write(&xml_path, &(f.xml)())
                .and_then(|_| write(&doc_path, &(f.html)()))
                .map(|_| println!("wrote {} and {}", xml_path.display(), doc_path.display())),
            "docs" => {
                write(&doc_path, &(f.html)()).map(|_| println!("wrote {}", doc_path.display()))
            }
            "check" => {
                if up_to_date(&f) {
                    println!("{}: up to date", xml_path.display());
                } else {
                    failed = true;
                }
                Ok(())
            }
            _ => {
                println!("{} {}", f.id, f.crate_name);
                Ok(())
            }
        };
        if let Err(e) = r {
            eprintln!("{}: {e}", f.id);
            failed = true;
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
