//! Model Exchange behind the co-simulation step: [`MeSlave`] is a [`Slave`] whose
//! [`Slave::do_step`] integrates an FMU's Model Exchange interface (FMI 2.0 or 3.0, the
//! [`MeInstance`] calls) over `[t, t + h]` with an error-controlled variable-step solver, the
//! inputs held over the interval. The loop ([`crate::run`]) does not know: to it the slave is
//! one more component stepped every communication point (docs/scenario-format.md
//! "Model Exchange").
//!
//! What a tool that imports the FMU as ME beside sampled-data (CS) components does:
//!
//! - a `set_real` in continuous-time mode (the loop sets the inputs at a communication point)
//!   is an external event: `EnterEventMode`, the values set, and at the next `do_step` the
//!   event iteration (`NewDiscreteStates` / `UpdateDiscreteStates` until no new), then
//!   `EnterContinuousTimeMode`; the states are read again when `valuesOfContinuousStatesChanged`,
//!   the nominals when `nominalsOfContinuousStatesChanged`;
//! - the solver is Dormand-Prince 5(4) of the `ode_solvers` crate ([`Dopri5`]) on the states
//!   scaled by their nominals (`rtol = tolerance`, `atol = tolerance x nominal`, as fmpy's CVode),
//!   restarted after every event (an event is a discontinuity), its first step twice the last
//!   accepted one (at most the interval); on a stack vector ([`PADDED`]) for up to 32 states;
//! - time events (`nextEventTime`) end an integration exactly there;
//! - state events: a change of domain of an event indicator (`z > 0` to `z <= 0` or back)
//!   between two accepted solver points is located by bisection, re-integrating from the
//!   left point, to within [`EVENT_RESOLUTION`] s, and handled just after the crossing;
//! - `CompletedIntegratorStep` after each accepted solver step (its `enterEventMode` is a
//!   step event; its `terminateSimulation` ends the flight);
//! - `terminateSimulation` (from any of these calls) makes `do_step` return
//!   [`Status::Discard`]: the flight ends as a co-simulation slave's discard ends it.

use std::cell::RefCell;

use fmi::EventFlags;
use ode_solvers::{DVector, Dopri5, OutputType, SVector, System};

use crate::{Slave, Status, Typed};

/// State events are located to within this time (s).
pub const EVENT_RESOLUTION: f64 = 1e-12;

/// An interval shorter than this (s) is crossed by one explicit Euler step (the solver
/// refuses steps near the resolution of the time), e.g. between a communication point and a
/// time event an ulp after it.
const TINY_SPAN: f64 = 1e-10;

/// Up to this many states the solver works on a stack vector of this length, zero-padded
/// (its arithmetic then allocates nothing): the padding has derivative 0 and error 0, and
/// the tolerances are scaled by `sqrt(states / PADDED)` so that the solver's error norm
/// (an RMS over the vector's length) is that of the states alone, step for step.
pub const PADDED: usize = 32;

/// Event iterations at one instant before the FMU is taken to be stuck.
const MAX_EVENT_ITERATIONS: usize = 100;

/// The calls of a Model Exchange instance of either FMI version that [`MeSlave`] makes.
pub trait MeInstance {
    fn fmi3(&self) -> bool;
    /// FMI 2.0 `fmi2SetupExperiment`; FMI 3.0 keeps the times for
    /// `fmi3EnterInitializationMode`.
    fn setup_experiment(&mut self, start: f64, stop: f64) -> Status;
    fn set_start(&mut self, vr: u32, value: Typed) -> Status;
    fn enter_initialization_mode(&mut self) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    fn terminate(&mut self) -> Status;
    fn enter_event_mode(&mut self) -> Status;
    fn enter_continuous_time_mode(&mut self) -> Status;
    /// `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`.
    fn update_discrete_states(&mut self, flags: &mut EventFlags) -> Status;
    fn completed_integrator_step(&mut self, enter_event: &mut bool, terminate: &mut bool)
        -> Status;
    fn set_time(&mut self, t: f64) -> Status;
    fn get_states(&mut self, x: &mut [f64]) -> Status;
    fn set_states(&mut self, x: &[f64]) -> Status;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Status;
    fn get_nominals(&mut self, nominals: &mut [f64]) -> Status;
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Status;
}

