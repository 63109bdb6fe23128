"""pytest entry of the C-ABI hardening suite (tests/abi_suite/, docs/reliability.md).

Every part runs in child processes, so that a crash of an FMU is a failed test here, not a
dead pytest:
  - the ctypes case suite (one process per case, 30 s timeout each): crash 0, hang 0, every
    status as the FMI 2.0 standard / docs/fmi-layer.md require (known FMU defects are listed
    in tests/abi_suite/suite.py KNOWN and reported, not failed);
  - random FMI call sequences against a model of the state machine (hypothesis;
    $ABI_HYPOTHESIS_EXAMPLES examples per FMU, 200 by default);
  - N instances in N threads give the same bits as one after another;
  - a short valgrind memcheck of the three FMUs (plant, controller, wind: C driver,
    $ABI_MEMCHECK_CYCLES cycles each, 1000 by default), of the plant as Model Exchange
    (memcheck_driver_me.c) and of the core cases when valgrind is installed: invalid accesses
    0, bytes lost 0.
The Model Exchange cases (me/...) are in suite.py's table too; tests/test_abi_suite_me.py
asserts on them.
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


@pytest.fixture(scope="module", autouse=True)
def fmus_unzipped(tmp_path_factory):
    """The FMUs unzipped once for every child process of this module."""
    import fmi2
    d = fmi2.extract(str(tmp_path_factory.mktemp("abi_fmus")))
    os.environ["ABI_SUITE_FMUS"] = d
    yield d
    os.environ.pop("ABI_SUITE_FMUS", None)


def _run(args, timeout, env=None):
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                       env=dict(os.environ, **(env or {})))
    return p


def test_abi_cases(tmp_path):
    report = tmp_path / "abi_report.json"
    p = _run([PY, str(SUITE / "suite.py"), "--report", str(report)], timeout=600)
    assert report.is_file(), p.stdout[-3000:] + p.stderr[-3000:]
    rep = json.loads(report.read_text())
    s = rep["summary"]
    bad = [r for r in rep["cases"] if r["result"] in ("fail", "crash", "hang")]
    msg = "\n".join(f"{r['result']}: {r['id']}: {r.get('error') or r.get('signal') or r.get('rc')}"
                    for r in bad[:40])
    assert s["crash"] == 0 and s["hang"] == 0 and s["fail"] == 0, f"{s}\n{msg}"
    assert s["cases"] > 1600
    fmus = {r["id"].split("/")[1] for r in rep["cases"]}
    assert fmus == {"plant", "controller", "wind"}, fmus
    fixed = [r["id"] for r in rep["cases"] if r["result"] == "fixed"]
    if fixed:
        print(f"known defects that pass now (remove from suite.KNOWN): {fixed}")


def test_random_call_sequences():
    pytest.importorskip("hypothesis")
    p = _run([PY, str(SUITE / "random_sequences.py")], timeout=600)
    out = p.stdout + p.stderr
    assert p.returncode == 0, (f"exit {p.returncode} (negative: killed by signal "
                               f"{-p.returncode})\n{out[-6000:]}")


def test_threads_bit_identical():
    p = _run([PY, str(SUITE / "threads.py"), "--threads", "4", "--steps", "1000"], timeout=300)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    res = json.loads(p.stdout.strip().splitlines()[-1])
    assert res["identical"] == res["instances"] == 12  # 4 per FMU


@pytest.mark.skipif(shutil.which("valgrind") is None or shutil.which("gcc") is None,
                    reason="valgrind/gcc not installed (Debian packages valgrind, gcc)")
def test_memcheck_short():
    n = os.environ.get("ABI_MEMCHECK_CYCLES", "1000")
    p = _run(["bash", str(ROOT / "scripts" / "memcheck.sh"), n, "--python"], timeout=900)
    runs = [json.loads(ln) for ln in p.stdout.splitlines() if ln.startswith('{"run"')]
    total = [ln for ln in p.stdout.splitlines() if ln.startswith('{"memcheck_total"')]
    assert p.returncode == 0 and total, p.stdout[-4000:] + p.stderr[-4000:]
    assert {r["run"] for r in runs if r["run"].startswith("C driver")} == {
        f"C driver {fid}" for fid in ("QuadrotorPlant", "QuadrotorController", "QuadrotorWind")}
    # the plant's Model Exchange driver (memcheck_driver_me.c) runs with it
    me = [r for r in runs if r["run"] == "ME driver QuadrotorPlant"]
    assert me and me[0]["driver"]["failures"] == 0 and me[0]["driver"]["events"] > 0, runs
    t = json.loads(total[-1])["memcheck_total"]
    assert t == {"invalid_accesses": 0, "definitely_lost_bytes": 0, "indirectly_lost_bytes": 0,
                 "other_errors": 0}, t
