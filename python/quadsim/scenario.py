"""Scenario files (docs/scenario-format.md), from the Rust master's one implementation.

Reading, checking and normalizing a scenario, its start values against the FMUs (presets, the
reference selector, types and ranges of modelDescription.xml), the external reference and the
clock's communication points are the Rust master's (crate ``master``), reached through the
native module ``quadsim_native``; this module only adapts them to the fmpy master: paths,
:class:`ScenarioError`, fmpy's variables. Every user mistake raises :class:`ScenarioError`
with the Rust master's message, which names the file, the key and what is allowed.
"""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np

from . import system as _system
from ._native import native as _native

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
# the scenario key "fmi_version" picks the default files: dist/<model>.fmu or dist/fmi3/...
FMI_VERSIONS = ("2.0", "3.0")
PRESETS = ROOT / "fmu-controller" / "presets"
SCENARIOS = ROOT / "scenarios"
# the scenario's own keys (the rest are its system's component names)
SCENARIO_KEYS = tuple(_native.SCENARIO_KEYS)


class ScenarioError(ValueError):
    """A scenario that cannot be flown as written (the message says why)."""


def _system_path(system):
    """The file of ``system`` (a path or a :class:`quadsim.system.System`), or None."""
    if system is None:
        return None
    return str(system.path if isinstance(system, _system.System) else Path(system))


def load_scenario(path_or_dict, *, system=None, fmus=None, check=True) -> dict:
    """Read and check a scenario (a path to a JSON file or a dict); return it normalized, every
    default filled in (but ``fmi_version`` and ``system``, kept only when given; ``system``
    then as an absolute path). Its start values are checked against the FMUs'
    modelDescription.xml (``check=False``: not): of the files the scenario picks
    (:func:`fmu_files`), each one given in ``fmus`` (component name -> file) instead.
    ``system``: the system (a path or a
    :class:`quadsim.system.System`) of a scenario without the key ``system`` (default:
    systems/quadrotor.json). A relative path is looked up in the working folder, then in the
    repository (``scenarios/paper_mission.json`` works from any folder); the scenario's
    ``system`` relative to the scenario file's folder, then to the repository."""
    src = "scenario" if isinstance(path_or_dict, dict) else str(path_or_dict)
    try:
        s = _native.load_scenario(path_or_dict if isinstance(path_or_dict, dict)
                                  else str(path_or_dict), system=_system_path(system))
    except ValueError as e:
        raise ScenarioError(str(e)) from None
    if check:
        sys_ = system_of(s, system)
        try:
            _checker(sys_, fmu_files(s, fmus, sys_)).start_values(s)
        except ValueError as e:
            raise ScenarioError(f"{src}: {e}") from None
    return s


def find_file(path) -> Path:
    """A scenario file as the masters look it up: ``path`` as given, or (relative and not in the
    working folder) the repository's."""
    try:
        return Path(_native.find_scenario(str(path)))
    except ValueError as e:
        raise ScenarioError(str(e)) from None


def find_system(path, here=None) -> Path:
    """A system file given by the user: relative to ``here`` (default: the working folder),
    then to the repository's root."""
    if not isinstance(path, str) or not path:
        raise ScenarioError(f"system must be the path of a system description, got {path!r}")
    try:
        return Path(_native.find_system(path, None if here is None else str(here))).absolute()
    except ValueError as e:
        raise ScenarioError(str(e)) from None


def system_of(s, default=None):
    """The :class:`quadsim.system.System` a normalized scenario flies: its ``system``, else
    ``default`` (a path or a System), else systems/quadrotor.json."""
    if "system" in s:
        return _system.load(s["system"])
    if default is None:
        return _system.default()
    return default if isinstance(default, _system.System) else _system.load(default)


def interface_of(s, name) -> tuple:
    """(interface, tolerance or None) of component ``name`` in a loaded scenario."""
    sec = s.get(name, {})
    return sec.get("interface", "co-simulation"), sec.get("tolerance")


def output_every(s) -> int:
    """Steps per recorded row: ``output_interval / step`` rounded (half away from zero), >= 1."""
    return max(1, int(np.floor(s["output_interval"] / s["step"] + 0.5)))


def n_steps(s) -> int:
    """Steps of the flight: ``duration / step`` rounded (half away from zero)."""
    return int(np.floor(s["duration"] / s["step"] + 0.5))


def fmu_dict(fmus, where) -> dict:
    """``fmus`` (component name -> FMU file, or None) as a dict; anything else is a TypeError
    that says what ``where`` takes (a path alone cannot say which component it is)."""
    if fmus is None:
        return {}
    if not isinstance(fmus, dict):
        raise TypeError(f"{where}: fmus is a dict of FMU files by component name "
                        f"({{\"<component>\": \"<file>.fmu\"}}), got {fmus!r}")
    return dict(fmus)


