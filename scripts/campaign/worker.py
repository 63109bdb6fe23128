"""The flight runner that lives in each Dask worker.

``quadsim.run_scenario`` instantiates and frees both FMUs for every run, so it cannot keep
instances between flights; this module flies the loop of docs/scenario-format.md itself, on
fmpy's ``FMU2Slave``, with FMUs that stay in the worker:

* the FMU files travel once per worker (as bytes in a :class:`FlightSetup` that the client
  scatters), are extracted once per worker process and loaded once;
* both instances are made by the first flight and then reused: ``fmi2Reset`` between flights
  (after a flight that ended in fmi2Error or fmi2Fatal, or after a failed reset, the instance is
  freed and a new one made instead);
* a flight records only what its figures need (plant x y z phi theta, controller ref_x ref_y
  ref_z and rotor_saturated at every output row) and returns one row of the campaign table.

The calls and their order are those of the contract (and of ``quadsim``): instantiate,
fmi2SetupExperiment(tolerance undefined, start, stop), start values (preset, then parameters,
then ``reference``), fmi2EnterInitializationMode on both, plant outputs -> controller (and an
external reference at start_time), fmi2ExitInitializationMode plant then controller, omega ->
plant, row 0; then Gauss-Seidel (plant first) or Jacobi steps. Any status other than fmi2OK ends
the flight; a non-finite value exchanged or recorded ends it too.
"""

from __future__ import annotations

import atexit
import ctypes
import hashlib
import math
import os
import shutil
import tempfile
import threading
import time
from collections import deque
from dataclasses import dataclass

import sys

import numpy as np

# the contract's pieces come from the quadsim master (scripts/quadsim), which sits next to
# this package: the wiring, the status names, the external references and the clock
_SCRIPTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _SCRIPTS not in sys.path:
    sys.path.insert(0, _SCRIPTS)
from quadsim.fmu import status_name  # noqa: E402
from quadsim.master import (CONTROLLER_TO_PLANT, PLANT_TO_CONTROLLER,  # noqa: E402
                            REFERENCE_INPUTS)
from quadsim.scenario import communication_points, reference_function  # noqa: E402

REC_PLANT = ["x", "y", "z", "phi", "theta"]
REC_CONTROLLER = ["ref_x", "ref_y", "ref_z"]


@dataclass
class FlightSetup:
    """What every worker needs once: the two FMUs (their bytes, so a remote worker needs no
    copy of dist/), named by the hash of both."""
    key: str
    plant: bytes
    controller: bytes

    @classmethod
    def from_files(cls, plant_fmu, controller_fmu) -> "FlightSetup":
        p, c = open(plant_fmu, "rb").read(), open(controller_fmu, "rb").read()
        key = hashlib.sha256(hashlib.sha256(p).digest() + hashlib.sha256(c).digest()).hexdigest()
        return cls(key=key, plant=p, controller=c)


class FlightFailed(Exception):
    def __init__(self, kind: str, message: str, time_s: float):
        self.kind, self.message, self.time_s = kind, message, time_s
        super().__init__(message)


# ---- one FMU in the worker -----------------------------------------------------------------
class _Logger:
    """The FMU's logger callback, one per FMU.

    Not through fmpy's ``addLoggerProxy``: that C proxy keeps ONE global Python logger (the last
    one registered in the process), so with two FMUs every message would reach the second
    FMU's logger. These FMUs pass each message as the format string with ``%`` escaped as
    ``%%`` and no variadic arguments (docs/fmi2-layer.md, Logging), so a plain ctypes callback
    reads it as it is (after un-escaping ``%%``)."""

    def __init__(self):
        from fmpy import calloc, free
        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        self.lines: deque = deque(maxlen=20)
        self.warnings = 0

        def log(_env, _inst, status, category, message):
            dec = lambda b: b.decode("utf-8", "replace") if b else ""  # noqa: E731
            self.lines.append(f"[{status_name(status)}] {dec(category)}: "
                              + dec(message).replace("%%", "%"))
            if status == 1:
                self.warnings += 1

        self._log = fmi2CallbackLoggerTYPE(log)
        self._alloc = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._free = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._log
        self.callbacks.allocateMemory = self._alloc
        self.callbacks.freeMemory = self._free

    def clear(self):
        self.lines.clear()
        self.warnings = 0


