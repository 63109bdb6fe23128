//! `fmu-tool`: writes and checks the generated files of every FMU of the workspace.
//!
//! ```text
//! fmu-tool gen            write modelDescription/<id>.xml and target/fmu-docs/<id>/index.html
//! fmu-tool check          exit 1 when a checked-in modelDescription/<id>.xml differs from the code
//! fmu-tool docs           write target/fmu-docs/<id>/index.html only
//! fmu-tool list           print the model identifiers
//! ```

use std::path::Path;
use std::process::ExitCode;

use fmu_tool::{fmus, root, xml_path};

fn write(path: &Path, text: &str) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, text)
}

fn main() -> ExitCode {
    let cmd = std::env::args().nth(1).unwrap_or_default();
    let root = root();
    let mut failed = false;
    for f in fmus() {
        let xml_path = xml_path(f.id);
        let doc_path = root
            .join("target")
            .join("fmu-docs")
            .join(f.id)
            .join("index.html");
        let r = match cmd.as_str() {
            "gen" => write(&xml_path, &(f.xml)())
                .and_then(|_| write(&doc_path, &(f.html)()))
                .map(|_| println!("wrote {} and {}", xml_path.display(), doc_path.display())),
            "docs" => {
                write(&doc_path, &(f.html)()).map(|_| println!("wrote {}", doc_path.display()))
            }
            "check" => {
                match std::fs::read_to_string(&xml_path) {
                    Ok(s) if s == (f.xml)() => println!("{}: up to date", xml_path.display()),
                    Ok(_) => {
                        eprintln!(
                            "{} is out of date with the variable table: run scripts/gen_model_description.sh",
                            xml_path.display()
                        );
                        failed = true;
                    }
                    Err(e) => {
                        eprintln!(
                            "{}: {e}: run scripts/gen_model_description.sh",
                            xml_path.display()
                        );
                        failed = true;
                    }
                }
                Ok(())
            }
            "list" => {
                println!("{}", f.id);
                Ok(())
            }
            _ => {
                eprintln!("usage: fmu-tool gen|check|docs|list");
                return ExitCode::from(2);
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
