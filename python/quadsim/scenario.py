"""Scenario files (docs/scenario-format.md): loading, validation, defaults, references.

Every user mistake raises :class:`ScenarioError` with a message that names the file, the key and
what is allowed; nothing is silently ignored (a typo must not fly the default mission).
"""

from __future__ import annotations

import copy
import itertools
import json
import math
from pathlib import Path

import numpy as np

from . import system as _system
from .system import SystemFileError

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
PLANT_FMU = DIST / "QuadrotorPlant.fmu"
CONTROLLER_FMU = DIST / "QuadrotorController.fmu"
# the scenario key "fmi_version" picks the default pair: dist/<id>.fmu or dist/fmi3/<id>.fmu
FMI_VERSIONS = ("2.0", "3.0")
DEFAULT_FMUS = {"2.0": (PLANT_FMU, CONTROLLER_FMU),
                "3.0": (DIST / "fmi3" / PLANT_FMU.name, DIST / "fmi3" / CONTROLLER_FMU.name)}
PRESETS = ROOT / "fmu-controller" / "presets"
SCENARIOS = ROOT / "scenarios"

TOP_KEYS = {"name", "description", "duration", "start_time", "step", "algorithm", "clock",
            "output_interval", "plant", "controller", "reference", "limits", "fmi_version",
            "system"}   # and a section per component of the system (its name)
ALGORITHMS = ("gauss-seidel", "jacobi")
CLOCKS = ("exact", "nanoseconds", "accumulated")
REFERENCE_KINDS = {"paper_helix": 1, "hover": 3, "figure_eight": 2, "table": 2}
# the tracking limits of the verdict (docs/scenario-format.md "limits and the verdict")
LIMIT_DEFAULTS = {"after": 2.0, "max_position_error": 1.0, "max_rmse": 0.5,
                  "max_saturation_fraction": 0.2}
FIGURE_EIGHT_DEFAULTS = {"a": 2.0, "b": 1.0, "period": 40.0, "climb": 0.0, "psi": 0.0}

# inputs the master drives itself in the default system (systems/quadrotor.json): a start
# value for them would be overwritten
WIRED_INPUTS = {role: _system.default().wired_inputs(role) for role in ("plant", "controller")}


class ScenarioError(ValueError):
    """A scenario that cannot be flown as written (the message says why)."""


def round_half_away(x: float) -> int:
    """Rounding as Rust's f64::round (half away from zero), not Python's round-half-even."""
    return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)


def _number(where, value, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where} must be a number, got {json.dumps(value)}")
    value = float(value)
    if not math.isfinite(value):
        raise ScenarioError(f"{where} must be finite, got {value}")
    if positive and value <= 0:
        raise ScenarioError(f"{where} must be > 0, got {value}")
    return value


def _check_keys(where, d, allowed):
    if not isinstance(d, dict):
        raise ScenarioError(f"{where} must be a JSON object, got {json.dumps(d)}")
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; "
                            f"allowed: {', '.join(sorted(allowed))}")


def list_presets():
    return sorted(p.stem for p in PRESETS.glob("*.json"))


def load_preset(name: str) -> dict:
    """The parameters of fmu-controller/presets/<name>.json."""
    if not isinstance(name, str) or not name or "/" in name or "\\" in name:
        raise ScenarioError(f"controller.preset must be a preset name, got {json.dumps(name)}; "
                            f"available: {', '.join(list_presets())}")
    path = PRESETS / f"{name}.json"
    if not path.is_file():
        raise ScenarioError(f"controller.preset: no preset {name!r} in {PRESETS}; "
                            f"available: {', '.join(list_presets())}")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ScenarioError(f"preset file {path} is not valid JSON: {e}") from None
    params = data.get("parameters") if isinstance(data, dict) else None
    if not isinstance(params, dict):
        raise ScenarioError(f"preset file {path} has no \"parameters\" object")
    return params


