#!/usr/bin/env python3
"""Pack the quadrotor closed loop as an SSP 1.0 file: dist/QuadrotorClosedLoop.ssp.

    build_ssp.py [--dist dist] [--out dist/QuadrotorClosedLoop.ssp] [--no-validate]

Reads the two FMUs (dist/QuadrotorPlant.fmu, dist/QuadrotorController.fmu) and the controller
presets (fmu-controller/presets/*.json) and writes a zip with

    SystemStructure.ssd              the system: components `plant` and `controller`, the
                                     connections declared in wiring.json, units, default
                                     experiment 0..120 s with libcosim's fixed-step annotation
                                     (h = 1 ms)
    resources/QuadrotorPlant.fmu
    resources/QuadrotorController.fmu
    resources/<set>.ssv              the controller's values of parameter set <set>: its preset
                                     of that name (default, table2, authors_code)
    resources/plant/<set>.ssv        the plant's values of parameter set <set>: the start of the
                                     paper's mission (the same for every set)
    resources/mission.ssv            the plant's mission start again, as set `mission` (not
                                     bound: for tools that read it by name)

Parameter sets: every set is bound on both components, under the same name (the `name` of
each .ssv). Ecos applies one set name per run to every component bound to it. The bindings run
default, table2, authors_code, default: a tool that applies only the first binding (libcosim)
and one that applies every binding in order, a later one winning (SSP 1.0), both fly `default`
(every set names the same parameters). run_ssp.py keeps the chosen set's bindings only.

Every name written is checked against the FMUs' modelDescription.xml (causality, type, unit).
The SSD and every SSV are validated against the SSP 1.0 schemas vendored in ssp/schema/ before
the archive is written (lxml). The archive is deterministic (fixed entry order and timestamps):
the same inputs give the same bytes.

The XML uses exactly the prefixes ssd:, ssc:, ssv:, osp: — libcosim's parser (boost
property_tree) matches the prefixes literally, not the namespaces.
"""

from __future__ import annotations

import argparse
import json
import sys
import zipfile
from pathlib import Path

from lxml import etree

from ..fmu import FMULoadError, missing_fmu, preflight
from ..scenario import ROOT
from ..wiring import WIRING

SCHEMA_DIR = ROOT / "ssp" / "schema"
PRESET_DIR = ROOT / "fmu-controller" / "presets"

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

SSP_NAME = "QuadrotorClosedLoop"
PLANT, CONTROLLER = "plant", "controller"
PLANT_FMU, CONTROLLER_FMU = "QuadrotorPlant.fmu", "QuadrotorController.fmu"
START_TIME, STOP_TIME, STEP = 0.0, 120.0, 0.001

# What a user wants in a result table besides the wired variables (fmpy's simulate_ssp records
# every connector and nothing else): the plant's true state and thrust, the controller's reference.
STATE = ["x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"]


def _union(*lists):
    return list(dict.fromkeys(n for names in lists for n in names))


# Connectors exposed per component (kind, names): the wired variables (wiring.json) and the above.
PLANT_CONNECTORS = [("input", WIRING.plant_inputs),
                    ("output", _union(STATE, WIRING.plant_outputs, ["U_p"]))]
CONTROLLER_CONNECTORS = [("input", WIRING.controller_inputs),
                         ("output", _union(WIRING.controller_outputs, ["ref_x", "ref_y", "ref_z"]))]

# (start element, start connector, end element, end connector): wiring.json's connections.
CONNECTIONS = ([(PLANT, a, CONTROLLER, b) for a, b in WIRING.plant_to_controller]
               + [(CONTROLLER, a, PLANT, b) for a, b in WIRING.controller_to_plant])

# The paper's mission (section 4.1): the plant at rest on the ground at (0, 2, 0), level,
# with the built-in disturbances on.
MISSION = {"x0": 0.0, "y0": 2.0, "z0": 0.0, "phi0": 0.0, "theta0": 0.0, "psi0": 0.0,
           "vx0": 0.0, "vy0": 0.0, "vz0": 0.0,
           "phi_dot0": 0.0, "theta_dot0": 0.0, "psi_dot0": 0.0,
           "disturbances": True}

# The parameter sets: one per controller preset, each bound on both components under the
# preset's name (the plant's half is the mission start). The first is what a tool that applies
# the first binding (libcosim) flies.
PRESETS = ["default", "table2", "authors_code"]
PLANT_SET_DIR = "plant"   # resources/plant/<set>.ssv
# Binding order on each component: `default` first (libcosim applies the first binding only)
# and last (SSP 1.0 applies all in order, a later binding winning).
BINDING_ORDER = PRESETS + PRESETS[:1]