class _Unit:
    """One FMU, extracted and loaded once; its instance made once and reset between flights."""

    def __init__(self, role: str, data: bytes, workdir: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        self.role = role
        path = os.path.join(workdir, f"{role}.fmu")
        with open(path, "wb") as f:
            f.write(data)
        self.md = read_model_description(path, validate=False)
        unzip = os.path.join(workdir, role)
        extract(path, unzipdir=unzip)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.logger = _Logger()
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=unzip,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=role)
        d = self.fmu.dll  # the raw ctypes functions (fmpy set their argtypes): status as int
        self.f_setup = d.fmi2SetupExperiment
        self.f_enter = d.fmi2EnterInitializationMode
        self.f_exit = d.fmi2ExitInitializationMode
        self.f_reset = d.fmi2Reset
        self.f_terminate = d.fmi2Terminate
        self.f_free = d.fmi2FreeInstance
        self.f_get_real = d.fmi2GetReal
        self.f_set_real = d.fmi2SetReal
        self.f_get_int = d.fmi2GetInteger
        self.f_set_int = d.fmi2SetInteger
        self.f_get_bool = d.fmi2GetBoolean
        self.f_set_bool = d.fmi2SetBoolean
        self.f_step = d.fmi2DoStep
        self.c = None
        self.flights = 0          # flights flown by the current instance
        self.dirty = False        # the current instance must be freed, not reset

    def vrs(self, names):
        return (ctypes.c_uint32 * len(names))(*[self.vars[n].valueReference for n in names])

    def check(self, status, call, t):
        if status != 0:
            if status >= 3:
                self.dirty = True
            tail = " | ".join(list(self.logger.lines)[-3:])
            # fmi2Discard from a step: the flight left the model's validity (diverged, pitch
            # at max_pitch, a non-finite value); the FMU rolled back and names the state
            kind = "diverged" if status == 2 and call == "fmi2DoStep" else "fmu_error"
            raise FlightFailed(kind,
                               f"{self.role}: {call} returned {status_name(status)} at t = {t!r} s"
                               + (f" ({tail})" if tail else ""), t)

    def prepare(self) -> bool:
        """A fresh instance for the next flight; True when an existing one was reset."""
        self.logger.clear()
        if self.c is not None and not self.dirty:
            if self.f_reset(self.c) == 0:
                self.logger.clear()
                self.flights += 1
                return True
            self.dirty = True
        self.free()
        self.c = self.fmu.fmi2Instantiate(self.role.encode(), 1, self.md.guid.encode(),
                                          _resource_uri(self.fmu.unzipDirectory),
                                          ctypes.byref(self.logger.callbacks), 0, 0)
        if not self.c:
            self.c = None
            raise FlightFailed("fmu_error", f"{self.role}: fmi2Instantiate returned NULL", math.nan)
        self.flights, self.dirty = 1, False
        return False

    def free(self):
        if self.c is not None:
            try:
                if not self.dirty:
                    self.f_terminate(self.c)
                self.f_free(self.c)
            except Exception:
                pass
            self.c = None

    def set_values(self, values, t):
        """values: [(vr, kind, value)] with kind 'Real' | 'Integer' | 'Boolean'."""
        for kind, fn, ctype in (("Real", self.f_set_real, ctypes.c_double),
                                ("Integer", self.f_set_int, ctypes.c_int),
                                ("Boolean", self.f_set_bool, ctypes.c_int)):
            sel = [(vr, x) for vr, k, x in values if k == kind]
            if sel:
                vrs = (ctypes.c_uint32 * len(sel))(*[vr for vr, _ in sel])
                arr = (ctype * len(sel))(*[x for _, x in sel])
                self.check(fn(self.c, vrs, len(sel), arr), f"fmi2Set{kind}(start values)", t)


def _resource_uri(unzipdir):
    import pathlib
    return pathlib.Path(unzipdir, "resources").as_uri().encode("utf-8")


