"""System descriptions (docs/system-format.md): the FMUs of a closed loop and their connections.

:func:`load` reads and checks a system file (``systems/quadrotor.json`` is :data:`DEFAULT`);
:meth:`System.check` checks its names against the FMUs' modelDescriptions (causality, type)
before anything flies. Every Python master, the campaign engine, the cross-check export and the
SSP builder take the loop's connections from here.

A mistake raises :class:`SystemFileError`, whose message names the file and the problem.
"""

from __future__ import annotations

import json
import pkgutil
import re
from dataclasses import dataclass, field
from pathlib import Path

from ._native import native as _native

ROOT = Path(__file__).resolve().parents[2]
SYSTEMS = ROOT / "systems"
DEFAULT = SYSTEMS / "quadrotor.json"

TOP_KEYS = {"description", "components", "connections", "reference"}
COMPONENT_KEYS = {"name", "model", "fmu"}
REFERENCE_KEYS = {"inputs", "selector"}
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
# names a component may not take: the scenario's own keys (a section per component name)
RESERVED = set(_native.SCENARIO_KEYS) | {"time"}   # (the Rust master's cosim::SCENARIO_KEYS)


class SystemFileError(ValueError):
    """A system description that cannot be flown as written (the message says where and why)."""


@dataclass(frozen=True)
class Component:
    name: str
    model: str               # the FMU's modelIdentifier
    fmu: Path | None = None  # the file the system names (absolute), or None: dist/ by model


@dataclass(frozen=True)
class System:
    path: Path
    description: str
    components: tuple        # of Component, in Gauss-Seidel order
    connections: tuple       # ((source component, output), (destination component, input))
    reference_inputs: tuple = ()   # ((component, input) x 4): x, y, z, psi of an external reference
    selector: tuple | None = None  # (component, input) set from reference.kind
    raw: dict = field(default_factory=dict, compare=False)

    @property
    def names(self) -> list:
        return [c.name for c in self.components]

    def component(self, name) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(name)

    def index(self, name) -> int:
        return self.names.index(name)

    def links(self, source, destination) -> list:
        """[(output of ``source``, input of ``destination``)] in the file's order."""
        return [(a, b) for (sc, a), (dc, b) in self.connections
                if sc == source and dc == destination]

    def driving_outputs(self, name) -> list:
        """The outputs of component ``name`` that drive a connection (the file's order, once each)."""
        return list(dict.fromkeys(a for (sc, a), _ in self.connections if sc == name))

    def driven_inputs(self, name) -> list:
        """The inputs of component ``name`` that a connection drives (the file's order)."""
        return [b for _, (dc, b) in self.connections if dc == name]

    def wired_inputs(self, name) -> set:
        """The inputs of component ``name`` the master sets itself (connections, the external
        reference and its selector): a start value for them would be overwritten."""
        out = set(self.driven_inputs(name))
        out |= {v for c, v in self.reference_inputs if c == name}
        if self.selector is not None and self.selector[0] == name:
            out.add(self.selector[1])
        return out

    @property
    def reference_component(self) -> str | None:
        return self.reference_inputs[0][0] if self.reference_inputs else None

    def is_pair(self) -> bool:
        """Whether it is the loop of two components named plant and controller (the native
        engine's)."""
        return self.names == ["plant", "controller"]

    def fmu_file(self, name, fmi_version="2.0", dist=None) -> Path:
        """The FMU file of component ``name`` when none is given to the master: the system's
        ``fmu``, else ``dist/<model>.fmu`` (FMI 2.0) or ``dist/fmi3/<model>.fmu`` (3.0)."""
        c = self.component(name)
        if c.fmu is not None:
            return c.fmu
        d = Path(dist) if dist is not None else ROOT / "dist"
        return (d / f"{c.model}.fmu") if fmi_version == "2.0" else (d / "fmi3" / f"{c.model}.fmu")

    def check(self, infos: dict):
        """The names against the FMUs (``infos``: component name -> quadsim.fmu.FMUInfo): each
        connection joins a Real output to a Real input, the reference inputs are Real inputs,
        the selector an Enumeration or Integer input; each FMU's modelIdentifier is the model's."""
        from .fmu import value_kind
        where = str(self.path)
        for c in self.components:
            info = infos[c.name]
            if info.identifier != c.model:
                raise SystemFileError(
                    f"{where}: component {c.name!r} is model {c.model}, but its FMU "
                    f"{info.path} is {info.identifier}")

        def var(comp, name, causality, kinds, what):
            info = infos[comp]
            v = info.variables.get(name)
            if v is None:
                raise SystemFileError(f"{where}: {what} {comp}.{name}: {info.identifier} has no "
                                      f"variable {name!r}")
            if v.causality != causality:
                raise SystemFileError(f"{where}: {what} {comp}.{name} is not "
                                      f"{'a' if causality == 'parameter' else 'an'} {causality} of "
                                      f"{info.identifier} (it is a {v.causality})")
            if value_kind(v) not in kinds:
                raise SystemFileError(f"{where}: {what} {comp}.{name} is {value_kind(v)}, not "
                                      f"{' or '.join(kinds)}")
            return v

        for (sc, a), (dc, b) in self.connections:
            what = f"connection [\"{sc}.{a}\", \"{dc}.{b}\"]:"
            var(sc, a, "output", ("Real",), what)
            var(dc, b, "input", ("Real",), what)
        for c, n in self.reference_inputs:
            var(c, n, "input", ("Real",), "reference input")
        if self.selector is not None:
            comp, name = self.selector
            v = infos[comp].variables.get(name)
            causality = v.causality if v is not None and v.causality == "parameter" else "input"
            var(comp, name, causality, ("Enumeration", "Integer"), "reference selector")

