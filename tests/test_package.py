"""The Python side as an installed package (pyproject.toml, python/quadsim): importable and its
console commands working from any folder, no sys.path edits anywhere."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
COMMANDS = ["quadsim-fly", "quadsim-compare", "quadsim-campaign", "quadsim-ssp",
            "quadsim-build-ssp", "quadsim-cross-check"]


def _run(args, cwd="/", timeout=300):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def test_imports_from_the_root_folder():
    p = _run([sys.executable, "-c", "import quadsim, quadsim.campaign.engine, quadsim.ssp.run, "
              "quadsim.ssp.build, quadsim.cross_check, quadsim.compare; "
              "print(quadsim.__file__)"])
    assert p.returncode == 0, p.stderr
    assert Path(p.stdout.strip()).resolve() == ROOT / "python" / "quadsim" / "__init__.py"


@pytest.mark.parametrize("cmd", COMMANDS)
def test_console_commands_run_from_anywhere(cmd):
    exe = BIN / cmd
    assert exe.is_file(), f"{exe} missing: scripts/setup.sh installs the package"
    p = _run([str(exe), "--help"])
    assert p.returncode == 0, p.stderr
    assert "usage:" in p.stdout


def test_fly_from_another_folder(tmp_path):
    """quadsim-fly from a folder outside the repository: a scenario given relative to the
    repository is found there, the outputs go where --out says."""
    s = json.loads((ROOT / "scenarios" / "paper_mission.json").read_text())
    s.update(name="short", duration=2.0)
    (tmp_path / "short.json").write_text(json.dumps(s))
    p = _run([str(BIN / "quadsim-fly"), "--no-progress", "--no-figures", "--out", "out",
              "short.json"], cwd=tmp_path)
    assert p.returncode in (0, 3), p.stderr       # 3: the 2 s flight fails its default limits
    summary = json.loads((tmp_path / "out" / "short" / "summary.json").read_text())
    assert summary["ok"] and summary["steps_done"] == 2000
    p = _run([str(BIN / "quadsim-fly"), "--no-progress", "--no-figures", "--out",
              str(tmp_path / "o2"), "scenarios/does_not_exist.json"], cwd=tmp_path)
    assert p.returncode == 2 and "does not exist" in p.stderr


def test_no_sys_path_edits():
    files = subprocess.run(["git", "ls-files", "*.py"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    bad = [f for f in files if "sys.path.insert" in (ROOT / f).read_text()
           or "sys.path.append" in (ROOT / f).read_text()]
    assert bad == [f for f in bad if f == "tests/test_package.py"], bad
