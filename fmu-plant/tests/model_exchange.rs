//! The plant as a Model Exchange model, driven through the `Model` trait as the layer drives
//! it (initialize, the initial event at t0, states in and derivatives out, event indicators,
//! event updates at the time events and the located state events), against analytic values,
//! a fixed-step RK4 written here, and the Co-Simulation step.

#![allow(clippy::disallowed_methods)] // std's functions as independent references

use fmi_cs::{find_var, states_of, EventUpdate, Log, LogStatus, Model, StepEnd, Values};
use fmu_plant::{vr, Plant, HOVER_OMEGA, N_EVENT_INDICATORS, N_STATES};

// Table 1 (docs/model.md), written out independently of the table's start values.
const M: f64 = 0.650;
const B: f64 = 2.980e-6;
const A_DRAG: f64 = 0.25;
const G: f64 = 9.81;

fn vref(name: &str) -> u32 {
    find_var(Plant::VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// Paper-order state indices.
const THETA: usize = 2;
const THETA_DOT: usize = 3;
const X: usize = 6;
const Z: usize = 10;
const VZ: usize = 11;

type Xs = [f64; N_STATES];

/// A Model Exchange run: the plant, its values, the log and the time.
struct Me {
    plant: Plant,
    v: Values,
    log: Log,
    t: f64,
    /// What the last event update said.
    last: EventUpdate,
}

impl Me {
    /// Start values, `setup`, initialize at `t0`, then the initial event (as the layer does).
    fn new(t0: f64, setup: impl FnOnce(&mut Values)) -> Me {
        let mut v = Values::from_start(Plant::VARIABLES);
        setup(&mut v);
        let mut log = Log::capture(Plant::INFO.log_categories);
        assert!(log.set("logEvents", true));
        let mut plant = Plant::new();
        plant.initialize(&mut v, t0, &mut log).expect("initialize");
        let mut me = Me {
            plant,
            v,
            log,
            t: t0,
            last: EventUpdate::default(),
        };
        me.event();
        me
    }

    fn get(&self, name: &str) -> f64 {
        self.v.raw(vref(name))
    }

    fn x(&self) -> Xs {
        let mut x = [0.0; N_STATES];
        self.plant.continuous_states(&mut x);
        x
    }

    fn set_x(&mut self, x: &Xs) {
        self.plant.set_continuous_states(x);
    }

    fn der_at(&mut self, t: f64) -> Xs {
        let mut dx = [0.0; N_STATES];
        self.plant
            .derivatives(&self.v, t, &mut dx)
            .expect("derivatives");
        dx
    }

    fn der(&mut self) -> Xs {
        self.der_at(self.t)
    }

    fn indicators(&mut self) -> [f64; N_EVENT_INDICATORS] {
        let mut z = [0.0; N_EVENT_INDICATORS];
        self.plant
            .event_indicators(&self.v, self.t, &mut z)
            .expect("event indicators");
        z
    }

    fn outputs(&mut self) {
        self.plant
            .continuous_outputs(&mut self.v, self.t)
            .expect("continuous outputs");
    }

    fn event(&mut self) -> EventUpdate {
        self.last = self
            .plant
            .event_update(&mut self.v, self.t, &mut self.log)
            .expect("event update");
        self.last
    }

    fn completed(&mut self) -> StepEnd {
        self.plant
            .completed_integrator_step(&mut self.v, self.t, &mut self.log)
            .expect("completed integrator step")
    }

    /// One classical RK4 step of `h` over the plant's derivatives (written here, not the
    /// plant's).
    fn rk4(&mut self, h: f64) {
        let (t, x0) = (self.t, self.x());
        let stage = |me: &mut Me, x: &Xs, tt: f64| {
            me.set_x(x);
            me.der_at(tt)
        };
        let axpy = |a: f64, k: &Xs| {
            let mut y = x0;
            for i in 0..N_STATES {
                y[i] += a * k[i];
            }
            y
        };
        let k1 = stage(self, &x0, t);
        let k2 = stage(self, &axpy(0.5 * h, &k1), t + 0.5 * h);
        let k3 = stage(self, &axpy(0.5 * h, &k2), t + 0.5 * h);
        let k4 = stage(self, &axpy(h, &k3), t + h);
        let mut x = x0;
        for i in 0..N_STATES {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.set_x(&x);
        self.t = t + h;
    }

    /// Integrate to `t_end` in RK4 steps of at most `h`, stopping at every time event for an
    /// event update (as a master does); `each` after every accepted step.
    fn run_to(&mut self, t_end: f64, h: f64, mut each: impl FnMut(&mut Me)) {
        while self.t < t_end - 1e-12 {
            let stop = self.last.next_event_time.map_or(t_end, |te| te.min(t_end));
            while self.t < stop - 1e-12 {
                let hh = h.min(stop - self.t);
                self.rk4(hh);
                if (self.t - stop).abs() < 1e-12 {
                    self.t = stop;
                }
                assert_eq!(self.completed(), StepEnd::default(), "t = {}", self.t);
                each(self);
            }
            if Some(self.t) == self.last.next_event_time {
                self.event();
            }
        }
    }

    fn messages(&self, status: LogStatus) -> Vec<String> {
        self.log
            .captured()
            .iter()
            .filter(|m| m.0 == status)
            .map(|m| m.2.clone())
            .collect()
    }
}

fn set(v: &mut Values, name: &str, x: f64) {
    v.set_raw(vref(name), x);
}

fn set_omegas(v: &mut Values, w: [f64; 4]) {
    for (n, wi) in ["omega1", "omega2", "omega3", "omega4"].iter().zip(w) {
        set(v, n, wi);
    }
}

// ---------------------------------------------------------------------------------------
// States, nominals, the table

#[test]
fn states_are_the_rigid_body_then_the_rotors() {
    let states: Vec<u32> = states_of(Plant::VARIABLES).map(|(s, _)| s).collect();
    let mut want = vr::STATE.to_vec();
    want.extend(vr::ROTORS);
    assert_eq!(states, want);
    let ders: Vec<u32> = states_of(Plant::VARIABLES).map(|(_, d)| d).collect();
    assert_eq!(ders, vr::DERS);
    for (s, d) in states_of(Plant::VARIABLES) {
        let name = &Plant::VARIABLES[d as usize].name;
        assert_eq!(
            *name,
            format!("der({})", Plant::VARIABLES[s as usize].name),
            "{name}"
        );
    }
    assert_eq!(
        fmi_cs::event_indicators_of(Plant::VARIABLES).collect::<Vec<_>>(),
        [
            vref("event_ground"),
            vref("event_pitch_up"),
            vref("event_pitch_down")
        ]
    );
    // the new variables come after every earlier one
    assert!(vr::ROTORS[0] > vr::WIND_Z);
    assert_eq!(vr::SENSOR_PERIOD as usize, Plant::VARIABLES.len() - 1);

    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "omega_max", 1200.0);
        set_omegas(v, [100.0, 2000.0, -3.0, 700.0]);
    });
    let x = me.x();
    assert_eq!(x[Z], 1.0);
    assert_eq!(x[8], 2.0); // y0
                           // the rotors start at the clamped command of initialization, written into the locals
    assert_eq!(&x[12..], &[100.0, 1200.0, 0.0, 700.0]);
    for (i, r) in vr::ROTORS.iter().enumerate() {
        assert_eq!(me.v.real(*r), x[12 + i]);
    }
    let mut n = [0.0; N_STATES];
    me.plant.nominals(&mut n);
    assert_eq!(&n[..12], &[0.1; 12]);
    assert_eq!(&n[12..], &[1200.0; 4]);
    let mut y = x;
    y[X] = 3.5;
    y[13] = 640.0;
    me.set_x(&y);
    assert_eq!(me.x(), y);
    me.outputs();
    assert_eq!(me.get("x"), 3.5);
    assert_eq!(me.get("omega2_rotor"), 640.0);
}

