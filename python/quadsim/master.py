"""The closed loop of docs/scenario-format.md on fmpy's FMU2Slave or FMU3Slave (FMI 2.0 or
3.0, each FMU as its modelDescription says; the calls that differ are behind
:class:`quadsim.fmu.Fmi2Api` / :class:`quadsim.fmu.Fmi3Api`), written once: a :class:`Session`
holds the two FMU instances and flies any number of scenarios (initialization, Gauss-Seidel
(plant first) or Jacobi stepping, recording); :func:`run_scenario` flies one in a session of its
own and writes the outputs of a run (CSV, summary, figures)."""

from __future__ import annotations

import ctypes
import json
import math
import os
import shutil
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import scenario as sc
from .fmu import FMUCallError, MeSlave, Slave, value_kind, vr_array
from .metrics import VERDICT_COLUMNS, verdict
from .system import SystemFileError



@dataclass
class Result:
    scenario: dict
    columns: list
    data: np.ndarray
    summary: dict = field(default_factory=dict)
    ok: bool = True
    error: str | None = None
    out_dir: Path | None = None
    log: dict = field(default_factory=dict)   # role -> last log lines of the FMU (this flight)
    reused: bool = False                      # both instances were reset, not made, for it
    # component -> what its integration did, for each component flown as Model Exchange
    me_stats: dict = field(default_factory=dict)

    def column(self, name: str) -> np.ndarray:
        """One column by its CSV name (``time``, ``plant.x``, ``controller.ref_x`` ...)."""
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"no column {name!r} in the result") from None


class _Recorder:
    """Reads outputs of one FMU into a slice of a row, with buffers made once (one raw Get call
    per kind of variable: Real, Integer, Enumeration, Boolean, as the FMU's FMI version gets
    them)."""

    def __init__(self, slave: Slave, variables: list, first_col: int):
        self.slave = slave
        self.names = [v.name for v in variables]
        groups = {"Real": [], "Integer": [], "Enumeration": [], "Boolean": []}
        for i, v in enumerate(variables):
            t = value_kind(v)
            if t in groups:
                groups[t].append((first_col + i, v.valueReference))
        self.parts = []
        for t, items in groups.items():
            if not items:
                continue
            cols = [c for c, _ in items]
            if cols == list(range(cols[0], cols[0] + len(cols))):
                cols = slice(cols[0], cols[0] + len(cols))
            else:
                cols = np.array(cols)
            vrs = vr_array([r for _, r in items])
            call, fn, ctype = slave.api.getter(t)
            buf = (ctype * len(items))()
            self.parts.append((call, fn, cols, vrs, len(items), buf, np.ctypeslib.as_array(buf)))

    def read(self, row: np.ndarray):
        c = self.slave.c
        for call, fn, cols, vrs, n, buf, view in self.parts:
            st = fn(c, vrs, n, buf)
            if st:
                self.slave.fail(call, st)
            row[cols] = view


def _finite(buf, names, role, t):
    if not math.isfinite(sum(buf)):
        bad = [n for n, x in zip(names, buf) if not math.isfinite(x)]
        if bad:  # (a sum can overflow to inf from finite values: only real non-finite count)
            raise _NonFinite(f"{role} output(s) {', '.join(f'{n} = {buf[names.index(n)]}' for n in bad)} "
                             f"at t = {t!r} s are not finite")


class _NonFinite(Exception):
    pass


def _step_detail(t, h):
    return f"(currentCommunicationPoint={t!r}, communicationStepSize={h!r})"


class _Transfer:
    """Values of one component's outputs (a buffer read by one Get call) set into one driven
    component with one Set call: a view into the source buffer when the inputs take a
    contiguous run of it, else a buffer of its own filled value by value."""

    def __init__(self, slave, inputs):
        # inputs: [(input ScalarVariable of slave, source buffer, index in it)]
        self.slave = slave
        self.vr = vr_array([v.valueReference for v, _, _ in inputs])
        self.n = len(inputs)
        bufs = {id(b) for _, b, _ in inputs}
        idx = [i for _, _, i in inputs]
        if len(bufs) == 1 and idx == list(range(idx[0], idx[0] + len(idx))):
            self.buf = (ctypes.c_double * self.n).from_buffer(inputs[0][1],
                                                             idx[0] * ctypes.sizeof(ctypes.c_double))
            self.copies = ()
        else:
            self.buf = (ctypes.c_double * self.n)()
            self.copies = tuple((j, b, i) for j, (_, b, i) in enumerate(inputs))


