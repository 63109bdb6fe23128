//! Initialization and the stepping loop over the N components of a system
//! (docs/system-format.md "The loop over N components"; for the plant and the controller of
//! `systems/quadrotor.json` the calls of docs/scenario-format.md "The loop", in its order).

use crate::links::{Links, Write};
use crate::slave::Call;
use crate::{Algorithm, Clock, Slave, Status, Typed, NREF};

/// A non-OK status (or a non-finite value) that ended the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The component, by its index in the system.
    pub component: usize,
    /// The FMI call with its arguments, in the names of the component's FMI version.
    pub call: String,
    /// Simulation time of the call (the communication point for fmi2DoStep).
    pub time: f64,
    /// "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending" (FMI 3.0:
    /// "fmi3Warning", ...) or "non-finite value".
    pub status: &'static str,
}

impl Failure {
    /// The failure of `call` (its arguments `args`, as `"(...)"`) on component `component`.
    #[cold]
    #[inline(never)]
    pub fn of(
        component: usize,
        fmi3: bool,
        time: f64,
        status: Status,
        call: Call,
        args: std::fmt::Arguments<'_>,
    ) -> Failure {
        Failure {
            component,
            call: format!("{}{args}", call.name(fmi3)),
            time,
            status: status.name(fmi3),
        }
    }
}

/// What to run: the experiment, the algorithm, the start values and the connections.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a> {
    pub algorithm: Algorithm,
    pub clock: Clock,
    /// `start_time`.
    pub start: f64,
    /// stopTime of fmi2SetupExperiment (`start_time + duration`).
    pub stop: f64,
    /// The communication step `step`.
    pub h: f64,
    /// Number of steps N.
    pub steps: u64,
    /// Per component (the system's order; missing ones: none), the start values set before
    /// fmi2EnterInitializationMode, in order.
    pub starts: &'a [Vec<(u32, Typed)>],
    /// The system's connections resolved against the slaves' variables.
    pub links: &'a Links,
}

/// Whether the run goes on after an observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// End the run here (no failure; every slave is terminated).
    Stop,
}

/// Sees the slaves after initialization (`steps = 0`, `t = start_time`) and after every step
/// (`steps = k + 1`, `t = t_k+1`, after the whole step), with the exchange buffer (the values
/// moved last, at [`Links::outputs`] of each component).
pub trait Observer<S: ?Sized> {
    fn observe(
        &mut self,
        steps: u64,
        t: f64,
        slaves: &mut [&mut S],
        x: &[f64],
    ) -> Result<Flow, Failure>;
}

