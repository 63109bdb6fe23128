"""Campaign files (docs/campaigns.md): loading, validation, and each flight's inputs.

A flight is a scenario (docs/scenario-format.md): the campaign's base scenario with the flight's
sampled parameters written into ``plant.parameters`` and ``controller.parameters`` (and maybe
another ``controller.preset``), and into ``<component>.parameters`` of the system's other
components (inputs named ``<component>.<parameter>``: ``wind.intensity``). :func:`flight_scenario` gives that scenario as a dict, which
``quadsim.run_scenario`` flies as it is (``--replay``); :func:`worker_spec` checks its values
and gives it (its preset written out) to a worker, whose quadsim session flies it the same way.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from .. import scenario as _sc
from . import grid as gridmod
from . import rng

ROOT = _sc.ROOT
# the files of the default system (systems/quadrotor.json) when a campaign names none
PLANT_FMU = _sc.fmu_files({})["plant"]
CONTROLLER_FMU = _sc.fmu_files({})["controller"]
PRESETS = _sc.PRESETS
FORMAT = 2   # of the chunk files; a change makes old chunks stale

TOP_KEYS = {"name", "description", "scenario", "flights", "seed", "chunk_size", "duration",
            "inputs", "failure", "settle_time", "grid"}
CHANNELS = ("x", "y", "z", "phi", "theta", "psi")
SCALAR_INPUTS = (["disturbance_seed", "noise_seed", "dist_gain"]
                 + [f"dist_gain_{c}" for c in CHANNELS]
                 + ["mass_scale", "inertia_scale", "Ix_scale", "Iy_scale", "Iz_scale",
                    "noise_std_pos", "noise_std_att", "motor_tau", "sensor_delay_samples",
                    "step"])
INTEGER_INPUTS = {"disturbance_seed", "noise_seed", "sensor_delay_samples"}
INPUT_KEYS = set(SCALAR_INPUTS) | {"gains", "gain_scales", "variant"}
VARIANT_KEYS = {"name", "preset", "control_law", "use_disturbance_observer",
                "use_state_observer", "parameters"}
FAILURE_DEFAULTS = {"max_position_error": 0.5, "max_tilt": 1.0, "max_rmse": None}
DEFAULT_CHUNK = 20
INT32 = (-(2 ** 31), 2 ** 31 - 1)


class CampaignError(ValueError):
    """A campaign file that cannot be run as written (the message says why)."""


def _quadsim():
    import quadsim
    return quadsim


def _check_keys(where, d, allowed):
    if not isinstance(d, dict):
        raise CampaignError(f"{where} must be a JSON object, got {json.dumps(d)}")
    bad = sorted(set(d) - set(allowed))
    if bad:
        raise CampaignError(f"{where}: unknown key(s) {', '.join(map(repr, bad))}; "
                            f"allowed: {', '.join(sorted(allowed))}")


def _int(where, x, lo=None, hi=None):
    if isinstance(x, bool) or not isinstance(x, int):
        raise CampaignError(f"{where} must be an integer, got {json.dumps(x)}")
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        raise CampaignError(f"{where} = {x} is outside [{lo}, {hi}]")
    return x


def load_preset(name):
    path = PRESETS / f"{name}.json"
    if not isinstance(name, str) or "/" in name or not path.is_file():
        have = ", ".join(sorted(p.stem for p in PRESETS.glob("*.json")))
        raise CampaignError(f"controller preset {json.dumps(name)} not found in {PRESETS} "
                            f"(available: {have})")
    return dict(json.loads(path.read_text())["parameters"])


# ---- the FMUs as the client sees them ------------------------------------------------------
FMI3_TYPES = {"Float64": "Real", "Int32": "Integer"}


class Models:
    """The components' modelDescription.xml (for names, types, ranges and start values): the
    plant's, the controller's and (``others``: name -> FMU file) those of the system's other
    components; ``system``: the quadsim.system.System they fly in (default
    systems/quadrotor.json)."""

    def __init__(self, plant_fmu=PLANT_FMU, controller_fmu=CONTROLLER_FMU, others=None,
                 system=None):
        from fmpy import read_model_description
        from quadsim import system as systems
        self.system = systems.default() if system is None else system
        self.paths = {"plant": Path(plant_fmu), "controller": Path(controller_fmu)}
        self.paths.update({n: Path(f) for n, f in (others or {}).items()})
        for role, p in self.paths.items():
            if not p.is_file():
                from quadsim.fmu import missing_fmu
                raise CampaignError(missing_fmu(p))
        self.vars = {}
        for role, p in self.paths.items():
            md = read_model_description(str(p), validate=False)
            for v in md.modelVariables:
                # the checks below speak FMI 2.0's type names; FMI 3.0 calls the same
                # variables Float64 and Int32
                v.type = FMI3_TYPES.get(v.type, v.type)
            self.vars[role] = {v.name: v for v in md.modelVariables}
        self.sha256 = {r: hashlib.sha256(p.read_bytes()).hexdigest() for r, p in self.paths.items()}

    def start(self, role, name):
        v = self.vars[role][name]
        return convert(role, v, _start_value(v), f"{role} start value of {name}")

    def component_inputs(self) -> dict:
        """{"<component>.<parameter>": variable} of the components other than the plant and
        the controller: each parameter (or input the master does not drive) that takes a
        start value, a campaign input of that name (docs/campaigns.md)."""
        out = {}
        for name in self.system.names:
            if name in ("plant", "controller"):
                continue
            wired = self.system.wired_inputs(name)
            for v in self.vars[name].values():
                if v.causality in ("parameter", "input") and v.variability != "constant" \
                        and v.name not in wired \
                        and v.type in ("Real", "Integer", "Boolean", "Enumeration"):
                    out[f"{name}.{v.name}"] = v
        return out


def _start_value(v):
    s = v.start
    if v.type == "Boolean":
        return s in (True, "true", "1", 1)
    if v.type in ("Integer", "Enumeration"):
        return int(s)
    return float(s)


def convert(role, v, value, where):
    """A JSON value as (kind, value) start value of variable v; raises CampaignError."""
    t = v.type
    if t == "Boolean":
        if not isinstance(value, bool):
            raise CampaignError(f"{where} is a Boolean: true or false, got {json.dumps(value)}")
        return value
    if t == "Enumeration":
        items = {it.name: int(it.value) for it in v.declaredType.items}
        if isinstance(value, str) and value in items:
            return items[value]
        if isinstance(value, int) and not isinstance(value, bool) and value in items.values():
            return value
        raise CampaignError(f"{where}: {json.dumps(value)} is not an item of "
                            f"{v.declaredType.name} ({', '.join(f'{k} = {i}' for k, i in items.items())})")
    if t == "Integer":
        if isinstance(value, bool) or not isinstance(value, int):
            raise CampaignError(f"{where} is an Integer, got {json.dumps(value)}")
        return _int(where, value, *INT32)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise CampaignError(f"{where} must be a finite number, got {json.dumps(value)}")
    x = float(value)
    lo, hi = getattr(v, "min", None), getattr(v, "max", None)
    if lo is not None and x < float(lo):
        raise CampaignError(f"{where} = {x!r} is below its minimum {lo} (modelDescription.xml)")
    if hi is not None and x > float(hi):
        raise CampaignError(f"{where} = {x!r} is above its maximum {hi} (modelDescription.xml)")
    return x


def enum_name(v, value):
    for it in v.declaredType.items:
        if int(it.value) == int(value):
            return it.name
    return str(value)


# ---- the campaign --------------------------------------------------------------------------
@dataclass
class Campaign:
    name: str
    description: str
    source: str
    base: dict            # the base scenario, normalized by quadsim.load_scenario
    flights: int
    seed: int
    chunk_size: int
    inputs: dict
    failure: dict
    settle_time: float
    models: Models
    grid: "gridmod.Grid | None" = None
    raw: dict = field(default_factory=dict)
    replay_args: str = ""   # the command-line overrides a replay needs too (--duration, --out)

    @property
    def n_chunks(self) -> int:
        return -(-self.flights // self.chunk_size)

    def chunk_range(self, c: int) -> range:
        return range(c * self.chunk_size, min(self.flights, (c + 1) * self.chunk_size))

    def identity(self) -> dict:
        """Everything a flight's result depends on (not the number of flights, the name or the
        description: a campaign can be extended and its old chunks stay valid)."""
        base = copy.deepcopy(self.base)
        base.pop("name", None)
        base.pop("description", None)
        presets = {}
        for p in {base["controller"].get("preset")} | {
                v.get("preset") for v in _variants(self.inputs.get("variant"))}:
            if p:
                presets[p] = load_preset(p)
        if "system" in base:   # its content, not where it lies (a campaign resumes elsewhere)
            base["system"] = self.models.system.raw
        out = {"format": FORMAT, "base": base, "presets": presets, "seed": self.seed,
               "chunk_size": self.chunk_size, "inputs": self.inputs, "failure": self.failure,
               "settle_time": self.settle_time, "fmu_sha256": self.models.sha256}
        if self.grid is not None:
            out["grid"] = self.grid.identity()
        return out

    def key(self) -> str:
        s = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(s.encode()).hexdigest()


def check_step(where, base, h) -> float:
    """A communication step h that divides the base scenario's duration (as quadsim's
    scenario check demands); returns it as a float."""
    if isinstance(h, bool) or not isinstance(h, (int, float)) or not math.isfinite(h) or h <= 0:
        raise CampaignError(f"{where} (communication step, s) must be a number > 0, got {json.dumps(h)}")
    h = float(h)
    dur = base["duration"]
    n = math.floor(dur / h + 0.5)
    if n < 1 or abs(n * h - dur) > 1e-9 * max(1.0, dur):
        raise CampaignError(f"{where} = {h:g} s does not divide the duration {dur:g} s into "
                            "whole steps")
    return h


def _variants(spec):
    if spec is None:
        return []
    if isinstance(spec, dict) and "dist" in spec:
        return list(spec.get("values", []))
    return [spec]


def load_campaign(path_or_dict, flights=None, duration=None, plant_fmu=None,
                  controller_fmu=None, fmus=None) -> Campaign:
    """Read and check a campaign (a JSON file or a dict). ``flights``/``duration`` override the
    file's (for a quick look at a big campaign). ``fmus``: FMU files by component name
    (``plant_fmu``, ``controller_fmu`` are short for two of them). FMUs not given are the
    scenario's: FMI 2.0 ``dist/<id>.fmu``, or FMI 3.0 ``dist/fmi3/<id>.fmu`` with
    ``"fmi_version": "3.0"``."""
    if isinstance(path_or_dict, dict):
        raw, src, here, stem = copy.deepcopy(path_or_dict), "campaign", Path.cwd(), "campaign"
    else:
        p = Path(path_or_dict)
        if not p.is_file() and not p.is_absolute() and (ROOT / p).is_file():
            p = ROOT / p   # relative: the working folder's, then the repository's
        if not p.is_file():
            where = "" if Path(path_or_dict).is_absolute() else f" (nor {ROOT / path_or_dict})"
            raise CampaignError(f"campaign file {path_or_dict} does not exist{where}")
        try:
            raw = json.loads(p.read_text())
        except json.JSONDecodeError as e:
            raise CampaignError(f"{p} is not valid JSON: {e}") from None
        src, here, stem = str(p), p.resolve().parent, p.stem
    try:
        return _load(raw, src, here, stem, flights, duration, plant_fmu, controller_fmu, fmus)
    except (CampaignError, rng.DistributionError, gridmod.GridError) as e:
        raise CampaignError(f"{src}: {e}") from None


def _load(raw, src, here, stem, flights, duration, plant_fmu, controller_fmu, fmus=None):
    _check_keys("campaign", raw, TOP_KEYS)
    name = raw.get("name", stem)
    if not isinstance(name, str) or not name or any(c in name for c in "/\\\0") or name in (".", ".."):
        raise CampaignError(f"name must be a folder name, got {json.dumps(name)}")
    if "scenario" not in raw:
        raise CampaignError("\"scenario\" (a scenario file, relative to the campaign file, or "
                            "an inline scenario object) is required")
    qs = _quadsim()
    scen = raw["scenario"]
    if isinstance(scen, str):
        sp = Path(scen)
        # beside the campaign file, then the repository's (as from campaigns/, where the shipped
        # files are, so that a copied campaign's "../scenarios/x.json" still resolves)
        cands = [sp] if sp.is_absolute() else [here / sp, ROOT / sp, ROOT / "campaigns" / sp]
        found = next((c for c in cands if c.is_file()), None)
        if found is None:
            raise CampaignError(f"scenario file {scen} not found (looked at "
                                f"{', '.join(map(str, cands))})")
        scen = found
    elif not isinstance(scen, dict):
        raise CampaignError("scenario must be a file name or a scenario object")
    given = dict(fmus or {})
    given.update({n: f for n, f in (("plant", plant_fmu), ("controller", controller_fmu))
                  if f is not None})
    try:
        base = qs.load_scenario(scen, fmus=given)
        dur = duration if duration is not None else raw.get("duration")
        if dur is not None:
            base = qs.load_scenario({**base, "duration": dur}, fmus=given)
    except qs.ScenarioError as e:
        raise CampaignError(f"scenario: {e}") from None
    # the files the flights fly: the ones given, else the scenario's (its system's models,
    # its fmi_version)
    from quadsim.scenario import fmu_files, system_of
    system = system_of(base)
    try:
        files = fmu_files(base, given, system)
    except qs.ScenarioError as e:
        raise CampaignError(f"scenario: {e}") from None
    for role in ("plant", "controller"):
        if role not in files:
            raise CampaignError(f"scenario: the system {system.path} has no component "
                                f"{role!r} (a campaign flies the plant and the controller)")
    models = Models(files["plant"], files["controller"],
                    {n: f for n, f in files.items() if n not in ("plant", "controller")}, system)
    component_inputs = models.component_inputs()

    inputs = raw.get("inputs", {})
    _check_keys("inputs", inputs, INPUT_KEYS | set(component_inputs))
    grid = None
    if "grid" in raw:
        def check_level(where, key, value):
            if key == "variant":
                _check_variant(where, value, models)
                return
            if key in component_inputs:
                _check_component_input(where, key, value, component_inputs[key])
                return
            rng.validate(where, value, integer=key in INTEGER_INPUTS)
            if key == "step":
                check_step(where, base, value)
        grid = gridmod.parse(raw["grid"], set(SCALAR_INPUTS) | set(component_inputs) | {"variant"},
                             check_level, object_inputs={"variant"})
        clash = sorted({k for a in grid.axes for lvl in a.levels for k in lvl} & set(inputs))
        if clash:
            raise CampaignError(f"{', '.join(clash)}: set by the grid and by inputs; keep one")

    n = flights if flights is not None else raw.get("flights")
    if n is None and grid is not None:
        n = grid.n_flights
    if n is None:
        raise CampaignError("\"flights\" (the number of flights) is required")
    n = _int("flights", n, 1, 10 ** 7)
    if grid is not None and n > grid.n_flights:
        raise CampaignError(f"flights = {n}, but the grid has {grid.n_flights} flights "
                            f"({len(grid.cells)} cells x {grid.repeats} repeats)")
    seed = _int("seed", raw.get("seed", 0), 0, 2 ** 63 - 1)
    chunk = _int("chunk_size", raw.get("chunk_size", DEFAULT_CHUNK), 1, 10 ** 6)
    settle = raw.get("settle_time", 10.0)
    if isinstance(settle, bool) or not isinstance(settle, (int, float)) or settle < 0:
        raise CampaignError("settle_time must be a number >= 0 (s)")

    fail = raw.get("failure", {})
    _check_keys("failure", fail, set(FAILURE_DEFAULTS))
    failure = {}
    for k, d in FAILURE_DEFAULTS.items():
        x = fail.get(k, d)
        if x is not None and (isinstance(x, bool) or not isinstance(x, (int, float)) or x <= 0):
            raise CampaignError(f"failure.{k} must be a number > 0 or null (no limit)")
        failure[k] = None if x is None else float(x)

    for k in SCALAR_INPUTS:
        if k in inputs:
            rng.validate(f"inputs.{k}", inputs[k], integer=k in INTEGER_INPUTS)
    for k, v in component_inputs.items():
        if k in inputs:
            _check_component_input(f"inputs.{k}", k, inputs[k], v)
    cvars = models.vars["controller"]
    for group in ("gains", "gain_scales"):
        g = inputs.get(group, {})
        if not isinstance(g, dict):
            raise CampaignError(f"inputs.{group} must be an object of parameter name: distribution")
        for pname, spec in g.items():
            v = cvars.get(pname)
            if v is None or v.causality != "parameter" or v.type != "Real":
                raise CampaignError(f"inputs.{group}.{pname}: not a Real parameter of the controller")
            rng.validate(f"inputs.{group}.{pname}", spec)
    if "variant" in inputs:
        vs = inputs["variant"]
        if isinstance(vs, dict) and "dist" in vs:
            if vs["dist"] != "choice":
                raise CampaignError("inputs.variant: a distribution of variants must be a choice")
            rng.validate("inputs.variant", vs)
        for i, v in enumerate(_variants(vs)):
            _check_variant(f"inputs.variant[{i}]", v, models)
    c = Campaign(name=name, description=raw.get("description", ""), source=src, base=base,
                 flights=n, seed=seed, chunk_size=chunk, inputs=inputs, failure=failure,
                 settle_time=float(settle), models=models, grid=grid, raw=raw)
    # every flight must resolve: check the first few (a bad range shows at once)
    for k in range(min(n, 3)):
        worker_spec(c, k)
    return c


def _check_component_input(where, key, spec, var):
    """A campaign input ``<component>.<parameter>``: a constant or a distribution of values
    the variable takes (names, types, min/max as convert checks them)."""
    comp = key.split(".", 1)[0]
    integer = var.type == "Integer"
    if var.type in ("Boolean", "Enumeration") and isinstance(spec, dict) \
            and spec.get("dist") not in ("choice", None):
        raise CampaignError(f"{where}: {key} is {'a Boolean' if var.type == 'Boolean' else 'an Enumeration'}: "
                            "a constant or a choice of values")
    if var.type == "Enumeration" and isinstance(spec, dict) and spec.get("dist") is None:
        raise CampaignError(f"{where}: a constant or a distribution, got {json.dumps(spec)}")
    rng.validate(where, spec, integer=integer)
    if not isinstance(spec, dict):
        convert(comp, var, spec, where)
    elif spec["dist"] == "choice":
        for i, x in enumerate(spec["values"]):
            convert(comp, var, x, f"{where}.values[{i}]")
    elif spec["dist"] in ("uniform", "loguniform", "integers"):
        convert(comp, var, spec["low"], f"{where}.low")
        convert(comp, var, spec["high"], f"{where}.high")
    elif spec["dist"] == "sequence":
        convert(comp, var, spec.get("start", 0), f"{where}.start")


def _component_value(var, value):
    """A component input's value as its table column holds it: an Enumeration by its item's
    name, Integer an int, Boolean a bool, Real a float."""
    if var.type == "Enumeration":
        return enum_name(var, convert("", var, value, var.name))
    if var.type == "Boolean":
        return bool(value)
    if var.type == "Integer":
        return int(value)
    return float(value)


def _check_variant(where, v, models):
    _check_keys(where, v, VARIANT_KEYS)
    if "preset" in v:
        load_preset(v["preset"])
    cv = models.vars["controller"]
    for k in ("control_law", "use_disturbance_observer", "use_state_observer"):
        if k in v:
            convert("controller", cv[k], v[k], f"{where}.{k}")
    params = v.get("parameters", {})
    _check_keys(f"{where}.parameters", params, set(cv))
    if "name" in v and not isinstance(v["name"], str):
        raise CampaignError(f"{where}.name must be a string")


def variant_label(v: dict) -> str:
    if v.get("name"):
        return v["name"]
    parts = []
    if "preset" in v:
        parts.append(v["preset"])
    if "control_law" in v:
        parts.append(str(v["control_law"]))
    for k, short in (("use_disturbance_observer", "DO"), ("use_state_observer", "HGO")):
        if k in v:
            parts.append(f"{short} {'on' if v[k] else 'off'}")
    return ", ".join(parts) or "base"


# ---- one flight ----------------------------------------------------------------------------
def flight_inputs(c: Campaign, k: int):
    """(row, scenario): the flight's inputs as table columns and the scenario that flies it."""
    if not 0 <= k < c.flights:
        raise CampaignError(f"flight {k} is not in 0 .. {c.flights - 1}")
    s = copy.deepcopy(c.base)
    s["name"] = f"{c.name}-flight{k:05d}"
    s["description"] = (f"flight {k} of campaign {c.name} (seed {c.seed}); "
                        f"base: {c.base.get('description', c.base['name'])}")
    pp, cp = s["plant"]["parameters"], s["controller"]["parameters"]
    inp = c.inputs if c.grid is None else {**c.inputs, **c.grid.inputs(k)}
    M = c.models

    def draw(name, spec):
        return rng.draw(spec, c.seed, k, name)

    row = {"flight": k}
    if c.grid is not None:
        row.update(c.grid.columns(k))
    # controller variant first: the nominal values and gains below read the values it sets
    if "variant" in inp:
        # a grid level's variant is the object itself; an input's is a choice of them
        v = inp["variant"] if "dist" not in inp["variant"] else draw("variant", inp["variant"])
        if "preset" in v:
            s["controller"]["preset"] = v["preset"]
        for key in ("control_law", "use_disturbance_observer", "use_state_observer"):
            if key in v:
                cp[key] = v[key]
        cp.update(v.get("parameters", {}))
        row["variant"] = variant_label(v)
    else:
        row["variant"] = "base"
    preset = s["controller"].get("preset")
    preset_params = load_preset(preset) if preset else {}

    def ctrl_value(name):
        if name in cp:
            return convert("controller", M.vars["controller"][name], cp[name], name)
        if name in preset_params:
            return convert("controller", M.vars["controller"][name], preset_params[name], name)
        return M.start("controller", name)

    def plant_value(name):
        if name in pp:
            return convert("plant", M.vars["plant"][name], pp[name], name)
        return M.start("plant", name)

    row["preset"] = preset or ""
    row["control_law"] = enum_name(M.vars["controller"]["control_law"], ctrl_value("control_law"))
    row["use_disturbance_observer"] = bool(ctrl_value("use_disturbance_observer"))
    row["use_state_observer"] = bool(ctrl_value("use_state_observer"))

    for key in ("disturbance_seed", "noise_seed"):
        if key in inp:
            pp[key] = int(draw(key, inp[key]))
        row[key] = int(plant_value(key))

    g = float(draw("dist_gain", inp["dist_gain"])) if "dist_gain" in inp else 1.0
    row["dist_gain"] = g
    for ch in CHANNELS:
        key = f"dist_gain_{ch}"
        if "dist_gain" in inp or key in inp:
            gc = float(draw(key, inp[key])) if key in inp else 1.0
            pp[key] = plant_value(key) * g * gc
        row[key] = float(plant_value(key))

    ms = float(draw("mass_scale", inp["mass_scale"])) if "mass_scale" in inp else 1.0
    if "mass_scale" in inp:
        pp["mass"] = plant_value("mass") * ms
    row["mass_scale"] = ms
    row["plant_mass"] = float(plant_value("mass"))
    row["mass_mismatch"] = row["plant_mass"] / ctrl_value("mass") - 1.0
    si = float(draw("inertia_scale", inp["inertia_scale"])) if "inertia_scale" in inp else 1.0
    row["inertia_scale"] = si
    for ax in ("Ix", "Iy", "Iz"):
        key = f"{ax}_scale"
        sa = float(draw(key, inp[key])) if key in inp else 1.0
        if "inertia_scale" in inp or key in inp:
            pp[ax] = plant_value(ax) * si * sa
        row[key] = sa
    for ax in ("Ix", "Iy", "Iz"):
        row[f"plant_{ax}"] = float(plant_value(ax))
        row[f"{ax}_mismatch"] = row[f"plant_{ax}"] / ctrl_value(ax) - 1.0

    for key in ("noise_std_pos", "noise_std_att"):
        if key in inp:
            pp[key] = float(draw(key, inp[key]))
        row[key] = float(plant_value(key))

    if "step" in inp:
        s["step"] = check_step("inputs.step", c.base, draw("step", inp["step"]))
    row["step"] = float(s["step"])
    if "motor_tau" in inp:
        pp["motor_tau"] = float(draw("motor_tau", inp["motor_tau"]))
    row["motor_tau"] = float(plant_value("motor_tau"))
    if "sensor_delay_samples" in inp:
        pp["sensor_delay_samples"] = int(draw("sensor_delay_samples", inp["sensor_delay_samples"]))
    row["sensor_delay_samples"] = int(plant_value("sensor_delay_samples"))
    row["sensor_delay_s"] = row["sensor_delay_samples"] * row["step"]

    for pname in sorted(inp.get("gains", {})):
        cp[pname] = float(draw(f"gains.{pname}", inp["gains"][pname]))
    for pname in sorted(inp.get("gain_scales", {})):
        sc = float(draw(f"gain_scales.{pname}", inp["gain_scales"][pname]))
        row[f"gain_scale.{pname}"] = sc
        cp[pname] = ctrl_value(pname) * sc
    for pname in sorted(set(inp.get("gains", {})) | set(inp.get("gain_scales", {}))):
        row[f"gain.{pname}"] = float(ctrl_value(pname))
    comps = M.component_inputs() if len(M.system.names) > 2 else {}
    for key in sorted(k for k in inp if k in comps):
        comp, pname = key.split(".", 1)
        value = draw(key, inp[key])
        if comps[key].type == "Integer":
            value = int(value)
        elif comps[key].type == "Real":
            value = float(value)
        s[comp]["parameters"][pname] = value
        row[key] = _component_value(comps[key], value)
    return row, s