def _read(path: Path) -> str:
    try:
        return path.read_text()
    except FileNotFoundError:
        pass
    except OSError as e:
        raise SystemFileError(f"{path}: cannot read the system description: {e}") from None
    # quadsim shipped without the repository (a campaign's remote workers): the client packed
    # the repository's systems/ into the package
    if path.parent == SYSTEMS:
        data = None
        try:
            data = pkgutil.get_data(__package__, f"systems/{path.name}")
        except OSError:
            pass
        if data is not None:
            return data.decode("utf-8")
    raise SystemFileError(f"system description {path} does not exist")


def _keys(where, d, allowed):
    if not isinstance(d, dict):
        raise SystemFileError(f"{where} must be a JSON object, got {json.dumps(d)}")
    bad = sorted(set(d) - set(allowed))
    if bad:
        raise SystemFileError(f"{where}: unknown key(s) {', '.join(map(repr, bad))}; "
                              f"allowed: {', '.join(sorted(allowed))}")


_LOADED: dict = {}


def load(path=DEFAULT) -> System:
    """The system described in ``path`` (a file; default systems/quadrotor.json), checked for
    its form: known keys, unique component names, connections between known components, each
    input driven at most once. Read once per file and modification time."""
    path = Path(path).absolute()
    try:
        key = (str(path), path.stat().st_mtime_ns)
    except OSError:
        key = None
    if key is not None and key in _LOADED:
        return _LOADED[key]
    text = _read(path)
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        raise SystemFileError(f"{path} is not valid JSON: {e}") from None
    try:
        system = _parse(d, path)
    except SystemFileError as e:
        raise SystemFileError(f"{path}: {e}") from None
    if key is not None:
        _LOADED[key] = system
    return system


def _ref(where, text, names, kind):
    if not isinstance(text, str) or text.count(".") != 1:
        raise SystemFileError(f"{where}: {json.dumps(text)} is not \"<component>.<variable>\"")
    comp, var = text.split(".")
    if comp not in names:
        raise SystemFileError(f"{where}: {json.dumps(text)} names no component of the system "
                              f"(components: {', '.join(names)})")
    if not var:
        raise SystemFileError(f"{where}: {json.dumps(text)} names no {kind}")
    return comp, var


def _parse(d, path: Path) -> System:
    _keys("the system description", d, TOP_KEYS)
    desc = d.get("description", "")
    if not isinstance(desc, str):
        raise SystemFileError("description must be a string")
    comps = d.get("components")
    if not isinstance(comps, list) or not comps:
        raise SystemFileError("\"components\" must be a non-empty list of "
                              "{\"name\": ..., \"model\": ...}")
    components, names = [], []
    for i, c in enumerate(comps):
        where = f"components[{i}]"
        _keys(where, c, COMPONENT_KEYS)
        name = c.get("name")
        if not isinstance(name, str) or not NAME.match(name):
            raise SystemFileError(f"{where}.name must match [A-Za-z_][A-Za-z0-9_]*, got "
                                  f"{json.dumps(name)}")
        if name in RESERVED:
            raise SystemFileError(f"{where}.name {name!r} is a scenario key; name the component "
                                  "otherwise")
        if name in names:
            raise SystemFileError(f"{where}: duplicate component name {name!r}")
        model = c.get("model")
        if not isinstance(model, str) or not model:
            raise SystemFileError(f"{where} ({name}).model must be the FMU's modelIdentifier")
        fmu = c.get("fmu")
        if fmu is not None:
            if not isinstance(fmu, str) or not fmu:
                raise SystemFileError(f"{where} ({name}).fmu must be a file name")
            fmu = (path.parent / fmu)
        names.append(name)
        components.append(Component(name, model, fmu))
    conns = d.get("connections", [])
    if not isinstance(conns, list):
        raise SystemFileError("\"connections\" must be a list of [\"a.output\", \"b.input\"]")
    connections, driven = [], {}
    for i, c in enumerate(conns):
        where = f"connections[{i}]"
        if not isinstance(c, list) or len(c) != 2:
            raise SystemFileError(f"{where} must be [\"a.output\", \"b.input\"], got {json.dumps(c)}")
        src = _ref(where, c[0], names, "output")
        dst = _ref(where, c[1], names, "input")
        if dst in driven:
            raise SystemFileError(f"{where}: input {dst[0]}.{dst[1]} is driven twice (by "
                                  f"{driven[dst][0]}.{driven[dst][1]} and {src[0]}.{src[1]})")
        driven[dst] = src
        connections.append((src, dst))
    refs, selector = (), None
    if "reference" in d:
        r = d["reference"]
        _keys("reference", r, REFERENCE_KEYS)
        inputs = r.get("inputs")
        if not isinstance(inputs, list) or len(inputs) != 4:
            raise SystemFileError("reference.inputs must be the 4 inputs of x, y, z, psi "
                                  "(\"controller.x_ref\", ...)")
        refs = tuple(_ref(f"reference.inputs[{i}]", x, names, "input") for i, x in enumerate(inputs))
        if len({c for c, _ in refs}) != 1:
            raise SystemFileError("reference.inputs must be inputs of one component")
        for x in refs:
            if x in driven:
                raise SystemFileError(f"reference input {x[0]}.{x[1]} is driven by a connection "
                                      f"too ({driven[x][0]}.{driven[x][1]})")
        if len(set(refs)) != 4:
            raise SystemFileError("reference.inputs names an input twice")
        if "selector" in r:
            selector = _ref("reference.selector", r["selector"], names, "input")
    return System(path=path, description=desc, components=tuple(components),
                  connections=tuple(connections), reference_inputs=refs, selector=selector, raw=d)


def default() -> System:
    """systems/quadrotor.json: the plant and the controller."""
    return load(DEFAULT)
