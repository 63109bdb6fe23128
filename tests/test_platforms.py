"""Every platform's binaries of both FMUs fly the same flight as the linux64 ones, bit for bit.

tests/platforms/importer.c (our own minimal FMI 2.0 importer) is compiled once per platform:
with gcc for linux64 (binaries/linux64/*.so with dlopen), with mingw-w64 for win64
(binaries/win64/*.dll with LoadLibrary, run under Debian's wine64) and with
aarch64-linux-gnu-gcc for aarch64-linux (binaries/aarch64-linux/*.so with dlopen, run under
Debian's qemu-aarch64 with the aarch64 glibc of libc6-arm64-cross). Each flies the first 20 s
of the paper mission at 1 ms through the closed loop of docs/scenario-format.md and writes
every output of both FMUs at every step as raw doubles; every platform's file must equal the
linux64 file byte for byte, and the linux64 run must equal the fmpy master's (python/quadsim)
to the last bit too. The same program runs the state machine and misuse essentials (wrong
GUID, calls in the wrong state, FMU state get/set and serialize/deserialize round trips) on
each binary, and prints the same lines on every platform. The FMI 3.0 FMUs carry the same
binaries (checked byte for byte), so this covers their code too.

wine 8.0 (bookworm) lacks bcryptprimitives.dll, which Rust's std imports (ProcessPrng): the
test builds tests/platforms/processprng_stub.c into that DLL next to the test program only;
the FMUs never carry it.

Outside CI a missing cross compiler, wine or qemu, or an FMU without that platform's binaries
(built with FMU_SKIP_WIN64=1 or FMU_SKIP_AARCH64=1), skips that platform's tests; in CI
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
from quadsim.system import default as default_system  # noqa: E402

SRC = ROOT / "tests" / "platforms"
FMUS = {"plant": ROOT / "dist" / "QuadrotorPlant.fmu",
        "controller": ROOT / "dist" / "QuadrotorController.fmu"}
FMUS3 = {role: ROOT / "dist" / "fmi3" / fmu.name for role, fmu in FMUS.items()}
SECONDS = 20.0
WINE = next((p for p in ("/usr/lib/wine/wine64", shutil.which("wine64") or "",
                         shutil.which("wine") or "") if p and os.access(p, os.X_OK)), None)
QEMU = shutil.which("qemu-aarch64")
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")   # Debian's libc6-arm64-cross
WARN = ["-O2", "-std=c99", "-Wall", "-Wextra", "-Werror"]

# platform -> (binary extension, C compiler, FMI 3.0 folder, the build switch that leaves it out)
PLATFORMS = {
    "linux64": ("so", "gcc", "x86_64-linux", None),
    "win64": ("dll", "x86_64-w64-mingw32-gcc", "x86_64-windows", "FMU_SKIP_WIN64"),
    "aarch64-linux": ("so", "aarch64-linux-gnu-gcc", "aarch64-linux", "FMU_SKIP_AARCH64"),
}
CROSS = [p for p in PLATFORMS if p != "linux64"]


def _unavailable(why: str):
    if os.environ.get("CI") == "true":
        pytest.fail(f"{why} (CI must run the platform tests: scripts/setup.sh installs them)",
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
    """The linux64 importer built, both FMUs' linux64 binaries extracted, the flight's
    configuration."""
    if shutil.which("gcc") is None:
        _unavailable("gcc is not installed")
    for role, fmu in FMUS.items():
        if not fmu.is_file():
            pytest.fail(f"{fmu.relative_to(ROOT)} is missing: run scripts/build_fmus.sh",
                        pytrace=False)
    d = tmp_path_factory.mktemp("platforms")
    libs = {(role, "linux64"): _extract(d, fmu, "linux64") for role, fmu in FMUS.items()}
    (d / "linux64").mkdir(exist_ok=True)
    _run(["gcc", *WARN, "-o", str(d / "linux64" / "importer"), str(SRC / "importer.c"), "-ldl"])

    s = sc.load_scenario(str(ROOT / "scenarios" / "paper_mission.json"))
    s = dict(s, duration=SECONDS)
    values, infos = sc.resolve_system(s, dict(FMUS))
    (pvals, cvals), (pinfo, cinfo) = values.values(), infos.values()   # (plant, controller)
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
    # the connections of systems/quadrotor.json, in its order (the order the masters set the
    # inputs)
    for a, b in default_system().links("plant", "controller"):
        lines.append(f"p2c {pinfo.variables[a].valueReference} {cinfo.variables[b].valueReference}")
    for a, b in default_system().links("controller", "plant"):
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
            "steps": sc.n_steps(s), "platforms": {"linux64": [str(d / "linux64" / "importer")]}}


def _extract(d: Path, fmu: Path, plat: str):
    """binaries/<plat>/<id>.<ext> of `fmu` written to d/<plat>/ (skips or fails without it)."""
    ext, _, _, switch = PLATFORMS[plat]
    arc = f"binaries/{plat}/{fmu.stem}.{ext}"
    with zipfile.ZipFile(fmu) as z:
        if arc not in z.namelist():
            _unavailable(f"{fmu.name} has no {arc} (built with {switch}=1?)")
        out = d / plat / f"{fmu.stem}.{ext}"
        out.parent.mkdir(exist_ok=True)
        out.write_bytes(z.read(arc))
    return out


def _importer(work, plat):
    """The command that runs the importer built for `plat` (built on first use) and its cwd."""
    d = work["dir"]
    if plat in work["platforms"]:
        return work["platforms"][plat], d / plat
    _, cc, _, _ = PLATFORMS[plat]
    if shutil.which(cc) is None:
        _unavailable(f"{cc} is not installed")
    for role, fmu in FMUS.items():
        work["libs"][(role, plat)] = _extract(d, fmu, plat)
    if plat == "win64":
        if WINE is None:
            _unavailable("wine64 is not installed")
        _run([cc, *WARN, "-o", str(d / plat / "importer.exe"), str(SRC / "importer.c")])
        # test only: the ProcessPrng stub beside importer.exe (see the module docstring)
        _run([cc, "-O2", "-Wall", "-Werror", "-shared", "-o",
              str(d / plat / "bcryptprimitives.dll"), str(SRC / "processprng_stub.c"),
              "-ladvapi32"])
        cmd = [WINE, str(d / plat / "importer.exe")]
    else:
        if QEMU is None:
            _unavailable("qemu-aarch64 is not installed (Debian's qemu-user)")
        if not (AARCH64_SYSROOT / "lib" / "libc.so.6").is_file():
            _unavailable(f"{AARCH64_SYSROOT} has no aarch64 glibc (Debian's libc6-arm64-cross)")
        _run([cc, *WARN, "-o", str(d / plat / "importer"), str(SRC / "importer.c"), "-ldl"])
        cmd = [QEMU, "-L", str(AARCH64_SYSROOT), str(d / plat / "importer")]
    work["platforms"][plat] = cmd
    return cmd, d / plat


def _lib(work, role, plat):
    return str(work["libs"][(role, plat)])


def _fly(work, plat):
    cmd, cwd = _importer(work, plat)
    out = work["dir"] / f"{plat}.bin"
    libs = [_lib(work, "plant", plat), _lib(work, "controller", plat)]
    _run(cmd + ["fly", str(work["cfg"]), *libs, str(out)], cwd=cwd, env=work["env"])
    data = np.fromfile(out, dtype="<f8")
    return out.read_bytes(), data.reshape(-1, len(work["columns"]))


@pytest.fixture(scope="module")
def linux64_flight(work):
    return _fly(work, "linux64")


@pytest.mark.parametrize("plat", CROSS)
def test_every_platform_flies_the_paper_mission_bit_for_bit_like_linux64(work, linux64_flight,
                                                                           plat):
    lin_bytes, lin = linux64_flight
    other_bytes, other = _fly(work, plat)
    n = work["steps"] + 1
    assert lin.shape == (n, len(work["columns"])) == other.shape
    assert np.all(np.isfinite(lin))
    if lin_bytes != other_bytes:
        diff = np.abs(lin - other).max(axis=0)
        worst = sorted(zip(diff, work["columns"]), reverse=True)[:5]
        rows = np.nonzero((lin != other).any(axis=1))[0]
        pytest.fail(f"{plat} differs from linux64 from t = {lin[rows[0], 0]} s on; "
                    f"largest differences: {worst}")
    # and it is a flight: the helix starts at (0, 2, 1) and climbs 0.1 m/s (paper section 5.1)
    col = work["columns"].index
    z, y = lin[:, col("plant.z")], lin[:, col("plant.y")]
    assert abs(z[-1] - (1.0 + SECONDS / 10.0)) < 0.05 and abs(y[-1] - (2.0 + 3.0 * np.sin(SECONDS / 15.0))) < 0.05


def test_linux64_importer_equals_the_fmpy_master(work, linux64_flight):
    """The C loop is the loop of docs/scenario-format.md: the fmpy master's numbers, exactly."""
    res = run_scenario(work["scenario"], out_dir=None, progress=False, fmus=dict(FMUS),
                       figures=False, csv=False)
    assert res.ok, res.error
    lin = linux64_flight[1]
    assert res.data.shape == lin.shape
    for j, name in enumerate(work["columns"]):
        np.testing.assert_array_equal(lin[:, j], res.column(name), err_msg=name)


