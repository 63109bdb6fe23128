"""The native engine: the Rust master's loop (crate ``master``, the ``quadsim`` binary's) flown
from Python through the extension module ``quadsim_native`` (crate ``pyengine/``, installed by
``scripts/setup.sh`` with ``pip install ./pyengine``).

:class:`NativeSession` has the interface of :class:`quadsim.master.Session` and returns the same
:class:`quadsim.master.Result`: the same columns and the same numbers, bit for bit (the same FMI
calls with the same values in the same order), the summary computed by the same code
(:func:`quadsim.master.flight_summary`), the error and the FMU log lines written the same way.

    from quadsim.native import NativeSession
    with NativeSession() as s:
        res = s.fly("scenarios/paper_mission.json")     # ~20x faster than the fmpy Session

:func:`refuses` tells why the native engine does not fly a set of FMU files (it flies this
repository's models: its log lines rely on how our FMUs log, see pyengine/src/convert.rs).
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

from . import scenario as sc
from ._native import native as _ext
from .master import Result, error_text, flight_summary

# the repository's models: the native engine flies any system of them
OUR_MODELS = ("QuadrotorPlant", "QuadrotorController", "QuadrotorWind")


class NativeUnavailable(RuntimeError):
    """engine="native" was asked for and cannot be used (the message says why)."""


def _model_description(path) -> str | None:
    try:
        with zipfile.ZipFile(path) as z:
            return z.read("modelDescription.xml").decode("utf-8", "replace")
    except (OSError, KeyError, zipfile.BadZipFile):
        return None


def _attribute(path, element, name) -> str | None:
    xml = _model_description(path)
    m = re.search(rf'<{element}[^>]*\s{name}\s*=\s*"([^"]*)"', xml) if xml else None
    return m.group(1) if m else None


def _identifier(path) -> str | None:
    return _attribute(path, "CoSimulation", "modelIdentifier")


def refuses(files: dict) -> str | None:
    """None when the native engine flies the FMU ``files`` (component name -> file), else why
    not: a file whose model is not one of :data:`OUR_MODELS`. Missing or broken files are left
    to the session to report."""
    for name, f in files.items():
        ident = _identifier(f) if Path(f).is_file() else None
        if ident is not None and ident not in OUR_MODELS:
            return (f"the native engine flies this repository's models ({', '.join(OUR_MODELS)}); "
                    f"the {name} FMU {f} is {ident}")
    return None


class NativeSession:
    """:class:`quadsim.master.Session` on the native loop: the FMUs of a system (default
    systems/quadrotor.json) loaded once, the instances made by
    the first flight and reset (fmi2Reset) for each later one, or freed and made anew after
    fmi2Error / fmi2Fatal or a failed reset. ``system``: another system description (a path;
    docs/system-format.md), ``fmus``: FMU files by component name (a component not given
    flies the system's ``fmu``, else ``dist/<model>.fmu``). Raises :class:`ScenarioError` for
    a bad system or a file that is not its component's FMU."""

    def __init__(self, fmus=None, workdir=None, *, system=None):
        # (workdir: the fmpy Session's extraction folder; the native import unzips the FMUs
        # into a temporary folder of its own, removed by close())
        try:
            if isinstance(system, (str, Path)):   # the working folder's, then the repository's
                system = sc.find_system(str(system))
            self.system = sc.system_of({}, system)
        except ValueError as e:   # (ScenarioError, SystemFileError)
            raise sc.ScenarioError(str(e)) from None
        given = {str(k): str(v) for k, v in sc.fmu_dict(fmus, "NativeSession").items()
                 if v is not None}
        try:
            self._s = _ext.NativeSession(system=str(self.system.path), fmus=given,
                                         presets_dir=str(sc.PRESETS))
        except ValueError as e:
            raise sc.ScenarioError(str(e)) from None
        self.names = list(self._s.names)
        self.flights = 0
        self.closed = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Free both instances; unload the FMUs."""
        if not self.closed:
            self.closed = True
            self._s.close()

    def columns(self, outputs=None) -> list:
        """The columns of a flight: ``time``, then the recorded outputs (default: every output
        of each component in the system's order, each in modelDescription order)."""
        if self.closed:
            raise RuntimeError("the session is closed")
        try:
            return self._s.columns(None if outputs is None else list(outputs))
        except ValueError as e:
            raise sc.ScenarioError(str(e)) from None

    def fly(self, scenario, progress=False, outputs=None, with_verdict=True) -> Result:
        """Fly a scenario (path, dict or the result of :func:`quadsim.load_scenario`), as
        :meth:`quadsim.master.Session.fly` does (``progress`` is accepted and ignored: a flight
        takes a fraction of a second)."""
        if self.closed:
            raise RuntimeError("the session is closed")
        s = sc.load_scenario(scenario, check=False, system=self.system)
        self.flights += 1
        # (fmi_version picks the FMU files; this session's are chosen: the loop needs no key)
        plan = {k: v for k, v in s.items() if k != "fmi_version"}
        plan.setdefault("system", str(self.system.path))
        try:
            r = self._s.fly(plan, None if outputs is None else list(outputs))
        except ValueError as e:
            raise sc.ScenarioError(str(e)) from None
        err = r["error"]
        if err is not None:
            err = {k: v for k, v in err.items() if k != "native_call"}
        logs = r["log"]
        res = Result(scenario=s, columns=r["columns"], data=r["data"], ok=r["ok"],
                     error=None if err is None else error_text(err["message"], logs),
                     log=logs, reused=r["reused"], me_stats=dict(r.get("me_stats", {})))
        fw = r["first_warnings"]
        res.summary = flight_summary(
            res, recorded_all=outputs is None, error=err, steps_planned=r["steps_planned"],
            steps_done=r["steps_done"], rows=r["rows"], wall_time_s=r["wall_time_s"],
            warnings=dict(r["warnings"]),
            first_warnings=[w for name in self.names for w in fw.get(name, [])[:5]],
            with_verdict=with_verdict)
        return res


def session(engine, fmus=None, workdir=None, note=None, *, system=None):
    """A session of ``engine`` on ``system`` (default systems/quadrotor.json) with the FMU files
    ``fmus`` (component name -> file): "native", "fmpy", or None (native when the FMUs are this
    repository's, else fmpy, with a one-line ``note``); engine="native" when it cannot be used
    raises :class:`NativeUnavailable`."""
    from .master import Session, engine_for
    sys_ = sc.system_of({}, system)
    files = sc.fmu_files({}, sc.fmu_dict(fmus, "session"), sys_)
    if engine_for(engine, sys_, files, note) == "native":
        return NativeSession(files, workdir, system=sys_.path)
    return Session(files, workdir, system=sys_.path)
