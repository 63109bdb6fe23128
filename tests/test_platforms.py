"""The win64 binaries of both FMUs fly the same flight as the linux64 ones, bit for bit.

tests/win64/importer.c (our own minimal FMI 2.0 importer) is compiled twice: with mingw-w64
for Windows (it loads binaries/win64/*.dll with LoadLibrary and runs under Debian's wine64)
and with gcc for Linux (binaries/linux64/*.so with dlopen). Both fly the first 20 s of the
paper mission at 1 ms through the closed loop of docs/scenario-format.md and write every
output of both FMUs at every step as raw doubles; the two files must be equal byte for byte,
and the linux64 run must equal the fmpy master's (python/quadsim) to the last bit too. The
same program runs the state machine and misuse essentials (wrong GUID, calls in the wrong
state, FMU state get/set and serialize/deserialize round trips) on each DLL and each .so.

wine 8.0 (bookworm) lacks bcryptprimitives.dll, which Rust's std imports (ProcessPrng): the
test builds tests/win64/processprng_stub.c into that DLL next to the test program only; the
FMUs never carry it.

Outside CI a missing mingw-w64/wine or an FMU without win64 binaries skips these tests; in CI
(CI=true) it fails them.
"""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

import quadsim.scenario as sc  # noqa: E402
from quadsim.master import run_scenario  # noqa: E402
from quadsim.wiring import WIRING  # noqa: E402

SRC = ROOT / "tests" / "win64"
FMUS = {"plant": ROOT / "dist" / "QuadrotorPlant.fmu",
        "controller": ROOT / "dist" / "QuadrotorController.fmu"}
SECONDS = 20.0
WINE = next((p for p in ("/usr/lib/wine/wine64", shutil.which("wine64") or "",
                         shutil.which("wine") or "") if p and os.access(p, os.X_OK)), None)


def _unavailable(why: str):
    if os.environ.get("CI") == "true":
        pytest.fail(f"{why} (CI must run the win64 test: scripts/setup.sh installs it)",
                    pytrace=False)
    pytest.skip(why)


def _hex(x: float) -> str:
    return "%016x" % struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def _run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)
    assert r.returncode == 0, f"{cmd[0]} failed ({r.returncode}):\n{r.stdout}\n{r.stderr[-4000:]}"
    return r


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """Both importers built, both FMUs' binaries extracted, the flight's configuration."""
    for tool in ("gcc", "x86_64-w64-mingw32-gcc"):
        if shutil.which(tool) is None:
            _unavailable(f"{tool} is not installed")
    if WINE is None:
        _unavailable("wine64 is not installed")
    for role, fmu in FMUS.items():
        if not fmu.is_file():
            pytest.fail(f"{fmu.relative_to(ROOT)} is missing: run scripts/build_fmus.sh",
                        pytrace=False)
    d = tmp_path_factory.mktemp("win64")
    libs = {}
    for role, fmu in FMUS.items():
        with zipfile.ZipFile(fmu) as z:
            names = z.namelist()
            ident = fmu.stem
            for plat, ext in (("linux64", "so"), ("win64", "dll")):
                arc = f"binaries/{plat}/{ident}.{ext}"
                if arc not in names:
                    _unavailable(f"{fmu.name} has no {arc} (built with FMU_SKIP_WIN64=1?)")
                (d / plat).mkdir(exist_ok=True)
                out = d / plat / f"{ident}.{ext}"
                out.write_bytes(z.read(arc))
                libs[(role, plat)] = out
    warn = ["-O2", "-std=c99", "-Wall", "-Wextra", "-Werror"]
    _run(["gcc", *warn, "-o", str(d / "linux64" / "importer"), str(SRC / "importer.c"), "-ldl"])
    _run(["x86_64-w64-mingw32-gcc", *warn, "-o", str(d / "win64" / "importer.exe"),
          str(SRC / "importer.c")])
    # test only: the ProcessPrng stub beside importer.exe (see the module docstring)
    _run(["x86_64-w64-mingw32-gcc", "-O2", "-Wall", "-Werror", "-shared", "-o",
          str(d / "win64" / "bcryptprimitives.dll"), str(SRC / "processprng_stub.c"),
          "-ladvapi32"])

    s = sc.load_scenario(str(ROOT / "scenarios" / "paper_mission.json"))
    s = dict(s, duration=SECONDS)
    pvals, cvals, pinfo, cinfo = sc.resolve(s, FMUS["plant"], FMUS["controller"])
    assert s["algorithm"] == "gauss-seidel" and s.get("clock", "exact") == "exact"
    assert sc.output_every(s) == 1 and s["reference"]["kind"] == "paper_helix"
    assert sc.reference_function(s["reference"]) is None, "the importer has no external reference"
    lines = [f"guid 0 {pinfo.model_description.guid}", f"guid 1 {cinfo.model_description.guid}",
             f"steps {sc.n_steps(s)}", f"step {_hex(s['step'])}", f"start {_hex(s['start_time'])}"]
    for r, vals in ((0, pvals), (1, cvals)):
        for v, x in vals:
            if v.type == "Real":
                lines.append(f"real {r} {v.valueReference} {_hex(x)}")
            elif v.type in ("Integer", "Enumeration"):
                lines.append(f"int {r} {v.valueReference} {int(x)}")
            else:
                lines.append(f"bool {r} {v.valueReference} {1 if x else 0}")
    # the wiring of wiring.json, in its order (the order the masters set the inputs)
    for a, b in WIRING.plant_to_controller:
        lines.append(f"p2c {pinfo.variables[a].valueReference} {cinfo.variables[b].valueReference}")
    for a, b in WIRING.controller_to_plant:
        lines.append(f"c2p {cinfo.variables[a].valueReference} {pinfo.variables[b].valueReference}")
    columns = ["time"]
    for r, role, info in ((0, "plant", pinfo), (1, "controller", cinfo)):
        reals = [v for v in info.outputs if v.type == "Real"]
        bools = [v for v in info.outputs if v.type == "Boolean"]
        assert len(reals) + len(bools) == len(info.outputs), "an output of another type"
        for v in reals:
            lines.append(f"out {r} real {v.valueReference}")
        for v in bools:
            lines.append(f"out {r} bool {v.valueReference}")
        columns += [f"{role}.{v.name}" for v in reals + bools]
    cfg = d / "flight.cfg"
    cfg.write_text("\n".join(lines) + "\n")
    env = dict(os.environ, WINEPREFIX=str(d / "wineprefix"), WINEDEBUG="-all",
               WINEDLLOVERRIDES="mscoree,mshtml=")
    return {"dir": d, "libs": libs, "cfg": cfg, "columns": columns, "scenario": s, "env": env,
            "steps": sc.n_steps(s)}


