"""pytest entry of the Model Exchange part of the C-ABI hardening suite (tests/abi_suite/
spec_me.py, cases_me.py, cases_me3.py, random_sequences_me.py, memcheck_driver_me.c;
docs/reliability.md), FMI 2.0 and FMI 3.0, the plant's ME interface (the controller and the
wind as CS-only FMUs that must refuse it).

Every part runs in child processes, so a crash of an FMU is a failed test here:
  - the ME cases (suite.py --prefix me/, one process per case): crash 0, hang 0, every status
    and every state as the standard (spec_me.py) says; a case where the FMU disagrees fails
    and names the function, the state and both answers;
  - random ME call sequences against spec_me's state machine ($ABI_HYPOTHESIS_EXAMPLES per
    FMI version, 200 by default);
  - valgrind of the ME C driver, both versions ($ABI_MEMCHECK_CYCLES cycles, 1000 by
    default): invalid accesses 0, bytes definitely/indirectly lost 0, no status failure.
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

GROUPS = {"state", "cs_refuses", "instantiate_me", "null_array", "wrong_n", "nonfinite",
          "component", "fmustate", "flight", "discard"}


@pytest.fixture(scope="module", autouse=True)
def fmus_unzipped(tmp_path_factory):
    """Both versions' FMUs unzipped once for every child process of this module."""
    import fmi2
    import fmi3
    missing = [p for p in (fmi2.DIST / "QuadrotorPlant.fmu", fmi3.DIST3 / "QuadrotorPlant.fmu")
               if not p.is_file()]
    if missing:
        pytest.skip(f"FMUs missing: {missing} (run scripts/build_fmus.sh)")
    os.environ["ABI_SUITE_FMUS"] = fmi2.extract(str(tmp_path_factory.mktemp("me_fmus")))
    os.environ["ABI_SUITE_FMUS3"] = fmi3.extract(str(tmp_path_factory.mktemp("me_fmus3")))
    yield
    os.environ.pop("ABI_SUITE_FMUS", None)
    os.environ.pop("ABI_SUITE_FMUS3", None)


def _run(args, timeout):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                          env=dict(os.environ))


@pytest.mark.parametrize("version,minimum", [("2", 400), ("3", 600)])
def test_me_cases(tmp_path, version, minimum):
    report = tmp_path / f"me{version}.json"
    p = _run([PY, str(SUITE / "suite.py"), "--fmi", version, "--prefix", "me/",
              "--report", str(report)], timeout=600)
    assert report.is_file(), p.stdout[-3000:] + p.stderr[-3000:]
    rep = json.loads(report.read_text())
    s = rep["summary"]
    assert s["fmi"] == version and s["cases"] >= minimum, s
    groups = {r["id"].split("/")[2] for r in rep["cases"]}
    assert GROUPS <= groups, groups
    assert {r["id"].split("/")[1] for r in rep["cases"]} == {"plant", "controller", "wind"}
    bad = [r for r in rep["cases"] if r["result"] in ("fail", "crash", "hang")]
    msg = "\n".join(f"{r['result']}: {r['id']}: {r.get('error') or r.get('signal') or r.get('rc')}"
                    for r in bad[:40])
    assert s["crash"] == 0 and s["hang"] == 0, f"{s}\n{msg}"
    assert s["fail"] == 0, f"{s}\n{msg}"


def test_me_random_call_sequences():
    pytest.importorskip("hypothesis")
    p = _run([PY, str(SUITE / "random_sequences_me.py"), "--fmi", "both"], timeout=600)
    out = p.stdout + p.stderr
    assert p.returncode == 0, (f"exit {p.returncode} (negative: killed by signal "
                               f"{-p.returncode})\n{out[-6000:]}")
    assert "random ME sequences: FMI 2+3" in out and ": ok" in out, out[-2000:]


@pytest.mark.skipif(shutil.which("valgrind") is None or shutil.which("gcc") is None,
                    reason="valgrind/gcc not installed (Debian packages valgrind, gcc)")
def test_me_memcheck():
    n = os.environ.get("ABI_MEMCHECK_CYCLES", "1000")
    p = _run(["bash", str(ROOT / "scripts" / "memcheck.sh"), n, "--me-only", "--both"],
             timeout=900)
    runs = [json.loads(ln) for ln in p.stdout.splitlines() if ln.startswith('{"run"')]
    total = [ln for ln in p.stdout.splitlines() if ln.startswith('{"memcheck_total"')]
    assert p.returncode == 0 and total, p.stdout[-4000:] + p.stderr[-4000:]
    assert {r["run"] for r in runs} == {"ME driver QuadrotorPlant",
                                        "ME driver FMI 3.0 QuadrotorPlant"}, runs
    for r in runs:
        d = r["driver"]
        assert d["failures"] == 0 and d["cycles"] == int(n), d
        assert d["events"] > 0 and (int(n) < 16 or d["landings"] >= int(n) // 16), d
        assert d["error_log_lines"] > 0, d   # every misuse told through the logger
    t = json.loads(total[-1])["memcheck_total"]
    assert t == {"invalid_accesses": 0, "definitely_lost_bytes": 0, "indirectly_lost_bytes": 0,
                 "other_errors": 0}, t
