"""The flight runner that lives in each Dask worker.

It flies quadsim's loop (docs/scenario-format.md) with FMUs that stay in the worker, on the
engine the campaign chose: ``native`` (``quadsim.native.NativeSession``, the Rust master's
loop) or ``fmpy`` (``quadsim.master.Session``); both give the same rows, bit for bit:

* the FMU files travel once per worker (as bytes in a :class:`FlightSetup` that the client
  scatters), are extracted once per worker process (into a folder of this process) and loaded
  once, in one ``Session`` per pair of FMUs;
* both instances are made by the first flight and then reused: ``fmi2Reset`` between flights
  (after a flight that ended in fmi2Error or fmi2Fatal, or after a failed reset, the instance is
  freed and a new one made instead: the session's rule);
* a flight records only what its table row needs (``quadsim.metrics.FLIGHT_COLUMNS``) and
  returns that row, computed by ``quadsim.metrics.flight_row`` (the session's summary leaves
  out the scenario's verdict, which the row does not use).
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import tempfile
import threading
import time
from dataclasses import dataclass, field

# the loop (either engine's session) and the metrics are the quadsim master's
from .. import native
from ..metrics import FLIGHT_COLUMNS, flight_row
from ..system import default as _default_system


@dataclass
class FlightSetup:
    """What every worker needs once: the FMUs (their bytes, so a remote worker needs no copy of
    dist/), named by the hash of all of them; for a system other than systems/quadrotor.json
    its description too (``system``: its JSON, the FMUs travel in ``others``, by component)."""
    key: str
    plant: bytes
    controller: bytes
    others: dict = field(default_factory=dict)   # component name -> FMU bytes
    system: dict | None = None                   # the system description's JSON

    @classmethod
    def from_files(cls, plant_fmu, controller_fmu, others=None, system=None) -> "FlightSetup":
        p, c = open(plant_fmu, "rb").read(), open(controller_fmu, "rb").read()
        digest = hashlib.sha256(p).digest() + hashlib.sha256(c).digest()
        more = {n: open(f, "rb").read() for n, f in (others or {}).items()}
        raw = None
        if system is not None and system.path.resolve() != _default_system().path.resolve():
            # (the FMU files travel by component: the description names none)
            raw = dict(system.raw)
            raw["components"] = [{k: v for k, v in comp.items() if k != "fmu"}
                                 for comp in raw["components"]]
        if more or raw is not None:
            for n in sorted(more):
                digest += n.encode() + hashlib.sha256(more[n]).digest()
            digest += json.dumps(raw, sort_keys=True).encode()
        key = hashlib.sha256(digest).hexdigest()
        return cls(key=key, plant=p, controller=c, others=more, system=raw)


class Pair:
    """The plant and the controller of one worker: a quadsim session (of ``engine``: "native",
    "fmpy", or None for the default of :func:`quadsim.native.session`) on this process's copy
    of the FMUs."""

    def __init__(self, setup: FlightSetup, engine=None):
        self.key = setup.key
        _remove_stale_workdirs()
        self.workdir = tempfile.mkdtemp(prefix=f"{_WORKDIR_PREFIX}{os.getpid()}-")
        try:
            paths = {}
            for role, data in (("plant", setup.plant), ("controller", setup.controller),
                               *setup.others.items()):
                paths[role] = os.path.join(self.workdir, f"{role}.fmu")
                with open(paths[role], "wb") as f:
                    f.write(data)
            if setup.system is None:
                self.session = native.session(engine, paths, workdir=self.workdir)
            else:   # another system: the N-component loop of the engine asked for (None: fmpy)
                from ..master import Session
                sys_file = os.path.join(self.workdir, "system.json")
                with open(sys_file, "w") as f:
                    json.dump(setup.system, f)
                if engine == "native":
                    self.session = native.NativeSession(system=sys_file, fmus=paths)
                else:
                    self.session = Session(system=sys_file, fmus=paths, workdir=self.workdir)
        except BaseException:
            shutil.rmtree(self.workdir, ignore_errors=True)
            raise
        self.flights = 0
        # which of this process's pairs (one per worker thread that flew): timing.csv's worker
        self.slot = len(_PAIRS)

    def close(self):
        try:
            self.session.close()
        finally:
            shutil.rmtree(self.workdir, ignore_errors=True)

    def fly(self, spec: dict) -> dict:
        """Fly one flight (a spec made by campaign.spec.worker_spec); return its result row."""
        wall0 = time.perf_counter()
        # (the session holds the system: the scenario's path to it is the client's)
        scenario = {k: v for k, v in spec["scenario"].items() if k != "system"}
        res = self.session.fly(scenario, outputs=FLIGHT_COLUMNS, with_verdict=False)
        self.flights += 1
        out = flight_row(res, spec["settle_time"], **spec["failure"])
        out["warnings"] = int(sum(res.summary["warnings"].values()))
        out["_wall_s"] = time.perf_counter() - wall0
        out["_reused"] = bool(res.reused)
        out["_pid"] = os.getpid()
        out["_slot"] = self.slot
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


def pair_for(setup: FlightSetup, engine=None) -> Pair:
    """This thread's pair (one per worker thread: a worker process of one thread has one; the
    in-process cluster of the native engine, one per thread, each flying with the GIL released)."""
    key = (setup.key, engine, threading.get_ident())
    with _LOCK:
        p = _PAIRS.get(key)
        if p is None:
            p = _PAIRS[key] = Pair(setup, engine)
    return p


def run_flight(setup: FlightSetup, spec: dict, engine=None) -> dict:
    """The Dask task: fly one flight on this worker thread's FMU pair (made on first use) with
    ``engine`` ("native" or "fmpy"; it is no part of the flight's spec nor of the campaign's
    key: both engines fly the same rows). A pair is used by its own thread only."""
    return pair_for(setup, engine).fly(spec)
