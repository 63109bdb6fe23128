"""The closed loop's wiring, read from the repository's ``wiring.json`` (its one declaration).

Every Python master, test and the SSP builder takes the connected names from here:
``WIRING.plant_to_controller`` and ``WIRING.controller_to_plant`` are (output, input) pairs in
the order the masters set them, ``WIRING.reference_inputs`` the controller's external reference
inputs (set by the master for an external reference, not connected to the plant).
"""

from __future__ import annotations

import json
import pkgutil
from dataclasses import dataclass
from pathlib import Path

WIRING_FILE = Path(__file__).resolve().parents[2] / "wiring.json"


class WiringError(ValueError):
    """wiring.json is missing or not of the expected form (the message says where)."""


@dataclass(frozen=True)
class Wiring:
    plant: str                       # model identifiers
    controller: str
    plant_to_controller: tuple       # ((plant output, controller input), ...)
    controller_to_plant: tuple       # ((controller output, plant input), ...)
    reference_inputs: tuple          # controller inputs of an external reference

    @property
    def plant_outputs(self) -> list:
        return [a for a, _ in self.plant_to_controller]

    @property
    def controller_inputs(self) -> list:
        return [b for _, b in self.plant_to_controller]

    @property
    def controller_outputs(self) -> list:
        return [a for a, _ in self.controller_to_plant]

    @property
    def plant_inputs(self) -> list:
        return [b for _, b in self.controller_to_plant]

    def wired_inputs(self, role: str) -> set:
        """The inputs of ``role`` ("plant" | "controller") that the master drives every step."""
        if role == "plant":
            return set(self.plant_inputs)
        return set(self.controller_inputs) | set(self.reference_inputs)


def _pairs(d, key, path):
    v = d.get(key)
    if not isinstance(v, list) or not v or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(n, str) and n for n in p)
            for p in v):
        raise WiringError(f"{path}: \"{key}\" must be a non-empty list of [output, input] names")
    return tuple((a, b) for a, b in v)


def _read(path: Path) -> str:
    try:
        return path.read_text()
    except FileNotFoundError:
        pass
    if path == WIRING_FILE:   # quadsim shipped without the repository (a campaign's remote
        data = None           # workers): the client packed the file into the package
        try:
            data = pkgutil.get_data(__package__, "wiring.json")
        except OSError:
            pass
        if data is not None:
            return data.decode("utf-8")
    raise WiringError(f"{path} does not exist (the closed loop's wiring is declared there)")


def load(path=WIRING_FILE) -> Wiring:
    """The wiring declared in ``path`` (default: the repository's wiring.json)."""
    path = Path(path)
    try:
        d = json.loads(_read(path))
    except json.JSONDecodeError as e:
        raise WiringError(f"{path} is not valid JSON: {e}") from None
    if not isinstance(d, dict):
        raise WiringError(f"{path} must hold a JSON object")
    for k in ("plant", "controller"):
        if not isinstance(d.get(k), str) or not d[k]:
            raise WiringError(f"{path}: \"{k}\" must be the FMU's model identifier")
    refs = d.get("reference_inputs")
    if not isinstance(refs, list) or not all(isinstance(n, str) and n for n in refs):
        raise WiringError(f"{path}: \"reference_inputs\" must be a list of names")
    w = Wiring(plant=d["plant"], controller=d["controller"],
               plant_to_controller=_pairs(d, "plant_to_controller", path),
               controller_to_plant=_pairs(d, "controller_to_plant", path),
               reference_inputs=tuple(refs))
    for names, what in ((w.controller_inputs + list(w.reference_inputs), "controller input"),
                        (w.plant_inputs, "plant input")):
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise WiringError(f"{path}: {what}(s) {', '.join(dup)} driven more than once")
    return w


WIRING = load()