#[test]
fn co_simulation_writes_the_rotor_locals() {
    let mut v = Values::from_start(Plant::VARIABLES);
    set(&mut v, "motor_tau", 0.05);
    set(&mut v, "z0", 1.0);
    let mut log = Log::capture(Plant::INFO.log_categories);
    let mut p = Plant::new();
    p.initialize(&mut v, 0.0, &mut log).unwrap();
    assert_eq!(v.raw(vref("omega1_rotor")), HOVER_OMEGA);
    set(&mut v, "omega1", 900.0);
    p.do_step(&mut v, 0.0, 0.01, &mut log).unwrap();
    let w1 = v.raw(vref("omega1_rotor"));
    assert_eq!(w1, v.raw(vref("omega1_applied")));
    // the exact lag: 900 + (hover - 900) exp(-0.01 / 0.05)
    let want = 900.0 + (HOVER_OMEGA - 900.0) * (-0.2f64).exp();
    assert!((w1 - want).abs() < 1e-9, "{w1} {want}");
}

// ---------------------------------------------------------------------------------------
// Derivatives

#[test]
fn hover_derivatives_are_zero() {
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "disturbances", 0.0);
    });
    for (i, d) in me.der().iter().enumerate() {
        assert!(d.abs() < 1e-12, "state {i}: {d}");
    }
}