class Pair:
    """The plant and the controller of one worker."""

    def __init__(self, setup: FlightSetup):
        self.key = setup.key
        _remove_stale_workdirs()
        self.workdir = tempfile.mkdtemp(prefix=f"{_WORKDIR_PREFIX}{os.getpid()}-")
        self.plant = _Unit("plant", setup.plant, self.workdir)
        self.ctrl = _Unit("controller", setup.controller, self.workdir)
        self.flights = 0

    def close(self):
        for u in (self.plant, self.ctrl):
            u.free()
            try:
                u.fmu.freeLibrary()
            except Exception:
                pass
        shutil.rmtree(self.workdir, ignore_errors=True)

    # ---- one flight ------------------------------------------------------------------------
    def fly(self, spec: dict) -> dict:
        """Fly one flight (a spec made by campaign.spec.worker_spec); return its result row."""
        wall0 = time.perf_counter()
        P, C = self.plant, self.ctrl
        h, t0, N, every = spec["step"], spec["start_time"], spec["n_steps"], spec["output_every"]
        jacobi = spec["algorithm"] == "jacobi"
        # communication points (docs/scenario-format.md, clock): exact t0 + k h, or libcosim's
        # integer nanoseconds (t0_ns + k h_ns) / 1e9 with h_k = t_k+1 - t_k
        ns_clock = spec.get("clock", "exact") == "nanoseconds"
        t0_ns, h_ns = spec.get("t0_ns", 0), spec.get("h_ns", 0)
        ref_f = reference_function(spec["reference"])
        n_rows = N // every + 1
        rec = np.full((n_rows, 1 + len(REC_PLANT) + len(REC_CONTROLLER) + 1), np.nan)
        rows = 0
        failure = None
        t_now = t0
        reused = []
        try:
            reused = [P.prepare(), C.prepare()]
            pc, cc = P.c, C.c
            p_out, c_in = P.vrs(PLANT_TO_CONTROLLER), C.vrs(PLANT_TO_CONTROLLER)
            c_out, p_in = C.vrs(CONTROLLER_TO_PLANT), P.vrs(CONTROLLER_TO_PLANT)
            c_ref = C.vrs(REFERENCE_INPUTS)
            p_rec, c_rec = P.vrs(REC_PLANT), C.vrs(REC_CONTROLLER)
            c_sat = C.vrs(["rotor_saturated"])
            meas = (ctypes.c_double * 12)()
            omega = (ctypes.c_double * 4)()
            refbuf = (ctypes.c_double * 4)()
            pbuf = (ctypes.c_double * len(REC_PLANT))()
            cbuf = (ctypes.c_double * len(REC_CONTROLLER))()
            sbuf = (ctypes.c_int * 1)()
            pview, cview = np.ctypeslib.as_array(pbuf), np.ctypeslib.as_array(cbuf)
            np_ = len(REC_PLANT)
            chk_p, chk_c = P.check, C.check
            p_get, p_set, p_step = P.f_get_real, P.f_set_real, P.f_step
            c_get, c_set, c_step = C.f_get_real, C.f_set_real, C.f_step
            c_getb = C.f_get_bool
            isfinite = math.isfinite

            def record(t):
                nonlocal rows
                chk_p(p_get(pc, p_rec, np_, pbuf), "fmi2GetReal", t)
                chk_c(c_get(cc, c_rec, 3, cbuf), "fmi2GetReal", t)
                chk_c(c_getb(cc, c_sat, 1, sbuf), "fmi2GetBoolean", t)
                row = rec[rows]
                row[0] = t
                row[1:1 + np_] = pview
                row[1 + np_:4 + np_] = cview
                row[4 + np_] = sbuf[0]
                rows += 1
                if not np.isfinite(row).all():
                    raise FlightFailed("non_finite", f"recorded value(s) not finite at t = {t!r} s", t)

            def finite(buf, names, who, t):
                if not isfinite(sum(buf)):
                    bad = [n for n, x in zip(names, buf) if not isfinite(x)]
                    if bad:
                        raise FlightFailed("non_finite", f"{who} output(s) {', '.join(bad)} not "
                                           f"finite at t = {t!r} s", t)

            def set_ref(r, t):
                refbuf[0], refbuf[1], refbuf[2], refbuf[3] = r
                finite(refbuf, REFERENCE_INPUTS, "reference", t)
                chk_c(c_set(cc, c_ref, 4, refbuf), "fmi2SetReal(reference)", t)

            # initialization (docs/scenario-format.md, steps 1-7)
            t_stop = t0 + spec["duration"]
            chk_p(P.f_setup(pc, 0, 0.0, t0, 1, t_stop), "fmi2SetupExperiment", t0)
            chk_c(C.f_setup(cc, 0, 0.0, t0, 1, t_stop), "fmi2SetupExperiment", t0)
            P.set_values(spec["plant"], t0)
            C.set_values(spec["controller"], t0)
            chk_p(P.f_enter(pc), "fmi2EnterInitializationMode", t0)
            chk_c(C.f_enter(cc), "fmi2EnterInitializationMode", t0)
            chk_p(p_get(pc, p_out, 12, meas), "fmi2GetReal", t0)
            finite(meas, PLANT_TO_CONTROLLER, "plant", t0)
            chk_c(c_set(cc, c_in, 12, meas), "fmi2SetReal", t0)
            if ref_f is not None:
                set_ref(ref_f(np.array([t0]))[0], t0)
            chk_p(P.f_exit(pc), "fmi2ExitInitializationMode", t0)
            chk_c(C.f_exit(cc), "fmi2ExitInitializationMode", t0)
            chk_c(c_get(cc, c_out, 4, omega), "fmi2GetReal", t0)
            finite(omega, CONTROLLER_TO_PLANT, "controller", t0)
            chk_p(p_set(pc, p_in, 4, omega), "fmi2SetReal", t0)
            record(t0)

            ref_table, ref_base = None, 0
            hk = h
            for k in range(N):
                if ns_clock:
                    t_now, t_next = (t0_ns + k * h_ns) / 1e9, (t0_ns + (k + 1) * h_ns) / 1e9
                    hk = t_next - t_now
                else:
                    t_now = t0 + k * h
                    t_next = t0 + (k + 1) * h
                if ref_f is not None and (ref_table is None or k % 10000 == 0):
                    kk = np.arange(k, min(N, k + 10000)) + (0 if jacobi else 1)
                    ref_table = ref_f(communication_points(spec, kk))
                    ref_base = k
                if jacobi:
                    chk_p(p_get(pc, p_out, 12, meas), "fmi2GetReal", t_now)
                    chk_c(c_get(cc, c_out, 4, omega), "fmi2GetReal", t_now)
                    finite(meas, PLANT_TO_CONTROLLER, "plant", t_now)
                    finite(omega, CONTROLLER_TO_PLANT, "controller", t_now)
                    chk_c(c_set(cc, c_in, 12, meas), "fmi2SetReal", t_now)
                    chk_p(p_set(pc, p_in, 4, omega), "fmi2SetReal", t_now)
                    if ref_f is not None:
                        set_ref(ref_table[k - ref_base], t_now)
                    s = p_step(pc, t_now, hk, 1)
                    if s:
                        chk_p(s, "fmi2DoStep", t_now)
                    s = c_step(cc, t_now, hk, 1)
                    if s:
                        chk_c(s, "fmi2DoStep", t_now)
                else:
                    s = p_step(pc, t_now, hk, 1)
                    if s:
                        chk_p(s, "fmi2DoStep", t_now)
                    s = p_get(pc, p_out, 12, meas)
                    if s:
                        chk_p(s, "fmi2GetReal", t_next)
                    if not isfinite(sum(meas)):
                        finite(meas, PLANT_TO_CONTROLLER, "plant", t_next)
                    s = c_set(cc, c_in, 12, meas)
                    if s:
                        chk_c(s, "fmi2SetReal", t_next)
                    if ref_f is not None:
                        set_ref(ref_table[k - ref_base], t_next)
                    s = c_step(cc, t_now, hk, 1)
                    if s:
                        chk_c(s, "fmi2DoStep", t_now)
                    s = c_get(cc, c_out, 4, omega)
                    if s:
                        chk_c(s, "fmi2GetReal", t_next)
                    if not isfinite(sum(omega)):
                        finite(omega, CONTROLLER_TO_PLANT, "controller", t_next)
                    s = p_set(pc, p_in, 4, omega)
                    if s:
                        chk_p(s, "fmi2SetReal", t_next)
                if (k + 1) % every == 0:
                    record(t_next)
        except FlightFailed as e:
            failure = e
            if e.kind == "fmu_error":
                pass  # the failing unit marked itself dirty when the status was >= fmi2Error
        warnings = P.logger.warnings + C.logger.warnings
        self.flights += 1
        out = metrics(rec[:rows], spec, failure)
        out["warnings"] = int(warnings)
        out["_wall_s"] = time.perf_counter() - wall0
        out["_reused"] = bool(all(reused)) if reused else False
        out["_pid"] = os.getpid()
        return out