/// What a flight's integration did (summed over the flight).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeStats {
    /// Accepted solver steps (each followed by `CompletedIntegratorStep`).
    pub steps: u64,
    /// Rejected solver steps.
    pub rejected: u64,
    /// Evaluations of the derivatives.
    pub evaluations: u64,
    /// Integrations started (after initialization and after every event).
    pub restarts: u64,
    /// External events: inputs set in continuous-time mode.
    pub input_events: u64,
    /// Time events (`nextEventTime` reached).
    pub time_events: u64,
    /// State events (an event indicator changed its domain), located.
    pub state_events: u64,
    /// Step events (`CompletedIntegratorStep` asked for event mode).
    pub step_events: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Before initialization or in initialization mode: calls pass through.
    Setup,
    /// In event mode: the event iteration is due at the next `do_step`.
    Event,
    Continuous,
    /// `terminateSimulation` was asked for: every later step is refused.
    Terminated,
}

/// Where an integration stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Stop {
    /// The end of the interval.
    Reached,
    /// An indicator changed its domain between the accepted points `t_a` and `t_b`
    /// (`Core::y_a`, `Core::y_b`).
    StateEvent { t_a: f64, t_b: f64 },
    /// `CompletedIntegratorStep` asked for event mode at this time.
    StepEvent(f64),
    /// `CompletedIntegratorStep` asked to terminate.
    Terminate,
}

/// The mutable part the solver's callbacks share (through a `RefCell`).
struct Core<'a, I> {
    inst: &'a mut I,
    nominal: &'a [f64],
    /// Unscaled states (scratch).
    x: &'a mut [f64],
    z_a: &'a mut [f64],
    z_b: &'a mut [f64],
    /// The last accepted point (scaled states) and the one after it at a state event.
    t_a: f64,
    y_a: &'a mut [f64],
    y_b: &'a mut [f64],
    /// Check the indicators and call CompletedIntegratorStep at each accepted point.
    watch: bool,
    needs_completed: bool,
    status: Status,
    stop: Stop,
    last_h: f64,
}

impl<I: MeInstance> Core<'_, I> {
    fn check(&mut self, s: Status) -> bool {
        if s != Status::Ok && self.status == Status::Ok {
            self.status = s;
        }
        self.status == Status::Ok
    }

    /// Time and (scaled) states into the FMU.
    fn put(&mut self, t: f64, y: &[f64]) -> bool {
        for ((x, &y), &n) in self.x.iter_mut().zip(y).zip(self.nominal) {
            *x = y * n;
        }
        let s = self.inst.set_time(t);
        self.check(s) && {
            let s = self.inst.set_states(self.x);
            self.check(s)
        }
    }
}

/// The right-hand side and the accepted-step hook of the solver.
struct Rhs<'c, 'a, I> {
    core: &'c RefCell<Core<'a, I>>,
    /// The FMU's states: the first `nx` of the solver's vector (the rest is padding, 0).
    nx: usize,
}

fn crossed(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).any(|(&a, &b)| (a > 0.0) != (b > 0.0))
}