#[test]
fn free_fall_derivative() {
    let vz = -2.0;
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 10.0);
        set(v, "vz0", vz);
        set(v, "vx0", 0.5);
        set(v, "disturbances", 0.0);
        set_omegas(v, [0.0; 4]);
    });
    let dx = me.der();
    assert_eq!(dx[VZ].to_bits(), (-G - A_DRAG / M * vz).to_bits());
    assert_eq!(dx[Z], vz);
    assert_eq!(dx[X], 0.5);
    assert_eq!(dx[7], -A_DRAG / M * 0.5); // der(vx): drag only
}

#[test]
fn rotor_lag_derivative() {
    let tau = 0.05;
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "disturbances", 0.0);
        set(v, "motor_tau", tau);
        set_omegas(v, [700.0; 4]);
    });
    assert_eq!(&me.x()[12..], &[700.0; 4]);
    set_omegas(&mut me.v, [2000.0, -5.0, 800.0, 700.0]);
    let dx = me.der();
    let want = [(1500.0 - 700.0) / tau, -700.0 / tau, 100.0 / tau, 0.0];
    for i in 0..4 {
        assert!(
            (dx[12 + i] - want[i]).abs() < 1e-9,
            "rotor {i}: {}",
            dx[12 + i]
        );
    }
    // the dynamics apply the rotor states, not the commands: der(vz) from b sum w^2
    let mut x = me.x();
    x[12..].copy_from_slice(&[600.0, 650.0, 700.0, 750.0]);
    me.set_x(&x);
    let up = B * (600.0f64 * 600.0 + 650.0 * 650.0 + 700.0 * 700.0 + 750.0 * 750.0);
    let dx = me.der();
    assert!((dx[VZ] - (up / M - G)).abs() < 1e-12, "{}", dx[VZ]);
    // with motor_tau = 0 the rotor states are unused: derivative 0, the commands applied
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "disturbances", 0.0);
    });
    let mut x = me.x();
    x[12..].copy_from_slice(&[0.0; 4]);
    me.set_x(&x);
    let dx = me.der();
    assert_eq!(&dx[12..], &[0.0; 4]);
    assert!(dx[VZ].abs() < 1e-12, "hover from the commands: {}", dx[VZ]);
}

#[test]
fn resting_on_the_ground_gives_all_zeros() {
    // on the ground at z0 = 0 with the rotors stopped and the profiles on (d_z = 0.1 < g)
    let mut me = Me::new(0.0, |v| set_omegas(v, [0.0; 4]));
    assert_eq!(me.get("on_ground"), 1.0);
    assert_eq!(me.der(), [0.0; N_STATES]);
    // below hover thrust: still resting
    set_omegas(&mut me.v, [0.9 * HOVER_OMEGA; 4]);
    assert_eq!(me.der(), [0.0; N_STATES]);
}

