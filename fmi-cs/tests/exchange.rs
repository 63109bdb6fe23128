//! Model Exchange through the layer: a bouncing ball (`h' = v`, `v' = -g + u`, a state event at
//! `h = 0` with restitution `e`, a time event every `tick` seconds) flown through the FMI 2.0
//! and FMI 3.0 C entry points by a small event-locating integrator written here, checked
//! against the closed-form bounce times; every Model Exchange function refused outside its
//! states, on a co-simulation instance, and with wrong array lengths or non-finite states.

mod common;

use common::{callbacks, cstr, Messages, ERROR, OK};
use fmi_cs::sys::*;
use fmi_cs::{
    Capabilities, EventUpdate, Log, LogCategory, Model, ModelError, ModelInfo, StepEnd, Values, Var,
};
use serde::{Deserialize, Serialize};

mod vr {
    pub const G: u32 = 0;
    pub const E: u32 = 1;
    pub const U: u32 = 2;
    pub const H: u32 = 3;
    pub const V: u32 = 4;
    pub const DER_H: u32 = 5;
    pub const DER_V: u32 = 6;
    pub const H0: u32 = 7;
    pub const TICKS: u32 = 8;
    pub const EVENT_H: u32 = 9;
    pub const TICK: u32 = 10;
}

const VARS: &[Var] = &[
    Var::param(vr::G, "g", 9.81, "m/s2", "gravity"),
    Var::param(vr::E, "e", 0.5, "1", "restitution").tunable(),
    Var::input(vr::U, "u", 0.0, "m/s2", "extra acceleration"),
    Var::output(vr::H, "h", "m", "height (state)"),
    Var::output(vr::V, "v", "m/s", "velocity (state)"),
    Var::derivative(vr::DER_H, "der(h)", vr::H, "m/s", "dh/dt").depends(&[vr::V]),
    Var::derivative(vr::DER_V, "der(v)", vr::V, "m/s2", "dv/dt").depends(&[vr::U]),
    Var::param(vr::H0, "h0", 1.0, "m", "initial height"),
    Var {
        variability: fmi_cs::Variability::Discrete,
        ..Var::output(vr::TICKS, "ticks", "1", "time events so far")
    },
    Var::event_indicator(vr::EVENT_H, "event_h", "h: the bounce"),
    Var::param(vr::TICK, "tick", 0.25, "s", "time-event period"),
];

#[derive(Clone, Serialize, Deserialize, PartialEq, Debug)]
struct Ball {
    h: f64,
    v: f64,
    ticks: u64,
    t0: f64,
}

impl Ball {
    fn outputs(&self, v: &mut Values) {
        v.set_real(vr::H, self.h);
        v.set_real(vr::V, self.v);
        v.set_real(vr::TICKS, self.ticks as f64);
    }
    fn next_tick(&self, v: &Values) -> f64 {
        self.t0 + (self.ticks + 1) as f64 * v.real(vr::TICK)
    }
}