/// The solver's callbacks for a state vector type: [`SVector`] of [`PADDED`] (no heap) for up
/// to [`PADDED`] states, [`DVector`] beyond.
macro_rules! rhs_for {
    ($v:ty) => {
        impl<I: MeInstance> System<f64, $v> for Rhs<'_, '_, I> {
            fn system(&self, t: f64, y: &$v, dy: &mut $v) {
                let nx = self.nx;
                let mut c = self.core.borrow_mut();
                dy.fill(0.0); // (the padding stays 0)
                if c.status != Status::Ok || !c.put(t, &y.as_slice()[..nx]) {
                    return;
                }
                let dy = &mut dy.as_mut_slice()[..nx];
                let s = c.inst.get_derivatives(dy);
                if !c.check(s) {
                    dy.fill(0.0);
                    return;
                }
                for (d, &n) in dy.iter_mut().zip(c.nominal) {
                    *d /= n;
                }
            }

            fn solout(&mut self, t: f64, y: &$v, _dy: &$v) -> bool {
                let nx = self.nx;
                let mut c = self.core.borrow_mut();
                let c = &mut *c;
                if c.status != Status::Ok {
                    return true;
                }
                c.last_h = t - c.t_a;
                if !c.watch {
                    c.t_a = t;
                    c.y_a.copy_from_slice(&y.as_slice()[..nx]);
                    return false;
                }
                if !c.put(t, &y.as_slice()[..nx]) {
                    return true;
                }
                let s = c.inst.get_event_indicators(c.z_b);
                if !c.check(s) {
                    return true;
                }
                if crossed(c.z_a, c.z_b) {
                    c.y_b.copy_from_slice(&y.as_slice()[..nx]);
                    c.stop = Stop::StateEvent { t_a: c.t_a, t_b: t };
                    return true;
                }
                c.t_a = t;
                c.y_a.copy_from_slice(&y.as_slice()[..nx]);
                c.z_a.copy_from_slice(c.z_b);
                if c.needs_completed {
                    let (mut enter, mut terminate) = (false, false);
                    let s = c.inst.completed_integrator_step(&mut enter, &mut terminate);
                    if !c.check(s) {
                        return true;
                    }
                    if terminate {
                        c.stop = Stop::Terminate;
                        return true;
                    }
                    if enter {
                        c.stop = Stop::StepEvent(t);
                        return true;
                    }
                }
                false
            }
        }
    };
}

rhs_for!(SVector<f64, PADDED>);
rhs_for!(DVector<f64>);

/// A Model Exchange instance stepped as a co-simulation slave (module documentation).
pub struct MeSlave<I> {
    pub inst: I,
    /// The integrator's relative tolerance (absolute: `tolerance x nominal`).
    pub tolerance: f64,
    needs_completed: bool,
    mode: Mode,
    /// The FMU's time (may run an ulp ahead of the loop's point after a time event).
    t: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    y_b: Vec<f64>,
    nominal: Vec<f64>,
    z_a: Vec<f64>,
    z_b: Vec<f64>,
    next_event: Option<f64>,
    /// The last accepted step size (the next integration's first try).
    h_last: f64,
    stats: MeStats,
}

impl<I: MeInstance> MeSlave<I> {
    /// `nx` continuous states, `nz` event indicators (the modelDescription's);
    /// `needs_completed`: call `CompletedIntegratorStep` (FMI 2.0:
    /// `completedIntegratorStepNotNeeded = false`, FMI 3.0: `needsCompletedIntegratorStep`).
    pub fn new(inst: I, nx: usize, nz: usize, tolerance: f64, needs_completed: bool) -> Self {
        MeSlave {
            inst,
            tolerance,
            needs_completed,
            mode: Mode::Setup,
            t: 0.0,
            x: vec![0.0; nx],
            y: vec![0.0; nx],
            y_b: vec![0.0; nx],
            nominal: vec![1.0; nx],
            z_a: vec![0.0; nz],
            z_b: vec![0.0; nz],
            next_event: None,
            h_last: 0.0,
            stats: MeStats::default(),
        }
    }

    /// What the integration did since the last [`MeSlave::restart`].
    pub fn stats(&self) -> MeStats {
        self.stats
    }