def flight_scenario(c: Campaign, k: int) -> dict:
    return flight_inputs(c, k)[1]


def resolve_values(c: Campaign, s: dict):
    """[(vr, kind, value)] of each FMU for a scenario: preset, then parameters, then the
    reference kind (as the contract orders them)."""
    M = c.models
    REF = {"paper_helix": 1, "hover": 3, "figure_eight": 2, "table": 2}

    def one(role, params, where):
        out = []
        for name, value in params.items():
            v = M.vars[role].get(name)
            if v is None or v.causality not in ("parameter", "input"):
                raise CampaignError(f"{where}.{name}: not a parameter of the {role}")
            kind = "Integer" if v.type == "Enumeration" else v.type
            out.append((v.valueReference, kind, convert(role, v, value, f"{where}.{name}")))
        return out

    plant = one("plant", s["plant"]["parameters"], "plant.parameters")
    ctrl = []
    if s["controller"].get("preset"):
        ctrl += one("controller", load_preset(s["controller"]["preset"]),
                    f"preset {s['controller']['preset']}")
    ctrl += one("controller", s["controller"]["parameters"], "controller.parameters")
    ctrl.append((M.vars["controller"]["reference"].valueReference, "Integer",
                 REF[s["reference"]["kind"]]))
    for name in M.system.names:   # the other components' values: checked (the worker sets them)
        if name not in ("plant", "controller"):
            one(name, s.get(name, {}).get("parameters", {}), f"{name}.parameters")
    return plant, ctrl


def worker_spec(c: Campaign, k: int) -> dict:
    """What a worker needs to fly flight k (plus the row of its inputs under "inputs"): the
    flight's scenario, its values checked against the FMUs, with the preset's parameters
    written out (a worker needs no presets folder; the values in effect are the same: the
    scenario's parameters override the preset's), and the metric settings."""
    row, s = flight_inputs(c, k)
    resolve_values(c, s)   # every value checked here, before anything flies
    preset = s["controller"].pop("preset", None)
    if preset:
        s["controller"]["parameters"] = {**load_preset(preset), **s["controller"]["parameters"]}
    return {
        "index": k,
        "inputs": row,
        "scenario": s,
        "settle_time": c.settle_time,
        "failure": c.failure,
    }