FIXED_DATE = (1980, 1, 1, 0, 0, 0)
BASE_UNIT_ATTRS = ["kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset"]


class BuildError(Exception):
    pass


def q(prefix: str, tag: str) -> str:
    return "{%s}%s" % (NS[prefix], tag)


def fmt(v: float) -> str:
    """Shortest text that reads back as the same double."""
    return repr(float(v))


# --- the FMUs' model descriptions ---------------------------------------------------------

class ModelInfo:
    def __init__(self, fmu: Path):
        with zipfile.ZipFile(fmu) as zf:
            root = etree.fromstring(zf.read("modelDescription.xml"))
        if root.get("fmiVersion") != "2.0" or root.find("CoSimulation") is None:
            raise BuildError(f"{fmu}: not an FMI 2.0 co-simulation FMU")
        self.path = fmu
        self.guid = root.get("guid")
        self.model_name = root.get("modelName")
        self.units = {}
        for u in root.findall("UnitDefinitions/Unit"):
            bu = u.find("BaseUnit")
            self.units[u.get("name")] = {} if bu is None else dict(bu.attrib)
        self.vars = {}
        for sv in root.findall("ModelVariables/ScalarVariable"):
            tnode = next(iter(sv))
            self.vars[sv.get("name")] = {
                "causality": sv.get("causality", "local"),
                "variability": sv.get("variability", "continuous"),
                "type": tnode.tag,
                "unit": tnode.get("unit"),
                "start": tnode.get("start"),
            }

    def var(self, name: str, causality: str | None = None, vtype: str | None = None) -> dict:
        v = self.vars.get(name)
        if v is None:
            raise BuildError(f"{self.path.name}: no variable {name!r}")
        if causality is not None and v["causality"] != causality:
            raise BuildError(f"{self.path.name}: {name} is {v['causality']}, expected {causality}")
        if vtype is not None and v["type"] != vtype:
            raise BuildError(f"{self.path.name}: {name} is {v['type']}, expected {vtype}")
        return v


# --- XML pieces ---------------------------------------------------------------------------

def units_element(parent_tag: str, unit_names: list[str], models: list[ModelInfo]):
    """ssd:Units or ssv:Units with the base-unit exponents of the FMUs' UnitDefinitions."""
    el = etree.Element(parent_tag)
    for name in unit_names:
        base = None
        for m in models:
            if name in m.units:
                base = m.units[name]
                break
        if base is None:
            raise BuildError(f"unit {name!r} has no UnitDefinition in the FMUs")
        u = etree.SubElement(el, q("ssc", "Unit"), name=name)
        bu = etree.SubElement(u, q("ssc", "BaseUnit"))
        for a in BASE_UNIT_ATTRS:
            if a in base:
                bu.set(a, base[a])
    return el


def parameter_set(name: str, values: dict, model: ModelInfo, description: str):
    """An ssv:ParameterSet (a standalone .ssv document)."""
    root = etree.Element(q("ssv", "ParameterSet"), nsmap={"ssv": NS["ssv"], "ssc": NS["ssc"]},
                         version="1.0", name=name)
    root.set("description", description)
    root.set("generationTool", "scripts/build_ssp.py")
    params = etree.SubElement(root, q("ssv", "Parameters"))
    used_units = []
    for pname, value in values.items():
        v = model.var(pname)
        if v["causality"] != "parameter" or v["variability"] not in ("fixed", "tunable"):
            raise BuildError(f"{model.path.name}: {pname} is not a settable parameter")
        p = etree.SubElement(params, q("ssv", "Parameter"), name=pname)
        if v["type"] == "Real":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise BuildError(f"{pname}: Real parameter needs a number, got {value!r}")
            r = etree.SubElement(p, q("ssv", "Real"), value=fmt(value))
            if v["unit"]:
                r.set("unit", v["unit"])
                if v["unit"] not in used_units:
                    used_units.append(v["unit"])
        elif v["type"] == "Boolean":
            if not isinstance(value, bool):
                raise BuildError(f"{pname}: Boolean parameter needs true/false, got {value!r}")
            etree.SubElement(p, q("ssv", "Boolean"), value="true" if value else "false")
        elif v["type"] == "Integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise BuildError(f"{pname}: Integer parameter needs an integer, got {value!r}")
            etree.SubElement(p, q("ssv", "Integer"), value=str(value))
        else:
            # libcosim 0.11 aborts the process on an ssv:Enumeration (COSIM_PANIC in
            # parse_parameter_set), so enumerations are never written into a parameter set.
            raise BuildError(f"{pname}: {v['type']} parameters are not written to .ssv "
                             "(libcosim cannot read them)")
    if used_units:
        root.append(units_element(q("ssv", "Units"), used_units, [model]))
    return root