    /// For another flight on the same instance (after the FMU's reset): counters to zero,
    /// back to the setup phase.
    pub fn restart(&mut self, tolerance: f64) {
        self.tolerance = tolerance;
        self.mode = Mode::Setup;
        self.next_event = None;
        self.h_last = 0.0;
        self.stats = MeStats::default();
    }

    /// The event iteration at time `t` (event mode already entered), then continuous-time
    /// mode with the states, nominals and indicators read.
    fn event_iteration(&mut self, first: bool) -> Status {
        let mut flags = EventFlags::default();
        let (mut values, mut nominals) = (first, first);
        let mut n = 0;
        loop {
            flags.reset();
            let s = self.inst.update_discrete_states(&mut flags);
            if s != Status::Ok {
                return s;
            }
            if flags.terminate_simulation {
                self.mode = Mode::Terminated;
                return Status::Discard;
            }
            values |= flags.values_of_continuous_states_changed;
            nominals |= flags.nominals_of_continuous_states_changed;
            n += 1;
            if !flags.discrete_states_need_update {
                break;
            }
            if n >= MAX_EVENT_ITERATIONS {
                return Status::Error;
            }
        }
        let s = self.inst.enter_continuous_time_mode();
        if s != Status::Ok {
            return s;
        }
        self.mode = Mode::Continuous;
        self.next_event = flags.next_event_time;
        if values {
            let s = self.inst.get_states(&mut self.x);
            if s != Status::Ok {
                return s;
            }
        }
        if nominals {
            let s = self.inst.get_nominals(&mut self.nominal);
            if s != Status::Ok {
                return s;
            }
            for n in &mut self.nominal {
                if !(n.is_finite() && *n > 0.0) {
                    *n = 1.0;
                }
            }
        }
        for ((y, &x), &n) in self.y.iter_mut().zip(&self.x).zip(&self.nominal) {
            *y = x / n;
        }
        if first {
            self.h_last = 0.0;
        }
        self.inst.get_event_indicators(&mut self.z_a)
    }

    /// Event mode at `t` (the states there in `self.y`), the iteration, back to
    /// continuous-time mode.
    fn event_at(&mut self, t: f64) -> Status {
        self.t = t;
        for ((x, &y), &n) in self.x.iter_mut().zip(&self.y).zip(&self.nominal) {
            *x = y * n;
        }
        for s in [self.inst.set_time(t), self.inst.set_states(&self.x)] {
            if s != Status::Ok {
                return s;
            }
        }
        let s = self.inst.enter_event_mode();
        if s != Status::Ok {
            return s;
        }
        self.mode = Mode::Event;
        self.event_iteration(false)
    }

