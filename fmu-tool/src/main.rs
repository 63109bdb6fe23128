//! `fmu-tool`: the workspace's FMUs (the registry in lib.rs) and their generated files.
//!
//! ```text
//! fmu-tool gen            write modelDescription/<id>.xml, modelDescription/fmi3/<id>.xml and
//!                         target/fmu-docs/<id>/index.html (+ target/fmu-docs/fmi3/<id>/)
//! fmu-tool check          exit 1 when a checked-in modelDescription (2.0 or 3.0) differs from
//!                         the code
//! fmu-tool docs           write the documentation only
//! fmu-tool list           print "<model identifier> <crate>" per FMU
//! fmu-tool pack --out DIR PLATFORM=LIBDIR...
//!                         write DIR/<id>.fmu (FMI 2.0, binaries/<PLATFORM>/<id>.<ext>) and
//!                         DIR/fmi3/<id>.fmu (FMI 3.0, binaries/x86_64-linux/...) for every FMU
//!                         from LIBDIR/<cargo's name of the crate's cdylib> (PLATFORM: linux64,
//!                         win64, darwin64, aarch64-linux); checks the XML against the checked-in one and each
//!                         binary's format and its 34 FMI 2.0 and 75 FMI 3.0 exports first
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fmi_cs::Face;
use fmu_tool::{fmus, out_dir_for, pack, root, xml_path_for, Fmu, Platform, FACES};

const USAGE: &str = "usage: fmu-tool gen|check|docs|list\n       fmu-tool pack --out DIR PLATFORM=LIBDIR... (PLATFORM: linux64, win64, darwin64, aarch64-linux)";

fn write(path: &Path, text: &str) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, text)
}

fn doc_path(face: Face, f: &Fmu) -> PathBuf {
    let dir = root().join("target").join("fmu-docs");
    let dir = match face {
        Face::Fmi2 => dir,
        Face::Fmi3 => dir.join("fmi3"),
    };
    dir.join(f.id).join("index.html")
}

/// Whether the checked-in XML of `f` for `face` is what the code generates (explains when
/// not).
fn up_to_date(face: Face, f: &Fmu) -> bool {
    let xml_path = xml_path_for(face, f.id);
    match std::fs::read_to_string(&xml_path) {
        Ok(s) if s == f.xml_for(face) => true,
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
        for face in FACES {
            stale |= !up_to_date(face, &f);
        }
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
                    "{}: {e} (build it: cargo build --profile ship -p {c} --features {c}/export)",
                    lib.display(),
                    c = f.crate_name
                )
            })?;
            bins.push((*p, bytes));
        }
        for face in FACES {
            let fmu = pack(&f, face, &bins, &out_dir_for(face, &out))?;
            let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
            let plats: Vec<&str> = bins.iter().map(|(p, _)| p.dir_for(face)).collect();
            println!(
                "wrote {} (FMI {}, {} KiB; {})",
                fmu.display(),
                face.version(),
                size / 1024,
                plats.join(", ")
            );
        }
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
        if cmd == "list" {
            println!("{} {}", f.id, f.crate_name);
            continue;
        }
        for face in FACES {
            let xml_path = xml_path_for(face, f.id);
            let doc_path = doc_path(face, &f);
            let r = match cmd {
                "gen" => write(&xml_path, &f.xml_for(face))
                    .and_then(|_| write(&doc_path, &f.html_for(face)))
                    .map(|_| println!("wrote {} and {}", xml_path.display(), doc_path.display())),
                "docs" => write(&doc_path, &f.html_for(face))
                    .map(|_| println!("wrote {}", doc_path.display())),
                _ => {
                    if up_to_date(face, &f) {
                        println!("{}: up to date", xml_path.display());
                    } else {
                        failed = true;
                    }
                    Ok(())
                }
            };
            if let Err(e) = r {
                eprintln!("{}: {e}", f.id);
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