impl Model for Ball {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Ball",
        model_identifier: "Ball",
        description: "bouncing ball",
        author: "tests",
        version: "1",
        enum_types: &[],
        log_categories: &[LogCategory {
            name: "logEvents",
            description: "events",
        }],
        default_start_time: 0.0,
        default_stop_time: 3.0,
        default_step_size: 0.01,
        documentation_html: "<p>ball</p>",
    };
    const VARIABLES: &'static [Var] = VARS;
    const CAPABILITIES: Capabilities = Capabilities {
        model_exchange: true,
        ..Capabilities::NONE
    };
    fn guid_cell() -> &'static fmi_cs::xml::GuidCells {
        fmi_cs::guid_cell!()
    }
    fn new() -> Self {
        Ball {
            h: 0.0,
            v: 0.0,
            ticks: 0,
            t0: 0.0,
        }
    }
    fn initialize(&mut self, v: &mut Values, t0: f64, _: &mut Log) -> Result<(), ModelError> {
        *self = Ball {
            h: v.real(vr::H0),
            v: 0.0,
            ticks: 0,
            t0,
        };
        self.outputs(v);
        Ok(())
    }
    /// Co-Simulation from the Model Exchange side: the layer's fixed-step RK4 with events.
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        fmi_cs::continuous::rk4_step(self, v, t, h, 1e-4, 2, 1, log)
    }
    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&[self.h, self.v]);
    }
    fn set_continuous_states(&mut self, x: &[f64]) {
        (self.h, self.v) = (x[0], x[1]);
    }
    fn nominals(&self, n: &mut [f64]) {
        n.copy_from_slice(&[1.0, 10.0]);
    }
    fn derivatives(&mut self, v: &Values, _: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        dx.copy_from_slice(&[self.v, -v.real(vr::G) + v.real(vr::U)]);
        Ok(())
    }
    fn event_indicators(&mut self, _: &Values, _: f64, z: &mut [f64]) -> Result<(), ModelError> {
        z[0] = self.h;
        Ok(())
    }
    fn continuous_outputs(&mut self, v: &mut Values, _: f64) -> Result<(), ModelError> {
        self.outputs(v);
        Ok(())
    }
    fn event_update(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<EventUpdate, ModelError> {
        let mut u = EventUpdate::default();
        if self.h <= 1e-12 && self.v < 0.0 {
            self.h = 0.0;
            self.v *= -v.real(vr::E);
            u.values_changed = true;
            log.event("logEvents", format_args!("bounce at t = {t}"));
        }
        while t >= self.next_tick(v) - 1e-12 {
            self.ticks += 1;
        }
        u.next_event_time = Some(self.next_tick(v));
        self.outputs(v);
        Ok(u)
    }
    fn completed_integrator_step(
        &mut self,
        _: &mut Values,
        _: f64,
        _: &mut Log,
    ) -> Result<StepEnd, ModelError> {
        Ok(StepEnd {
            terminate_simulation: self.v.abs() > 1e3,
            ..StepEnd::default()
        })
    }
}

fmi_cs::export_fmi2!(Ball);