def _misuse(work, role, plat):
    key = ("misuse", role, plat)
    if key not in work:
        cmd, cwd = _importer(work, plat)
        r = subprocess.run(cmd + ["misuse", str(work["cfg"]), role, _lib(work, role, plat)],
                           cwd=cwd, env=work["env"], capture_output=True, text=True, timeout=600)
        out = r.stdout.replace("\r\n", "\n")
        assert r.returncode == 0 and out.rstrip().endswith("0 failed"), \
            f"{role} {plat}:\n{out}\n{r.stderr[-3000:]}"
        assert out.count("\nok ") + out.startswith("ok ") >= 12, out
        work[key] = out
    return work[key]


@pytest.mark.parametrize("plat", CROSS)
@pytest.mark.parametrize("role", ["plant", "controller"])
def test_state_machine_and_misuse_give_the_same_lines_on_every_platform(work, role, plat):
    # the same checks, the same serialized size and the same output bits as on linux64
    assert _misuse(work, role, plat) == _misuse(work, role, "linux64")


@pytest.mark.parametrize("plat", list(PLATFORMS))
@pytest.mark.parametrize("role", ["plant", "controller"])
def test_the_fmi3_fmu_carries_the_same_binary(role, plat):
    """One binary per platform serves both FMI versions: binaries/<FMI 2.0 name>/ of the FMI
    2.0 FMU and binaries/<platform tuple>/ of the FMI 3.0 FMU hold the same bytes."""
    ext, _, tuple3, switch = PLATFORMS[plat]
    for fmu in (FMUS[role], FMUS3[role]):
        if not fmu.is_file():
            pytest.fail(f"{fmu.relative_to(ROOT)} is missing: run scripts/build_fmus.sh",
                        pytrace=False)
    with zipfile.ZipFile(FMUS[role]) as z2, zipfile.ZipFile(FMUS3[role]) as z3:
        a2 = f"binaries/{plat}/{FMUS[role].stem}.{ext}"
        a3 = f"binaries/{tuple3}/{FMUS[role].stem}.{ext}"
        if a2 not in z2.namelist():
            _unavailable(f"{FMUS[role].name} has no {a2} (built with {switch}=1?)")
        assert a3 in z3.namelist(), f"fmi3/{FMUS3[role].name} has no {a3}"
        assert z2.read(a2) == z3.read(a3), f"{a2} and fmi3's {a3} differ"