def _fly(work, plat):
    d = work["dir"]
    out = d / f"{plat}.bin"
    libs = [str(work["libs"][("plant", plat)]), str(work["libs"][("controller", plat)])]
    if plat == "win64":
        cmd = [WINE, str(d / "win64" / "importer.exe")]
        cwd = d / "win64"
    else:
        cmd = [str(d / "linux64" / "importer")]
        cwd = d
    _run(cmd + ["fly", str(work["cfg"]), *libs, str(out)], cwd=cwd, env=work["env"])
    data = np.fromfile(out, dtype="<f8")
    return out.read_bytes(), data.reshape(-1, len(work["columns"]))


@pytest.fixture(scope="module")
def flights(work):
    return {plat: _fly(work, plat) for plat in ("linux64", "win64")}


def test_win64_flies_the_paper_mission_bit_for_bit_like_linux64(work, flights):
    (lin_bytes, lin), (win_bytes, win) = flights["linux64"], flights["win64"]
    n = work["steps"] + 1
    assert lin.shape == (n, len(work["columns"])) == win.shape
    assert np.all(np.isfinite(lin))
    if lin_bytes != win_bytes:
        diff = np.abs(lin - win).max(axis=0)
        worst = sorted(zip(diff, work["columns"]), reverse=True)[:5]
        rows = np.nonzero((lin != win).any(axis=1))[0]
        pytest.fail(f"win64 differs from linux64 from t = {lin[rows[0], 0]} s on; "
                    f"largest differences: {worst}")
    # and it is a flight: the helix starts at (0, 2, 1) and climbs 0.1 m/s (paper section 5.1)
    col = work["columns"].index
    z, y = lin[:, col("plant.z")], lin[:, col("plant.y")]
    assert abs(z[-1] - (1.0 + SECONDS / 10.0)) < 0.05 and abs(y[-1] - (2.0 + 3.0 * np.sin(SECONDS / 15.0))) < 0.05


def test_linux64_importer_equals_the_fmpy_master(work, flights):
    """The C loop is the loop of docs/scenario-format.md: the fmpy master's numbers, exactly."""
    res = run_scenario(work["scenario"], out_dir=None, progress=False, plant_fmu=FMUS["plant"],
                       controller_fmu=FMUS["controller"], figures=False, csv=False)
    assert res.ok, res.error
    lin = flights["linux64"][1]
    assert res.data.shape == lin.shape
    for j, name in enumerate(work["columns"]):
        np.testing.assert_array_equal(lin[:, j], res.column(name), err_msg=name)


@pytest.mark.parametrize("role", ["plant", "controller"])
def test_state_machine_and_misuse_on_both_platforms(work, role):
    d = work["dir"]
    outs = {}
    for plat in ("linux64", "win64"):
        lib = str(work["libs"][(role, plat)])
        if plat == "win64":
            cmd, cwd = [WINE, str(d / "win64" / "importer.exe")], d / "win64"
        else:
            cmd, cwd = [str(d / "linux64" / "importer")], d
        r = subprocess.run(cmd + ["misuse", str(work["cfg"]), role, lib], cwd=cwd,
                           env=work["env"], capture_output=True, text=True, timeout=600)
        out = r.stdout.replace("\r\n", "\n")
        assert r.returncode == 0 and out.rstrip().endswith("0 failed"), \
            f"{role} {plat}:\n{out}\n{r.stderr[-3000:]}"
        assert out.count("\nok ") + out.startswith("ok ") >= 12, out
        outs[plat] = out
    # the same checks, the same serialized size and the same output bits on both platforms
    assert outs["linux64"] == outs["win64"]
