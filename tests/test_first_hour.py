"""A new user's first hour: what went wrong when the commands were tried from a folder outside
the repository, each reproduced here (a broken FMU of every kind: tests/test_broken_fmus.py).

- A start value the FMU refuses (``"mass": 0``) is bad input: exit 2, the file named, and
  nothing flown, not even the good scenarios before it, in both masters.
- A rerun never mixes with or destroys an earlier result: a run's folder is replaced whole
  (no figure of an earlier run beside a new CSV), a run that ends early goes to
  ``<name>.failed`` and leaves the good ``<name>`` alone, and two scenario files of one name in
  one command are refused.
- One rule for paths, in every command: relative inputs from the working folder, then the
  repository's; outputs to out/ of the working folder; a copied campaign file still finds its
  scenario; the replay command a campaign prints runs as printed, from any folder.
- A mistyped FMU path is "does not exist", without the hint to build the FMUs (which is for
  the repository's own dist/ only).
- A partial envelope run says "not flown", not "none", for levels it has no flight of
  (tests/test_campaign_grid.py); comparison.md names the loop that flew it.
"""

from __future__ import annotations

import json
import re
import shutil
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


def _masters(rust_master):
    """(label, command prefix) of both masters, figures off (the Rust master draws none)."""
    return [("fmpy", [str(BIN / "quadsim-fly"), "--no-progress", "--engine", "fmpy"]),
            ("native", [str(BIN / "quadsim-fly"), "--no-progress", "--engine", "native"]),
            ("rust", [str(rust_master), "--quiet"])]


SHORT = dict(json.loads(GOOD.read_text()), name="rerun")   # a 3 s take-off to a hover
# ends early at once: a roll disturbance far beyond the rotors' authority, in the air
DIVERGING = {"name": "rerun", "duration": 2.0,
             "plant": {"parameters": {"dist_gain_phi": 1e5, "ground_contact": False, "z0": 1.0}},
             "controller": {"parameters": {"hover_x": 0.0, "hover_y": 2.0, "hover_z": 1.0}},
             "reference": {"kind": "hover"}}


