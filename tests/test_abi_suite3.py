"""pytest entry of the FMI 3.0 C-ABI hardening suite (dist/fmi3/*.fmu; tests/abi_suite/
cases3.py, spec3.py, random_sequences3.py, memcheck_driver3.c; docs/reliability.md).

The same driver as the FMI 2.0 entry (tests/test_abi_suite.py), with --fmi 3; every part runs
in child processes, so a crash of an FMU is a failed test here, not a dead pytest:
  - the ctypes cases (one process per case, 30 s timeout each): crash 0, hang 0, fail 0;
  - random FMI 3.0 call sequences against spec3 ($ABI_HYPOTHESIS_EXAMPLES per FMU, 200);
  - one FMI 3.0 instance per thread, 12 threads (4 per FMU), bit-identical to one after another;
  - valgrind of the FMI 3.0 C driver ($ABI_MEMCHECK_CYCLES cycles per FMU, 1000) and of the
    FMI 3.0 core cases: invalid accesses 0, bytes definitely/indirectly lost 0.
Without dist/fmi3 the module is skipped, except under CI=true, where it fails.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SUITE = ROOT / "tests" / "abi_suite"
PY = sys.executable
FMUS3 = [ROOT / "dist" / "fmi3" / f"{fid}.fmu"
         for fid in ("QuadrotorPlant", "QuadrotorController", "QuadrotorWind")]
MISSING = [str(p) for p in FMUS3 if not p.is_file()]
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="module", autouse=True)
def fmus3_unzipped(tmp_path_factory):
    """The FMI 3.0 FMUs unzipped once for every child process of this module."""
    if MISSING:
        msg = f"FMI 3.0 FMUs missing: {MISSING} (run scripts/build_fmus.sh)"
        if IN_CI:
            pytest.fail(msg)
        pytest.skip(msg)
    import fmi3
    d = fmi3.extract(str(tmp_path_factory.mktemp("abi_fmus3")))
    os.environ["ABI_SUITE_FMUS3"] = d
    yield d
    os.environ.pop("ABI_SUITE_FMUS3", None)


def _run(args, timeout, env=None):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                          env=dict(os.environ, **(env or {})))


def test_abi3_cases(tmp_path):
    report = tmp_path / "abi3_report.json"
    p = _run([PY, str(SUITE / "suite.py"), "--fmi", "3", "--report", str(report)], timeout=900)
    assert report.is_file(), p.stdout[-3000:] + p.stderr[-3000:]
    rep = json.loads(report.read_text())
    s = rep["summary"]
    bad = [r for r in rep["cases"] if r["result"] in ("fail", "crash", "hang")]
    msg = "\n".join(f"{r['result']}: {r['id']}: {r.get('error') or r.get('signal') or r.get('rc')}"
                    for r in bad[:40])
    assert s["fmi"] == "3"
    assert s["crash"] == 0 and s["hang"] == 0 and s["fail"] == 0, f"{s}\n{msg}"
    assert s["cases"] > 3800
    fmus = {r["id"].split("/")[1] for r in rep["cases"]}
    assert fmus == {"plant", "controller", "wind"}, fmus
    groups = {r["id"].split("/")[0] for r in rep["cases"]}
    assert {"state", "component", "cross", "instantiate", "null_array", "nvalues", "vr",
            "novar", "fmustate", "step", "diverge"} <= groups, groups


def test_abi3_random_call_sequences():
    pytest.importorskip("hypothesis")
    p = _run([PY, str(SUITE / "random_sequences3.py")], timeout=900)
    out = p.stdout + p.stderr
    assert p.returncode == 0, (f"exit {p.returncode} (negative: killed by signal "
                               f"{-p.returncode})\n{out[-6000:]}")


def test_abi3_threads_bit_identical():
    p = _run([PY, str(SUITE / "threads.py"), "--fmi", "3", "--threads", "4", "--steps", "1000"],
             timeout=300)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    res = json.loads(p.stdout.strip().splitlines()[-1])
    assert res["fmi"] == "3" and res["identical"] == res["instances"] == 12  # 4 per FMU


@pytest.mark.skipif(shutil.which("valgrind") is None or shutil.which("gcc") is None,
                    reason="valgrind/gcc not installed (Debian packages valgrind, gcc)")
def test_abi3_memcheck_short():
    n = os.environ.get("ABI_MEMCHECK_CYCLES", "1000")
    p = _run(["bash", str(ROOT / "scripts" / "memcheck.sh"), n, "--fmi3", "--python"],
             timeout=1200)
    runs = [json.loads(ln) for ln in p.stdout.splitlines() if ln.startswith('{"run"')]
    total = [ln for ln in p.stdout.splitlines() if ln.startswith('{"memcheck_total"')]
    assert p.returncode == 0 and total, p.stdout[-4000:] + p.stderr[-4000:]
    assert len([r for r in runs if r["run"].startswith("C driver FMI 3.0")]) == 3, runs
    me = [r for r in runs if r["run"] == "ME driver FMI 3.0 QuadrotorPlant"]   # Model Exchange
    assert me and me[0]["driver"]["failures"] == 0 and me[0]["driver"]["events"] > 0, runs
    assert all(r["driver"]["failures"] == 0 for r in runs if r.get("driver")), runs
    py = [r for r in runs if r["run"] == "python FMI 3.0 core cases"]
    assert py and py[0]["cases"] > 1100 and py[0]["case_failures"] == 0, py
    t = json.loads(total[-1])["memcheck_total"]
    assert t == {"invalid_accesses": 0, "definitely_lost_bytes": 0, "indirectly_lost_bytes": 0,
                 "other_errors": 0}, t