#[test]
fn rk4_over_the_derivatives_reproduces_the_co_simulation_step() {
    for tau in [0.0, 0.02] {
        let setup = |v: &mut Values| {
            set(v, "z0", 1.0);
            set(v, "ground_contact", 0.0);
            set(v, "motor_tau", tau);
            set(v, "wind_x", 0.7);
            set(v, "wind_z", -0.3);
            set(v, "d_ext_phi", 0.05);
        };
        // commands changed after initialization (the rotors lag towards them)
        let cmd = [
            HOVER_OMEGA * 1.002,
            HOVER_OMEGA * 0.999,
            HOVER_OMEGA * 0.998,
            HOVER_OMEGA * 1.003,
        ];
        // Co-Simulation: 10 ms communication steps of 1e-4 s internal RK4 steps
        let mut v = Values::from_start(Plant::VARIABLES);
        setup(&mut v);
        set(&mut v, "max_internal_step", 1e-4);
        let mut log = Log::capture(Plant::INFO.log_categories);
        let mut cs = Plant::new();
        cs.initialize(&mut v, 0.0, &mut log).unwrap();
        set_omegas(&mut v, cmd);
        let mut t = 0.0;
        for k in 0..200 {
            cs.do_step(&mut v, t, 0.01, &mut log).unwrap();
            t = (k + 1) as f64 * 0.01;
        }
        // Model Exchange: this file's RK4 at 1e-4 s, stopping at the time events
        let mut me = Me::new(0.0, setup);
        set_omegas(&mut me.v, cmd);
        me.run_to(2.0, 1e-4, |_| {});
        assert_eq!(me.t, 2.0);
        let x = me.x();
        for (i, &r) in vr::STATE.iter().enumerate() {
            let c = v.real(r);
            assert!(
                (x[i] - c).abs() <= 1e-9 * c.abs().max(1.0),
                "tau {tau}: {} ME {} CS {c}",
                Plant::VARIABLES[r as usize].name,
                x[i]
            );
        }
        // the flight went somewhere: attitude and position moved
        assert!(x[THETA].abs() > 1e-3 && (x[X] - 0.0).abs() > 1e-2, "{x:?}");
        // the rotor states (with motor_tau = 0 Model Exchange keeps them at the command of
        // initialization, unused, where Co-Simulation writes the clamped command)
        for (i, &r) in vr::ROTORS.iter().enumerate() {
            let c = v.real(r);
            if tau > 0.0 {
                assert!(
                    (x[12 + i] - c).abs() <= 1e-9 * c,
                    "rotor {i}: {} {c}",
                    x[12 + i]
                );
                assert!((c - HOVER_OMEGA).abs() > 0.5, "the rotor {i} moved");
            } else {
                assert_eq!(x[12 + i], HOVER_OMEGA);
                assert_eq!(c, cmd[i]);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Events

#[test]
fn a_drop_lands_at_the_ground_event() {
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 0.5);
        set(v, "x0", 1.5);
        set(v, "vx0", 0.2);
        set(v, "theta_dot0", 0.1);
        set(v, "disturbances", 0.0);
        set_omegas(v, [0.0; 4]);
    });
    assert_eq!(me.get("on_ground"), 0.0);
    assert_eq!(me.indicators()[0], 0.5); // in flight: z
    let mut prev = me.indicators()[0];
    let mut crossed = false;
    for _ in 0..20_000 {
        me.rk4(1e-4);
        me.completed();
        let z = me.indicators()[0];
        assert_eq!(z, me.x()[Z]);
        if prev > 0.0 && z <= 0.0 {
            crossed = true;
            break;
        }
        prev = z;
    }
    assert!(crossed, "no touchdown");
    // free fall with drag from 0.5 m takes about sqrt(2 0.5 / g) = 0.319 s
    assert!((me.t - 0.32).abs() < 0.01, "t = {}", me.t);
    let before = me.x();
    let ev = me.event();
    assert!(ev.values_changed && !ev.terminate_simulation);
    assert_eq!(ev.next_event_time, None); // no profiles, ideal sensor
    let x = me.x();
    assert_eq!(x[Z], 0.0);
    for i in [1, 3, 5, 7, 9, 11] {
        assert_eq!(x[i], 0.0, "rate {i}");
    }
    for i in [0, 2, 4, 6, 8] {
        assert_eq!(x[i], before[i], "position/angle {i} kept");
    }
    assert_eq!(me.get("on_ground"), 1.0);
    assert_eq!(me.get("z"), 0.0);
    let ev = me.messages(LogStatus::Ok);
    assert!(
        ev.iter()
            .any(|m| m.starts_with("touchdown at t = ") && m.contains("z set to 0")),
        "{ev:?}"
    );
    // on the ground the indicator is the (negative) free acceleration at rest: -g
    assert_eq!(me.indicators()[0], -G);
    assert_eq!(&me.der()[..12], &[0.0; 12]);
    // a root located a hair above the ground lands too, one clearly above does not
    for (z, lands) in [(5e-10, true), (1e-6, false)] {
        let me = Me::new(0.0, |v| {
            set(v, "z0", z);
            set(v, "vz0", -1.0);
            set(v, "disturbances", 0.0);
        });
        assert_eq!(me.get("on_ground") == 1.0, lands, "z = {z}");
        assert_eq!(me.last.values_changed, lands, "z = {z}");
    }
}

#[test]
fn thrust_above_weight_lifts_off() {
    let mut me = Me::new(0.0, |v| {
        set(v, "disturbances", 0.0);
        set(v, "wind_z", -2.0); // a downdraft: the drag on the air-relative vz presses down
        set_omegas(v, [0.0; 4]);
    });
    assert_eq!(me.get("on_ground"), 1.0);
    // at rest the drag acts on 0 - wind_z = 2 m/s
    assert_eq!(me.indicators()[0], -G - A_DRAG / M * 2.0);
    let w = 1.1 * HOVER_OMEGA;
    set_omegas(&mut me.v, [w; 4]);
    let az = me.indicators()[0];
    let want = 4.0 * B * w * w / M - G - A_DRAG / M * 2.0;
    assert!((az - want).abs() < 1e-12, "{az} {want}");
    assert!(az > 0.0);
    // the integrator sees the sign change; the event lifts it off
    let ev = me.event();
    assert!(!ev.values_changed && !ev.terminate_simulation);
    assert_eq!(me.get("on_ground"), 0.0);
    assert!(me
        .messages(LogStatus::Ok)
        .iter()
        .any(|m| m.starts_with("lift-off at t = 0 s")));
    assert_eq!(me.indicators()[0], 0.0); // in flight again: z
    assert!((me.der()[VZ] - want).abs() < 1e-12);
    me.run_to(0.5, 1e-3, |_| {});
    assert!(me.x()[Z] > 0.05 && me.indicators()[0] == me.x()[Z]);
}

#[test]
fn the_pitch_limit_terminates() {
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 5.0);
        set(v, "ground_contact", 0.0);
        set(v, "disturbances", 0.0);
        set(v, "max_pitch", 0.3);
        set(v, "d_ext_theta", 2.0);
    });
    let z = me.indicators();
    assert_eq!((z[1], z[2]), (0.3, 0.3));
    let mut prev = z[1];
    loop {
        me.rk4(1e-3);
        let z = me.indicators();
        assert_eq!(z[1], 0.3 - me.x()[THETA]);
        assert_eq!(z[2], 0.3 + me.x()[THETA]);
        if prev > 0.0 && z[1] <= 0.0 {
            break;
        }
        prev = z[1];
        assert_eq!(me.completed(), StepEnd::default());
        assert!(me.t < 2.0);
    }
    // theta = d t^2 / 2 reaches 0.3 at sqrt(0.3) s
    assert!((me.t - 0.3f64.sqrt()).abs() < 2e-3, "t = {}", me.t);
    let ev = me.event();
    assert!(ev.terminate_simulation);
    let w = me.messages(LogStatus::Warning);
    assert!(
        w.iter().any(|m| m.starts_with("state theta = ")
            && m.contains("reached |theta| >= max_pitch = 0.3 rad")),
        "{w:?}"
    );
    // well inside the limit an event does not terminate
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 5.0);
        set(v, "theta0", -0.2);
        set(v, "max_pitch", 0.3);
    });
    assert!(!me.last.terminate_simulation);
    assert_eq!(me.indicators()[2], 0.3 - 0.2);
}

