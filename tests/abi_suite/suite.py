"""The C-ABI suite driver: every case in its own process, with a timeout.

    python tests/abi_suite/suite.py [--fmi 2|3] [--prefix P ...] [--jobs N] [--timeout S]
                                    [--mode fork|exec] [--report FILE]

--fmi 3: the FMI 3.0 face (dist/fmi3/*.fmu, cases3.py); default 2: the FMI 2.0 FMUs
(dist/*.fmu, cases.py). Driver, classification and report are the same for both.

--mode exec: each case is ``subprocess.run([python, runner.py, CASE_ID])`` (a fresh
interpreter per case; about 0.15 s per case).
--mode fork (default): the driver loads the two FMU binaries once and forks one child per
case (a few ms per case); the child runs the case and ``os._exit``s. Either way a case that
crashes kills only its own process.

Classification: exit 0 pass; exit 1 with a result line fail (a status differs from the
standard / docs); killed by a signal or any other exit crash; no exit within the timeout hang
(the process is killed). Prints a summary line (JSON); --report writes every case's
observations (docs/reliability.md is made from them).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))

import runner  # noqa: E402

# Cases that fail because of a known FMU defect (reported; see docs/reliability.md). They are
# counted as "known" instead of "fail"; when one passes it is reported as "fixed" so that the
# entry can be removed.
KNOWN: dict = {"2": {}, "3": {}}

# where each version's FMUs are unzipped (the environment variable its bindings read)
FMU_DIR_ENV = {"2": "ABI_SUITE_FMUS", "3": "ABI_SUITE_FMUS3"}


def classify(cid, rc_or_sig, out, err, seconds):
    rec = {"id": cid, "seconds": round(seconds, 3), "stderr": err[-2000:]}
    line = next((ln for ln in out.splitlines() if ln.startswith("{")), None)
    if line:
        rec.update({k: v for k, v in json.loads(line).items() if k != "id"})
    kind, val = rc_or_sig
    if kind == "hang":
        rec["result"] = "hang"
    elif kind == "signal":
        rec["result"] = "crash"
        rec["signal"] = signal.Signals(val).name
    elif val == 0 and line:
        rec["result"] = "pass"
    elif val == 1 and line:
        rec["result"] = "fail"
    else:
        rec["result"] = "crash"
        rec["rc"] = val
    return rec


def run_exec(ids, jobs, timeout, env):
    from concurrent.futures import ThreadPoolExecutor

    def one(cid):
        t0 = time.monotonic()
        try:
            p = subprocess.run([sys.executable, os.path.join(HERE, "runner.py"), cid],
                               capture_output=True, text=True, timeout=timeout, env=env)
        except subprocess.TimeoutExpired:
            return classify(cid, ("hang", None), "", "", timeout)
        st = ("signal", -p.returncode) if p.returncode < 0 else ("rc", p.returncode)
        return classify(cid, st, p.stdout, p.stderr, time.monotonic() - t0)

    with ThreadPoolExecutor(jobs) as ex:
        return list(ex.map(one, ids))


def run_fork(ids, jobs, timeout):
    _, binding = runner.modules()
    # load both binaries in the parent so that every child starts from the same image
    for fid in binding.FMU_IDS:
        binding.Fmu.get(fid)
    tmp = tempfile.mkdtemp(prefix="abi_suite_out-")
    try:
        return _run_fork(ids, jobs, timeout, runner, tmp)
    finally:
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)


def _run_fork(ids, jobs, timeout, runner, tmp):
    pending = list(reversed(ids))
    running = {}  # pid -> (cid, t0, out, err)
    results = {}
    while pending or running:
        while pending and len(running) < jobs:
            cid = pending.pop()
            base = os.path.join(tmp, str(len(results) + len(running)))
            out, err = base + ".out", base + ".err"
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
            if pid == 0:  # the case process
                try:
                    fo = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
                    fe = os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
                    os.dup2(fo, 1)
                    os.dup2(fe, 2)
                    sys.stdout = os.fdopen(1, "w", closefd=False)
                    sys.stderr = os.fdopen(2, "w", closefd=False)
                    code = runner.run([cid])
                    sys.stdout.flush()
                    sys.stderr.flush()
                finally:
                    pass
                os._exit(code)
            running[pid] = (cid, time.monotonic(), out, err)
        pid, status = os.waitpid(-1, os.WNOHANG)
        if pid == 0:
            now = time.monotonic()
            for p, (cid, t0, out, err) in list(running.items()):
                if now - t0 > timeout:
                    os.kill(p, signal.SIGKILL)
                    os.waitpid(p, 0)
                    del running[p]
                    results[cid] = classify(cid, ("hang", None), _read(out), _read(err), now - t0)
            time.sleep(0.002)
            continue
        cid, t0, out, err = running.pop(pid)
        st = (("signal", os.WTERMSIG(status)) if os.WIFSIGNALED(status)
              else ("rc", os.WEXITSTATUS(status)))
        results[cid] = classify(cid, st, _read(out), _read(err), time.monotonic() - t0)
    return [results[c] for c in ids]


def _read(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read()
    except OSError:
        return ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--prefix", nargs="*", default=[])
    ap.add_argument("--jobs", type=int, default=max(2, os.cpu_count() or 2))
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--mode", choices=("fork", "exec"), default="fork")
    ap.add_argument("--report", default=None)
    ap.add_argument("--fmi", choices=("2", "3"), default=os.environ.get("ABI_FMI", "2"))
    a = ap.parse_args(argv)
    os.environ["ABI_FMI"] = a.fmi

    import shutil
    _, binding = runner.modules(a.fmi)
    env = FMU_DIR_ENV[a.fmi]
    own = not os.environ.get(env)
    root = binding.extract() if own else os.environ[env]
    os.environ[env] = root
    try:
        return _main(a)
    finally:
        if own:
            shutil.rmtree(root, ignore_errors=True)


def _main(a) -> int:
    cases, _ = runner.modules(a.fmi)
    known = KNOWN[a.fmi]
    ids = [c for c in cases.cases() if not a.prefix or any(c.startswith(p) for p in a.prefix)]
    t0 = time.monotonic()
    if a.mode == "fork":
        recs = run_fork(ids, a.jobs, a.timeout)
    else:
        recs = run_exec(ids, a.jobs, a.timeout, dict(os.environ))
    wall = time.monotonic() - t0
    for r in recs:
        # no component, no logger: the reason must be on stderr (docs/fmi-layer.md)
        # (an instance of the other FMI face is live: its logger is told instead)
        parts = r["id"].split("/")
        if parts[0] == "component" and not parts[3].endswith("FreeInstance") \
                and parts[2] != "fmi2_instance" and r["result"] == "pass" \
                and f"[fmi-cs] {parts[3]}:" not in r["stderr"]:
            r["result"] = "fail"
            r["error"] = f"an error for a {parts[2]} component without a reason on stderr"
        if r["id"] in known:
            r["known"] = known[r["id"]]
            if r["result"] == "fail":
                r["result"] = "known"
            elif r["result"] == "pass":
                r["result"] = "fixed"
    counts = {k: sum(r["result"] == k for r in recs)
              for k in ("pass", "fail", "crash", "hang", "known", "fixed")}
    summary = {"fmi": a.fmi, "cases": len(recs), **counts, "mode": a.mode,
               "wall_seconds": round(wall, 1)}
    for r in recs:
        if r["result"] != "pass":
            tail = r["stderr"].strip()[-300:] if r["result"] in ("crash", "hang") else ""
            if r["result"] == "fixed":
                tail = "(passes now: remove it from suite.KNOWN)"
            print(f"{r['result'].upper():5} {r['id']}: "
                  f"{r.get('error') or r.get('signal') or r.get('rc', '')} {tail}")
    print(json.dumps(summary))
    if a.report:
        with open(a.report, "w") as f:
            json.dump({"summary": summary, "cases": recs}, f, indent=1, default=repr)
    return 0 if counts["fail"] == counts["crash"] == counts["hang"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