    /// Integrate from `(self.t, self.y)` to `t_end`: with `watch`, stopping at a state or step
    /// event; the solver's statistics added.
    fn integrate(&mut self, t_end: f64, watch: bool) -> (Status, Stop) {
        let t0 = self.t;
        let span = t_end - t0;
        if span <= 0.0 {
            return (Status::Ok, Stop::Reached);
        }
        self.stats.restarts += 1;
        let mut y_a = std::mem::take(&mut self.y);
        let nx = y_a.len();
        let (mut small, mut large) = (None, None);
        if nx <= PADDED {
            let mut y0 = SVector::<f64, PADDED>::zeros();
            y0.as_mut_slice()[..nx].copy_from_slice(&y_a);
            small = Some(y0);
        } else {
            large = Some(DVector::from_column_slice(&y_a));
        }
        let core = RefCell::new(Core {
            inst: &mut self.inst,
            nominal: &self.nominal,
            x: &mut self.x,
            z_a: &mut self.z_a,
            z_b: &mut self.z_b,
            t_a: t0,
            y_a: &mut y_a,
            y_b: &mut self.y_b,
            watch,
            needs_completed: self.needs_completed,
            status: Status::Ok,
            stop: Stop::Reached,
            last_h: self.h_last,
        });
        let h0 = if self.h_last > 0.0 {
            (2.0 * self.h_last).min(span)
        } else {
            0.0
        };
        // Dormand-Prince with the crate's default controller (safety 0.9, beta 0.04, step
        // factors 0.2 to 10), no step longer than the interval
        macro_rules! dopri5 {
            ($y0:expr, $tol:expr) => {
                Dopri5::from_param(
                    Rhs { core: &core, nx },
                    t0,
                    t_end,
                    span,
                    $y0,
                    $tol,
                    $tol,
                    0.9,
                    0.04,
                    0.2,
                    10.0,
                    span,
                    h0,
                    100_000,
                    1000,
                    OutputType::Sparse,
                )
                .integrate()
            };
        }
        let result = match (small, large) {
            (Some(y0), _) => dopri5!(y0, self.tolerance * (nx as f64 / PADDED as f64).sqrt()),
            (None, Some(y0)) => dopri5!(y0, self.tolerance),
            (None, None) => unreachable!("one of the two vectors is made"),
        };
        let (status, stop, t_a, last_h) = {
            let c = core.into_inner();
            (c.status, c.stop, c.t_a, c.last_h)
        };
        self.y = y_a;
        self.t = t_a;
        if last_h > 0.0 && stop == Stop::Reached {
            self.h_last = last_h;
        }
        match result {
            Ok(st) => {
                self.stats.steps += u64::from(st.accepted_steps);
                self.stats.rejected += u64::from(st.rejected_steps);
                self.stats.evaluations += u64::from(st.num_eval);
            }
            Err(_) if status == Status::Ok => return (Status::Error, stop),
            Err(_) => {}
        }
        (status, stop)
    }

    /// A state event between the accepted points `(t_a, self.y)` and `(t_b, self.y_b)`:
    /// bisection to within [`EVENT_RESOLUTION`], re-integrating from the left point; leaves
    /// the FMU at the point just after the crossing (`self.t`, `self.y`).
    fn locate(&mut self, mut t_b: f64) -> Status {
        // the indicators at the left point stay in z_a; z_b is the scratch
        let z_left = self.z_a.clone();
        let mut y_left = self.y.clone();
        let mut t_left = self.t;
        let mut y_right = self.y_b.clone();
        while t_b - t_left > EVENT_RESOLUTION {
            let t_m = 0.5 * (t_left + t_b);
            if t_m <= t_left || t_m >= t_b {
                break;
            }
            self.t = t_left;
            self.y.copy_from_slice(&y_left);
            let (s, _) = self.integrate(t_m, false);
            if s != Status::Ok {
                return s;
            }
            let s = self.put_state(t_m);
            if s != Status::Ok {
                return s;
            }
            let s = self.inst.get_event_indicators(&mut self.z_b);
            if s != Status::Ok {
                return s;
            }
            if crossed(&z_left, &self.z_b) {
                t_b = t_m;
                y_right.copy_from_slice(&self.y);
            } else {
                t_left = t_m;
                y_left.copy_from_slice(&self.y);
            }
        }
        self.t = t_b;
        self.y.copy_from_slice(&y_right);
        self.put_state(t_b)
    }

    /// Time and states `self.y` into the FMU.
    fn put_state(&mut self, t: f64) -> Status {
        for ((x, &y), &n) in self.x.iter_mut().zip(&self.y).zip(&self.nominal) {
            *x = y * n;
        }
        match self.inst.set_time(t) {
            Status::Ok => self.inst.set_states(&self.x),
            s => s,
        }
    }

    /// One explicit Euler step over a span below [`TINY_SPAN`].
    fn euler(&mut self, t_end: f64) -> Status {
        let s = self.put_state(self.t);
        if s != Status::Ok {
            return s;
        }
        let s = self.inst.get_derivatives(&mut self.x);
        if s != Status::Ok {
            return s;
        }
        let dt = t_end - self.t;
        for ((y, &d), &n) in self.y.iter_mut().zip(&self.x).zip(&self.nominal) {
            *y += d * dt / n;
        }
        self.t = t_end;
        self.put_state(t_end)
    }