# ---- parameter values against the modelDescription ---------------------------------------
def convert_value(role: str, var, value, where: str):
    """A JSON value as the start value of ``var`` (Real, Integer, Boolean, Enumeration)."""
    from .fmu import value_kind
    t = value_kind(var)   # (FMI 3.0's Float64 is Real, Int32 Integer)
    if t == "Real":
        x = _number(where, value)
    elif t == "Boolean":
        if not isinstance(value, bool):
            raise ScenarioError(f"{where} is a Boolean: write true or false, got {json.dumps(value)}")
        return value
    elif t == "Integer":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(f"{where} is an Integer, got {json.dumps(value)}")
        x = value
    elif t == "Enumeration":
        items = {it.name: int(it.value) for it in var.declaredType.items}
        if isinstance(value, str):
            if value not in items:
                raise ScenarioError(f"{where}: {value!r} is not an item of {var.declaredType.name}; "
                                    f"items: " + ", ".join(f"{k} (= {v})" for k, v in items.items()))
            return items[value]
        if isinstance(value, bool) or not isinstance(value, int) or value not in items.values():
            raise ScenarioError(f"{where}: {json.dumps(value)} is not a value of "
                                f"{var.declaredType.name}; items: "
                                + ", ".join(f"{k} (= {v})" for k, v in items.items()))
        return value
    else:
        raise ScenarioError(f"{where}: variables of type {t} cannot be set from a scenario")
    lo = getattr(var, "min", None)
    hi = getattr(var, "max", None)
    if lo is not None and x < float(lo):
        raise ScenarioError(f"{where} = {x} is below its minimum {lo} (modelDescription.xml)")
    if hi is not None and x > float(hi):
        raise ScenarioError(f"{where} = {x} is above its maximum {hi} (modelDescription.xml)")
    return x


def resolve_start_values(role: str, info, params: dict, where: str, system=None):
    """[(ScalarVariable, value)] for a parameters object of component ``role`` of ``system``
    (default: systems/quadrotor.json), checked against the FMU."""
    system = _system.default() if system is None else system
    wired = system.wired_inputs(role) if role in system.names else set()
    out = []
    for name, value in params.items():
        v = info.variables.get(name)
        w = f"{where}.{name}"
        if v is None:
            import difflib
            close = difflib.get_close_matches(name, info.variables, n=3)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise ScenarioError(f"{w}: {info.identifier} has no variable named {name!r}{hint}")
        if v.causality not in ("parameter", "input") or v.variability == "constant":
            raise ScenarioError(f"{w}: {name!r} is a {v.causality} of {info.identifier}, "
                                "not a parameter (only parameters and unwired inputs take start values)")
        if system.selector == (role, name):
            raise ScenarioError(f"{w}: the {role}'s {name} is chosen by the scenario's "
                                "\"reference\" key ({\"kind\": \"paper_helix\" | \"hover\" | "
                                "\"figure_eight\" | \"table\"}), not as a parameter")
        if name in wired:
            raise ScenarioError(f"{w}: {name!r} is an input the master drives every step "
                                "(it cannot take a start value)")
        out.append((v, convert_value(role, v, value, w)))
    return out


# ---- the scenario -------------------------------------------------------------------------
def _validate_reference(ref, where="reference"):
    if ref is None:
        return {"kind": "paper_helix"}
    if not isinstance(ref, dict) or "kind" not in ref:
        raise ScenarioError(f"{where} must be an object with a \"kind\": "
                            f"one of {', '.join(REFERENCE_KINDS)}")
    kind = ref["kind"]
    if kind not in REFERENCE_KINDS:
        raise ScenarioError(f"{where}.kind: unknown kind {json.dumps(kind)}; "
                            f"one of {', '.join(REFERENCE_KINDS)}")
    if kind in ("paper_helix", "hover"):
        _check_keys(where, ref, {"kind"})
        return {"kind": kind}
    if kind == "figure_eight":
        _check_keys(where, ref, {"kind", "center"} | set(FIGURE_EIGHT_DEFAULTS))
        if "center" not in ref:
            raise ScenarioError(f"{where}: a figure_eight needs \"center\": [cx, cy, cz] (m)")
        c = ref["center"]
        if not isinstance(c, list) or len(c) != 3:
            raise ScenarioError(f"{where}.center must be [cx, cy, cz], got {json.dumps(c)}")
        out = {"kind": kind, "center": [_number(f"{where}.center[{i}]", x) for i, x in enumerate(c)]}
        for k, d in FIGURE_EIGHT_DEFAULTS.items():
            out[k] = _number(f"{where}.{k}", ref.get(k, d), positive=(k == "period"))
        return out
    # table
    _check_keys(where, ref, {"kind", "points"})
    pts = ref.get("points")
    if not isinstance(pts, list) or not pts:
        raise ScenarioError(f"{where}.points must be a non-empty list of [t, x, y, z, psi]")
    rows = []
    for i, p in enumerate(pts):
        if not isinstance(p, list) or len(p) != 5:
            raise ScenarioError(f"{where}.points[{i}] must be [t, x, y, z, psi], got {json.dumps(p)}")
        rows.append([_number(f"{where}.points[{i}][{j}]", x) for j, x in enumerate(p)])
    for i in range(1, len(rows)):
        if rows[i][0] <= rows[i - 1][0]:
            raise ScenarioError(f"{where}.points: times must increase strictly "
                                f"(point {i} at t = {rows[i][0]} after t = {rows[i - 1][0]})")
    return {"kind": kind, "points": rows}


