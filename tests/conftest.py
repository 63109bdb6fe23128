"""Fixtures shared by the FMU tests: the packed FMUs in dist/, unzipped once per session."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DIST = ROOT / "dist"
PLANT_FMU = DIST / "QuadrotorPlant.fmu"
QUADSIM_BIN = ROOT / "target" / "release" / "quadsim"


def _require(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first "
                    "(the tests run against the packed FMU)", pytrace=False)
    return path


@pytest.fixture(scope="session")
def rust_master() -> Path:
    """target/release/quadsim, the Rust master, brought up to date once per session (cargo
    rebuilds only what changed)."""
    r = subprocess.run(["cargo", "build", "--release", "-q", "-p", "master"], cwd=ROOT,
                       capture_output=True, text=True)
    if r.returncode != 0 or not QUADSIM_BIN.is_file():
        pytest.fail(f"cargo build --release -p master failed:\n{r.stderr[-4000:]}",
                    pytrace=False)
    return QUADSIM_BIN


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    """dist/QuadrotorPlant.fmu; fails (does not skip) when it was not built."""
    return _require(PLANT_FMU)


@pytest.fixture(scope="session")
def plant_md(plant_fmu):
    from fmpy import read_model_description
    return read_model_description(str(plant_fmu), validate=True)


@pytest.fixture(scope="session")
def plant_dir(plant_fmu):
    """The FMU extracted once into a temporary folder."""
    from fmpy import extract
    d = tempfile.mkdtemp(prefix="QuadrotorPlant-")
    extract(str(plant_fmu), unzipdir=d)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture
def plant(plant_dir, plant_md):
    """A factory of plant instances that frees each one at the end of the test."""
    from fmu_helpers import Slave
    made = []

    def make(**kw):
        s = Slave(plant_dir, plant_md, instance_name=kw.pop("instance_name", f"plant{len(made)}"), **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.free()


@pytest.fixture(scope="session")
def plant_defaults(plant_md):
    """Start values of every variable, by name (numbers; booleans as bool)."""
    out = {}
    for v in plant_md.modelVariables:
        if v.start is None:
            continue
        s = v.start
        if v.type == "Boolean":
            s = s in (True, "true", "1", 1)
        elif v.type in ("Integer", "Enumeration"):
            s = int(s)
        else:
            s = float(s)
        out[v.name] = s
    return out


def pytest_collection_finish(session):
    """Without the packed FMU every test would fail the same way: say it once and stop."""
    if session.items and not PLANT_FMU.is_file():
        pytest.exit(f"{PLANT_FMU.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first "
                    "(the tests run against the packed FMU)", returncode=1)
