"""System descriptions (docs/system-format.md): the FMUs of a closed loop and their connections.

:func:`load` reads a system file (``systems/quadrotor.json`` is :data:`DEFAULT`), checked by the
Rust master's one implementation (``cosim::System``, through ``quadsim_native``); its names are
checked against the FMUs' modelDescriptions by the Rust master too, before anything flies
(:func:`quadsim.scenario.component_infos`). Every Python master, the campaign engine, the
cross-check export and the SSP builder take the loop's connections from here.

A mistake raises :class:`SystemFileError`, whose message names the file and the problem.
"""

from __future__ import annotations

import json
import pkgutil
from dataclasses import dataclass, field
from pathlib import Path

from ._native import native as _native

ROOT = Path(__file__).resolve().parents[2]
SYSTEMS = ROOT / "systems"
DEFAULT = SYSTEMS / "quadrotor.json"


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

    def fmu_file(self, name, fmi_version="2.0", dist=None) -> Path:
        """The FMU file of component ``name`` when none is given to the master: the system's
        ``fmu``, else ``dist/<model>.fmu`` (FMI 2.0) or ``dist/fmi3/<model>.fmu`` (3.0)."""
        c = self.component(name)
        if c.fmu is not None:
            return c.fmu
        d = Path(dist) if dist is not None else ROOT / "dist"
        return (d / f"{c.model}.fmu") if fmi_version == "2.0" else (d / "fmi3" / f"{c.model}.fmu")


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
    system = _parse(_read(path), path)
    if key is not None:
        _LOADED[key] = system
    return system


def _parse(text: str, path: Path) -> System:
    """The system of ``text`` (the file ``path``), read and checked by the Rust master
    (``cosim::System`` through ``quadsim_native.parse_system``)."""
    try:
        d = _native.parse_system(text, str(path), str(path.parent))
    except ValueError as e:
        raise SystemFileError(str(e)) from None
    components = tuple(Component(c["name"], c["model"],
                                 None if c["fmu"] is None else Path(c["fmu"]))
                       for c in d["components"])
    return System(path=path, description=d["description"], components=components,
                  connections=tuple((tuple(a), tuple(b)) for a, b in d["connections"]),
                  reference_inputs=tuple(tuple(x) for x in d["reference_inputs"]),
                  selector=None if d["selector"] is None else tuple(d["selector"]),
                  raw=json.loads(text))


def default() -> System:
    """systems/quadrotor.json: the plant and the controller."""
    return load(DEFAULT)