def fmu_files(s, fmus=None, system=None) -> dict:
    """{component name: FMU file} of a flight of scenario ``s``: each file given in ``fmus``
    (name -> file) wins, then the system's own ``fmu``, then ``dist/<model>.fmu`` (or
    ``dist/fmi3/<model>.fmu`` with ``"fmi_version": "3.0"``). Names in ``fmus`` that are no
    component of the system raise :class:`ScenarioError`."""
    system = system_of(s, system)
    fmus = {k: v for k, v in (fmus or {}).items() if v is not None}
    unknown = sorted(set(fmus) - set(system.names))
    if unknown:
        raise ScenarioError(f"FMU file(s) for {', '.join(map(repr, unknown))}: no such component "
                            f"in {system.path} (components: {', '.join(system.names)})")
    version = s.get("fmi_version", "2.0")
    return {n: Path(fmus[n]) if n in fmus else system.fmu_file(n, version, DIST)
            for n in system.names}


# ---- the start values, checked by the Rust master ------------------------------------------
_CHECKERS = threading.local()   # (a ScenarioChecker stays on the thread that made it)


def _checker(system, files: dict):
    """The native checker of ``system`` on the FMU files ``files`` (name -> file), made once per
    thread and set of files (a file's modification time included)."""
    paths = {n: Path(files[n]).resolve() for n in system.names}
    try:
        key = (str(Path(system.path).resolve()), system.path.stat().st_mtime_ns,
               tuple((n, str(p), p.stat().st_mtime_ns) for n, p in paths.items()))
    except OSError:   # a missing file: the Rust master's message below says which and why
        key = None
    cache = getattr(_CHECKERS, "cache", None)
    if cache is None:
        cache = _CHECKERS.cache = {}
    c = cache.get(key) if key is not None else None
    if c is None:
        try:
            c = _native.ScenarioChecker(str(system.path), {n: str(p) for n, p in paths.items()},
                                        str(PRESETS))
        except ValueError as e:
            raise ScenarioError(str(e)) from None
        if len(cache) >= 16:
            cache.clear()
        if key is not None:
            cache[key] = c
    return c


def component_infos(system, files: dict, workdir=None) -> dict:
    """{component name: FMUInfo} of the FMU files (``files``: name -> file), each checked by the
    Rust master to be its component's model with the variables of the system's connections;
    ``workdir``: extract into ``<workdir>/<name>`` (see :func:`quadsim.fmu.fmu_info`)."""
    from .fmu import fmu_info
    infos = {}
    for name in system.names:
        path = files[name]
        try:
            infos[name] = fmu_info(path, None if workdir is None else Path(workdir) / name)
        except FileNotFoundError as e:
            raise ScenarioError(str(e)) from None
        except Exception as e:  # not a zip, no modelDescription.xml, not co-simulation ...
            raise ScenarioError(f"cannot read the {name} FMU {path}: {e}") from None
    _checker(system, {n: infos[n].path for n in system.names})
    return infos


def resolve_system(s, files=None, infos=None, system=None):
    """The start values of every component: ({name: [(var, value)]}, {name: FMUInfo}), of the
    FMU files (``files``: name -> file) or of ``infos`` (from :func:`component_infos`), as the
    Rust master sets them: each component's preset, then its ``parameters``, then the
    reference kind on the system's selector. Every refusal of the Rust master (a name, a
    type, a range, a driven input, Model Exchange asked of an FMU without it) raises
    :class:`ScenarioError`."""
    system = system_of(s, system)
    if infos is None:
        infos = component_infos(system, files)
    try:
        raw = _checker(system, {n: infos[n].path for n in system.names}).start_values(s)
    except ValueError as e:
        raise ScenarioError(str(e)) from None
    values = {n: [(infos[n].variables[name], v) for name, v in raw[n]] for n in system.names}
    return values, infos


# ---- the external reference and the clock --------------------------------------------------
def reference_function(ref):
    """For an external reference, f(t: ndarray) -> array (len(t), 4) of x, y, z, psi (the Rust
    master's); else None."""
    if ref["kind"] not in ("figure_eight", "table"):
        return None

    def f(t):
        return _native.reference_values(ref, np.ascontiguousarray(t, dtype=float).reshape(-1))
    return f


def communication_points(s, k):
    """t_k for step index k (an int or a numpy int array), per the scenario's clock
    (docs/scenario-format.md): ``exact`` t0 + k h; ``nanoseconds`` (libcosim's clock)
    (t0_ns + k h_ns) / 1e9; ``accumulated`` t0 + h + h + ... (k terms, summed in order)."""
    kk = np.ascontiguousarray(np.atleast_1d(k), dtype=np.int64)
    t = _native.communication_points(s.get("clock", "exact"), s["start_time"], s["step"], kk)
    return t.reshape(np.shape(k)) if np.ndim(k) else float(t[0])