def _validate_limits(raw, where="limits"):
    """The limits with every default filled in; ``None`` = not checked (``after`` is a number)."""
    if raw is None:
        raw = {}
    _check_keys(where, raw, LIMIT_DEFAULTS)
    out = {}
    for k, d in LIMIT_DEFAULTS.items():
        v = raw.get(k, d)
        if v is None and k != "after":
            out[k] = None
            continue
        x = _number(f"{where}.{k}", v)
        if k == "after" and x < 0:
            raise ScenarioError(f"{where}.after must be >= 0 s, got {x}")
        if k != "after" and x <= 0:
            raise ScenarioError(f"{where}.{k} must be > 0 (or null: not checked), got {x}")
        if k == "max_saturation_fraction" and x > 1:
            raise ScenarioError(f"{where}.{k} is a fraction of the rows: 0 .. 1, got {x}")
        out[k] = x
    return out


def find_file(path, what) -> Path:
    """``path`` as given, or (relative and not in the working folder) in the repository."""
    p = Path(path)
    if p.is_file():
        return p
    if not p.is_absolute() and (ROOT / p).is_file():
        return ROOT / p
    where = f" (nor {ROOT / p})" if not p.is_absolute() else ""
    raise ScenarioError(f"{what} {p} does not exist{where}")


# load_scenario's default FMUs: the scenario's own pair (default_fmus)
FROM_SCENARIO = "the scenario's FMUs"


def load_scenario(path_or_dict, plant_fmu=FROM_SCENARIO, controller_fmu=FROM_SCENARIO,
                  system=None, fmus=None) -> dict:
    """Read and validate a scenario (a path to a JSON file or a dict); return it normalized,
    every default filled in (but ``fmi_version`` and ``system``, kept only when given;
    ``system`` then as an absolute path). Parameter names are checked against the FMUs'
    modelDescription.xml: by default the files the scenario picks (:func:`fmu_files`), else
    the files given (``plant_fmu``, ``controller_fmu``, ``fmus``: component name -> file; pass
    ``plant_fmu=None, controller_fmu=None`` to skip that check). ``system``: the system (a
    path or a :class:`quadsim.system.System`) of a scenario without the key ``system``
    (default: systems/quadrotor.json). A relative path is looked up in the working folder, then
    in the repository (``scenarios/paper_mission.json`` works from any folder); the scenario's
    ``system`` relative to the scenario file's folder, then to the repository."""
    if isinstance(path_or_dict, dict):
        raw, src, stem, here = copy.deepcopy(path_or_dict), "scenario", None, None
    else:
        p = find_file(path_or_dict, "scenario file")
        try:
            raw = json.loads(p.read_text())
        except json.JSONDecodeError as e:
            raise ScenarioError(f"{p} is not valid JSON: {e}") from None
        src, stem, here = str(p), p.stem, p.absolute().parent
    try:
        return _normalize(raw, stem, plant_fmu, controller_fmu, system, fmus, here)
    except ScenarioError as e:
        raise ScenarioError(f"{src}: {e}") from None
    except SystemFileError as e:
        raise ScenarioError(f"{src}: system: {e}") from None


def find_system(path, here=None) -> Path:
    """A scenario's ``system``: relative to the scenario file's folder ``here`` (a dict's:
    the working folder), then to the repository's root."""
    if not isinstance(path, str) or not path:
        raise ScenarioError(f"system must be the path of a system description, got "
                            f"{json.dumps(path)}")
    p = Path(path)
    if p.is_absolute():
        cands = [p]
    else:
        cands = [(here if here is not None else Path.cwd()) / p, ROOT / p]
    for c in cands:
        if c.is_file():
            return c.absolute()
    raise ScenarioError(f"system: {path} does not exist (looked at "
                        f"{', '.join(str(c) for c in cands)})")