def test_a_rerun_replaces_the_whole_folder_and_a_failed_one_touches_nothing(tmp_path,
                                                                             rust_master):
    good = _write(tmp_path, "good.json", SHORT)
    bad = _write(tmp_path, "bad.json", DIVERGING)
    for label, cmd in _masters(rust_master):
        out = tmp_path / f"out-{label}"
        # a first run with the figures (the fmpy master draws them)
        r = subprocess.run([str(BIN / "quadsim-fly"), "--no-progress", "--out", str(out),
                            str(good)], cwd=tmp_path, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert list((out / "rerun").glob("*.png")), "the first run drew no figure"
        # the rerun without figures: nothing of the first run is left beside its files
        extra = ["--no-figures"] if cmd[0].endswith("quadsim-fly") else []
        r = subprocess.run(cmd + extra + ["--out", str(out), str(good)], cwd=tmp_path,
                           capture_output=True, text=True)
        assert r.returncode == 0, f"{label}: {r.stderr}"
        assert sorted(p.name for p in (out / "rerun").iterdir()) == \
            ["summary.json", "trajectory.csv"], f"{label}: {sorted((out / 'rerun').iterdir())}"
        kept = {p.name: p.read_bytes() for p in (out / "rerun").iterdir()}
        # a rerun that ends early: the good folder untouched, the failed run beside it
        r = subprocess.run(cmd + extra + ["--out", str(out), str(bad)], cwd=tmp_path,
                           capture_output=True, text=True)
        assert r.returncode == 1, f"{label}: exit {r.returncode}: {r.stderr}"
        assert {p.name: p.read_bytes() for p in (out / "rerun").iterdir()} == kept, label
        failed = out / "rerun.failed"
        assert (failed / "summary.json").is_file() and (failed / "trajectory.csv").is_file()
        assert json.loads((failed / "summary.json").read_text())["verdict"]["status"] == "failed"
        # a good run again removes the stale failed one; no partial folder is ever left
        r = subprocess.run(cmd + extra + ["--out", str(out), str(good)], cwd=tmp_path,
                           capture_output=True, text=True)
        assert r.returncode == 0 and not failed.exists(), f"{label}: {r.stderr}"
        assert sorted(p.name for p in out.iterdir()) == ["rerun"], sorted(out.iterdir())


def test_two_scenarios_of_one_name_in_one_command_are_refused(tmp_path, rust_master):
    a = _write(tmp_path, "a.json", SHORT)
    b = _write(tmp_path, "b.json", dict(SHORT, duration=1.0))
    for label, cmd in _masters(rust_master):
        out = tmp_path / f"out-{label}"
        r = subprocess.run(cmd + ["--out", str(out), str(a), str(b)], cwd=tmp_path,
                           capture_output=True, text=True)
        assert r.returncode == 2, f"{label}: exit {r.returncode}: {r.stderr}"
        (line,) = [ln for ln in r.stderr.splitlines() if "error:" in ln]
        assert "a.json" in line and "b.json" in line and "'rerun'" in line.replace('"', "'"), line
        assert not out.exists(), f"{label} flew before refusing"


def test_relative_inputs_from_the_repository_and_outputs_to_the_working_folder(tmp_path,
                                                                               rust_master):
    rel = "scenarios/short_hover.json"   # not in tmp_path: the repository's
    for cmd in ([str(BIN / "quadsim-fly"), "--no-progress", "--no-figures"], [str(rust_master)]):
        work = tmp_path / Path(cmd[0]).name
        work.mkdir()
        r = subprocess.run(cmd + [rel], cwd=work, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, f"{cmd[0]}: {r.stderr}"
        assert (work / "out" / "short_hover" / "trajectory.csv").is_file(), sorted(work.rglob("*"))
    r = subprocess.run([str(BIN / "quadsim-compare"), "--no-progress"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "comparison" / "comparison.md").is_file()


def test_a_copied_campaign_runs_and_its_replay_runs_as_printed_from_elsewhere(tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    shutil.copyfile(ROOT / "campaigns" / "paper_mission_200.json", work / "mine.json")
    r = subprocess.run([str(BIN / "quadsim-campaign"), "mine.json", "--flights", "2",
                        "--duration", "3", "--workers", "1", "--no-progress"], cwd=work,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    (d,) = (work / "out" / "campaigns").iterdir()
    text = (d / "summary.md").read_text()
    cmds = re.findall(r"`([^`]*--replay \d+)`", text)
    assert cmds, text
    # the campaign file given relative to the repository, from another folder, works too
    r = subprocess.run([str(BIN / "quadsim-campaign"), "campaigns/paper_mission_200.json",
                        "--flights", "1", "--duration", "1", "--workers", "1", "--no-progress",
                        "--out", str(tmp_path / "c2")], cwd=tmp_path / "work",
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    r = subprocess.run(cmds[0], shell=True, cwd=elsewhere, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, f"{cmds[0]}\n{r.stderr[-3000:]}"
    assert list((d / "replay").glob("*/trajectory.csv")), sorted((d / "replay").rglob("*"))
    assert not list(elsewhere.iterdir()), "the replay wrote into the folder it ran from"


def test_a_mistyped_fmu_path_gets_no_build_hint(tmp_path, rust_master):
    from quadsim.fmu import missing_fmu
    typo = tmp_path / "QuadrotorPlnat.fmu"
    for cmd in ([str(BIN / "quadsim-fly"), "--no-progress"], [str(rust_master)]):
        r = subprocess.run(cmd + ["--plant", str(typo), str(GOOD)], cwd=tmp_path,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and str(typo) in r.stderr, r.stderr
        assert "build_fmus" not in r.stderr, r.stderr
    assert "build_fmus.sh" in missing_fmu(ROOT / "dist" / "fmi3" / "QuadrotorPlant.fmu")
    assert "build_fmus.sh" not in missing_fmu(typo)


def test_comparison_md_names_the_loop_that_flew_it(tmp_path):
    from quadsim.compare import write_md
    for engine, words in (("native", "(the native engine)"), ("fmpy", "(the fmpy master)")):
        write_md([], tmp_path / "c.md", "quadsim-compare", engine)
        assert words in (tmp_path / "c.md").read_text().splitlines()[0]


def test_the_estimation_error_figures_zoom_past_the_start_spike(tmp_path, monkeypatch):
    import numpy as np
    import quadsim.plots as plots
    from quadsim.master import run_scenario
    res = run_scenario(GOOD, out_dir=None, progress=False, engine="fmpy")
    seen = []
    monkeypatch.setattr(plots, "_finish", lambda fig, path, title: seen.append(fig) or path.name)
    c = plots._Cols(res)
    for fig_fn in (plots.fig_hgo_position, plots.fig_hgo_attitude):
        fig_fn(c, "t", tmp_path / "x.png")
        fig = seen.pop()
        right = fig.axes[1::2]          # the estimation errors
        for ax in right:
            (line,) = ax.get_lines()
            t, e = line.get_xdata(), line.get_ydata()
            late = np.abs(e[t >= c.t[0] + plots.HGO_SETTLE]).max()
            lo, hi = ax.get_ylim()
            # the axis spans the error after the start, not the spike at t = 0
            assert max(abs(lo), abs(hi)) < max(3 * late, 1e-9) + 0.2 * late + 1e-12 \
                or np.abs(e).max() <= 3 * late, (ax.get_ylabel(), lo, hi, late, np.abs(e).max())


def test_the_readme_says_what_the_plant_demo_does(tmp_path):
    """README: "z sinks from 1.0 to 0.71 m by t = 10 s" (it said "stays put")."""
    text = (ROOT / "README.md").read_text()
    m = re.search(r"z sinks\s+from ([0-9.]+) to ([0-9.]+) m by t = 10 s", text)
    assert m, "README no longer describes the plant demo's z"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "demo_plant.py"), "--out",
                        str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    z = float(re.search(r"at t = 10 s: .* z = ([-0-9.]+) m", r.stdout + r.stderr).group(1))
    assert float(m.group(1)) == 1.0 and abs(z - float(m.group(2))) < 0.005, (z, m.group(0))


GENERATED = {"target", "out", "dist", "build", "__pycache__"}


def test_the_docs_name_only_files_that_exist():
    """Every repository path the docs quote (`fmi-cs/src/...`, `tests/...`) exists, at the
    root or in a crate (a crate's own docs say `tests/model.rs`); performance.md named
    fmi-cs/src/abi.rs after it had become a folder."""
    top = ("fmi-cs|fmu-plant|fmu-controller|fmu-tool|fmu-binary|cosim|master|bench|pyengine|"
           "python|scripts|tests|docs|campaigns|scenarios|modelDescription|ssp")
    pat = re.compile(rf"`((?:{top})/[^`\s]*)`")
    crates = [p for p in ROOT.iterdir() if (p / "Cargo.toml").is_file()]
    missing = []
    for f in sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]:
        for m in pat.finditer(f.read_text()):
            p = re.split(r"[:#(]", m.group(1).rstrip(".,;:)"))[0]
            if any(c in p for c in "*<>{}"):
                continue   # a pattern, not a file
            if any(part.startswith(".") or part in GENERATED for part in Path(p).parts):
                continue   # made by a script (scripts/peers/.venv, target/, out/ ...)
            if not any((base / p).exists() for base in [ROOT, *crates]):
                missing.append(f"{f.name}: {p}")
    assert not missing, "\n".join(missing)


def test_every_option_of_every_console_command_says_what_it_does():
    for cmd in ("quadsim-fly", "quadsim-compare", "quadsim-campaign", "quadsim-ssp",
                "quadsim-build-ssp", "quadsim-cross-check"):
        r = subprocess.run([str(BIN / cmd), "--help"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        opts = r.stdout.split("options:", 1)[1].splitlines()
        bare = []
        for i, ln in enumerate(opts):
            m = re.match(r"^  (-\S+(?:,? -\S+)*(?: \S+)?)$", ln)   # an option alone on its line
            if m and not (i + 1 < len(opts) and opts[i + 1].startswith(" " * 8)):
                bare.append(m.group(1))
            elif re.match(r"^  -", ln) and not m and len(ln.split("  ")) < 3:
                bare.append(ln.strip())
        assert not bare, f"{cmd}: options without help: {bare}"


def test_quadsim_fly_says_what_it_writes_and_times_the_whole_run(tmp_path):
    """No silent minute: a line before a long run's results are written (unless --no-progress),
    and the times printed cover the flight and its results (the table's wall column too), not
    the flight alone."""
    s = dict(json.loads(GOOD.read_text()), name="long_hover", duration=12.0)
    f = _write(tmp_path, "long.json", s)
    r = subprocess.run([str(BIN / "quadsim-fly"), "--no-figures", "--out",
                        str(tmp_path / "out"), str(f)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    writing = [i for i, ln in enumerate(lines) if "writing" in ln and "trajectory.csv" in ln]
    done = [i for i, ln in enumerate(lines) if "s in all: flight" in ln]
    assert writing and done and writing[0] < done[0], r.stderr
    m = re.search(r"([0-9.]+) s in all: flight ([0-9.]+) s, results ([0-9.]+) s", lines[done[0]])
    total, flight, results = map(float, m.groups())
    assert total >= flight and total >= results
    summary = json.loads((tmp_path / "out" / "long_hover" / "summary.json").read_text())
    assert summary["results_write_s"] > 0
    assert re.search(r"flight\(s\) in [0-9.]+ s, all of this command", r.stderr)
