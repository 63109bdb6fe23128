"""A new user's first hour: what went wrong when the commands were tried from a folder outside
the repository, each reproduced here (a broken FMU of every kind: tests/test_broken_fmus.py).

- A start value the FMU refuses (``"mass": 0``) is bad input: exit 2, the file named, and
  nothing flown, not even the good scenarios before it, in both masters.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent          # .venv/bin: the console commands
GOOD = ROOT / "scenarios" / "short_hover.json"


def _write(tmp: Path, name: str, scenario: dict) -> Path:
    p = tmp / name
    p.write_text(json.dumps(scenario))
    return p


def test_a_refused_start_value_is_exit_2_and_nothing_is_flown(tmp_path, rust_master):
    bad = _write(tmp_path, "massless.json", {"name": "massless", "duration": 2.0,
                                             "plant": {"parameters": {"mass": 0}}})
    for cmd in ([str(BIN / "quadsim-fly"), "--no-progress", "--no-figures"], [str(rust_master)]):
        out = tmp_path / f"out-{Path(cmd[0]).name}"
        r = subprocess.run(cmd + ["--out", str(out), str(GOOD), str(bad)], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
        text = r.stdout + r.stderr
        assert r.returncode == 2, f"{cmd[0]}: exit {r.returncode}\n{text}"
        assert "Traceback" not in text
        (line,) = [ln for ln in text.splitlines() if "error:" in ln]
        assert "massless.json" in line and "refuse it at initialization" in line, line
        assert "mass = 0 must be > 0" in text, text
        # the good scenario before it was not flown either: no output at all
        assert not out.exists(), f"{cmd[0]} wrote {sorted(out.rglob('*'))}"
