"""A broken FMU is bad input for every command: exit 2, one message naming the file and the
problem, no traceback, nothing flown and no crash.

Each kind of damage is made from the packed dist/QuadrotorPlant.fmu: no binary for this
platform, a modelDescription whose GUID is not the binary's, the binary truncated (at half:
only its debug sections and section headers are cut, the loader would still map it; and at
300 kB: inside the code, where dlopen dies with SIGBUS), the archive itself truncated, and
another platform's binary (aarch64) in this platform's folder. Every console command runs
from a temporary folder outside the repository: quadsim-fly, quadsim-compare,
quadsim-campaign (one message, not every flight's), quadsim-build-ssp, quadsim-cross-check,
quadsim-ssp (the broken FMU inside an SSP), and the Rust master target/release/quadsim.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DIST = ROOT / "dist"
PLANT = DIST / "QuadrotorPlant.fmu"
CONTROLLER = DIST / "QuadrotorController.fmu"
SSP = DIST / "QuadrotorClosedLoop.ssp"
BIN = Path(sys.executable).parent          # .venv/bin: the console commands
LIB = "binaries/linux64/QuadrotorPlant.so"

# kind -> the words its message must hold
KINDS = {
    "no_binary": "has no binary for this platform",
    "wrong_guid": "does not match",
    "truncated_binary_debug": "is truncated",
    "truncated_binary_code": "is truncated",
    "truncated_zip": "cannot be read as an FMU",
    "wrong_platform": "built for Aarch64",
}


def _rewrite(src: Path, dst: Path, fn):
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zo:
        for it in zi.infolist():
            data = fn(it.filename, zi.read(it.filename))
            if data is not None:
                zo.writestr(it, data)


def _make(kind: str, dst: Path):
    if kind == "no_binary":
        _rewrite(PLANT, dst, lambda n, d: None if n.startswith("binaries/linux64/") else d)
    elif kind == "wrong_guid":
        _rewrite(PLANT, dst, lambda n, d: d.replace(b'guid="{', b'guid="{0')
                 if n == "modelDescription.xml" else d)
    elif kind == "truncated_binary_debug":
        _rewrite(PLANT, dst, lambda n, d: d[:len(d) // 2] if n == LIB else d)
    elif kind == "truncated_binary_code":
        _rewrite(PLANT, dst, lambda n, d: d[:300_000] if n == LIB else d)
    elif kind == "truncated_zip":
        b = PLANT.read_bytes()
        dst.write_bytes(b[:len(b) // 2])
    elif kind == "wrong_platform":
        with zipfile.ZipFile(PLANT) as z:
            arm = "binaries/aarch64-linux/QuadrotorPlant.so"
            if arm not in z.namelist():
                if os.environ.get("CI") == "true":
                    pytest.fail("dist/QuadrotorPlant.fmu has no aarch64-linux binary", pytrace=False)
                pytest.skip("dist/QuadrotorPlant.fmu has no aarch64-linux binary (FMU_SKIP_AARCH64=1?)")
            other = z.read(arm)
        _rewrite(PLANT, dst, lambda n, d: other if n == LIB else d)
    else:
        raise AssertionError(kind)


@pytest.fixture(scope="module")
def broken(tmp_path_factory):
    for f in (PLANT, CONTROLLER, SSP):
        if not f.is_file():
            pytest.fail(f"{f.relative_to(ROOT)} is missing: run scripts/build_fmus.sh", pytrace=False)
    d = tmp_path_factory.mktemp("broken")
    return d


def _broken_fmu(broken: Path, kind: str) -> Path:
    f = broken / kind / "QuadrotorPlant.fmu"   # a dist-like folder: the FMU under its own name
    if not f.is_file():
        f.parent.mkdir(exist_ok=True)
        _make(kind, f)
        shutil.copyfile(CONTROLLER, f.parent / CONTROLLER.name)
    return f


def _broken_ssp(broken: Path, kind: str) -> Path:
    f = broken / kind / "QuadrotorClosedLoop.ssp"
    if not f.is_file():
        fmu = _broken_fmu(broken, kind).read_bytes()
        _rewrite(SSP, f, lambda n, d: fmu if n.endswith("QuadrotorPlant.fmu") else d)
    return f


def _commands(broken: Path, kind: str, rust_master: Path):
    fmu = _broken_fmu(broken, kind)
    out = broken / kind / "out"
    scen = str(ROOT / "scenarios" / "paper_mission.json")
    return {
        "quadsim-fly": [str(BIN / "quadsim-fly"), "--no-progress", "--out", str(out),
                        "--plant", str(fmu), scen],
        "quadsim-fly (fmpy engine)": [str(BIN / "quadsim-fly"), "--no-progress", "--engine",
                                      "fmpy", "--out", str(out), "--plant", str(fmu), scen],
        "quadsim-compare": [str(BIN / "quadsim-compare"), "--no-progress", "--out", str(out),
                            "--plant", str(fmu)],
        "quadsim-campaign": [str(BIN / "quadsim-campaign"), "--no-progress", "--flights", "4",
                             "--duration", "1", "--workers", "1", "--out", str(out),
                             "--plant", str(fmu), str(ROOT / "campaigns" / "paper_mission_200.json")],
        "quadsim-build-ssp": [str(BIN / "quadsim-build-ssp"), "--dist", str(fmu.parent),
                              "--out", str(out / "x.ssp")],
        "quadsim-cross-check": [str(BIN / "quadsim-cross-check"), "--dist", str(fmu.parent),
                                "--out", str(out / "cross-check")],
        "quadsim-ssp": [str(BIN / "quadsim-ssp"), "--ssp", str(_broken_ssp(broken, kind)),
                        "--duration", "1", "--csv", str(out / "ssp.csv")],
        "quadsim (Rust master)": [str(rust_master), "--quiet", "--out", str(out),
                                  "--plant", str(fmu), scen],
    }


COMMANDS = ["quadsim-fly", "quadsim-fly (fmpy engine)", "quadsim-compare", "quadsim-campaign",
            "quadsim-build-ssp", "quadsim-cross-check", "quadsim-ssp", "quadsim (Rust master)"]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("kind", list(KINDS))
def test_a_broken_fmu_is_one_message_and_exit_2(broken, rust_master, tmp_path, kind, command):
    cmd = _commands(broken, kind, rust_master)[command]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    text = r.stdout + r.stderr
    assert r.returncode == 2, f"{command} on {kind}: exit {r.returncode}\n{text[-3000:]}"
    assert "Traceback" not in text, f"{command} on {kind}:\n{text[-3000:]}"
    errors = [ln for ln in text.splitlines() if "error:" in ln or "error" == ln[:5]]
    assert len(errors) == 1, f"{command} on {kind}: {len(errors)} error lines\n{text[-3000:]}"
    assert KINDS[kind] in text, f"{command} on {kind}: {text[-3000:]}"
    name = "QuadrotorClosedLoop.ssp" if command == "quadsim-ssp" else "QuadrotorPlant.fmu"
    assert name in errors[0], f"{command} on {kind}: the message names no file: {errors[0]}"
    # nothing flown: no trajectory anywhere under the command's output folder
    out = broken / kind / "out"
    assert not list(out.rglob("trajectory.csv")) if out.exists() else True
    assert not list(tmp_path.iterdir()), f"{command} wrote into the working folder"


def test_quadsim_fly_refuses_an_out_that_is_a_file_before_flying(tmp_path):
    f = tmp_path / "a_file"
    f.write_text("keep me\n")
    r = subprocess.run([str(BIN / "quadsim-fly"), "--no-progress", "--out", str(f)],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and f"--out {f} is a file, not a folder" in r.stderr
    assert "rows" not in r.stderr, "it flew before refusing"
    assert f.read_text() == "keep me\n"