#[test]
fn completed_integrator_step_checks_the_co_simulation_bounds() {
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 5.0);
        set(v, "max_pitch", 0.3);
    });
    assert_eq!(me.completed(), StepEnd::default());
    let x0 = me.x();
    for (i, value, text) in [
        (THETA, 0.31, "reached |theta| >= max_pitch = 0.3 rad"),
        (VZ, 2e4, "exceeds the bound |vz| <= 10000 m/s"),
        (THETA_DOT, f64::NAN, "state theta_dot = NaN"),
    ] {
        let mut x = x0;
        x[i] = value;
        me.set_x(&x);
        let end = me.completed();
        assert!(end.terminate_simulation && !end.enter_event_mode, "{text}");
        let w = me.messages(LogStatus::Warning);
        assert!(w.last().unwrap().contains(text), "{w:?}");
    }
}

#[test]
fn time_events_come_in_order() {
    // t0 = 0.25: d_psi every second from t0, d_phi and d_theta every 15 s from t0, the d_y
    // step at 50 s and the end of the d_z ramp at 100 s (absolute times)
    let t0 = 0.25;
    let mut want: Vec<f64> = (1..=101).map(|k| t0 + k as f64).collect();
    want.extend((1..=6).map(|k| t0 + 15.0 * k as f64));
    want.extend([50.0, 100.0]);
    want.sort_by(f64::total_cmp);
    want.dedup();
    want.retain(|&t| t <= 101.0);
    let mut me = Me::new(t0, |v| set(v, "z0", 1.0));
    let mut got = Vec::new();
    let mut d_psi = me.get("d_psi");
    while let Some(te) = me.last.next_event_time {
        if te > 101.0 {
            break;
        }
        got.push(te);
        me.t = te; // the state does not matter for the time events
        me.outputs();
        let (d_y, d_z) = (me.get("d_y"), me.get("d_z"));
        me.event();
        // right-continuous: the event's new segment
        if te == 50.0 {
            assert_eq!((d_y, me.get("d_y")), (0.0, 1.0));
        }
        if te == 100.0 {
            assert!((d_z - 1.1).abs() < 1e-12 && me.get("d_z") == 0.0, "{d_z}");
        }
        if (te - t0).fract() == 0.0 {
            assert_ne!(me.get("d_psi"), d_psi, "new d_psi sample at {te}");
        }
        d_psi = me.get("d_psi");
    }
    assert_eq!(got, want);

    // a sampled sensor adds its samples t0 + k sensor_period
    let mut me = Me::new(t0, |v| {
        set(v, "z0", 1.0);
        set(v, "noise_std_pos", 0.01);
        set(v, "sensor_period", 0.3);
    });
    let mut want: Vec<f64> = (1..=40).map(|k| t0 + k as f64 * 0.3).collect();
    want.extend((1..=12).map(|k| t0 + k as f64));
    want.sort_by(f64::total_cmp);
    // a sample at a profile jump is one event (0.25 + 10 * 0.3 is 3.25)
    want.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    want.retain(|&t| t <= t0 + 12.0);
    let mut got = Vec::new();
    while let Some(te) = me.last.next_event_time {
        if te > t0 + 12.0 {
            break;
        }
        got.push(te);
        me.t = te;
        me.event();
    }
    assert_eq!(got, want);
    // the profiles off and an ideal sensor: no time events at all
    let me = Me::new(0.0, |v| set(v, "disturbances", 0.0));
    assert_eq!(me.last, EventUpdate::default());
}