def system_of(s, default=None):
    """The :class:`quadsim.system.System` a normalized scenario flies: its ``system``, else
    ``default`` (a path or a System), else systems/quadrotor.json."""
    if "system" in s:
        return _system.load(s["system"])
    if default is None:
        return _system.default()
    return default if isinstance(default, _system.System) else _system.load(default)


INTERFACES = ("co-simulation", "model-exchange")
SECTION_KEYS = {"parameters", "interface", "tolerance"}   # of every component's section
DEFAULT_TOLERANCE = 1e-8


def _interface(name, sec, out):
    """``interface`` and ``tolerance`` of the section ``sec`` of component ``name`` checked,
    and kept in ``out`` only for model-exchange (docs/scenario-format.md "Model Exchange")."""
    kind = sec.get("interface", "co-simulation")
    if kind not in INTERFACES:
        raise ScenarioError(f"{name}.interface must be \"co-simulation\" or \"model-exchange\", "
                            f"got {json.dumps(kind)}")
    if kind == "co-simulation":
        if "tolerance" in sec:
            raise ScenarioError(f"{name}.tolerance: only a component with \"interface\": "
                                "\"model-exchange\" takes a tolerance (co-simulation: the FMU's "
                                "own fixed-step solver)")
        return
    tol = _number(f"{name}.tolerance", sec.get("tolerance", DEFAULT_TOLERANCE))
    if not 0.0 < tol < 1.0:
        raise ScenarioError(f"{name}.tolerance must be > 0 and < 1 (the integrator's relative "
                            f"tolerance), got {tol}")
    out["interface"], out["tolerance"] = kind, tol


def check_interface(s, name, info):
    """Refuse ``"interface": "model-exchange"`` for component ``name`` when its FMU (``info``)
    has no ModelExchange interface (the message names the FMU file, the component and the
    model)."""
    if interface_of(s, name)[0] == "model-exchange" \
            and info.model_description.modelExchange is None:
        raise ScenarioError(
            f"{info.path}: component {name!r} asks for \"interface\": \"model-exchange\", but "
            f"this FMU ({info.identifier}) has no ModelExchange interface (its "
            "modelDescription.xml has no <ModelExchange> element); fly it as \"co-simulation\"")


def interface_of(s, name) -> tuple:
    """(interface, tolerance or None) of component ``name`` in a loaded scenario."""
    sec = s.get(name, {})
    return sec.get("interface", "co-simulation"), sec.get("tolerance")


def _normalize(raw, stem, plant_fmu, controller_fmu, system=None, fmus=None, here=None):
    if isinstance(raw, dict) and "system" in raw:
        system = _system.load(find_system(raw["system"], here))
    else:
        system = system_of({}, system)
    sections = set(system.names)
    _check_keys("scenario", raw, TOP_KEYS | sections)
    name = raw.get("name", stem or "scenario")
    if not isinstance(name, str) or not name or any(c in name for c in "/\\\0") or name in (".", ".."):
        raise ScenarioError(f"name must be a non-empty folder name, got {json.dumps(name)}")
    s = {"name": name}
    if "description" in raw:
        if not isinstance(raw["description"], str):
            raise ScenarioError("description must be a string")
        s["description"] = raw["description"]
    s["duration"] = _number("duration", raw.get("duration", 120.0), positive=True)
    s["start_time"] = _number("start_time", raw.get("start_time", 0.0))
    s["step"] = _number("step", raw.get("step", 0.001), positive=True)
    n = round_half_away(s["duration"] / s["step"])
    if n < 1 or abs(n * s["step"] - s["duration"]) > 1e-9 * max(1.0, s["duration"]):
        raise ScenarioError(f"duration = {s['duration']} s is not a whole number of steps of "
                            f"{s['step']} s (the last step would pass the stop time)")
    algo = raw.get("algorithm", "gauss-seidel")
    if algo not in ALGORITHMS:
        raise ScenarioError(f"algorithm: {json.dumps(algo)} is not one of {', '.join(ALGORITHMS)}")
    s["algorithm"] = algo
    clock = raw.get("clock", "exact")
    if clock not in CLOCKS:
        raise ScenarioError(f"clock: {json.dumps(clock)} is not one of {', '.join(CLOCKS)}")
    s["clock"] = clock
    if "fmi_version" in raw:   # kept only when given: it picks the FMU files, not the flight
        s["fmi_version"] = check_fmi_version(raw["fmi_version"])
    s["output_interval"] = _number("output_interval", raw.get("output_interval", s["step"]),
                                   positive=True)

    if "system" in raw:
        s["system"] = str(system.path)
    for name in ["plant"] + [n for n in system.names if n not in ("plant", "controller")]:
        sec = raw.get(name, {})
        _check_keys(name, sec, SECTION_KEYS)
        pp = sec.get("parameters", {})
        if not isinstance(pp, dict):
            raise ScenarioError(f"{name}.parameters must be an object of name: value")
        s[name] = {"parameters": dict(pp)}
        _interface(name, sec, s[name])

    ctrl = raw.get("controller", {})
    _check_keys("controller", ctrl, {"preset"} | SECTION_KEYS)
    cp = ctrl.get("parameters", {})
    if not isinstance(cp, dict):
        raise ScenarioError("controller.parameters must be an object of name: value")
    s["controller"] = {"parameters": dict(cp)}
    _interface("controller", ctrl, s["controller"])
    if ctrl.get("preset") is not None:
        load_preset(ctrl["preset"])  # exists and parses
        s["controller"]["preset"] = ctrl["preset"]
    s["reference"] = _validate_reference(raw.get("reference"))
    s["limits"] = _validate_limits(raw.get("limits"))

    if s["reference"]["kind"] in ("figure_eight", "table") and not system.reference_inputs:
        raise ScenarioError(f"reference: an external reference ({s['reference']['kind']}) needs "
                            f"the system's \"reference\" inputs; {system.path} has none")
    if plant_fmu is not None or controller_fmu is not None:
        files = dict(fmus or {})
        for role, f in (("plant", plant_fmu), ("controller", controller_fmu)):
            if f is not None and f is not FROM_SCENARIO:
                files[role] = f
        resolve_system(s, fmu_files(s, files, system), system=system)  # names, types, ranges
    return s


