"""Summarize a valgrind memcheck XML file (``--xml=yes --xml-file=F``).

    python vgparse.py FILE [--only-obj SUBSTRING]

Prints one JSON line: invalid accesses (InvalidRead/InvalidWrite/InvalidFree/...), other
errors, bytes definitely and indirectly lost, the first few error stacks. With --only-obj,
only errors/leaks with a stack frame in an object whose path contains SUBSTRING are counted
(used for the Python run, where the interpreter's own allocations are not the FMUs').
"""
import json
import sys
import xml.etree.ElementTree as ET

INVALID = {"InvalidRead", "InvalidWrite", "InvalidFree", "MismatchedFree", "InvalidJump",
           "InvalidMemPool", "Overlap", "UninitCondition", "UninitValue", "SyscallParam",
           "ClientCheck", "FishyValue"}


def summarize(path, only_obj=None):
    root = ET.parse(path).getroot()
    out = {"invalid_accesses": 0, "other_errors": 0, "definitely_lost_bytes": 0,
           "indirectly_lost_bytes": 0, "leak_records": 0, "examples": []}
    for e in root.iter("error"):
        kind = e.findtext("kind")
        frames = [(f.findtext("obj") or "", f.findtext("fn") or "?") for f in e.iter("frame")]
        if only_obj and not any(only_obj in o for o, _ in frames):
            continue
        if kind in ("Leak_DefinitelyLost", "Leak_IndirectlyLost"):
            x = e.find("xwhat")
            n = int(x.findtext("leakedbytes")) if x is not None else 0
            out["definitely_lost_bytes" if kind == "Leak_DefinitelyLost"
                else "indirectly_lost_bytes"] += n
            out["leak_records"] += 1
        elif kind.startswith("Leak_"):
            continue  # possibly lost / still reachable: not counted
        elif kind in INVALID:
            out["invalid_accesses"] += 1
        else:
            out["other_errors"] += 1
        if len(out["examples"]) < 5:
            what = e.findtext("what") or (e.find("xwhat").findtext("text") if e.find("xwhat") is not None else "")
            out["examples"].append({"kind": kind, "what": what,
                                    "stack": [f"{fn} ({o.rsplit('/', 1)[-1]})" for o, fn in frames[:8]]})
    return out


if __name__ == "__main__":
    only = None
    if "--only-obj" in sys.argv:
        only = sys.argv[sys.argv.index("--only-obj") + 1]
    print(json.dumps(summarize(sys.argv[1], only)))