    fn advance(&mut self, t: f64, h: f64) -> Status {
        if self.mode == Mode::Event {
            let s = self.event_iteration(false);
            if s != Status::Ok {
                return s;
            }
        }
        let t_end = t + h;
        // the loop's point (an FMU time an ulp ahead of it after a time event stays)
        self.t = self.t.max(t);
        // events at one instant in a row (an FMU that keeps asking for the same time event)
        let mut stuck = 0;
        loop {
            let t_before = self.t;
            let (t_stop, timed) = match self.next_event {
                Some(te) if te <= t_end + TINY_SPAN => (te.min(t_end).max(self.t), true),
                _ => (t_end, false),
            };
            let span = t_stop - self.t;
            let (s, stop) = if span <= 0.0 {
                (Status::Ok, Stop::Reached)
            } else if span < TINY_SPAN {
                (self.euler(t_stop), Stop::Reached)
            } else {
                self.integrate(t_stop, true)
            };
            if s != Status::Ok {
                return s;
            }
            let s = match stop {
                Stop::Reached if timed => {
                    self.stats.time_events += 1;
                    let te = self.next_event.unwrap_or(t_stop);
                    self.event_at(te.max(self.t))
                }
                Stop::Reached => return self.put_state(t_end),
                Stop::StateEvent { t_b, .. } => {
                    self.stats.state_events += 1;
                    let s = self.locate(t_b);
                    if s != Status::Ok {
                        return s;
                    }
                    if self.needs_completed {
                        let (mut enter, mut terminate) = (false, false);
                        let s = self
                            .inst
                            .completed_integrator_step(&mut enter, &mut terminate);
                        if s != Status::Ok {
                            return s;
                        }
                        if terminate {
                            self.mode = Mode::Terminated;
                            return Status::Discard;
                        }
                    }
                    self.event_at(self.t)
                }
                Stop::StepEvent(ts) => {
                    self.stats.step_events += 1;
                    self.event_at(ts)
                }
                Stop::Terminate => {
                    self.mode = Mode::Terminated;
                    return Status::Discard;
                }
            };
            if s != Status::Ok {
                return s;
            }
            if self.t >= t_end {
                return Status::Ok;
            }
            stuck = if self.t > t_before { 0 } else { stuck + 1 };
            if stuck >= MAX_EVENT_ITERATIONS {
                return Status::Error;
            }
        }
    }
}

impl<I: MeInstance> Slave for MeSlave<I> {
    fn fmi3(&self) -> bool {
        self.inst.fmi3()
    }

    fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
        self.t = start;
        self.inst.setup_experiment(start, stop)
    }

    fn set_start(&mut self, vr: u32, value: Typed) -> Status {
        self.inst.set_start(vr, value)
    }

    fn enter_initialization_mode(&mut self) -> Status {
        self.mode = Mode::Setup;
        self.inst.enter_initialization_mode()
    }

    fn exit_initialization_mode(&mut self) -> Status {
        let s = self.inst.exit_initialization_mode();
        if s != Status::Ok {
            return s;
        }
        // the FMU is in event mode: the initial event iteration, then continuous time
        self.mode = Mode::Event;
        self.event_iteration(true)
    }

    #[inline]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.inst.get_real(vrs, out)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if self.mode == Mode::Continuous {
            // a continuous input changes at a sample instant: an external event
            let s = self.inst.enter_event_mode();
            if s != Status::Ok {
                return s;
            }
            self.mode = Mode::Event;
            self.stats.input_events += 1;
        }
        self.inst.set_real(vrs, values)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Status {
        match self.mode {
            Mode::Terminated => Status::Discard,
            Mode::Setup => Status::Error,
            _ => self.advance(t, h),
        }
    }

    fn terminate(&mut self) -> Status {
        self.inst.terminate()
    }
}