// ---------------------------------------------------------------------------------------
// Sensor

#[test]
fn the_sampled_sensor_draws_the_co_simulation_noise() {
    let setup = |v: &mut Values| {
        set(v, "z0", 1.0);
        set(v, "ground_contact", 0.0);
        set(v, "noise_std_pos", 0.01);
        set(v, "noise_std_att", 0.002);
        set(v, "noise_seed", 17.0);
        set_omegas(v, [HOVER_OMEGA * 1.01; 4]);
    };
    let noise = |v: &Values| -> [f64; 6] {
        let truth = [vr::X, vr::Y, vr::Z, vr::PHI, vr::THETA, vr::PSI];
        std::array::from_fn(|i| v.real(vr::MEAS[i]) - v.real(truth[i]))
    };
    // Co-Simulation at 1 ms: sample 0 at initialization, one per communication point
    let mut v = Values::from_start(Plant::VARIABLES);
    setup(&mut v);
    let mut log = Log::capture(Plant::INFO.log_categories);
    let mut cs = Plant::new();
    cs.initialize(&mut v, 0.0, &mut log).unwrap();
    let mut cs_noise = vec![noise(&v)];
    for k in 0..50 {
        cs.do_step(&mut v, k as f64 * 1e-3, 1e-3, &mut log).unwrap();
        cs_noise.push(noise(&v));
    }
    // Model Exchange with sensor_period = 1 ms: sample k at the event at k ms
    let mut me = Me::new(0.0, setup);
    let mut me_noise = vec![noise(&me.v)];
    for k in 1..=50 {
        let tk = k as f64 * 1e-3;
        assert_eq!(me.last.next_event_time, Some(tk));
        // held between samples: an output update half way does not move meas_*
        me.rk4(0.5e-3);
        let held = me.get("meas_z");
        me.outputs();
        assert_eq!(me.get("meas_z"), held);
        assert_ne!(me.get("z"), held);
        me.rk4(tk - me.t);
        me.t = tk;
        me.event();
        me_noise.push(noise(&me.v));
    }
    assert_eq!(me_noise.len(), 51);
    for (k, (a, b)) in me_noise.iter().zip(&cs_noise).enumerate() {
        for i in 0..6 {
            assert!(
                (a[i] - b[i]).abs() < 1e-13,
                "sample {k} channel {i}: {a:?} {b:?}"
            );
        }
        // it is noise: the position channels of 0.01 are not zero
        assert!(a[0].abs() > 1e-6, "sample {k}");
    }
    // the samples differ from one another
    assert_ne!(me_noise[1][0], me_noise[2][0]);
}