class Session:
    """The components of a system description (docs/system-format.md; default
    systems/quadrotor.json: the plant and the controller) loaded once, instantiated once,
    flying any number of scenarios (the N-component loop of docs/system-format.md)::

        with Session() as s:                       # dist/QuadrotorPlant.fmu, ...Controller.fmu
            a = s.fly("scenarios/paper_mission.json")
            b = s.fly({"duration": 3.0, "algorithm": "jacobi"})
        with Session(system="systems/quadrotor_wind.json", fmus={"wind": "my/Wind.fmu"}) as s:
            c = s.fly("scenarios/wind_moderate.json")

    The FMU files: ``fmus`` (component name -> file), else the system's own ``fmu``, else
    ``dist/<model>.fmu`` (``fmi_version`` "3.0": ``dist/fmi3/<model>.fmu``). Each FMU is FMI
    2.0 or 3.0, as its modelDescription says (they mix); a scenario's ``fmi_version`` does not
    change the session's FMUs (it only picks the default files of :func:`run_scenario` and
    ``quadsim-fly``). A scenario with a ``system`` key must name the session's system. The first
    flight instantiates every FMU; each later one resets them (fmi2Reset / fmi3Reset), or frees
    and instantiates anew an instance whose last call returned an Error or Fatal status (or
    whose reset failed). ``workdir``: extract each FMU into ``<workdir>/<component name>`` (a
    folder the caller owns) instead of quadsim's per-process cache. A file that is not an FMU,
    or not the component's model, raises :class:`ScenarioError`."""

    def __init__(self, fmus=None, workdir=None, *, system=None, fmi_version="2.0"):
        try:
            self.system = sc.system_of({}, system)
        except SystemFileError as e:
            raise sc.ScenarioError(str(e)) from None
        given = sc.fmu_dict(fmus, "Session")
        self.files = sc.fmu_files({"fmi_version": fmi_version}, given, self.system)
        self.infos = sc.component_infos(self.system, self.files, workdir)
        self.slaves = {n: Slave(self.infos[n], n) for n in self.system.names}
        # (component, interface) -> its instance: a scenario picks each component's interface
        # (docs/scenario-format.md "Model Exchange"), the other instance waits
        self._made = {(n, "co-simulation"): sl for n, sl in self.slaves.items()}
        self.flights = 0
        self.closed = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Terminate (when healthy) and free every instance; unload the FMUs."""
        if not self.closed:
            self.closed = True
            for slave in self._made.values():
                slave.terminate_and_free()

    def _choose(self, s):
        """Each component's instance for the scenario ``s``: Co-Simulation, or Model Exchange
        (:class:`quadsim.fmu.MeSlave`, made at its first flight) where its section says
        ``"interface": "model-exchange"`` (an FMU without it was refused by
        :func:`quadsim.scenario.resolve_system`)."""
        kinds = {n: sc.interface_of(s, n) for n in self.system.names}
        for n, (kind, tol) in kinds.items():
            key = (n, kind)
            if key not in self._made:
                self._made[key] = (MeSlave if kind == "model-exchange" else Slave)(self.infos[n], n)
            slave = self._made[key]
            if tol is not None:
                slave.tolerance = tol
            self.slaves[n] = slave

    def _prepare(self) -> bool:
        """Every instance ready for a flight (reset or made anew); True when all were reset."""
        reused = True
        for slave in self.slaves.values():
            slave.logger.clear()
            if slave.reset():
                slave.logger.clear()   # (nothing the reset logged belongs to the next flight)
            else:
                reused = False
                slave.free_instance()
                slave.instantiate()
        return reused

    def columns(self, outputs=None) -> list:
        """The columns of a flight: ``time``, then the recorded outputs (default: every output
        of each component, in the system's order, each in modelDescription order)."""
        rec = self._recorded(outputs)
        return ["time"] + [f"{n}.{v.name}" for n, vs in rec.items() for v in vs]

    def _recorded(self, outputs) -> dict:
        names = self.system.names
        if outputs is None:
            return {n: list(self.infos[n].outputs) for n in names}
        out = {n: [] for n in names}
        for col in outputs:
            role, _, name = col.partition(".")
            info = self.infos.get(role)
            v = info.variables.get(name) if info is not None else None
            if v is None or v.causality != "output":
                raise sc.ScenarioError(f"cannot record {col!r}: not an output \"<component>.<name>\" "
                                       f"of the components {', '.join(names)}")
            out[role].append(v)
        return out

    def fly(self, scenario, progress=False, outputs=None, with_verdict=True) -> Result:
        """Fly a scenario (path, dict or the result of :func:`load_scenario`); nothing written.

        ``outputs``: the columns to record (``["plant.x", ...]``; default every output, and then
        the summary has every figure of merit of quadsim.metrics; with a subset it has only the
        run's facts: ok, error, steps, rows, warnings, and the limits and the verdict when the
        subset has :data:`quadsim.metrics.VERDICT_COLUMNS`). ``with_verdict=False`` leaves the
        limits and the verdict out of the summary (a campaign's row does not use them).
        Raises :class:`ScenarioError` for a bad scenario; an FMU failure during the run does not
        raise: it ends the run, ``ok`` is False and ``error`` says which call failed, when, and
        what the FMU logged."""
        if self.closed:
            raise RuntimeError("the session is closed")
        system = self.system
        s = sc.load_scenario(scenario, check=False, system=system)
        if "system" in s and Path(s["system"]).resolve() != system.path.resolve():
            raise sc.ScenarioError(f"{s['name']}: the scenario flies the system {s['system']}, "
                                   f"this session holds {system.path}")
        values, _ = sc.resolve_system(s, infos=self.infos, system=system)
        rec_vars = self._recorded(outputs)
        self._choose(s)

        h, t0, N = s["step"], s["start_time"], sc.n_steps(s)
        every = sc.output_every(s)
        t_stop = t0 + s["duration"]
        jacobi = s["algorithm"] == "jacobi"
        ref_f = sc.reference_function(s["reference"])
        names = system.names
        slaves = [self.slaves[n] for n in names]
        position = {n: i for i, n in enumerate(names)}

        columns = ["time"] + [f"{n}.{v.name}" for n in names for v in rec_vars[n]]
        n_rows = N // every + 1
        data = np.full((n_rows, len(columns)), np.nan)
        rows = 0
        error = None
        err_detail = {}
        wall0 = time.perf_counter()

        pbar = None
        phase = "instantiation"
        t_now = t0
        k = -1  # the step under way (steps 0 .. k-1 are complete)
        reused = False
        self.flights += 1
        try:
            # each component's driving outputs: one buffer, read by one Get call
            out_names = {n: system.driving_outputs(n) for n in names}
            out_vr = {n: vr_array([self.infos[n].variables[a].valueReference for a in out_names[n]])
                      for n in names}
            out_buf = {n: (ctypes.c_double * len(out_names[n]))() for n in names}

            def transfers(pred):
                """The connections whose (source index, destination index) satisfy pred, as
                transfer items grouped per (source, destination) pair and per destination."""
                per_pair, per_dst = {}, {}
                for (src, a), (dst, b) in system.connections:
                    if not pred(position[src], position[dst]):
                        continue
                    item = (self.infos[dst].variables[b], out_buf[src], out_names[src].index(a))
                    per_pair.setdefault((src, dst), []).append(item)
                    per_dst.setdefault(dst, []).append(item)
                return per_pair, per_dst

            def make(items):
                return {key: _Transfer(self.slaves[key[1] if isinstance(key, tuple) else key],
                                       its) for key, its in items.items()}

            every_pair, every_dst = transfers(lambda i, j: True)
            fwd_pair, _ = transfers(lambda i, j: j > i)
            back_pair, _ = transfers(lambda i, j: j <= i)
            gs_sets = make(every_pair)       # (src, dst) -> transfer
            jacobi_sets = make(every_dst)    # dst -> transfer
            init_fwd, init_back = make(fwd_pair), make(back_pair)

            ref_comp = system.reference_component if ref_f is not None else None
            ref_slave = self.slaves[ref_comp] if ref_comp is not None else None
            r_names = [v for _, v in system.reference_inputs]
            n_ref = len(r_names)
            ref_vr = vr_array([self.infos[ref_comp].variables[v].valueReference for v in r_names]) \
                if ref_comp is not None else None
            refbuf = (ctypes.c_double * max(n_ref, 1))()
            recorders = []
            col = 1
            for n in names:
                recorders.append(_Recorder(self.slaves[n], rec_vars[n], col))
                col += len(rec_vars[n])

            def record(t):
                nonlocal rows
                row = data[rows]
                row[0] = t
                for r in recorders:
                    r.read(row)
                rows += 1

            def set_reference(t):
                r = ref_f(np.array([t]))[0]
                for i in range(n_ref):
                    refbuf[i] = r[i]
                _finite(refbuf, r_names, "reference", t)
                ref_slave.set_real_from(ref_vr, refbuf)

            def read_subset(n, targets, t):
                """Get the outputs of ``n`` that the transfers of ``targets`` need (one call,
                in the connection file's order), into ``n``'s buffer."""
                need = [a for (src, a), (dst, _) in system.connections
                        if src == n and (n, dst) in targets]
                need = list(dict.fromkeys(need))
                if not need:
                    return
                buf = (ctypes.c_double * len(need))()
                self.slaves[n].get_real_into(
                    vr_array([self.infos[n].variables[a].valueReference for a in need]), buf)
                _finite(buf, need, n, t)
                for a, x in zip(need, buf):
                    out_buf[n][out_names[n].index(a)] = x

            def send(targets, n):
                for (src, dst), tr in targets.items():
                    if src != n:
                        continue
                    for j, b, i in tr.copies:
                        tr.buf[j] = b[i]
                    tr.slave.set_real_from(tr.vr, tr.buf)

            # 1. instantiate (or reset), setup experiment
            reused = self._prepare()
            phase = "initialization"
            for slave in slaves:
                slave.setup_experiment(t0, t_stop)
            # 2. start values (the controller's preset first, then the scenario's, then the
            # reference kind)
            for n, slave in zip(names, slaves):
                slave.set_start_values(values[n])
            # 3.
            for slave in slaves:
                slave.enter_initialization_mode()
            # 4. in order: the reference (at start_time), outputs -> the components after
            for n in names:
                if n == ref_comp:
                    set_reference(t0)
                read_subset(n, init_fwd, t0)
                send(init_fwd, n)
            # 5.
            for slave in slaves:
                slave.exit_initialization_mode()
            # 6. in order: outputs -> the component itself and those before it
            for n in names:
                read_subset(n, init_back, t0)
                send(init_back, n)
            # 7.
            record(t0)

            phase = "stepping"
            from tqdm import tqdm
            show = progress and sys.stderr.isatty()
            pbar = tqdm(total=N, unit="step", unit_scale=True, desc=s["name"], delay=2.0,
                        disable=not show, leave=False, mininterval=0.5)
            chunk = 2000

            # the raw FMI functions (status as int): one Python call per FMI call
            def raw_sets(trs):
                return tuple((t.slave.c, t.slave.f_set_real, t.vr, t.n, t.buf, t.copies,
                              t.slave.fail, t.slave.n_set_real) for t in trs)

            comps = []
            for n, slave in zip(names, slaves):
                mine = [tr for (src, _), tr in gs_sets.items() if src == n]
                comps.append((n, slave.c, slave.f_do_step, slave.n_do_step, slave.f_get_real,
                              slave.n_get_real, slave.fail, out_vr[n], len(out_names[n]),
                              out_buf[n], out_names[n], raw_sets(mine), n == ref_comp))
            comps = tuple(comps)
            j_sets = raw_sets(jacobi_sets[n] for n in names if n in jacobi_sets)
            isfinite = math.isfinite
            ref_table = None
            clock = s.get("clock", "exact")
            exact_clock = clock == "exact"
            tk = sc.communication_points
            hk = h
            t_next = t0
            for k in range(N):
                if exact_clock:
                    t_now = t0 + k * h
                    t_next = t0 + (k + 1) * h
                elif clock == "accumulated":
                    t_now = t_next
                    t_next = t_now + h
                else:
                    t_now, t_next = tk(s, k), tk(s, k + 1)
                    hk = t_next - t_now
                if ref_f is not None and (ref_table is None or k % 10000 == 0):
                    # the reference at every time the inputs describe, 10000 at a time
                    kk = np.arange(k, min(N, k + 10000)) + (0 if jacobi else 1)
                    # a function of the nominal points t0 + k h, whatever the clock (as in cosim)
                    ref_table = ref_f(t0 + kk * h)
                    ref_base = k
                if jacobi:
                    for (n, c, step, n_step, get, n_get, fail, vr, nv, buf, onames, _,
                         _) in comps:
                        if nv:
                            st = get(c, vr, nv, buf)
                            if st:
                                fail(n_get, st)
                            if not isfinite(sum(buf)):
                                _finite(buf, onames, n, t_now)
                    for c, setf, vr, nv, buf, copies, fail, n_set in j_sets:
                        for j, b, i in copies:
                            buf[j] = b[i]
                        st = setf(c, vr, nv, buf)
                        if st:
                            fail(n_set, st)
                    if ref_f is not None:
                        refbuf[:n_ref] = ref_table[k - ref_base]
                        _finite(refbuf, r_names, "reference", t_now)
                        ref_slave.set_real_from(ref_vr, refbuf)
                    for (n, c, step, n_step, get, n_get, fail, vr, nv, buf, onames, _,
                         _) in comps:
                        st = step(c, t_now, hk, 1)
                        if st:
                            fail(n_step, st, _step_detail(t_now, hk))
                else:
                    for (n, c, step, n_step, get, n_get, fail, vr, nv, buf, onames, sets,
                         has_ref) in comps:
                        if has_ref:
                            refbuf[:n_ref] = ref_table[k - ref_base]
                            _finite(refbuf, r_names, "reference", t_next)
                            ref_slave.set_real_from(ref_vr, refbuf)
                        st = step(c, t_now, hk, 1)
                        if st:
                            fail(n_step, st, _step_detail(t_now, hk))
                        if nv:
                            st = get(c, vr, nv, buf)
                            if st:
                                fail(n_get, st)
                            if not isfinite(sum(buf)):
                                _finite(buf, onames, n, t_next)
                            for c2, setf, vr2, n2, buf2, copies, fail2, n_set in sets:
                                for j, b, i in copies:
                                    buf2[j] = b[i]
                                st = setf(c2, vr2, n2, buf2)
                                if st:
                                    fail2(n_set, st)
                if (k + 1) % every == 0:
                    record(t_next)
                    if not np.isfinite(data[rows - 1]).all():
                        bad = [c for c, x in zip(columns, data[rows - 1]) if not np.isfinite(x)]
                        raise _NonFinite(f"recorded output(s) {', '.join(bad[:8])} at t = {t_next!r} s "
                                         "are not finite")
                if (k + 1) % chunk == 0:
                    pbar.update(chunk)
        except FMUCallError as e:
            who = self.slaves[e.fmu]
            error = (f"{e.fmu} ({who.info.identifier}): {e.call}{e.detail} returned "
                     f"{e.status_text} during {phase} at t = {t_now!r} s")
            err_detail = {"fmu": e.fmu, "call": e.call + e.detail, "status": e.status_text,
                          "phase": phase, "time": t_now}
        except _NonFinite as e:
            error = f"non-finite value during {phase}: {e}"
            err_detail = {"fmu": None, "call": None, "status": "non-finite value", "phase": phase,
                          "time": t_now}
        finally:
            if pbar is not None:
                pbar.close()
        wall = time.perf_counter() - wall0

        logs = {n: list(self.slaves[n].logger.lines) for n in names}
        if error is not None:
            err_detail["log"] = {r: logs[r][-20:] for r in logs}
            err_detail["message"] = error
            error = error_text(error, logs)

        res = Result(scenario=s, columns=columns, data=data[:rows], ok=error is None, error=error,
                     log=logs, reused=reused,
                     me_stats={n: self.slaves[n].me_stats() for n in names
                               if isinstance(self.slaves[n], MeSlave)})
        res.summary = flight_summary(
            res, recorded_all=outputs is None, error=err_detail or None, steps_planned=N,
            steps_done=N if error is None else max(k, 0), rows=rows, wall_time_s=wall,
            warnings={n: self.slaves[n].logger.counts["warning"] for n in names},
            first_warnings=[w for n in names for w in self.slaves[n].logger.first_warnings[:5]],
            start_values=values, with_verdict=with_verdict)
        return res


def error_text(message: str, logs: dict) -> str:
    """``Result.error``: the failure's one-line message, then the last lines of every FMU's
    log (``logs``: component name -> lines)."""
    tail = []
    for role in logs:
        for line in logs[role][-10:]:
            tail.append(f"  {role}: {line}")
    return message + "\nFMU log:\n" + ("\n".join(tail) if tail else "  (no messages)")


def flight_summary(res: Result, *, recorded_all: bool, error, steps_planned: int, steps_done: int,
                   rows: int, wall_time_s: float, warnings: dict, first_warnings: list,
                   start_values=None, with_verdict=True) -> dict:
    """``Result.summary`` of a flight, whichever engine flew it (the fmpy :class:`Session` or
    :class:`quadsim.native.NativeSession`): the figures of merit of quadsim.metrics when every
    output was recorded, the run's facts, and (unless ``with_verdict`` is False) the limits and the
    verdict when the columns of :data:`quadsim.metrics.VERDICT_COLUMNS` were recorded."""
    out = {}
    if recorded_all:
        from .metrics import summarize
        out = summarize(res, start_values)
    out.update({
        "ok": res.ok,
        "error": error,
        "steps_planned": steps_planned,
        "steps_done": steps_done,
        "rows": rows,
        "wall_time_s": wall_time_s,
        "warnings": warnings,
        "first_warnings": first_warnings,
    })
    if with_verdict and all(col in res.columns for col in VERDICT_COLUMNS):
        out["limits"] = dict(res.scenario["limits"])
        out["verdict"] = verdict(res, error)
    return out


def initialization_errors(scenarios, fmus=None, system=None) -> list:
    """For each scenario, why the FMUs refuse it before its first step, or None: a start value
    the FMU rejects (``"mass": 0``), an instantiation or initialization that fails. That is bad
    input, found before anything flies (the commands exit 2): each scenario's instantiation and
    initialization run in memory, with one step (what happens in a step is the flight's own
    result). One session (fmpy) of ``system`` (default: the first scenario's) for all of them;
    the FMU files as :class:`Session` takes them."""
    out = []
    if system is None and scenarios:
        first = sc.load_scenario(scenarios[0], check=False)
        system = sc.system_of(first)
    with Session(fmus, system=system) as session:
        for scenario in scenarios:
            s = sc.load_scenario(scenario, check=False, system=system)
            one = dict(s, duration=s["step"], output_interval=s["step"])
            first_output = next(f"{n}.{v.name}" for n in session.system.names
                                for v in session.infos[n].outputs)
            res = session.fly(one, outputs=[first_output], with_verdict=False)
            phase = (res.summary.get("error") or {}).get("phase")
            out.append(res.error if not res.ok and phase != "stepping" else None)
    return out


def engine_for(engine, system, files, note=None) -> str:
    """"native" or "fmpy" for a flight of ``system`` with the FMU ``files`` (name -> file):
    ``engine`` as asked ("native" raises :class:`quadsim.native.NativeUnavailable` when a file
    is not one of this repository's models, :data:`quadsim.native.OUR_MODELS`); None: native
    when every file is one of them, else fmpy (with a one-line ``note``). Both engines fly the
    same bits."""
    from . import native
    if engine not in (None, "native", "fmpy"):
        raise ValueError(f"engine must be \"native\" or \"fmpy\", got {engine!r}")
    if engine == "fmpy":
        return "fmpy"
    why = native.refuses(files)
    if why is None:
        return "native"
    if engine == "native":
        raise native.NativeUnavailable(f"{why}; use engine=\"fmpy\"")
    if note is not None:
        note(f"quadsim: {why}: flying {system.path.name} with the fmpy engine")
    return "fmpy"


def run_scenario(scenario, out_dir=None, progress=True, figures=True, csv=True, engine=None,
                 fmus=None) -> Result:
    """Fly a scenario (path, dict or the result of :func:`load_scenario`) in a session of its own.

    ``out_dir``: None keeps the run in memory; otherwise the files go to
    ``<out_dir>/<scenario name>/`` (trajectory.csv, summary.json, PNG figures).
    ``fmus``: FMU files by component name (``{"wind": "my/Wind.fmu"}``); a component not
    given flies the system's ``fmu``, else the file the scenario's ``fmi_version`` picks
    (dist/<model>.fmu, or dist/fmi3/<model>.fmu for "3.0").
    ``engine``: "native" (the Rust loop, :class:`quadsim.native.NativeSession`), "fmpy" (this
    module's :class:`Session`) or None: native when the extension is installed, the FMUs are
    this repository's and it flies them and the system (:func:`engine_for`), else fmpy (with a
    one-line note on stderr); both give the same result (bit for bit; a component flown as Model
    Exchange is integrated by each engine's own solver: docs/scenario-format.md "Model
    Exchange"). engine="native" when it cannot be
    used raises :class:`quadsim.native.NativeUnavailable`.
    Raises :class:`ScenarioError` for a bad scenario; an FMU failure during the run does not
    raise: it ends the run, ``ok`` is False and ``error`` says which call failed, when, and what
    the FMU logged."""
    from . import native
    s = sc.load_scenario(scenario, check=False)
    system = sc.system_of(s)
    files = sc.fmu_files(s, sc.fmu_dict(fmus, "run_scenario"), system)
    sc.resolve_system(s, files, system=system)   # a bad scenario raises before anything is loaded
    note = (lambda m: print(m, file=sys.stderr))
    if engine_for(engine, system, files, note) == "native":
        with native.NativeSession(files, system=system.path) as session:
            res = session.fly(s, progress=progress)
        res.scenario = s
    else:
        with Session(system=system, fmus=files) as session:
            res = session.fly(s, progress=progress)
    if out_dir is not None:
        write_outputs(res, Path(out_dir) / s["name"], figures=figures, csv=csv,
                      log=(lambda m: print(m, file=sys.stderr)) if progress else None)
    return res


def write_csv(res: Result, path: Path):
    """trajectory.csv as the contract has it: header, then %.17g numbers (Booleans 0/1). The
    Rust master's writer through quadsim_native when it is installed (the same bytes, about ten
    times faster, the GIL released), else numpy's."""
    try:
        from quadsim_native import write_csv as native_write_csv
    except ImportError:
        native_write_csv = None
    if native_write_csv is not None:
        native_write_csv(str(path), list(res.columns), np.ascontiguousarray(res.data, dtype=float))
        return
    with open(path, "w", newline="\n") as f:
        f.write(",".join(res.columns) + "\n")
        if len(res.data):
            np.savetxt(f, res.data, fmt="%.17g", delimiter=",")


def failed_dir(folder: Path) -> Path:
    """Where a run that ended early writes its results: ``<name>.failed`` beside ``<name>``,
    so that it never replaces a good run's folder."""
    return folder.with_name(folder.name + ".failed")


def _swap_in(tmp: Path, final: Path):
    """Put the finished folder `tmp` in the place of `final`: the old folder, if any, is moved
    aside first and removed after, so `final` is always either the old run or the new one,
    whole, never a mix."""
    old = None
    if final.exists() or final.is_symlink():
        if not final.is_dir():
            raise NotADirectoryError(f"{final} is a file, not a run's folder: not replaced")
        old = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-", dir=final.parent))
        os.rename(final, old / final.name)
    os.rename(tmp, final)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_outputs(res: Result, folder: Path, figures=True, csv=True, log=None):
    """The run's results (trajectory.csv, the figures, summary.json) written as a whole: into a
    new folder beside ``folder`` that replaces it only when everything is written, so that a
    rerun never mixes with or destroys an earlier result. A run that ended early goes to
    :func:`failed_dir` instead (``<name>.failed``) and leaves ``folder`` alone; a good run
    removes a stale ``<name>.failed``. The CSV is written on a thread while the figures are
    drawn. ``log``: a function for a progress line (the results of a long run take seconds)."""
    folder = Path(folder)
    final = folder if res.ok else failed_dir(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if log is not None and csv and res.data.size > 1_000_000:
        rows, cols = res.data.shape
        log(f"{res.scenario['name']}: writing {final}/: trajectory.csv ({rows} rows x {cols} "
            "columns)" + (", the figures" if figures else "") + ", summary.json")
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.partial-", dir=folder.parent))
    try:
        errors = []
        writer = None

        def start_csv():
            nonlocal writer
            if not csv:
                return

            def write():
                try:
                    write_csv(res, tmp / "trajectory.csv")
                except BaseException as e:  # noqa: BLE001 (re-raised below, in this thread)
                    errors.append(e)
            writer = threading.Thread(target=write, name="trajectory.csv")
            writer.start()
        try:
            if figures and len(res.data) > 1:
                from .plots import make_figures
                res.summary["figures"] = make_figures(res, tmp, meanwhile=start_csv)
            else:
                start_csv()
        finally:
            if writer is not None:
                writer.join()
        if errors:
            raise errors[0]
        res.summary["results_write_s"] = time.perf_counter() - t0
        with open(tmp / "summary.json", "w") as f:
            json.dump(_jsonable({"scenario": res.scenario, **res.summary}), f, indent=2)
            f.write("\n")
        _swap_in(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if res.ok and failed_dir(folder).is_dir():
        shutil.rmtree(failed_dir(folder), ignore_errors=True)
    res.out_dir = final
    return final


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