/// Observes nothing.
impl<S: ?Sized> Observer<S> for () {
    #[inline]
    fn observe(&mut self, _: u64, _: f64, _: &mut [&mut S], _: &[f64]) -> Result<Flow, Failure> {
        Ok(Flow::Continue)
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Steps completed.
    pub steps: u64,
    /// The call that ended the run early, if one did (fmi2Terminate included).
    pub failure: Option<Failure>,
    /// The exchange buffer: the values moved last ([`Links::outputs`]).
    pub exchange: Vec<f64>,
}

/// Check one call of slave `$i`; the description is built only when it failed.
macro_rules! call {
    ($slaves:expr, $i:expr, $time:expr, $res:expr, $call:expr, $($args:tt)+) => {
        match $res {
            Status::Ok => {}
            st => {
                let fmi3 = $slaves[$i].fmi3();
                return Err(Failure::of($i, fmi3, $time, st, $call, format_args!($($args)+)));
            }
        }
    };
}

#[cold]
#[inline(never)]
fn non_finite(i: usize, fmi3: bool, time: f64, buf: &[f64], names: &[String]) -> Failure {
    let joined = names.join(" ");
    let bad: Vec<String> = names
        .iter()
        .zip(buf)
        .filter(|(_, x)| !x.is_finite())
        .map(|(n, x)| format!("{n} = {x}"))
        .collect();
    Failure {
        component: i,
        call: format!(
            "{}({joined}) gave non-finite {}",
            Call::GetReal.name(fmi3),
            bad.join(", ")
        ),
        time,
        status: "non-finite value",
    }
}

const IN_INIT: &str = ", in initialization mode";

/// Every value finite: no exponent of all ones (infinity, NaN). Branch-free over the bits (an
/// integer OR that the compiler vectorizes): `(bits & EXP) + 2^52` reaches bit 63 only for
/// the exponent 0x7ff. (Also the Rust master's check of each recorded row.)
#[inline(always)]
pub fn all_finite(v: &[f64]) -> bool {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    const ONE: u64 = 0x0010_0000_0000_0000;
    v.iter()
        .fold(0u64, |bad, x| bad | ((x.to_bits() & EXP) + ONE))
        >> 63
        == 0
}

/// Read component `i`'s driving outputs into the buffer (one get_real), checked finite; in
/// step mode with its extra reads ([`Links::with_extra_reads`]; not checked here).
#[inline(always)]
fn read<S: Slave + ?Sized>(
    slaves: &mut [&mut S],
    links: &Links,
    i: usize,
    x: &mut [f64],
    t: f64,
    init: bool,
) -> Result<(), Failure> {
    let r = &links.reads[i];
    let n = if init { r.conn } else { r.vrs.len() };
    if n == 0 {
        return Ok(());
    }
    let out = &mut x[r.at..r.at + n];
    call!(
        slaves,
        i,
        t,
        slaves[i].get_real(&r.vrs[..n], out),
        Call::GetReal,
        "({}{})",
        if init {
            r.names[..n].join(" ")
        } else {
            r.joined.clone()
        },
        if init { IN_INIT } else { "" }
    );
    let conn = &out[..r.conn];
    if !all_finite(conn) {
        let names = &r.names[..r.conn];
        return Err(non_finite(i, slaves[i].fmi3(), t, conn, names));
    }
    Ok(())
}

/// Set one write's inputs from the buffer (one set_real).
#[inline(always)]
fn write<S: Slave + ?Sized>(
    slaves: &mut [&mut S],
    w: &Write,
    x: &[f64],
    scratch: &mut [f64],
    t: f64,
    init: bool,
) -> Result<(), Failure> {
    let n = w.vrs.len();
    let vals: &[f64] = match w.run {
        Some(a) => &x[a..a + n],
        None => {
            let vals = &mut scratch[..n];
            for (v, &k) in vals.iter_mut().zip(&w.src) {
                *v = x[k];
            }
            vals
        }
    };
    call!(
        slaves,
        w.target,
        t,
        slaves[w.target].set_real(&w.vrs, vals),
        Call::SetReal,
        "({} = {:?}{})",
        w.names,
        vals,
        if init { IN_INIT } else { "" }
    );
    Ok(())
}

/// Set the reference at `at` into the reference inputs (if the system has them).
#[inline(always)]
fn set_reference<S: Slave + ?Sized, R: Fn(f64) -> [f64; NREF]>(
    slaves: &mut [&mut S],
    links: &Links,
    f: &R,
    at: f64,
    t: f64,
) -> Result<(), Failure> {
    if let Some(r) = &links.reference {
        let v = f(at);
        call!(
            slaves,
            r.component,
            t,
            slaves[r.component].set_real(&r.vrs, &v),
            Call::SetReal,
            "({} = {v:?})",
            r.names
        );
    }
    Ok(())
}

/// Run the loop on the instantiated slaves of a system (one per component, in the system's
/// order): setup, start values, initialization, `steps` steps, fmi2Terminate of each.
/// `reference` (an external reference `[x, y, z, psi]` of `t`) is set into the system's
/// reference inputs when given: before the reference component's step (Gauss-Seidel: at
/// the nominal `t_k+1`; Jacobi: at `t_k`), and at `start_time` in initialization. A non-OK
/// status, a non-finite value read, or an observer's error ends the run and is the outcome's
/// failure. The buffers are allocated here, before initialization; no allocation and no
/// formatting per step unless a failure ends the run. Never inlined: `scripts/campaign_cost.sh`
/// counts the instructions inside it (by its name), whatever the build's inlining.
#[inline(never)]
pub fn run<S, R, O>(
    setup: &Setup<'_>,
    slaves: &mut [&mut S],
    reference: Option<R>,
    observer: &mut O,
) -> Outcome
where
    S: Slave + ?Sized,
    R: Fn(f64) -> [f64; NREF],
    O: Observer<S>,
{
    let links = setup.links;
    assert_eq!(
        slaves.len(),
        links.components(),
        "cosim::run: one slave per component of the system"
    );
    let mut steps = 0u64;
    let mut x = vec![0.0; links.len];
    let mut scratch = vec![0.0; links.widest];
    let r = stepping(
        setup,
        slaves,
        reference.as_ref(),
        observer,
        &mut steps,
        &mut x,
        &mut scratch,
    );
    let failure = match r {
        Ok(()) => {
            // the end of the last step (as the master reported it before the clock existed)
            let t_end = if steps == setup.steps {
                setup.start + setup.steps as f64 * setup.h
            } else {
                setup.clock.point(setup.start, setup.h, steps)
            };
            let mut first = None;
            for (i, s) in slaves.iter_mut().enumerate() {
                let st = s.terminate();
                if st != Status::Ok && first.is_none() {
                    first = Some(Failure::of(
                        i,
                        s.fmi3(),
                        t_end,
                        st,
                        Call::Terminate,
                        format_args!("()"),
                    ));
                }
            }
            first
        }
        Err(f) => Some(f),
    };
    Outcome {
        steps,
        failure,
        exchange: x,
    }
}

#[allow(clippy::too_many_arguments)] // the loop's state, borrowed separately
#[allow(clippy::needless_range_loop)] // `i` is the component (its failures name it)
#[inline(always)]
fn stepping<S, R, O>(
    setup: &Setup<'_>,
    slaves: &mut [&mut S],
    reference: Option<&R>,
    observer: &mut O,
    steps: &mut u64,
    x: &mut [f64],
    scratch: &mut [f64],
) -> Result<(), Failure>
where
    S: Slave + ?Sized,
    R: Fn(f64) -> [f64; NREF],
    O: Observer<S>,
{
    let (start, h, stop) = (setup.start, setup.h, setup.stop);
    let links = setup.links;
    let n = slaves.len();
    let ref_at = reference.and(links.reference.as_ref().map(|r| r.component));

    // setup and start values
    for i in 0..n {
        call!(slaves, i, start, slaves[i].setup_experiment(start, stop), Call::SetupExperiment,
            "(toleranceDefined = false, startTime = {start}, stopTimeDefined = true, stopTime = {stop})");
    }
    for i in 0..n {
        for &(vr, v) in setup.starts.get(i).map_or(&[][..], Vec::as_slice) {
            call!(
                slaves,
                i,
                start,
                slaves[i].set_start(vr, v),
                Call::Set,
                " (vr = {vr}, value = {v:?})"
            );
        }
    }
    // 1.
    for i in 0..n {
        call!(
            slaves,
            i,
            start,
            slaves[i].enter_initialization_mode(),
            Call::EnterInitializationMode,
            "()"
        );
    }
    // 2. in order: the reference, then the outputs that drive a later component
    for i in 0..n {
        if let (Some(f), true) = (reference, ref_at == Some(i)) {
            set_reference(slaves, links, f, start, start)?;
        }
        if links.after[i].iter().any(|w| w.target > i) {
            read(slaves, links, i, x, start, true)?;
            for w in links.after[i].iter().filter(|w| w.target > i) {
                write(slaves, w, x, scratch, start, true)?;
            }
        }
    }
    // 3.
    for i in 0..n {
        call!(
            slaves,
            i,
            start,
            slaves[i].exit_initialization_mode(),
            Call::ExitInitializationMode,
            "()"
        );
    }
    // 4. the outputs that drive the component itself or an earlier one
    for i in 0..n {
        if links.after[i].iter().any(|w| w.target <= i) {
            read(slaves, links, i, x, start, false)?;
            for w in links.after[i].iter().filter(|w| w.target <= i) {
                write(slaves, w, x, scratch, start, false)?;
            }
        }
    }
    // 5.
    if observer.observe(0, start, slaves, x)? == Flow::Stop {
        return Ok(());
    }

    let mut t1 = start;
    for k in 0..setup.steps {
        let t = t1;
        t1 = setup.clock.next(start, h, k, t);
        // the external reference is a function of the nominal points `start + k h`, whatever
        // the clock (so every clock of one grid sets the same reference values)
        let (nominal, nominal1) = (start + k as f64 * h, start + (k + 1) as f64 * h);
        let h = setup.clock.step(start, h, k);
        match setup.algorithm {
            Algorithm::GaussSeidel => {
                for i in 0..n {
                    if let (Some(f), true) = (reference, ref_at == Some(i)) {
                        set_reference(slaves, links, f, nominal1, t1)?;
                    }
                    call!(slaves, i, t, slaves[i].do_step(t, h), Call::DoStep,
                        "(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                    if !links.reads[i].vrs.is_empty() {
                        read(slaves, links, i, x, t1, false)?;
                        for w in &links.after[i] {
                            write(slaves, w, x, scratch, t1, false)?;
                        }
                    }
                }
            }
            Algorithm::Jacobi => {
                for i in 0..n {
                    read(slaves, links, i, x, t, false)?;
                }
                for w in &links.jacobi {
                    write(slaves, w, x, scratch, t, false)?;
                }
                if let Some(f) = reference {
                    set_reference(slaves, links, f, nominal, t)?;
                }
                for i in 0..n {
                    call!(slaves, i, t, slaves[i].do_step(t, h), Call::DoStep,
                        "(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                }
            }
        }
        *steps = k + 1;
        if observer.observe(k + 1, t1, slaves, x)? == Flow::Stop {
            return Ok(());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! The loop's calls, in order, against docs/system-format.md and docs/scenario-format.md
    //! ("The loop"), with mock slaves whose outputs are their own time (so a value tells when
    //! it was read).

    use super::*;
    use crate::links::{Causality, Port, VarType};
    use crate::System;
    use std::cell::RefCell;
    use std::rc::Rc;

    type Trace = Rc<RefCell<Vec<String>>>;

    struct Mock {
        name: &'static str,
        trace: Trace,
        t: f64,
        /// Outputs are NaN from this time on.
        nan_from: f64,
        fmi3: bool,
        /// do_step returns this from this time on.
        fail_from: f64,
    }

    impl Mock {
        fn log(&self, s: String) {
            self.trace.borrow_mut().push(format!("{}.{s}", self.name));
        }
    }

    impl Slave for Mock {
        fn fmi3(&self) -> bool {
            self.fmi3
        }
        fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
            self.t = start;
            self.log(format!("setup({start}, {stop})"));
            Status::Ok
        }
        fn set_start(&mut self, vr: u32, value: Typed) -> Status {
            self.log(format!("start({vr}, {value:?})"));
            Status::Ok
        }
        fn enter_initialization_mode(&mut self) -> Status {
            self.log("enter".into());
            Status::Ok
        }
        fn exit_initialization_mode(&mut self) -> Status {
            self.log("exit".into());
            Status::Ok
        }
        fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
            let v = if self.t >= self.nan_from {
                f64::NAN
            } else {
                self.t
            };
            out.fill(v);
            self.log(format!("get{}", vrs.len()));
            Status::Ok
        }
        fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
            self.log(format!("set{}({})", vrs.len(), values[0]));
            Status::Ok
        }
        fn do_step(&mut self, t: f64, h: f64) -> Status {
            self.log(format!("step({t}, {h})"));
            if t >= self.fail_from {
                return Status::Discard;
            }
            self.t = t + h;
            Status::Ok
        }
        fn terminate(&mut self) -> Status {
            self.log("terminate".into());
            Status::Ok
        }
    }

    /// Every name is a Real of the causality its connection needs (inputs: `u*`, `r*`).
    fn links_of(text: &str) -> Links {
        let s = System::from_json_str(text, "test.json", None).unwrap();
        Links::resolve(&s, |_, name| {
            Some(Port {
                vr: 0,
                causality: if name.starts_with('u') || name.starts_with('r') {
                    Causality::Input
                } else {
                    Causality::Output
                },
                ty: VarType::Real,
            })
        })
        .unwrap()
    }

    /// The quadrotor's shape: p drives 12 inputs of c, c drives 4 of p, 4 reference inputs.
    fn pair() -> Links {
        let mut conns: Vec<String> = (0..12)
            .map(|k| format!("[\"p.y{k}\", \"c.u{k}\"]"))
            .collect();
        conns.extend((0..4).map(|k| format!("[\"c.w{k}\", \"p.u{k}\"]")));
        links_of(&format!(
            r#"{{"components": [{{"name": "p", "model": "P"}}, {{"name": "c", "model": "C"}}],
                "connections": [{}],
                "reference": {{"inputs": ["c.r1", "c.r2", "c.r3", "c.r4"]}}}}"#,
            conns.join(", ")
        ))
    }

