"""Run ABI-suite cases in this process: ``python runner.py [--fmi 2|3] CASE_ID [CASE_ID ...]``.

--fmi 3 (or ABI_FMI=3) takes the cases of the FMI 3.0 face (cases3.py, fmi3.py bindings);
the default is FMI 2.0 (cases.py, fmi2.py).

Prints one JSON line per case ({"id", "ok", "obs" | "error"}) and exits 0 when every case
passed, 1 when one failed. A crash of the FMU kills this process: the driver (suite.py) runs
one case per process and sees the signal. With several ids (scripts/memcheck.sh runs the core
cases under valgrind in one process) a crash ends the whole group.
"""

import json
import os
import sys
import traceback


import importlib

MODULES = {"2": ("cases", "fmi2"), "3": ("cases3", "fmi3")}
# the Model Exchange cases (ids me/...), merged into each version's table
ME_MODULES = {"2": "cases_me", "3": "cases_me3"}


# the merged tables, built once per process (suite.py's forked children inherit the parent's)
_TABLES: dict = {}


class _Merged:
    """A cases module whose ``cases()`` also holds the Model Exchange cases; every other
    attribute (CORE_PREFIXES, helpers) is the base module's."""

    def __init__(self, base, extra):
        self._base, self._extra = base, extra

    def cases(self):
        key = self._base.__name__
        if key not in _TABLES:
            out = dict(self._base.cases())
            out.update(self._extra.cases())
            _TABLES[key] = out
        return _TABLES[key]

    @property
    def CORE_PREFIXES(self):  # noqa: N802 - the modules' name
        """The cases run under valgrind (scripts/memcheck.sh --python): both modules'."""
        return tuple(self._base.CORE_PREFIXES) + tuple(self._extra.CORE_PREFIXES)

    def __getattr__(self, name):
        return getattr(self._base, name)


def modules(version=None):
    """(cases module, bindings module) of FMI ``version`` ("2" or "3"; default $ABI_FMI or 2)."""
    v = str(version or os.environ.get("ABI_FMI", "2"))
    c, b = MODULES[v]
    base = importlib.import_module(c)
    return _Merged(base, importlib.import_module(ME_MODULES[v])), importlib.import_module(b)


def run(ids, version=None):
    cases, binding = modules(version)
    table = cases.cases()
    ok_all = True
    for cid in ids:
        binding.Inst.error_log_violations.clear()
        entry = table.get(cid)
        if entry is None:
            print(json.dumps({"id": cid, "ok": False, "error": "unknown case"}), flush=True)
            ok_all = False
            continue
        fn, *args = entry
        try:
            obs = fn(*args)
            if binding.Inst.error_log_violations:
                raise AssertionError("; ".join(binding.Inst.error_log_violations))
            binding.Inst.free_all()
            rec = {"id": cid, "ok": True, "obs": obs}
        except Exception as e:  # noqa: BLE001 - reported, not hidden
            binding.Inst.free_all()
            ok_all = False
            rec = {"id": cid, "ok": False, "error": f"{type(e).__name__}: {e}",
                   "trace": traceback.format_exc(limit=3)}
        print(json.dumps(rec, default=repr), flush=True)
    return 0 if ok_all else 1


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--fmi"]:
        os.environ["ABI_FMI"] = args[1]
        args = args[2:]
    cases, _ = modules()
    if args and args[0] == "--list":
        print("\n".join(cases.cases()))
        sys.exit(0)
    if args and args[0] == "--prefix-core":
        core = os.environ.get("ABI_CORE_PREFIXES")
        args = ["--prefix", *(core.split(",") if core else cases.CORE_PREFIXES)]
    if args and args[0] == "--prefix":
        args = [c for c in cases.cases() if any(c.startswith(p) for p in args[1:])]
    sys.exit(run(args))
