"""The native engine: the Rust master's loop (crate ``master``, the ``quadsim`` binary's) flown
from Python through the extension module ``quadsim_native`` (crate ``pyengine/``, installed by
``scripts/setup.sh`` with ``pip install ./pyengine``).

:class:`NativeSession` has the interface of :class:`quadsim.master.Session` and returns the same
:class:`quadsim.master.Result`: the same columns and the same numbers, bit for bit (the same FMI
calls with the same values in the same order), the summary computed by the same Python code
(:func:`quadsim.master.flight_summary`), the error and the FMU log lines written the same way.

    from quadsim.native import NativeSession
    with NativeSession() as s:
        res = s.fly("scenarios/paper_mission.json")     # ~20x faster than the fmpy Session

:func:`available` tells whether the extension imports; :func:`ours` whether an FMU pair is the
repository's (the native engine's log lines rely on how our FMUs log, see pyengine/src/convert.rs);
:func:`refuses` whether it flies a pair (FMI 3.0 FMUs go to the fmpy engine when its build does
not import them).
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

from . import scenario as sc
from .master import Result, error_text, flight_summary

IDENTIFIERS = ("QuadrotorPlant", "QuadrotorController")

try:
    import quadsim_native as _ext
    IMPORT_ERROR = None
except ImportError as e:   # not installed: scripts/setup.sh installs it (pip install ./pyengine)
    _ext = None
    IMPORT_ERROR = e


class NativeUnavailable(RuntimeError):
    """engine="native" was asked for and cannot be used (the message says why)."""


def available() -> bool:
    """Whether the extension module quadsim_native imports."""
    return _ext is not None


def require():
    if _ext is None:
        raise NativeUnavailable(
            f"the native engine is not installed (import quadsim_native: {IMPORT_ERROR}); "
            "install it with `bash scripts/setup.sh` (or `.venv/bin/pip install ./pyengine`), "
            "or use engine=\"fmpy\"")
    return _ext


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


_LOADS: dict = {}   # (FMU files and their times) -> None or why the native engine cannot load them


def refuses(plant_fmu, controller_fmu) -> str | None:
    """None when the native engine flies this pair, else why not: an FMI 2.0 pair it always
    flies; a pair with an FMI 3.0 FMU only if its build imports FMI 3.0 (tried once per process
    and pair: an older build's import refuses the modelDescription). Files that are not FMUs
    are left to the session to report."""
    versions = [_attribute(p, "fmiModelDescription", "fmiVersion")
                for p in (plant_fmu, controller_fmu)]
    if _ext is None or all(v in (None, "2.0") for v in versions):
        return None
    paths = [Path(p).resolve() for p in (plant_fmu, controller_fmu)]
    key = tuple((str(p), p.stat().st_mtime_ns) for p in paths)
    if key not in _LOADS:
        try:
            _ext.NativeSession(str(paths[0]), str(paths[1]), str(sc.PRESETS),
                               **_system_kw(_ext)).close()
            _LOADS[key] = None
        except ValueError as e:   # (e names the file and what the import said)
            _LOADS[key] = f"this build of the native engine cannot load FMI 3.0 FMUs ({e})"
    return _LOADS[key]


def _system_kw(ext, system=None) -> dict:
    """The ``system`` argument of the extension's NativeSession: the system description's path
    (default systems/quadrotor.json, found here rather than by the extension); none for a
    build that predates it."""
    if "system=" not in (ext.NativeSession.__doc__ or "") and system is None:
        return {}
    return {"system": str(sc.system_of({}, system).path)}


def ours(plant_fmu, controller_fmu) -> bool:
    """Whether the two files are this repository's plant and controller FMUs."""
    return (_identifier(plant_fmu), _identifier(controller_fmu)) == IDENTIFIERS


class NativeSession:
    """:class:`quadsim.master.Session` on the native loop: the FMUs of a system (default
    systems/quadrotor.json: the plant and the controller) loaded once, the instances made by
    the first flight and reset (fmi2Reset) for each later one, or freed and made anew after
    fmi2Error / fmi2Fatal or a failed reset. ``system``: another system description (a path;
    docs/system-format.md), ``fmus``: FMU files by component name (``plant_fmu`` and
    ``controller_fmu`` are short for the components plant and controller; a component not
    given flies the system's ``fmu``, else ``dist/<model>.fmu``). Raises
    :class:`NativeUnavailable` when the extension is not installed, :class:`ScenarioError` for
    a bad system or a file that is not its component's FMU."""

    def __init__(self, plant_fmu=None, controller_fmu=None, workdir=None,
                 *, system=None, fmus=None):
        ext = require()
        # (workdir: the fmpy Session's extraction folder; the native import unzips the FMUs
        # into a temporary folder of its own, removed by close())
        try:
            if isinstance(system, (str, Path)):   # the working folder's, then the repository's
                system = sc.find_system(str(system))
            self.system = sc.system_of({}, system)
        except ValueError as e:   # (ScenarioError, SystemFileError)
            raise sc.ScenarioError(str(e)) from None
        kw = _system_kw(ext, self.system.path)
        if fmus:
            kw["fmus"] = {str(k): str(v) for k, v in fmus.items() if v is not None}
        try:
            self._s = ext.NativeSession(None if plant_fmu is None else str(plant_fmu),
                                        None if controller_fmu is None else str(controller_fmu),
                                        str(sc.PRESETS), **kw)
        except ValueError as e:
            raise sc.ScenarioError(str(e)) from None
        self._kw = kw
        self.names = list(getattr(self._s, "names", ("plant", "controller")))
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
        """The columns of a flight: ``time``, then the recorded outputs (default: every output,
        plant then controller, in modelDescription order)."""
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
        s = sc.load_scenario(scenario, plant_fmu=None, controller_fmu=None, system=self.system)
        self.flights += 1
        # (fmi_version picks the FMU files; this session's are chosen: the loop needs no key)
        plan = {k: v for k, v in s.items() if k != "fmi_version"}
        if "system" in self._kw:
            # the sections of this session's components only, and its system by name
            plan = {k: v for k, v in plan.items()
                    if k in self.names or k not in ("plant", "controller")}
            plan.setdefault("system", self._kw["system"])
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


def session(engine, plant_fmu=None, controller_fmu=None, workdir=None, note=None):
    """A session of ``engine``: "native", "fmpy", or None (native when the extension imports
    and flies the FMUs (ours, see :func:`refuses`), else fmpy, with a one-line ``note``).
    engine="native" when it cannot be used raises :class:`NativeUnavailable`."""
    from .master import Session
    name = resolve_engine(engine, plant_fmu, controller_fmu, note)
    if name == "native":
        return NativeSession(plant_fmu, controller_fmu, workdir)
    return Session(plant_fmu, controller_fmu, workdir)


def resolve_engine(engine, plant_fmu=None, controller_fmu=None, note=None):
    """"native" or "fmpy" for the engine asked for (None: the default, see :func:`session`)."""
    default = sc.fmu_files({})
    plant_fmu = default["plant"] if plant_fmu is None else plant_fmu
    controller_fmu = default["controller"] if controller_fmu is None else controller_fmu
    if engine not in (None, "native", "fmpy"):
        raise ValueError(f"engine must be \"native\" or \"fmpy\", got {engine!r}")
    if engine == "fmpy":
        return "fmpy"
    if engine == "native":
        require()
        if Path(plant_fmu).is_file() and Path(controller_fmu).is_file() \
                and not ours(plant_fmu, controller_fmu):
            raise NativeUnavailable(
                f"the native engine flies this repository's FMUs ({', '.join(IDENTIFIERS)}); "
                f"{plant_fmu} / {controller_fmu} are not: use engine=\"fmpy\"")
        why = refuses(plant_fmu, controller_fmu)
        if why is not None:
            raise NativeUnavailable(f"{why}; use engine=\"fmpy\"")
        return "native"
    if _ext is None:
        why = f"the native engine is not installed ({IMPORT_ERROR})"
    elif not ours(plant_fmu, controller_fmu):
        why = "the FMUs are not this repository's plant and controller"
    else:
        why = refuses(plant_fmu, controller_fmu)
        if why is None:
            return "native"
    if note is not None:
        note(f"quadsim: {why}: flying with the fmpy engine")
    return "fmpy"
