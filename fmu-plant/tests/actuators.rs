//! Real actuators and sensors (issue 13 item 3): the rotor lag `motor_tau`, the sensor delay
//! `sensor_delay_samples`, the hover-impossible and clamp warnings; against analytic results
//! (docs/model.md "Rotor dynamics", "Sensor delay").

#![allow(clippy::disallowed_methods)] // std's functions as independent references

use fmi_cs::{find_var, Log, LogStatus, Model, ModelError, Values};
use fmu_plant::{Plant, HOVER_OMEGA};

// Table 1, written out independently of the table's start values.
const M: f64 = 0.650;
const B: f64 = 2.980e-6;
const G: f64 = 9.81;

fn vref(name: &str) -> u32 {
    find_var(Plant::VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn set(v: &mut Values, name: &str, x: f64) {
    v.set_raw(vref(name), x);
}

fn set_omegas(v: &mut Values, w: [f64; 4]) {
    for (i, wi) in w.iter().enumerate() {
        set(v, &format!("omega{}", i + 1), *wi);
    }
}

struct Sim {
    plant: Plant,
    v: Values,
    log: Log,
    t: f64,
}

impl Sim {
    fn try_new(setup: impl FnOnce(&mut Values)) -> Result<Sim, ModelError> {
        let mut v = Values::from_start(Plant::VARIABLES);
        setup(&mut v);
        let mut log = Log::capture(Plant::INFO.log_categories);
        let mut plant = Plant::new();
        plant.initialize(&mut v, 0.0, &mut log)?;
        Ok(Sim {
            plant,
            v,
            log,
            t: 0.0,
        })
    }

    fn new(setup: impl FnOnce(&mut Values)) -> Sim {
        Self::try_new(setup).expect("initialize")
    }

    fn step(&mut self, h: f64) {
        self.plant
            .do_step(&mut self.v, self.t, h, &mut self.log)
            .expect("step");
        self.t += h;
    }

    fn get(&self, name: &str) -> f64 {
        self.v.raw(vref(name))
    }

    fn set_inputs(&mut self, w: [f64; 4]) {
        set_omegas(&mut self.v, w);
        self.plant
            .update_outputs(&mut self.v, self.t, &mut self.log)
            .expect("update_outputs");
    }

    fn warnings(&self) -> Vec<String> {
        self.log
            .captured()
            .iter()
            .filter(|m| m.0 == LogStatus::Warning)
            .map(|m| m.2.clone())
            .collect()
    }
}

/// Airborne, no ground, no drag, no disturbances: the vertical motion is thrust - weight.
fn free_air(v: &mut Values) {
    set(v, "z0", 10.0);
    v.set_bool(vref("ground_contact"), false);
    v.set_bool(vref("disturbances"), false);
    set(v, "Az", 0.0);
}

/// The parameters of [`varied_flight`]: airborne, noise on, the translational and yaw
/// profiles on (the held roll and pitch profiles would tip the uncontrolled vehicle over).
fn varied_setup(v: &mut Values) {
    set(v, "z0", 1.0);
    set(v, "noise_std_pos", 0.01);
    set(v, "noise_std_att", 0.002);
    set(v, "dist_gain_phi", 0.0);
    set(v, "dist_gain_theta", 0.0);
}

/// A varied open-loop flight: changing commands (a yaw torque), now and then clamped.
fn varied_flight(sim: &mut Sim, n: usize, h: f64) {
    for k in 0..n {
        let s = (k as f64 * 0.01).sin();
        let w = HOVER_OMEGA * (1.02 + 0.05 * s);
        if k % 97 == 0 {
            sim.set_inputs([1600.0; 4]);
        } else {
            sim.set_inputs([w, w * 0.999, w, w * 0.999]);
        }
        sim.step(h);
    }
}

fn all_values(sim: &Sim) -> Vec<u64> {
    sim.v.as_slice().iter().map(|x| x.to_bits()).collect()
}

// ---------------------------------------------------------------------------------------
// Rotor dynamics

#[test]
fn motor_tau_zero_is_todays_flight_bit_for_bit() {
    let setup = varied_setup;
    let mut a = Sim::new(setup);
    let mut b = Sim::new(|v| {
        setup(v);
        set(v, "motor_tau", 0.0);
        set(v, "sensor_delay_samples", 0.0);
    });
    for sim in [&mut a, &mut b] {
        varied_flight(sim, 3000, 7e-3);
    }
    assert_eq!(all_values(&a), all_values(&b));
    assert_eq!(a.plant.state(), b.plant.state());
    // the applied-speed outputs are the clamped command
    a.set_inputs([-5.0, 100.0, 1500.0, 2000.0]);
    let applied: Vec<f64> = (1..=4)
        .map(|i| a.get(&format!("omega{i}_applied")))
        .collect();
    assert_eq!(applied, [0.0, 100.0, 1500.0, 1500.0]);
}

#[test]
fn rotor_step_response_is_the_exponential() {
    let tau = 0.05;
    let w0 = [0.0, 200.0, 731.0, 1500.0];
    let wc = [900.0, 100.0, 731.0, 2500.0]; // the last beyond omega_max: lags towards 1500
    let target = [900.0, 100.0, 731.0, 1500.0];
    let mut sim = Sim::new(|v| {
        set(v, "motor_tau", tau);
        set_omegas(v, w0);
    });
    // the rotors start at the clamped command of initialization
    for (i, w) in w0.iter().enumerate() {
        assert_eq!(sim.get(&format!("omega{}_applied", i + 1)), *w);
    }
    sim.set_inputs(wc);
    // the applied speed does not jump with the command
    assert_eq!(sim.get("omega1_applied"), 0.0);
    // communication steps of 7 ms: seven internal steps each
    for _ in 0..60 {
        sim.step(7e-3);
        let e = (-sim.t / tau).exp();
        for i in 0..4 {
            let want = target[i] * (1.0 - e) + w0[i] * e;
            let got = sim.get(&format!("omega{}_applied", i + 1));
            assert!(
                (got - want).abs() <= 1e-12 * 1500.0,
                "t = {} rotor {i}: {got} vs {want}",
                sim.t
            );
            assert_eq!(got, sim.plant.rotor_speeds()[i]);
            // the mixing outputs are those of the applied speeds
            assert!((sim.get(&format!("f{}", i + 1)) - B * got * got).abs() <= 1e-15);
        }
    }
}

#[test]
fn hover_thrust_lag_costs_one_and_a_half_g_tau() {
    // Rotors at rest in the air, then the hover command: w = wh (1 - e), e = exp(-t/tau),
    // thrust m g (1 - e)^2, so vz' = g (e^2 - 2 e):
    // vz(t) = g [tau/2 (1 - e^2) - 2 tau (1 - e)],
    // z(t) = z0 + g [(tau/2 - 2 tau) t - tau^2/4 (1 - e^2) + 2 tau^2 (1 - e)].
    let tau = 0.1;
    let wh = (M * G / (4.0 * B)).sqrt();
    let mut sim = Sim::new(|v| {
        free_air(v);
        set(v, "motor_tau", tau);
        set_omegas(v, [0.0; 4]);
    });
    sim.set_inputs([wh; 4]);
    for _ in 0..2000 {
        sim.step(1e-3);
        let (t, e) = (sim.t, (-sim.t / tau).exp());
        let vz = G * (tau / 2.0 * (1.0 - e * e) - 2.0 * tau * (1.0 - e));
        let z = 10.0
            + G * ((tau / 2.0 - 2.0 * tau) * t - tau * tau / 4.0 * (1.0 - e * e)
                + 2.0 * tau * tau * (1.0 - e));
        assert!(
            (sim.get("vz") - vz).abs() < 1e-9,
            "t = {t}: vz {} vs {vz}",
            sim.get("vz")
        );
        assert!(
            (sim.get("z") - z).abs() < 1e-9,
            "t = {t}: z {} vs {z}",
            sim.get("z")
        );
        let up = M * G * (1.0 - e) * (1.0 - e);
        assert!((sim.get("U_p") - up).abs() < 1e-10, "t = {t}");
    }
    // after 20 tau the vehicle falls at the asymptotic -1.5 g tau, no longer accelerating
    assert!((sim.get("vz") + 1.5 * G * tau).abs() < 1e-6);
    assert_eq!(sim.get("phi"), 0.0);
    assert_eq!(sim.get("x"), 0.0);
}

#[test]
fn hover_command_at_initialization_is_an_equilibrium_with_lag() {
    let wh = (M * G / (4.0 * B)).sqrt();
    let mut sim = Sim::new(|v| {
        free_air(v);
        set(v, "motor_tau", 0.08);
        set_omegas(v, [wh; 4]);
    });
    for _ in 0..1000 {
        sim.step(1e-3);
    }
    assert!(sim.get("vz").abs() < 1e-12);
    assert_eq!(sim.get("omega3_applied"), wh);
}

// ---------------------------------------------------------------------------------------
// Sensor delay

const MEAS: [(&str, &str); 6] = [
    ("meas_x", "x"),
    ("meas_y", "y"),
    ("meas_z", "z"),
    ("meas_phi", "phi"),
    ("meas_theta", "theta"),
    ("meas_psi", "psi"),
];

#[test]
fn sensor_delay_gives_the_true_state_n_points_earlier() {
    let n = 5;
    let mut sim = Sim::new(|v| {
        set(v, "z0", 1.0);
        set(v, "sensor_delay_samples", n as f64);
    });
    let mut truth: Vec<[f64; 6]> = Vec::new();
    let record = |sim: &Sim, truth: &mut Vec<[f64; 6]>| {
        let k = truth.len();
        truth.push(MEAS.map(|(_, t)| sim.get(t)));
        let want = truth[k.saturating_sub(n)];
        for (j, (m, _)) in MEAS.iter().enumerate() {
            assert_eq!(sim.get(m).to_bits(), want[j].to_bits(), "k = {k} {m}");
        }
    };
    record(&sim, &mut truth);
    for k in 0..400 {
        let w = HOVER_OMEGA * (1.1 + 0.05 * (k as f64 * 0.05).sin());
        sim.set_inputs([w, w * 1.001, w, w * 0.999]);
        sim.step(if k % 3 == 0 { 2e-3 } else { 1e-3 });
        record(&sim, &mut truth);
    }
    // the flight moved: the delay is visible
    assert_ne!(sim.get("meas_z"), sim.get("z"));
}

#[test]
fn sensor_delay_delays_the_noisy_measurement() {
    let setup = |v: &mut Values| {
        set(v, "z0", 1.0);
        set(v, "noise_std_pos", 0.01);
        set(v, "noise_std_att", 0.003);
    };
    let n = 12;
    let mut a = Sim::new(setup);
    let mut b = Sim::new(|v| {
        setup(v);
        set(v, "sensor_delay_samples", n as f64);
    });
    let mut past: Vec<[f64; 6]> = Vec::new();
    for k in 0..300usize {
        past.push(MEAS.map(|(m, _)| a.get(m)));
        let want = past[k.saturating_sub(n)];
        assert_eq!(MEAS.map(|(m, _)| b.get(m)), want, "k = {k}");
        a.step(1e-3);
        b.step(1e-3);
    }
}

// ---------------------------------------------------------------------------------------
// FMU state

#[test]
fn fmu_state_round_trip_with_lag_and_delay() {
    let mut a = Sim::new(|v| {
        varied_setup(v);
        set(v, "motor_tau", 0.03);
        set(v, "sensor_delay_samples", 7.0);
    });
    varied_flight(&mut a, 500, 1e-3);
    let bytes = postcard::to_allocvec(&a.plant).unwrap();
    let restored: Plant = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored, a.plant);
    // clone_from into an instance of another configuration (the layer's backup and
    // fmi2SetFMUstate)
    let mut cloned = Plant::new();
    cloned.clone_from(&a.plant);
    assert_eq!(cloned, a.plant);
    let mut b = Sim {
        plant: restored,
        v: a.v.clone(),
        log: Log::silent(Plant::INFO.log_categories),
        t: a.t,
    };
    let mut c = Sim {
        plant: cloned,
        v: a.v.clone(),
        log: Log::silent(Plant::INFO.log_categories),
        t: a.t,
    };
    for sim in [&mut a, &mut b, &mut c] {
        varied_flight(sim, 700, 1e-3);
    }
    assert_eq!(a.plant, b.plant);
    assert_eq!(all_values(&a), all_values(&b));
    assert_eq!(all_values(&a), all_values(&c));
}

// ---------------------------------------------------------------------------------------
// Warnings and checks

#[test]
fn hover_impossible_is_warned_with_the_figures() {
    let sim = Sim::new(|v| set(v, "omega_max", 500.0));
    let w = sim.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    let hover = format!("{}", (M * G / (4.0 * B)).sqrt());
    for part in [
        "omega_max = 500 rad/s",
        "cannot produce hover thrust",
        &hover[..7],
        "mass = 0.65 kg",
        "thrust_coeff = 0.00000298 N.s2",
        "g = 9.81",
    ] {
        assert!(w[0].contains(part), "{part:?} not in {}", w[0]);
    }
    // the defaults can hover: no warning; exactly hover is possible too
    assert!(Sim::new(|_| {}).warnings().is_empty());
    let wh = (M * G / (4.0 * B)).sqrt();
    let mut at = Sim::new(|v| set(v, "omega_max", wh * (1.0 + 1e-12)));
    assert!(at.warnings().is_empty());
    at.step(1e-3);
    assert!(at.warnings().is_empty());
}

#[test]
fn clamp_warning_is_rate_limited() {
    // on the ground (the default start), no disturbances
    let mut sim = Sim::new(|v| v.set_bool(vref("disturbances"), false));
    // in range: no warning
    for _ in 0..100 {
        sim.step(1e-3);
    }
    assert!(sim.warnings().is_empty());
    // 10 s at 1 ms with a command beyond the limits: 5 s below 0 (resting), 5 s above
    // omega_max (a climb)
    sim.set_inputs([-10.0, -10.0, -10.0, 0.0]);
    for k in 0..10_000 {
        if k == 5000 {
            sim.set_inputs([2000.0; 4]);
        }
        sim.step(1e-3);
    }
    assert!(sim.get("z") > 10.0);
    let w = sim.warnings();
    assert!((10..=11).contains(&w.len()), "{} warnings", w.len());
    assert!(w[0].starts_with("t = 0.100000 s"), "{}", w[0]);
    assert!(w[0].contains("[-10, -10, -10, 0]"), "{}", w[0]);
    assert!(w.iter().any(|m| m.contains("[2000, 2000, 2000, 2000]")));
    assert!(w[0].contains("omega_max = 1500"), "{}", w[0]);
    assert!(
        w[0].contains("1 clamped step(s) since the last warning"),
        "{}",
        w[0]
    );
    // the later ones count the clamped steps in between (about a second's worth)
    let counted: u64 = w[1]
        .split(';')
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!((999..=1001).contains(&counted), "{}", w[1]);
}

#[test]
fn bad_values_are_refused_naming_the_parameter() {
    let cases: &[(&str, f64, &str)] = &[
        ("motor_tau", -0.01, "motor_tau = -0.01 must be >= 0"),
        ("motor_tau", f64::NAN, "motor_tau = NaN must be finite"),
        ("motor_tau", f64::INFINITY, "motor_tau = inf must be finite"),
        (
            "sensor_delay_samples",
            1001.0,
            "sensor_delay_samples = 1001 must be <= 1000",
        ),
        (
            "sensor_delay_samples",
            -1.0,
            "sensor_delay_samples = -1 must be >= 0",
        ),
    ];
    for &(name, x, want) in cases {
        match Sim::try_new(|v| set(v, name, x)) {
            Ok(_) => panic!("{name} = {x} accepted"),
            Err(e) => assert!(format!("{e:?}").contains(want), "{name} = {x}: {e:?}"),
        }
    }
    // the largest delay is accepted
    let mut sim = Sim::new(|v| set(v, "sensor_delay_samples", 1000.0));
    sim.step(1e-3);
    assert_eq!(fmu_plant::MAX_SENSOR_DELAY_SAMPLES, 1000);
}