# the disassembler of each platform's binaries, and the mnemonics of its fused multiply-add
# instructions (scalar and vector)
OBJDUMP = {"linux64": ("objdump", r"\bvfn?m(add|sub)[0-9]*[ps][sd]\b"),
           "win64": ("x86_64-w64-mingw32-objdump", r"\bvfn?m(add|sub)[0-9]*[ps][sd]\b"),
           "aarch64-linux": ("aarch64-linux-gnu-objdump", r"\s(fn?madd|fn?msub|fmla|fmls)\s")}


@pytest.mark.parametrize("plat", list(PLATFORMS))
def test_no_binary_contains_a_fused_multiply_add(tmp_path, plat):
    """A fused multiply-add rounds once where a*b + c rounds twice: one contracted expression
    would make a platform's flight differ in the last bits and then visibly. Rust never
    contracts on its own and clippy.toml bans mul_add; this checks the machine code itself
    (docs/platforms.md "What could differ on ARM64"). The only functions allowed to hold one
    are the implementations of fma itself (the win64 std's libm has fma_with_fma and
    fma_with_fma4, picked at run time by CPU): they compute the correctly rounded a*b + c that
    IEEE 754 defines, the same bits on every platform, and nothing of ours calls them."""
    import re
    tool, pattern = OBJDUMP[plat]
    if shutil.which(tool) is None:
        _unavailable(f"{tool} is not installed")
    for fmu in FMUS.values():
        lib = _extract(tmp_path, fmu, plat)
        r = _run([tool, "-d", "--no-show-raw-insn", str(lib)])
        assert r.stdout.count("\n") > 10_000, f"{tool} disassembled too little of {lib.name}"
        hits, func = [], "?"
        for ln in r.stdout.splitlines():
            m = re.match(r"^[0-9a-f]+ <(.*)>:$", ln)
            if m:
                func = m.group(1)
            elif re.search(pattern, ln) and not re.search(r"fmaf?(_with|$)", func):
                hits.append(f"{func}: {ln.strip()}")
        assert not hits, f"{plat} {lib.name}: {len(hits)} fused multiply-adds, e.g. {hits[:3]}"