#[test]
fn the_sampled_sensor_delay_counts_samples() {
    // no noise but a delay of 2: sampled; meas at sample k is the truth of sample k - 2
    // (the first sample's until two exist)
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "ground_contact", 0.0);
        set(v, "disturbances", 0.0);
        set(v, "sensor_delay_samples", 2.0);
        set(v, "sensor_period", 0.01);
        set_omegas(v, [HOVER_OMEGA * 1.05; 4]);
    });
    let mut truth = vec![me.get("z")];
    assert_eq!(me.get("meas_z"), truth[0]);
    for k in 1..=20usize {
        let tk = k as f64 * 0.01;
        assert_eq!(me.last.next_event_time, Some(tk));
        me.run_to(tk, 1e-3, |_| {});
        assert_eq!(me.t, tk);
        truth.push(me.get("z"));
        assert_eq!(me.get("meas_z"), truth[k.saturating_sub(2)], "sample {k}");
    }
    assert!(truth[20] > truth[0] + 1e-3, "it climbs");
}

#[test]
fn an_ideal_sensor_is_continuous() {
    let mut me = Me::new(0.0, |v| set(v, "z0", 1.0));
    let mut x = me.x();
    x[Z] = 1.25;
    x[THETA] = 0.1;
    me.set_x(&x);
    me.outputs();
    assert_eq!(me.get("meas_z"), 1.25);
    assert_eq!(me.get("meas_theta"), 0.1);
    assert_eq!(me.get("z"), 1.25);
}

#[test]
fn the_clamp_warning_comes_at_events() {
    let me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "disturbances", 0.0);
        set_omegas(v, [2000.0, 0.0, 0.0, 0.0]);
    });
    let w = me.messages(LogStatus::Warning);
    assert!(
        w.len() == 1 && w[0].contains("clamped") && w[0].starts_with("t = 0.000000 s"),
        "{w:?}"
    );
}