    /// Gauss-Seidel over `links`, `steps` steps of `h` from `start`, no start values.
    fn plain_setup(links: &Links, clock: Clock, start: f64, h: f64, steps: u64) -> Setup<'_> {
        Setup {
            algorithm: Algorithm::GaussSeidel,
            clock,
            start,
            stop: start + h * steps as f64,
            h,
            steps,
            starts: &[],
            links,
        }
    }

    fn mock(name: &'static str, trace: &Trace, nan_from: f64) -> Mock {
        Mock {
            name,
            trace: trace.clone(),
            t: f64::NAN,
            nan_from,
            fmi3: false,
            fail_from: f64::INFINITY,
        }
    }

    fn fly(algorithm: Algorithm, nan_from: f64) -> (Outcome, Vec<String>) {
        let trace = Trace::default();
        let (mut p, mut c) = (mock("p", &trace, nan_from), mock("c", &trace, nan_from));
        let links = pair();
        let starts = [vec![(7, Typed::Real(2.0))], vec![(9, Typed::Integer(2))]];
        let setup = Setup {
            algorithm,
            clock: Clock::Exact,
            start: 0.0,
            stop: 1.0,
            h: 0.5,
            steps: 2,
            starts: &starts,
            links: &links,
        };
        // the reference's value is its time: it tells when it was evaluated
        let mut slaves: [&mut dyn Slave; 2] = [&mut p, &mut c];
        let o = run(&setup, &mut slaves, Some(|t: f64| [t; NREF]), &mut ());
        let v = trace.borrow().clone();
        (o, v)
    }

    fn expected(init: &str, steps: &[&str], last: &str) -> Vec<String> {
        let mut v: Vec<String> = init.split_whitespace().map(str::to_owned).collect();
        for s in steps {
            v.extend(s.split_whitespace().map(str::to_owned));
        }
        v.extend(last.split_whitespace().map(str::to_owned));
        v
    }

    const INIT: &str = "p.setup(0,1) c.setup(0,1) p.start(7,Real(2.0)) c.start(9,Integer(2)) \
        p.enter c.enter p.get12 c.set12(0) c.set4(0) p.exit c.exit c.get4 p.set4(0)";

    fn squash(v: Vec<String>) -> Vec<String> {
        v.into_iter().map(|s| s.replace(", ", ",")).collect()
    }

    #[test]
    fn gauss_seidel_plant_first_with_the_new_outputs() {
        let (o, trace) = fly(Algorithm::GaussSeidel, f64::INFINITY);
        assert_eq!(o.steps, 2);
        assert_eq!(o.failure, None);
        // values read after a step are at t_k+1; the reference is set at t_k+1
        let want = expected(
            INIT,
            &[
                "p.step(0,0.5) p.get12 c.set12(0.5) c.set4(0.5) c.step(0,0.5) c.get4 p.set4(0.5)",
                "p.step(0.5,0.5) p.get12 c.set12(1) c.set4(1) c.step(0.5,0.5) c.get4 p.set4(1)",
            ],
            "p.terminate c.terminate",
        );
        assert_eq!(squash(trace), want);
        assert_eq!(o.exchange, [1.0; 16]);
    }

    #[test]
    fn jacobi_every_component_from_the_outputs_at_t_k() {
        let (o, trace) = fly(Algorithm::Jacobi, f64::INFINITY);
        assert_eq!((o.steps, o.failure), (2, None));
        let want = expected(
            INIT,
            &[
                "p.get12 c.get4 c.set12(0) p.set4(0) c.set4(0) p.step(0,0.5) c.step(0,0.5)",
                "p.get12 c.get4 c.set12(0.5) p.set4(0.5) c.set4(0.5) p.step(0.5,0.5) c.step(0.5,0.5)",
            ],
            "p.terminate c.terminate",
        );
        assert_eq!(squash(trace), want);
    }

    /// Three components, as systems/quadrotor_wind.json: w drives p, p drives w (back) and c,
    /// c drives p (back); c takes the reference.
    fn three(algorithm: Algorithm) -> Vec<String> {
        let trace = Trace::default();
        let links = links_of(
            r#"{"components": [{"name": "w", "model": "W"}, {"name": "p", "model": "P"},
                               {"name": "c", "model": "C"}],
                "connections": [["w.y1", "p.uw1"], ["w.y2", "p.uw2"], ["p.z", "w.uz"],
                                ["p.m1", "c.u1"], ["p.m2", "c.u2"], ["p.m3", "c.u3"],
                                ["c.o1", "p.uo1"]],
                "reference": {"inputs": ["c.r1", "c.r2", "c.r3", "c.r4"]}}"#,
        );
        assert_eq!(links.len(), 2 + 4 + 1);
        assert_eq!(links.outputs(1), 2..6);
        assert_eq!(links.index_of(1, "m2"), Some(4));
        let (mut w, mut p, mut c) = (
            mock("w", &trace, f64::INFINITY),
            mock("p", &trace, f64::INFINITY),
            mock("c", &trace, f64::INFINITY),
        );
        let setup = Setup {
            algorithm,
            clock: Clock::Exact,
            start: 0.0,
            stop: 0.5,
            h: 0.5,
            steps: 1,
            starts: &[],
            links: &links,
        };
        let mut slaves: [&mut dyn Slave; 3] = [&mut w, &mut p, &mut c];
        let o = run(&setup, &mut slaves, Some(|t: f64| [t; NREF]), &mut ());
        assert_eq!(o.failure, None);
        let v = trace.borrow().clone();
        squash(v)
    }

    #[test]
    fn three_components_in_the_order_of_the_system() {
        let init = "w.setup(0,0.5) p.setup(0,0.5) c.setup(0,0.5) w.enter p.enter c.enter \
            w.get2 p.set2(0) p.get4 c.set3(0) c.set4(0) w.exit p.exit c.exit \
            p.get4 w.set1(0) c.get1 p.set1(0)";
        assert_eq!(
            three(Algorithm::GaussSeidel),
            expected(
                init,
                &["w.step(0,0.5) w.get2 p.set2(0.5) p.step(0,0.5) p.get4 w.set1(0.5) c.set3(0.5) \
                   c.set4(0.5) c.step(0,0.5) c.get1 p.set1(0.5)"],
                "w.terminate p.terminate c.terminate",
            )
        );
        // one set per driven component, in the order of their first connection
        assert_eq!(
            three(Algorithm::Jacobi),
            expected(
                init,
                &[
                    "w.get2 p.get4 c.get1 p.set3(0) w.set1(0) c.set3(0) c.set4(0) \
                   w.step(0,0.5) p.step(0,0.5) c.step(0,0.5)"
                ],
                "w.terminate p.terminate c.terminate",
            )
        );
    }

    /// Extra reads come with the driving outputs in the same get_real after each step (not in
    /// initialization), and are not checked finite by the loop (the observer sees them).
    #[test]
    fn extra_reads_come_with_the_read_after_each_step() {
        let trace = Trace::default();
        let (mut p, mut c) = (
            mock("p", &trace, f64::INFINITY),
            mock("c", &trace, f64::INFINITY),
        );
        let links = pair().with_extra_reads(&[
            vec![(50, "e0".into())],
            vec![(40, "e1".into()), (41, "e2".into())],
        ]);
        let setup = plain_setup(&links, Clock::Exact, 0.0, 0.5, 1);
        struct Seen(Vec<Vec<f64>>);
        impl<S: ?Sized> Observer<S> for Seen {
            fn observe(
                &mut self,
                _: u64,
                _: f64,
                _: &mut [&mut S],
                x: &[f64],
            ) -> Result<Flow, Failure> {
                self.0.push(x.to_vec());
                Ok(Flow::Continue)
            }
        }
        let mut seen = Seen(vec![]);
        // every output is its component's time
        let mut slaves: [&mut dyn Slave; 2] = [&mut p, &mut c];
        let o = run(
            &setup,
            &mut slaves,
            None::<fn(f64) -> [f64; NREF]>,
            &mut seen,
        );
        assert_eq!(o.failure, None);
        let trace = squash(trace.borrow().clone());
        // initialization mode: p's driving outputs only; after it (step mode) with the extras
        let want =
            "p.setup(0,0.5) c.setup(0,0.5) p.enter c.enter p.get12 c.set12(0) p.exit c.exit \
            c.get6 p.set4(0) p.step(0,0.5) p.get13 c.set12(0.5) c.step(0,0.5) c.get6 p.set4(0.5) \
            p.terminate c.terminate";
        assert_eq!(trace, want.split_whitespace().collect::<Vec<_>>());
        assert_eq!((links.extras(0), links.extras(1)), (12..13, 17..19));
        assert_eq!(seen.0[1][17..19], [0.5, 0.5]);
        assert_eq!(o.exchange.len(), 19);
        // the loop checks and names only the driving outputs (the extras are the observer's)
        let trace = Trace::default();
        let (mut p, mut c) = (mock("p", &trace, f64::INFINITY), mock("c", &trace, 0.5));
        let mut slaves: [&mut dyn Slave; 2] = [&mut p, &mut c];
        let o = run(&setup, &mut slaves, None::<fn(f64) -> [f64; NREF]>, &mut ());
        let f = o.failure.expect("c's outputs are NaN from t = 0.5");
        assert!(
            f.call.starts_with("fmi2GetReal(w0 w1 w2 w3) gave"),
            "{}",
            f.call
        );
    }

    #[test]
    fn all_finite_is_is_finite_of_every_value() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for a in special {
            for b in special {
                let v = [1.0, a, 2.0, b, 3.0];
                assert_eq!(all_finite(&v), a.is_finite() && b.is_finite(), "{a} {b}");
            }
        }
        assert!(all_finite(&[]));
    }

    #[test]
    fn a_non_finite_value_ends_the_run_without_terminate() {
        let (o, trace) = fly(Algorithm::GaussSeidel, 1.0);
        // step 0 done; step 1's plant outputs (at t = 1) are NaN
        assert_eq!(o.steps, 1);
        let f = o.failure.expect("a failure");
        assert_eq!(
            (f.component, f.time, f.status),
            (0, 1.0, "non-finite value")
        );
        assert!(
            f.call.starts_with("fmi2GetReal(y0 y1 ") && f.call.contains("gave non-finite y0 = NaN"),
            "{}",
            f.call
        );
        assert!(!trace.iter().any(|s| s.contains("terminate")));
        assert_eq!(trace.last().map(String::as_str), Some("p.get12"));
    }

    #[test]
    fn a_failure_is_told_in_the_names_of_its_fmi_version() {
        for fmi3 in [false, true] {
            let trace = Trace::default();
            let (mut p, mut c) = (
                mock("p", &trace, f64::INFINITY),
                mock("c", &trace, f64::INFINITY),
            );
            c.fmi3 = fmi3;
            c.fail_from = 0.5;
            let links = pair();
            let setup = Setup {
                algorithm: Algorithm::GaussSeidel,
                clock: Clock::Exact,
                start: 0.0,
                stop: 1.0,
                h: 0.5,
                steps: 2,
                starts: &[],
                links: &links,
            };
            let mut slaves: [&mut dyn Slave; 2] = [&mut p, &mut c];
            let o = run(&setup, &mut slaves, None::<fn(f64) -> [f64; NREF]>, &mut ());
            let f = o.failure.expect("a failure");
            let v = if fmi3 { "fmi3" } else { "fmi2" };
            assert_eq!((f.component, f.time, o.steps), (1, 0.5, 1));
            assert_eq!(f.status, if fmi3 { "fmi3Discard" } else { "fmi2Discard" });
            assert_eq!(
                f.call,
                format!(
                    "{v}DoStep(currentCommunicationPoint = 0.5, communicationStepSize = 0.5, \
                     noSetFMUStatePriorToCurrentPoint = true)"
                )
            );
        }
        assert_eq!(
            Call::SetupExperiment.name(true),
            "fmi3EnterInitializationMode"
        );
        assert_eq!(Call::GetReal.name(true), "fmi3GetFloat64");
        assert_eq!(Call::GetInteger.name(true), "fmi3GetInt32");
        assert_eq!(Call::Set.name(false), "fmi2Set");
    }

    #[test]
    fn an_observer_sees_every_point_and_can_stop() {
        struct Stop(Vec<(u64, f64, usize)>);
        impl<S: ?Sized> Observer<S> for Stop {
            fn observe(
                &mut self,
                steps: u64,
                t: f64,
                slaves: &mut [&mut S],
                _: &[f64],
            ) -> Result<Flow, Failure> {
                self.0.push((steps, t, slaves.len()));
                Ok(if steps == 1 {
                    Flow::Stop
                } else {
                    Flow::Continue
                })
            }
        }
        let trace = Trace::default();
        let (mut p, mut c) = (
            mock("p", &trace, f64::INFINITY),
            mock("c", &trace, f64::INFINITY),
        );
        let links = pair();
        let setup = plain_setup(&links, Clock::Nanoseconds, 0.25, 0.25, 3);
        let mut obs = Stop(vec![]);
        let mut slaves: [&mut dyn Slave; 2] = [&mut p, &mut c];
        let o = run(
            &setup,
            &mut slaves,
            None::<fn(f64) -> [f64; NREF]>,
            &mut obs,
        );
        assert_eq!(obs.0, [(0, 0.25, 2), (1, 0.5, 2)]);
        assert_eq!((o.steps, o.failure), (1, None));
        let trace = trace.borrow();
        assert_eq!(trace[trace.len() - 2..], ["p.terminate", "c.terminate"]);
        // no reference inputs set without a reference
        assert!(!trace.iter().any(|s| s.starts_with("c.set4")));
    }
}