def test_the_fmpy_master_takes_the_aarch64_binary_of_an_fmi2_fmu_on_arm64(tmp_path):
    """On ARM64, fmpy (and FMI Library, and the fmi crate) would load an FMI 2.0 FMU's
    binaries/linux64/, the x86-64 binary; FMI 2.0.4 section 2.3 puts ARM64 Linux in
    binaries/aarch64-linux/, and our master passes that library to fmpy."""
    from fmpy import extract
    from quadsim.fmu import fmi2_library_path
    d = extract(str(FMUS["plant"]), unzipdir=str(tmp_path / "plant"))
    if not (Path(d) / "binaries" / "aarch64-linux").is_dir():
        _unavailable("QuadrotorPlant.fmu has no aarch64-linux binary (FMU_SKIP_AARCH64=1?)")
    want = Path(d) / "binaries" / "aarch64-linux" / "QuadrotorPlant.so"
    for machine in ("aarch64", "arm64", "AARCH64"):
        assert fmi2_library_path(d, "QuadrotorPlant", machine, "linux") == str(want)
    # x86-64 hosts keep fmpy's choice (linux64, win64); no darwin binary: fmpy's error stands
    assert fmi2_library_path(d, "QuadrotorPlant", "x86_64", "linux") is None
    assert fmi2_library_path(d, "QuadrotorPlant", "AMD64", "win32") is None
    assert fmi2_library_path(d, "QuadrotorPlant", "arm64", "darwin") is None
    assert fmi2_library_path(d, "QuadrotorPlant", "aarch64", "win32") is None