# ---- figures of merit ----------------------------------------------------------------------
def _rms(e):
    return float(np.sqrt(np.mean(np.square(e)))) if len(e) else math.nan


def _maxabs(e):
    return float(np.max(np.abs(e))) if len(e) else math.nan


def metrics(rec: np.ndarray, spec: dict, failure: FlightFailed | None) -> dict:
    """A flight's table row from its recorded rows: tracking errors of the true position
    against the reference the controller used, over the metric window t >= start + settle
    (as quadsim's summary: settle = 10 s, or 0 for flights of 10 s or less)."""
    t0, dur = spec["start_time"], spec["duration"]
    settle = spec["settle_time"] if dur > spec["settle_time"] else 0.0
    out = {}
    t = rec[:, 0]
    win = t >= t0 + settle
    e = rec[:, 1:4] - rec[:, 6:9]            # x y z minus ref_x ref_y ref_z
    ew = e[win]
    for i, a in enumerate("xyz"):
        out[f"rmse_{a}"] = _rms(ew[:, i])
    out["rmse_pos"] = float(np.sqrt(np.mean(np.sum(ew ** 2, axis=1)))) if len(ew) else math.nan
    for i, a in enumerate("xyz"):
        out[f"max_err_{a}"] = _maxabs(ew[:, i])
    norm = np.sqrt(np.sum(ew ** 2, axis=1))
    out["max_err"] = float(norm.max()) if len(norm) else math.nan
    out["max_abs_roll"] = _maxabs(rec[:, 4])
    out["max_abs_pitch"] = _maxabs(rec[:, 5])
    dt_row = spec["step"] * spec["output_every"]
    out["saturation_time_s"] = float(np.sum(rec[1:, 9] > 0.5) * dt_row) if len(rec) > 1 else 0.0
    out["t_end"] = float(t[-1] - t0) if len(t) else 0.0
    out["completed"] = failure is None

    lim_e, lim_t = spec["failure"]["max_position_error"], spec["failure"]["max_tilt"]
    reason, kind, t_fail = "", "", math.nan
    if failure is not None:
        kind, reason, t_fail = failure.kind, failure.message, failure.time_s
    else:
        if lim_e is not None and len(norm) and out["max_err"] > lim_e:
            i = int(np.argmax(norm > lim_e))
            kind, t_fail = "max_error", float(t[win][i])
            reason = (f"position error {out['max_err']:.4g} m > {lim_e:g} m "
                      f"(first at t = {t_fail:.3f} s)")
        elif lim_t is not None and len(t):
            tilt = np.maximum(np.abs(rec[:, 4]), np.abs(rec[:, 5]))
            if tilt.max() > lim_t:
                i = int(np.argmax(tilt > lim_t))
                kind, t_fail = "max_tilt", float(t[i])
                reason = (f"tilt {tilt.max():.4g} rad > {lim_t:g} rad (first at t = {t_fail:.3f} s)")
    out["failed"] = bool(kind)
    out["failure_kind"] = kind
    out["failure_reason"] = reason
    out["failure_time"] = t_fail
    return out