fn instantiate_me(msgs: &Messages) -> fmi2Component {
    let cb = callbacks(msgs);
    let (name, g) = (cstr("ball"), cstr(fmi_cs::xml::guid::<Ball>()));
    // SAFETY: valid arguments.
    unsafe {
        fmi_cs::abi::instantiate::<Ball>(
            name.as_ptr(),
            fmi2Type_fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    }
}

/// The ball as an ME master flies it: RK4 steps of `dt`, a state event located by bisection
/// on the event indicator, time events hit exactly. Returns the bounce times.
fn fly(c: fmi2Component, t_end: f64, dt: f64) -> (Vec<f64>, f64) {
    use fmi_cs::abi;
    let mut bounces = Vec::new();
    // SAFETY: c is a live ME instance of Ball; all arrays sized 2 / 1.
    unsafe {
        assert_eq!(abi::setup_experiment::<Ball>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Ball>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<Ball>(c), OK);
        let mut info = fmi2EventInfo::default();
        assert_eq!(abi::new_discrete_states::<Ball>(c, &mut info), OK);
        assert_eq!(info.nextEventTimeDefined, 1);
        assert_eq!(abi::enter_continuous_time_mode::<Ball>(c), OK);
        let mut t = 0.0;
        let mut x = [0.0; 2];
        let mut z = [0.0; 1];
        assert_eq!(abi::get_continuous_states::<Ball>(c, x.as_mut_ptr(), 2), OK);
        assert_eq!(abi::get_event_indicators::<Ball>(c, z.as_mut_ptr(), 1), OK);
        let f = |x: &[f64; 2], t: f64| -> [f64; 2] {
            let mut dx = [0.0; 2];
            assert_eq!(abi::set_time::<Ball>(c, t), OK);
            assert_eq!(abi::set_continuous_states::<Ball>(c, x.as_ptr(), 2), OK);
            assert_eq!(abi::get_derivatives::<Ball>(c, dx.as_mut_ptr(), 2), OK);
            dx
        };
        let rk4 = |x: &[f64; 2], t: f64, h: f64| -> [f64; 2] {
            let k1 = f(x, t);
            let a = |k: &[f64; 2], s: f64| [x[0] + s * k[0], x[1] + s * k[1]];
            let k2 = f(&a(&k1, h / 2.0), t + h / 2.0);
            let k3 = f(&a(&k2, h / 2.0), t + h / 2.0);
            let k4 = f(&a(&k3, h), t + h);
            [
                x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            ]
        };
        let indicator = |x: &[f64; 2], t: f64| -> f64 {
            let mut z = [0.0];
            assert_eq!(abi::set_time::<Ball>(c, t), OK);
            assert_eq!(abi::set_continuous_states::<Ball>(c, x.as_ptr(), 2), OK);
            assert_eq!(abi::get_event_indicators::<Ball>(c, z.as_mut_ptr(), 1), OK);
            z[0]
        };
        let mut next_time_event = info.nextEventTime;
        while t < t_end - 1e-12 {
            let h = dt.min(next_time_event - t).min(t_end - t);
            let mut xn = rk4(&x, t, h);
            let mut tn = t + h;
            let zn = indicator(&xn, tn);
            let state_event = z[0] > 0.0 && zn <= 0.0;
            if state_event {
                // bisection on the step's length for the crossing (to 1e-13 s)
                let (mut lo, mut hi) = (0.0, h);
                while hi - lo > 1e-13 {
                    let mid = 0.5 * (lo + hi);
                    if indicator(&rk4(&x, t, mid), t + mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                xn = rk4(&x, t, hi);
                tn = t + hi;
                indicator(&xn, tn);
            }
            let (mut enter, mut term) = (0, 0);
            assert_eq!(
                abi::completed_integrator_step::<Ball>(c, 1, &mut enter, &mut term),
                OK
            );
            assert_eq!(term, 0);
            x = xn;
            t = tn;
            let time_event = (t - next_time_event).abs() < 1e-12;
            if state_event || time_event || enter != 0 {
                assert_eq!(abi::enter_event_mode::<Ball>(c), OK);
                let mut info = fmi2EventInfo::default();
                assert_eq!(abi::new_discrete_states::<Ball>(c, &mut info), OK);
                if state_event {
                    assert_eq!(info.valuesOfContinuousStatesChanged, 1);
                    bounces.push(t);
                }
                next_time_event = info.nextEventTime;
                assert_eq!(abi::enter_continuous_time_mode::<Ball>(c), OK);
                assert_eq!(abi::get_continuous_states::<Ball>(c, x.as_mut_ptr(), 2), OK);
            }
            assert_eq!(abi::get_event_indicators::<Ball>(c, z.as_mut_ptr(), 1), OK);
        }
        let mut ticks = [0.0];
        assert_eq!(
            abi::get_real::<Ball>(c, &vr::TICKS, 1, ticks.as_mut_ptr()),
            OK
        );
        (bounces, ticks[0])
    }
}

/// Bounce times against the closed form: the first at sqrt(2 h0 / g), then each flight
/// 2 e^k v1 / g long (v1 = sqrt(2 g h0)), until t = 1.3 s (the bounces accumulate at
/// 3 sqrt(2 h0 / g) = 1.355 s); a time event every 0.25 s counted.
#[test]
fn the_ball_bounces_when_the_closed_form_says() {
    let msgs = Messages::new();
    let c = instantiate_me(&msgs);
    assert!(!c.is_null(), "{:?}", msgs.all());
    // SAFETY: live instance; no categories.
    assert_eq!(
        unsafe { fmi_cs::abi::set_debug_logging::<Ball>(c, 1, 0, std::ptr::null()) },
        OK
    );
    let (bounces, ticks) = fly(c, 1.3, 1e-3);
    let (g, e, h0) = (9.81_f64, 0.5_f64, 1.0_f64);
    let v1 = (2.0 * g * h0).sqrt();
    let mut expected = vec![(2.0 * h0 / g).sqrt()];
    for k in 1..5 {
        let last = *expected.last().unwrap();
        expected.push(last + 2.0 * e.powi(k) * v1 / g);
    }
    assert_eq!(bounces.len(), 5, "{bounces:?}");
    for (b, x) in bounces.iter().zip(&expected) {
        assert!((b - x).abs() < 1e-9, "bounce at {b}, closed form {x}");
    }
    assert_eq!(ticks, 5.0, "time events at 0.25 .. 1.25 s");
    assert!(msgs.contains("bounce at t = "));
    // SAFETY: live instance.
    unsafe { fmi_cs::abi::free_instance::<Ball>(c) };
}

/// The derivative and event-indicator variables read with fmi2GetReal are what
/// fmi2GetDerivatives and fmi2GetEventIndicators return.
#[test]
fn derivative_and_indicator_variables_are_computed_when_read() {
    use fmi_cs::abi;
    let msgs = Messages::new();
    let c = instantiate_me(&msgs);
    // SAFETY: live instance, arrays sized as passed.
    unsafe {
        abi::setup_experiment::<Ball>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Ball>(c);
        let u = [2.0];
        assert_eq!(abi::set_real::<Ball>(c, &vr::U, 1, u.as_ptr()), OK);
        abi::exit_initialization_mode::<Ball>(c);
        let mut info = fmi2EventInfo::default();
        abi::new_discrete_states::<Ball>(c, &mut info);
        abi::enter_continuous_time_mode::<Ball>(c);
        let x = [0.3, -1.5];
        assert_eq!(abi::set_continuous_states::<Ball>(c, x.as_ptr(), 2), OK);
        let mut dx = [0.0; 2];
        assert_eq!(abi::get_derivatives::<Ball>(c, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx, [-1.5, -9.81 + 2.0]);
        let vrs = [vr::DER_H, vr::DER_V, vr::EVENT_H, vr::H, vr::V];
        let mut out = [0.0; 5];
        assert_eq!(
            abi::get_real::<Ball>(c, vrs.as_ptr(), 5, out.as_mut_ptr()),
            OK
        );
        assert_eq!(out, [-1.5, -9.81 + 2.0, 0.3, 0.3, -1.5]);
        // a continuous input may be set between events; the derivative follows it
        let u = [4.0];
        assert_eq!(abi::set_real::<Ball>(c, &vr::U, 1, u.as_ptr()), OK);
        assert_eq!(
            abi::get_real::<Ball>(c, &vr::DER_V, 1, out.as_mut_ptr()),
            OK
        );
        assert_eq!(out[0], -9.81 + 4.0);
        // a tunable parameter may not: only in event mode
        let e = [0.9];
        assert_eq!(abi::set_real::<Ball>(c, &vr::E, 1, e.as_ptr()), ERROR);
        assert!(msgs.contains("not between events"), "{:?}", msgs.all());
        abi::free_instance::<Ball>(c);
    }
}

/// Where [`reset_to`] drives an ME instance.
#[derive(PartialEq, PartialOrd)]
enum To {
    Init,
    Event,
    Continuous,
}

/// Reset the ME ball `c` and drive it to `to`, every call OK (the initial event iteration on
/// the way to continuous-time mode).
///
/// # Safety
/// `c` is a live ME instance of `Ball`.
unsafe fn reset_to(c: fmi2Component, to: To) {
    use fmi_cs::abi;
    // SAFETY: the caller's contract.
    unsafe {
        assert_eq!(abi::reset::<Ball>(c), OK);
        assert_eq!(abi::setup_experiment::<Ball>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<Ball>(c), OK);
        if to >= To::Event {
            assert_eq!(abi::exit_initialization_mode::<Ball>(c), OK);
        }
        if to >= To::Continuous {
            let mut info = fmi2EventInfo::default();
            assert_eq!(abi::new_discrete_states::<Ball>(c, &mut info), OK);
            assert_eq!(abi::enter_continuous_time_mode::<Ball>(c), OK);
        }
    }
}

/// Each Model Exchange function is refused outside the states the standard allows it in, on
/// a co-simulation instance, with a wrong array length and with a non-finite state, naming
/// the function and the reason.
#[test]
fn model_exchange_functions_follow_the_state_machine() {
    use fmi_cs::abi;
    let msgs = Messages::new();
    let c = instantiate_me(&msgs);
    let mut x = [0.0; 2];
    let mut info = fmi2EventInfo::default();
    // SAFETY: live instances, arrays sized as passed (or deliberately mis-sized).
    unsafe {
        // before initialization: no continuous-time mode, no states to set
        assert_eq!(abi::enter_continuous_time_mode::<Ball>(c), ERROR);
        assert!(msgs.contains("fmi2EnterContinuousTimeMode: not allowed in state Instantiated"));
        abi::reset::<Ball>(c);
        // nominals are allowed from instantiation on (FMI 2.0)
        assert_eq!(
            abi::get_nominals_of_continuous_states::<Ball>(c, x.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(x, [1.0, 10.0]);
        assert_eq!(abi::set_time::<Ball>(c, 1.0), ERROR);
        assert!(msgs.contains("fmi2SetTime: not allowed in state Instantiated"));
        reset_to(c, To::Init);
        // fmi2GetDerivatives is not allowed in initialization mode (FMI 2.0 3.2.3)
        assert_eq!(abi::get_derivatives::<Ball>(c, x.as_mut_ptr(), 2), ERROR);
        reset_to(c, To::Init);
        assert_eq!(abi::get_continuous_states::<Ball>(c, x.as_mut_ptr(), 2), OK);
        assert_eq!(x, [1.0, 0.0]);
        assert_eq!(abi::exit_initialization_mode::<Ball>(c), OK);
        // event mode: no states set, no doStep
        assert_eq!(abi::set_continuous_states::<Ball>(c, x.as_ptr(), 2), ERROR);
        assert!(msgs.contains("fmi2SetContinuousStates: not allowed in state EventMode"));
        reset_to(c, To::Event);
        assert_eq!(abi::do_step::<Ball>(c, 0.0, 0.1, 1), ERROR);
        reset_to(c, To::Event);
        assert_eq!(abi::new_discrete_states::<Ball>(c, &mut info), OK);
        assert_eq!(abi::enter_continuous_time_mode::<Ball>(c), OK);
        // continuous-time mode: wrong lengths, NaN, NULL
        assert_eq!(abi::set_continuous_states::<Ball>(c, x.as_ptr(), 3), ERROR);
        assert!(msgs.contains("fmi2SetContinuousStates: nx = 3, but the model has 2"));
        reset_to(c, To::Continuous);
        let bad = [f64::NAN, 0.0];
        assert_eq!(
            abi::set_continuous_states::<Ball>(c, bad.as_ptr(), 2),
            ERROR
        );
        assert!(msgs.contains("x[0] (h) = NaN is not finite"));
        reset_to(c, To::Continuous);
        assert_eq!(
            abi::get_derivatives::<Ball>(c, std::ptr::null_mut(), 2),
            ERROR
        );
        assert!(msgs.contains("fmi2GetDerivatives: derivatives is NULL but nx = 2"));
        reset_to(c, To::Continuous);
        assert_eq!(abi::new_discrete_states::<Ball>(c, &mut info), ERROR);
        assert!(msgs.contains("fmi2NewDiscreteStates: not allowed in state ContinuousTimeMode"));
        // terminate from continuous-time mode, then only the getters remain
        reset_to(c, To::Continuous);
        assert_eq!(abi::terminate::<Ball>(c), OK);
        assert_eq!(abi::get_derivatives::<Ball>(c, x.as_mut_ptr(), 2), OK);
        assert_eq!(abi::enter_event_mode::<Ball>(c), ERROR);
        abi::free_instance::<Ball>(c);

        // a co-simulation instance refuses every Model Exchange function
        let msgs = Messages::new();
        let cs = common::instantiate_model::<Ball>(&msgs);
        assert!(!cs.is_null());
        assert_eq!(abi::enter_event_mode::<Ball>(cs), ERROR);
        assert!(
            msgs.contains("fmi2EnterEventMode: the instance was instantiated for Co-Simulation")
        );
        abi::free_instance::<Ball>(cs);

        // a co-simulation-only model refuses fmi2ModelExchange at instantiation
        let msgs = Messages::new();
        let cb = callbacks(&msgs);
        let (name, g) = (cstr("toy"), cstr(fmi_cs::xml::guid::<common::Toy>()));
        let toy = abi::instantiate::<common::Toy>(
            name.as_ptr(),
            fmi2Type_fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(toy.is_null());
        assert!(msgs.contains("supports co-simulation (fmi2CoSimulation = 1) only"));
    }
}

/// An FMU state saved in continuous-time mode brings back time, states and mode; a state of
/// a Model Exchange instance is refused by a co-simulation one.
#[test]
fn fmu_state_round_trip_in_continuous_time_mode() {
    use fmi_cs::abi;
    let msgs = Messages::new();
    let c = instantiate_me(&msgs);
    let mut info = fmi2EventInfo::default();
    // SAFETY: live instances; states owned by c.
    unsafe {
        abi::setup_experiment::<Ball>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Ball>(c);
        abi::exit_initialization_mode::<Ball>(c);
        abi::new_discrete_states::<Ball>(c, &mut info);
        abi::enter_continuous_time_mode::<Ball>(c);
        let x = [0.4, -2.0];
        abi::set_time::<Ball>(c, 0.3);
        abi::set_continuous_states::<Ball>(c, x.as_ptr(), 2);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(abi::get_fmu_state::<Ball>(c, &mut s), OK);
        let y = [0.1, 5.0];
        abi::set_time::<Ball>(c, 0.5);
        abi::set_continuous_states::<Ball>(c, y.as_ptr(), 2);
        assert_eq!(abi::set_fmu_state::<Ball>(c, s), OK);
        let mut back = [0.0; 2];
        assert_eq!(
            abi::get_continuous_states::<Ball>(c, back.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(back, x);
        let mut size = 0usize;
        assert_eq!(abi::serialized_fmu_state_size::<Ball>(c, s, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            abi::serialize_fmu_state::<Ball>(c, s, bytes.as_mut_ptr().cast(), size),
            OK
        );

        let msgs2 = Messages::new();
        let cs = common::instantiate_model::<Ball>(&msgs2);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            abi::deserialize_fmu_state::<Ball>(cs, bytes.as_ptr().cast(), size, &mut s2),
            OK
        );
        assert_eq!(abi::set_fmu_state::<Ball>(cs, s2), ERROR);
        assert!(
            msgs2.contains(
                "saved by a Model Exchange instance; this one was instantiated for Co-Simulation"
            ),
            "{:?}",
            msgs2.all()
        );
        abi::free_instance::<Ball>(cs);
        abi::free_instance::<Ball>(c);
    }
}

/// The FMI 2.0 XML of a Model Exchange model: the ModelExchange element, the derivative and
/// reinit attributes, Derivatives with their dependencies, the initial unknowns, the event
/// indicators; FMI 3.0 the same in its form.
#[test]
fn the_model_description_declares_model_exchange() {
    let x2 = fmi_cs::xml::model_description::<Ball>();
    assert!(x2.contains(r#"numberOfEventIndicators="1""#));
    assert!(x2.contains(r#"<ModelExchange modelIdentifier="Ball""#));
    assert!(x2.contains(r#"<Real unit="m/s" derivative="4"/>"#), "{x2}");
    assert!(x2.contains(r#"<Real unit="m" reinit="true"/>"#), "{x2}");
    let ders = x2
        .split("<Derivatives>")
        .nth(1)
        .unwrap()
        .split("</Derivatives>")
        .next()
        .unwrap();
    assert!(ders.contains(r#"<Unknown index="6" dependencies="5" dependenciesKind="dependent"/>"#));
    assert!(ders.contains(r#"<Unknown index="7" dependencies="3" dependenciesKind="dependent"/>"#));
    let init = x2.split("<InitialUnknowns>").nth(1).unwrap();
    for i in [4, 5, 6, 7] {
        assert!(
            init.contains(&format!(r#"<Unknown index="{i}"/>"#)),
            "{init}"
        );
    }
    let x3 = fmi_cs::xml3::model_description::<Ball>();
    assert!(x3.contains(r#"<ModelExchange modelIdentifier="Ball""#));
    assert!(x3.contains(r#"derivative="3""#), "{x3}");
    assert!(x3.contains(r#"<ContinuousStateDerivative valueReference="5" dependencies="4" dependenciesKind="dependent"/>"#));
    assert!(x3.contains(r#"<EventIndicator valueReference="9"/>"#));
    // the controller-like CS-only toy has none of it
    let toy = fmi_cs::xml::model_description::<common::Toy>();
    assert!(!toy.contains("ModelExchange") && toy.contains(r#"numberOfEventIndicators="0""#));
}

/// The FMI 3.0 face: fmi3InstantiateModelExchange, event mode after initialization,
/// fmi3UpdateDiscreteStates, the counts, states and derivatives; a co-simulation instance
/// keeps its event-mode answer.
#[test]
fn fmi3_model_exchange_face() {
    use fmi_cs::abi3;
    use fmi_cs::sys3::*;
    let (name, token) = (
        cstr("ball3"),
        cstr(fmi_cs::xml3::instantiation_token::<Ball>()),
    );
    // SAFETY: valid arguments; no logger (messages go nowhere).
    unsafe {
        let c = abi3::instantiate_model_exchange::<Ball>(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            std::ptr::null_mut(),
            None,
        );
        assert!(!c.is_null());
        let (mut ns, mut ni) = (0usize, 0usize);
        assert_eq!(abi3::exchange::get_number_of::<Ball>(c, false, &mut ns), OK);
        assert_eq!(abi3::exchange::get_number_of::<Ball>(c, true, &mut ni), OK);
        assert_eq!((ns, ni), (2, 1));
        assert_eq!(
            abi3::enter_initialization_mode::<Ball>(c, 0, 0.0, 0.0, 0, 0.0),
            OK
        );
        let mut dx = [0.0; 2];
        // FMI 3.0 allows the derivatives in initialization mode
        assert_eq!(
            abi3::exchange::get_continuous_state_derivatives::<Ball>(c, dx.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(dx, [0.0, -9.81]);
        assert_eq!(abi3::exit_initialization_mode::<Ball>(c), OK);
        let (mut a, mut b, mut d, mut e, mut f, mut next) = (9u8, 9u8, 9u8, 9u8, 9u8, 0.0);
        assert_eq!(
            abi3::exchange::update_discrete_states::<Ball>(
                c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut next
            ),
            OK
        );
        assert_eq!((a, b, f, next), (0, 0, 1, 0.25));
        assert_eq!(abi3::exchange::enter_continuous_time_mode::<Ball>(c), OK);
        // FMI 3.0: fmi3EnterEventMode only from continuous-time mode
        assert_eq!(abi3::exchange::set_time::<Ball>(c, 0.1), OK);
        let x = [0.5, -1.0];
        assert_eq!(
            abi3::exchange::set_continuous_states::<Ball>(c, x.as_ptr(), 2),
            OK
        );
        let mut z = [0.0];
        assert_eq!(
            abi3::exchange::get_event_indicators::<Ball>(c, z.as_mut_ptr(), 1),
            OK
        );
        assert_eq!(z, [0.5]);
        assert_eq!(
            abi3::exchange::set_continuous_states::<Ball>(c, x.as_ptr(), 1),
            ERROR
        );
        abi3::free_instance::<Ball>(c);

        let cs = abi3::instantiate_co_simulation::<Ball>(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            0,
            0,
            0,
            0,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        );
        assert!(!cs.is_null());
        assert_eq!(abi3::exchange::enter_event_mode::<Ball>(cs), ERROR);
        let mut n = 0usize;
        assert_eq!(
            abi3::exchange::get_number_of::<Ball>(cs, false, &mut n),
            ERROR
        );
        abi3::free_instance::<Ball>(cs);
        let _: fmi3Status = OK;
    }
}

/// Co-Simulation built by the layer from the ball's Model Exchange side
/// (`fmi_cs::continuous::rk4_step`, substeps of 0.1 ms, 10 ms communication steps): each
/// bounce located to the substep in which `h` crosses 0: never early, late by at most one
/// substep plus what the earlier late bounces add (a bounce late by `d` starts a flight `2 e d`
/// longer: 0.4 ms for the first three), every tick of the time events counted.
#[test]
fn co_simulation_from_the_model_exchange_side() {
    use fmi_cs::abi;
    let msgs = Messages::new();
    let c = common::instantiate_model::<Ball>(&msgs);
    assert!(!c.is_null());
    // SAFETY: live instance; arrays sized as passed.
    unsafe {
        assert_eq!(
            abi::set_debug_logging::<Ball>(c, 1, 0, std::ptr::null()),
            OK
        );
        abi::setup_experiment::<Ball>(c, 0, 0.0, 0.0, 0, 0.0);
        abi::enter_initialization_mode::<Ball>(c);
        assert_eq!(abi::exit_initialization_mode::<Ball>(c), OK);
        let h = 0.01;
        for k in 0..125 {
            assert_eq!(
                abi::do_step::<Ball>(c, k as f64 * h, h, 1),
                OK,
                "{:?}",
                msgs.all()
            );
        }
        let mut ticks = [0.0];
        assert_eq!(
            abi::get_real::<Ball>(c, &vr::TICKS, 1, ticks.as_mut_ptr()),
            OK
        );
        assert_eq!(ticks[0], 5.0, "time events at 0.25 .. 1.25 s");
        abi::free_instance::<Ball>(c);
    }
    let bounces: Vec<f64> = msgs
        .all()
        .iter()
        .filter_map(|(_, _, m)| m.strip_prefix("bounce at t = ").map(|t| t.parse().unwrap()))
        .collect();
    let (g, e, h0) = (9.81_f64, 0.5_f64, 1.0_f64);
    let v1 = (2.0 * g * h0).sqrt();
    let closed = [
        (2.0 * h0 / g).sqrt(),
        (2.0 * h0 / g).sqrt() + 2.0 * e * v1 / g,
        (2.0 * h0 / g).sqrt() + 2.0 * (e + e * e) * v1 / g,
    ];
    assert!(bounces.len() >= 3, "{bounces:?}");
    for (b, x) in bounces.iter().zip(&closed) {
        assert!(
            *b >= *x - 1e-9 && b - x < 4e-4,
            "bounce at {b}, closed form {x}"
        );
    }
}