def check_fmi_version(value, where="fmi_version") -> str:
    """``value`` when it is one of :data:`FMI_VERSIONS` (the strings "2.0", "3.0"), else
    :class:`ScenarioError`."""
    if not isinstance(value, str) or value not in FMI_VERSIONS:
        hint = " (write it as a string)" if str(value) in FMI_VERSIONS else ""
        raise ScenarioError(f"{where}: {json.dumps(value)} is not one of "
                            f"{', '.join(json.dumps(v) for v in FMI_VERSIONS)}{hint}")
    return value


def default_fmus(s) -> tuple:
    """(plant, controller) FMU paths a scenario flies when none are given: the FMI 2.0 pair
    dist/<id>.fmu, or with ``"fmi_version": "3.0"`` the FMI 3.0 pair dist/fmi3/<id>.fmu."""
    return DEFAULT_FMUS[s.get("fmi_version", "2.0")]


def fmu_pair(s, plant_fmu=None, controller_fmu=None) -> tuple:
    """(plant, controller) FMU paths of a flight: each one given wins, else the scenario's
    default (:func:`default_fmus`)."""
    dp, dc = default_fmus(s)
    return (dp if plant_fmu is None else plant_fmu, dc if controller_fmu is None else controller_fmu)


def output_every(s) -> int:
    return max(1, round_half_away(s["output_interval"] / s["step"]))


def n_steps(s) -> int:
    return round_half_away(s["duration"] / s["step"])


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


def _required() -> dict:
    """What the metrics and the figures read of the components named plant and controller:
    the tracking columns of master/src/columns.rs (quadsim_native.metrics), by component."""
    from .metrics import TRACKING_COLUMNS
    out = {}
    for c in TRACKING_COLUMNS:
        comp, _, name = c.partition(".")
        out.setdefault(comp, []).append(name)
    return out


def component_infos(system, files: dict, workdir=None) -> dict:
    """{component name: FMUInfo} of the FMU files (``files``: name -> file), checked against the
    system description (:meth:`quadsim.system.System.check`); ``workdir``: extract into
    ``<workdir>/<name>`` (see :func:`quadsim.fmu.fmu_info`)."""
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
    for c in system.components:
        info = infos[c.name]
        if info.identifier != c.model:
            raise ScenarioError(f"the {c.name} FMU {info.path.name} is {info.identifier}, but "
                                f"the component {c.name!r} of {system.path.name} is model "
                                f"{c.model}: is it the {c.name}?")
    try:
        system.check(infos)   # the connections' names (the message names the system file)
    except SystemFileError as e:
        raise ScenarioError(str(e)) from None
    for name, info in infos.items():
        missing = [n for n in _required().get(name, []) if n not in info.variables]
        if missing:
            raise ScenarioError(f"the {name} FMU {info.path.name} ({info.identifier}) has no "
                                f"variable(s) {', '.join(missing)}: is it the {name}?")
    return infos


