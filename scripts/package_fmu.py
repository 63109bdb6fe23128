#!/usr/bin/env python3
"""Pack one FMI 2.0 co-simulation FMU from its built pieces.

    package_fmu.py --id QuadrotorPlant --lib target/release/libfmu_plant.so [--out dist]

takes modelDescription/<id>.xml, the shared library and target/fmu-docs/<id>/index.html and
writes <out>/<id>.fmu with the layout of the FMI 2.0 standard:

    modelDescription.xml
    binaries/linux64/<id>.so
    documentation/index.html

The archive is deterministic (sorted entries, fixed timestamps), so the same inputs give the
same bytes. Before packing it checks that the XML's modelIdentifier is <id> and that the
library exports the FMI 2.0 co-simulation functions (it must be built with the crate's
`export` feature).
"""

from __future__ import annotations

import argparse
import ctypes
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Every function an FMI 2.0 co-simulation FMU must export (FMI 2.0.x, sections 2.1 and 4.2).
FMI2_CS_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()

FIXED_DATE = (1980, 1, 1, 0, 0, 0)


def fail(msg: str) -> None:
    print(f"package_fmu: error: {msg}", file=sys.stderr)
    sys.exit(1)


def check_xml(xml: Path, model_id: str) -> None:
    try:
        root = ET.parse(xml).getroot()
    except ET.ParseError as e:
        fail(f"{xml}: not well-formed XML: {e}")
    if root.tag != "fmiModelDescription" or root.get("fmiVersion") != "2.0":
        fail(f"{xml}: not an FMI 2.0 modelDescription")
    cs = root.find("CoSimulation")
    if cs is None:
        fail(f"{xml}: no <CoSimulation> element")
    if cs.get("modelIdentifier") != model_id:
        fail(f"{xml}: modelIdentifier is {cs.get('modelIdentifier')!r}, expected {model_id!r}")


def check_exports(lib: Path, crate_hint: str) -> None:
    try:
        dll = ctypes.CDLL(str(lib.resolve()))
    except OSError as e:
        fail(f"cannot load {lib}: {e}")
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(dll, f)]
    if missing:
        fail(f"{lib} does not export {', '.join(missing[:4])}{' ...' if len(missing) > 4 else ''}: "
             f"build it with `cargo build --release -p {crate_hint} --features {crate_hint}/export`")


def pack(model_id: str, xml: Path, lib: Path, doc: Path, out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    fmu = out / f"{model_id}.fmu"
    entries = [
        ("binaries/linux64/" + model_id + ".so", lib, 0o755),
        ("documentation/index.html", doc, 0o644),
        ("modelDescription.xml", xml, 0o644),
    ]
    fd, tmp = tempfile.mkstemp(prefix=f".{model_id}.", suffix=".fmu", dir=out)
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=9) as zf:
            for arcname, src, mode in sorted(entries):
                info = zipfile.ZipInfo(arcname, date_time=FIXED_DATE)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.external_attr = (0o100000 | mode) << 16
                info.create_system = 3  # unix, so the mode bits are read back
                zf.writestr(info, src.read_bytes())
        os.chmod(tmp, 0o644)  # mkstemp makes it 0600; an FMU is a readable artefact
        os.replace(tmp, fmu)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return fmu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--id", required=True, help="model identifier, e.g. QuadrotorPlant")
    ap.add_argument("--lib", required=True, type=Path, help="the cdylib built with the export feature")
    ap.add_argument("--crate", default=None, help="crate name (for the error message)")
    ap.add_argument("--xml", type=Path, default=None, help="default: modelDescription/<id>.xml")
    ap.add_argument("--doc", type=Path, default=None, help="default: target/fmu-docs/<id>/index.html")
    ap.add_argument("--out", type=Path, default=ROOT / "dist")
    a = ap.parse_args()

    xml = a.xml or ROOT / "modelDescription" / f"{a.id}.xml"
    doc = a.doc or ROOT / "target" / "fmu-docs" / a.id / "index.html"
    for what, p, hint in (("model description", xml, "scripts/gen_model_description.sh"),
                          ("documentation", doc, "cargo run --release -p fmu-tool -- docs"),
                          ("shared library", a.lib, "scripts/build_fmus.sh")):
        if not p.is_file():
            fail(f"{what} {p} not found (run {hint})")
    check_xml(xml, a.id)
    check_exports(a.lib, a.crate or "<crate>")
    fmu = pack(a.id, xml, a.lib, doc, a.out)
    print(f"package_fmu: wrote {fmu.relative_to(ROOT) if fmu.is_relative_to(ROOT) else fmu} "
          f"({fmu.stat().st_size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