def plant_ssv(set_name: str) -> str:
    return f"resources/{PLANT_SET_DIR}/{set_name}.ssv"


def controller_ssv(set_name: str) -> str:
    return f"resources/{set_name}.ssv"


def component(name: str, fmu_name: str, model: ModelInfo, connectors, ssv_sources: list[str]):
    c = etree.Element(q("ssd", "Component"), name=name,
                      type="application/x-fmu-sharedlibrary",
                      source=f"resources/{fmu_name}", implementation="CoSimulation")
    c.set("description", model.model_name)
    conns = etree.SubElement(c, q("ssd", "Connectors"))
    used_units = []
    for kind, names in connectors:
        for n in names:
            v = model.var(n, causality=kind, vtype="Real")
            cn = etree.SubElement(conns, q("ssd", "Connector"), name=n, kind=kind)
            r = etree.SubElement(cn, q("ssc", "Real"))
            if v["unit"]:
                r.set("unit", v["unit"])
                used_units.append(v["unit"])
    pbs = etree.SubElement(c, q("ssd", "ParameterBindings"))
    for source in ssv_sources:
        etree.SubElement(pbs, q("ssd", "ParameterBinding"),
                         type="application/x-ssp-parameter-set", source=source)
    return c, used_units


def system_structure(plant: ModelInfo, controller: ModelInfo):
    root = etree.Element(q("ssd", "SystemStructureDescription"), nsmap=NS,
                         version="1.0", name=SSP_NAME)
    root.set("description", "Quadrotor closed loop (Mustafa 2025): plant and command-filtered "
             "backstepping controller, two FMI 2.0 co-simulation FMUs")
    root.set("generationTool", "scripts/build_ssp.py")
    system = etree.SubElement(root, q("ssd", "System"), name=SSP_NAME)
    system.set("description", "plant meas_* and true rates -> controller; controller "
               "omega1..4 -> plant")
    elements = etree.SubElement(system, q("ssd", "Elements"))
    units = []
    for name, fmu_name, model, connectors, sources in [
            (PLANT, PLANT_FMU, plant, PLANT_CONNECTORS, [plant_ssv(p) for p in BINDING_ORDER]),
            (CONTROLLER, CONTROLLER_FMU, controller, CONTROLLER_CONNECTORS,
             [controller_ssv(p) for p in BINDING_ORDER])]:
        c, used = component(name, fmu_name, model, connectors, sources)
        elements.append(c)
        units += [u for u in used if u not in units]
    connections = etree.SubElement(system, q("ssd", "Connections"))
    models = {PLANT: plant, CONTROLLER: controller}
    for se, sc, ee, ec in CONNECTIONS:
        src = models[se].var(sc, causality="output")
        dst = models[ee].var(ec, causality="input")
        if src["unit"] != dst["unit"]:
            raise BuildError(f"{se}.{sc} [{src['unit']}] -> {ee}.{ec} [{dst['unit']}]: units differ")
        etree.SubElement(connections, q("ssd", "Connection"), startElement=se,
                         startConnector=sc, endElement=ee, endConnector=ec)
    root.append(units_element(q("ssd", "Units"), units, [plant, controller]))
    de = etree.SubElement(root, q("ssd", "DefaultExperiment"),
                          startTime=fmt(START_TIME), stopTime=fmt(STOP_TIME))
    anns = etree.SubElement(de, q("ssd", "Annotations"))
    ann = etree.SubElement(anns, q("ssc", "Annotation"), type="com.opensimulationplatform")
    alg = etree.SubElement(ann, q("osp", "Algorithm"))
    etree.SubElement(alg, q("osp", "FixedStepAlgorithm"), baseStepSize=fmt(STEP))
    return root


# --- validation ---------------------------------------------------------------------------

_SCHEMAS: dict[str, etree.XMLSchema] = {}


def schema(name: str) -> etree.XMLSchema:
    if name not in _SCHEMAS:
        _SCHEMAS[name] = etree.XMLSchema(etree.parse(str(SCHEMA_DIR / name)))
    return _SCHEMAS[name]


def validate(doc, schema_file: str, what: str) -> list[str]:
    """Errors of `doc` (an element or bytes) against ssp/schema/<schema_file>."""
    if isinstance(doc, (bytes, str)):
        doc = etree.fromstring(doc)
    s = schema(schema_file)
    if s.validate(doc):
        return []
    return [f"{what}: line {e.line}: {e.message}" for e in s.error_log]