def fmu_infos(plant_fmu, controller_fmu, workdir=None):
    """(plant, controller) FMUInfo of two FMU files, checked to be the plant and the controller
    of systems/quadrotor.json (see :func:`component_infos`)."""
    infos = component_infos(_system.default(), {"plant": plant_fmu, "controller": controller_fmu},
                            workdir)
    return infos["plant"], infos["controller"]


def resolve_system(s, files=None, infos=None, system=None):
    """The start values of every component: ({name: [(var, value)]}, {name: FMUInfo}), of the
    FMU files (``files``: name -> file) or of ``infos`` (from :func:`component_infos`).
    Each component's ``parameters``; the controller's preset first; the reference kind on the
    system's selector last. A component asking for ``"interface": "model-exchange"`` whose FMU
    has no ModelExchange interface is refused."""
    system = system_of(s, system)
    if infos is None:
        infos = component_infos(system, files)
    for name in system.names:
        check_interface(s, name, infos[name])
    values = {}
    for name in system.names:
        info = infos[name]
        vals = []
        sec = s.get(name, {})
        if name == "controller" and "preset" in sec:
            vals += resolve_start_values(name, info, load_preset(sec["preset"]),
                                         f"preset {sec['preset']}", system)
        vals += resolve_start_values(name, info, sec.get("parameters", {}),
                                     f"{name}.parameters", system)
        values[name] = vals
    if system.selector is not None:
        comp, var = system.selector
        v = infos[comp].variables.get(var)
        if v is None:
            raise ScenarioError(f"{infos[comp].identifier} has no parameter \"{var}\"")
        values[comp].append((v, REFERENCE_KINDS[s["reference"]["kind"]]))
    return values, infos


def resolve(s, plant_fmu=None, controller_fmu=None, infos=None):
    """The start values of the plant and the controller of systems/quadrotor.json: (plant
    [(var, value)], controller [(var, value)], plant info, controller info), of the FMU files
    or of ``infos`` = (plant, controller) from :func:`fmu_infos`."""
    system = _system.default()
    if infos is not None:
        infos = {"plant": infos[0], "controller": infos[1]}
    values, infos = resolve_system(s, {"plant": plant_fmu, "controller": controller_fmu},
                                   infos, system)
    return values["plant"], values["controller"], infos["plant"], infos["controller"]


# ---- external references ------------------------------------------------------------------
def reference_function(ref):
    """For an external reference, f(t: ndarray) -> array (len(t), 4) of x, y, z, psi; else None."""
    kind = ref["kind"]
    if kind == "figure_eight":
        cx, cy, cz = ref["center"]
        a, b, climb, psi = ref["a"], ref["b"], ref["climb"], ref["psi"]
        w = 2.0 * math.pi / ref["period"]

        def f(t):
            t = np.asarray(t, dtype=float)
            return np.column_stack([cx + a * np.sin(w * t), cy + b * np.sin(2.0 * w * t),
                                    cz + climb * t, np.full_like(t, psi)])
        return f
    if kind == "table":
        pts = np.array(ref["points"], dtype=float)

        def f(t):
            t = np.asarray(t, dtype=float)
            return np.column_stack([np.interp(t, pts[:, 0], pts[:, j]) for j in range(1, 5)])
        return f
    return None


def communication_points(s, k):
    """t_k for step index k (an int or a numpy int array), per the scenario's clock
    (docs/scenario-format.md): ``exact`` t0 + k h; ``nanoseconds`` (libcosim's clock)
    (t0_ns + k h_ns) / 1e9; ``accumulated`` t0 + h + h + ... (k terms, summed in order)."""
    t0, h = s["start_time"], s["step"]
    clock = s.get("clock", "exact")
    if clock == "nanoseconds":
        t0_ns, h_ns = round_half_away(t0 * 1e9), round_half_away(h * 1e9)
        return (t0_ns + k * h_ns) / 1e9
    if clock == "accumulated":
        kk = np.asarray(k)
        sums = np.fromiter(itertools.accumulate(itertools.repeat(h, int(kk.max(initial=0))),
                                                initial=t0), dtype=float)
        return sums[kk] if kk.ndim else float(sums[kk])
    return t0 + k * h