/// The inputs and states a derivative or an output changes with, found by moving each one
/// at a generic flight state (every coupling term nonzero), in both rotor regimes: the
/// declared `.depends` is exactly their union.
#[test]
fn declared_dependencies_are_those_of_the_equations() {
    use fmi_cs::{Causality, Role, VarType};
    use std::collections::BTreeSet;
    let vars = Plant::VARIABLES;
    let states: Vec<u32> = states_of(vars).map(|(s, _)| s).collect();
    let inputs: Vec<u32> = vars
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.vr)
        .collect();
    // the outputs and derivatives to check (a state output is the state itself)
    let checked: Vec<u32> = vars
        .iter()
        .filter(|v| {
            matches!(v.role, Role::Derivative { .. })
                || (v.causality == Causality::Output
                    && v.ty == VarType::Real
                    && !states.contains(&v.vr))
        })
        .map(|v| v.vr)
        .collect();
    let mut found: Vec<BTreeSet<u32>> = vec![BTreeSet::new(); vars.len()];
    for tau in [0.0, 0.05] {
        let mut me = Me::new(0.0, |v| {
            set(v, "z0", 5.0);
            set(v, "phi0", 0.1);
            set(v, "theta0", -0.2);
            set(v, "psi0", 0.3);
            set(v, "phi_dot0", 0.2);
            set(v, "theta_dot0", -0.3);
            set(v, "psi_dot0", 0.4);
            set(v, "vx0", 0.5);
            set(v, "vy0", -0.6);
            set(v, "vz0", 0.7);
            set(v, "motor_tau", tau);
            set(v, "disturbances", 0.0);
            // Table 1 has Ix = Iy, which cancels phi_dot theta_dot in psi_ddot: the structure
            // is that of Ix != Iy
            set(v, "Iy", 8e-3);
            set_omegas(v, [700.0, 710.0, 720.0, 730.0]);
        });
        // rotor states away from the commands
        let mut x0 = me.x();
        x0[12..].copy_from_slice(&[650.0, 660.0, 670.0, 680.0]);
        me.set_x(&x0);
        let eval = |me: &mut Me| -> Vec<f64> {
            me.outputs();
            let dx = me.der();
            let mut vals = me.v.as_slice().to_vec();
            for (k, d) in vr::DERS.iter().enumerate() {
                vals[*d as usize] = dx[k];
            }
            vals
        };
        let base = eval(&mut me);
        for &r in inputs.iter().chain(&states) {
            let si = states.iter().position(|&s| s == r);
            if let Some(i) = si {
                let mut x = x0;
                x[i] += 0.01;
                me.set_x(&x);
            } else {
                let old = me.v.raw(r);
                me.v.set_raw(r, old + 0.01);
            }
            let moved = eval(&mut me);
            for &c in &checked {
                if moved[c as usize] != base[c as usize] {
                    found[c as usize].insert(r);
                }
            }
            if si.is_some() {
                me.set_x(&x0);
            } else {
                me.v.set_raw(r, me.v.raw(r) - 0.01);
            }
        }
    }
    for &c in &checked {
        let declared: BTreeSet<u32> = vars[c as usize].depends_on.iter().copied().collect();
        let names =
            |s: &BTreeSet<u32>| -> Vec<&str> { s.iter().map(|&r| vars[r as usize].name).collect() };
        assert_eq!(
            names(&found[c as usize]),
            names(&declared),
            "{}",
            vars[c as usize].name
        );
    }
}

#[test]
fn the_fmu_state_keeps_the_model_exchange_bookkeeping() {
    let mut me = Me::new(0.0, |v| {
        set(v, "z0", 1.0);
        set(v, "noise_std_pos", 0.01);
        set(v, "sensor_period", 0.01);
    });
    me.run_to(0.05, 1e-3, |_| {});
    // serde round trip (the layer's FMU state) and the layer's backup (clone_from)
    let bytes = postcard::to_allocvec(&me.plant).unwrap();
    let back: Plant = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back, me.plant);
    let mut copy = Plant::new();
    copy.clone_from(&me.plant);
    assert_eq!(copy, me.plant);
    // and they go on alike: the same next sample, the same noise
    let mut a = me.plant.clone();
    let mut b = back;
    let (mut va, mut vb) = (me.v.clone(), me.v.clone());
    let mut log = Log::capture(Plant::INFO.log_categories);
    let ea = a.event_update(&mut va, 0.06, &mut log).unwrap();
    let eb = b.event_update(&mut vb, 0.06, &mut log).unwrap();
    assert_eq!(ea, eb);
    assert_eq!(ea.next_event_time, Some(0.07));
    assert_eq!(va.as_slice(), vb.as_slice());
    assert_ne!(va.real(vr::MEAS_Z), me.v.real(vr::MEAS_Z)); // a new sample was taken
}