def validate_ssp(path: Path) -> list[str]:
    """Schema errors of every SSD/SSV in an .ssp archive, plus its references (empty = valid)."""
    errors = []
    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
        if "SystemStructure.ssd" not in names:
            return [f"{path}: no SystemStructure.ssd"]
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        errors += validate(ssd, "SystemStructureDescription.xsd", "SystemStructure.ssd")
        for n in sorted(names):
            if n.endswith(".ssv"):
                errors += validate(zf.read(n), "SystemStructureParameterValues.xsd", n)
        for c in ssd.iter(q("ssd", "Component")):
            if c.get("source") not in names:
                errors.append(f"component {c.get('name')}: {c.get('source')} not in the archive")
            for pb in c.iter(q("ssd", "ParameterBinding")):
                if pb.get("source") and pb.get("source") not in names:
                    errors.append(f"component {c.get('name')}: {pb.get('source')} not in the archive")
    return errors


# --- main ---------------------------------------------------------------------------------

def xml_bytes(root) -> bytes:
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def load_preset(name: str) -> dict:
    data = json.loads((PRESET_DIR / f"{name}.json").read_text())
    if data.get("name") != name or not isinstance(data.get("parameters"), dict):
        raise BuildError(f"presets/{name}.json: expected {{\"name\": {name!r}, \"parameters\": {{...}}}}")
    return data["parameters"]


def build(dist: Path, out: Path, check: bool = True) -> Path:
    plant_fmu, controller_fmu = dist / PLANT_FMU, dist / CONTROLLER_FMU
    for f in (plant_fmu, controller_fmu):
        if not f.is_file():
            raise FMULoadError(missing_fmu(f))
        preflight(f)   # an SSP is never packed around a broken FMU (FMULoadError)
    plant, controller = ModelInfo(plant_fmu), ModelInfo(controller_fmu)

    files: list[tuple[str, bytes]] = []
    ssd = system_structure(plant, controller)
    files.append(("SystemStructure.ssd", xml_bytes(ssd)))
    mission_text = ("Plant start values of the paper's mission: at rest on the ground at "
                    "(0, 2, 0), disturbances on")
    # (entry, root): the controller's and the plant's half of every set, then `mission`
    ssvs = []
    presets = {p: load_preset(p) for p in PRESETS}
    for p, values in presets.items():
        if set(values) != set(presets[PRESETS[0]]):
            raise BuildError(f"presets/{p}.json names other parameters than presets/{PRESETS[0]}.json "
                             "(a later binding must override every value of the first)")
    for p in PRESETS:
        ssvs.append((controller_ssv(p), parameter_set(
            p, presets[p], controller,
            f"Parameter set {p}, controller: preset {p} (fmu-controller/presets/{p}.json)")))
    for p in PRESETS:
        ssvs.append((plant_ssv(p), parameter_set(p, MISSION, plant,
                                                 f"Parameter set {p}, plant: {mission_text}")))
    ssvs.append(("resources/mission.ssv", parameter_set("mission", MISSION, plant, mission_text)))
    for name, root in ssvs:
        files.append((name, xml_bytes(root)))
    files.append((f"resources/{PLANT_FMU}", plant_fmu.read_bytes()))
    files.append((f"resources/{CONTROLLER_FMU}", controller_fmu.read_bytes()))

    if check:
        errors = validate(ssd, "SystemStructureDescription.xsd", "SystemStructure.ssd")
        for name, root in ssvs:
            errors += validate(root, "SystemStructureParameterValues.xsd", name)
        if errors:
            raise BuildError("schema validation failed:\n  " + "\n  ".join(errors))

    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w") as zf:
        for name, data in files:
            info = zipfile.ZipInfo(name, date_time=FIXED_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, data)
    tmp.replace(out)
    if check:
        errors = validate_ssp(out)
        if errors:
            raise BuildError("archive check failed:\n  " + "\n  ".join(errors))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dist", type=Path, default=ROOT / "dist", help="folder with the two FMUs")
    ap.add_argument("--out", type=Path, default=None,
                    help="output file (default <dist>/QuadrotorClosedLoop.ssp)")
    ap.add_argument("--no-validate", action="store_true", help="skip the schema validation")
    args = ap.parse_args(argv)
    out = args.out or args.dist / f"{SSP_NAME}.ssp"
    try:
        path = build(args.dist, out, check=not args.no_validate)
    except FMULoadError as e:
        print(f"build_ssp: error: {e}", file=sys.stderr)
        return 2
    except BuildError as e:
        print(f"build_ssp: error: {e}", file=sys.stderr)
        return 1
    with zipfile.ZipFile(path) as zf:
        n = len(zf.namelist())
    print(f"[build_ssp] wrote {path} ({n} entries, {path.stat().st_size} bytes)"
          + ("" if args.no_validate else "; SSD and SSVs valid against SSP 1.0"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
