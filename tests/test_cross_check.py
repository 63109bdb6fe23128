"""scripts/cross_check.py: the FMI Cross-Check export of both FMUs (docs/cross-check.md),
validated with fmpy.cross_check.validate_vendor_repo, its reference results reproduced by the
re-simulation fmpy's cross-check runs (simulate_fmu with _in.csv, then validate_result)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

from quadsim import cross_check  # noqa: E402

MODELS = list(cross_check.REF_OUTPUTS)


@pytest.fixture(scope="module")
def export(tmp_path_factory):
    out = tmp_path_factory.mktemp("xc")
    folders = cross_check.export(out, check=False)
    return out, folders


def test_layout(export):
    out, folders = export
    version = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]
    from fmpy import read_model_description
    tool = read_model_description(str(ROOT / "dist" / "QuadrotorPlant.fmu")).generationTool.split()[0]
    want = set()
    for m in MODELS:
        md = read_model_description(str(ROOT / "dist" / f"{m}.fmu"))
        for p in cross_check.platforms(ROOT / "dist" / f"{m}.fmu", md.coSimulation.modelIdentifier):
            want.add(out / "fmus" / "2.0" / "cs" / p / tool / version / m)
    assert "linux64" in {d.parts[-4] for d in want}
    assert set(folders) == want
    for d in folders:
        m = d.name
        assert {p.name for p in d.iterdir()} == {f"{m}.fmu", f"{m}_in.csv", f"{m}_ref.csv",
                                                 f"{m}_ref.opt", "ReadMe.txt", "LICENSE.txt"}
        assert (d / f"{m}.fmu").read_bytes() == (ROOT / "dist" / f"{m}.fmu").read_bytes()


def test_validate_vendor_repo_finds_no_problem(export):
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    out, folders = export
    fmu_count, _, problems = validate_repo(str(out))
    assert problems == []
    assert fmu_count == len(folders)


def test_validator_is_real(export, tmp_path):
    """A ref column that is no variable of the FMU is reported."""
    import shutil
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    out, _ = export
    bad = tmp_path / "bad"
    shutil.copytree(out, bad)
    ref = next(bad.rglob("QuadrotorPlant_ref.csv"))
    ref.write_text(ref.read_text().replace('"x"', '"not_a_variable"', 1))
    _, _, problems = validate_repo(str(bad))
    assert any("not_a_variable" in p for p in problems)


def test_csv_columns(export):
    from fmpy import read_model_description
    from fmpy.util import read_csv
    _, folders = export
    for d in folders:
        m = d.name
        md = read_model_description(str(d / f"{m}.fmu"))
        causality = {v.name: v.causality for v in md.modelVariables}
        ref, inp = read_csv(str(d / f"{m}_ref.csv")), read_csv(str(d / f"{m}_in.csv"))
        assert ref.dtype.names[0] == "time" and inp.dtype.names[0] == "time"
        assert all(causality[n] == "output" for n in ref.dtype.names[1:]), m
        assert len(ref.dtype.names) - 1 <= 10                      # the rules' "at most 10"
        # every input of the FMU, nothing else
        assert list(inp.dtype.names[1:]) == [v.name for v in md.modelVariables if v.causality == "input"]
        for f in (d / f"{m}_ref.csv", d / f"{m}_in.csv"):
            assert f.stat().st_size < 1_000_000
            assert f.read_text().splitlines()[0].startswith('"time",')
        opt = dict(line.split(", ") for line in (d / f"{m}_ref.opt").read_text().splitlines())
        assert float(opt["StartTime"]) == ref["time"][0] == inp["time"][0]
        assert float(opt["StopTime"]) == pytest.approx(ref["time"][-1]) == pytest.approx(inp["time"][-1])
        assert np.all(np.isfinite(ref.view((float, len(ref.dtype.names)))))


def test_inputs_are_the_closed_loop(export):
    """The controller's input is what the plant gave it in our loop: the mission starts at
    (0, 2, 0), and the plant's rotor speeds start at the hover command."""
    from fmpy.util import read_csv
    _, folders = export
    by = {d.name: d for d in folders if d.parts[-4] == "linux64"}
    c = read_csv(str(by["QuadrotorController"] / "QuadrotorController_in.csv"))
    assert (c["meas_x"][0], c["meas_y"][0], c["meas_z"][0]) == (0.0, 2.0, 0.0)
    assert c["meas_z"][-1] > 0.5                                   # it took off
    p = read_csv(str(by["QuadrotorPlant"] / "QuadrotorPlant_in.csv"))
    assert 800 < p["omega1"][0] < 1000


@pytest.mark.parametrize("model", MODELS)
def test_resimulation_agrees(export, model):
    """What fmpy.cross_check does with an exported FMU (simulate_fmu with _in.csv and the
    _ref.opt, then validate_result) passes, and in fact reproduces the reference exactly."""
    from fmpy import simulate_fmu
    from fmpy.cross_check import validate_result
    from fmpy.util import read_csv, read_ref_opt_file
    _, folders = export
    d = next(f for f in folders if f.name == model and f.parts[-4] == "linux64")
    opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    ref = read_csv(str(d / f"{model}_ref.csv"))
    res = simulate_fmu(str(d / f"{model}.fmu"), validate=False, step_size=opt["StepSize"],
                       stop_time=opt["StopTime"], input=read_csv(str(d / f"{model}_in.csv")),
                       output=list(ref.dtype.names[1:]))
    assert validate_result(result=res, reference=ref, t_start=opt["StartTime"],
                           t_stop=opt["StopTime"]) is None
    for n in ref.dtype.names[1:]:
        y = np.interp(ref["time"], res["time"], res[n])
        assert np.abs(y - ref[n]).max() < 1e-9, n


def test_cli_bad_arguments():
    assert cross_check.main(["--duration", "0"]) == 2