# ---- the worker's cache --------------------------------------------------------------------
_PAIRS: dict = {}
_LOCK = threading.Lock()
_WORKDIR_PREFIX = "campaign-fmus-"


def _close_all():
    for p in list(_PAIRS.values()):
        p.close()
    _PAIRS.clear()


# a Dask worker is a multiprocessing child: it leaves through os._exit, which skips atexit but
# runs multiprocessing's finalizers; a plain process runs atexit
atexit.register(_close_all)
try:
    from multiprocessing.util import Finalize
    Finalize(None, _close_all, exitpriority=10)
except Exception:  # pragma: no cover
    pass


def _remove_stale_workdirs():
    """Folders of worker processes that died without cleaning up (kill -9)."""
    base = tempfile.gettempdir()
    try:
        names = os.listdir(base)
    except OSError:
        return
    for n in names:
        if not n.startswith(_WORKDIR_PREFIX):
            continue
        try:
            pid = int(n[len(_WORKDIR_PREFIX):].split("-")[0])
        except ValueError:
            continue
        if pid == os.getpid():
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(os.path.join(base, n), ignore_errors=True)
        except OSError:
            pass


def pair_for(setup: FlightSetup) -> Pair:
    p = _PAIRS.get(setup.key)
    if p is None:
        p = _PAIRS[setup.key] = Pair(setup)
    return p


def run_flight(setup: FlightSetup, spec: dict) -> dict:
    """The Dask task: fly one flight on this worker's FMU pair (made on first use)."""
    with _LOCK:  # one flight at a time per process (the instances are not shared)
        return pair_for(setup).fly(spec)
