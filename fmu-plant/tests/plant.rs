//! The plant driven through the `Model` trait, against analytic or independent expectations.

#![allow(clippy::disallowed_methods)] // std's functions as independent references

use fmi_cs::{
    find_var, states_of, Causality, Log, LogStatus, Model, ModelError, Role, Values, VarType,
    Variability,
};
use fmu_plant::{vr, Plant, HOVER_OMEGA};

// Table 1 (docs/model.md), written out independently of the table's start values.
const M: f64 = 0.650;
const L: f64 = 0.235;
const B: f64 = 2.980e-6;
const D: f64 = 7.5e-7;
const JR: f64 = 3.357e-5;
const IX: f64 = 7.5e-3;
const IY: f64 = 7.5e-3;
const IZ: f64 = 1.3e-3;
const A_DRAG: f64 = 0.25;
const G: f64 = 9.81;

fn vref(name: &str) -> u32 {
    find_var(Plant::VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

struct Sim {
    plant: Plant,
    v: Values,
    log: Log,
    t: f64,
}

impl Sim {
    /// Start values, then `setup` (parameters, inputs), then initialize at `t0`.
    fn try_new(t0: f64, setup: impl FnOnce(&mut Values)) -> Result<Sim, ModelError> {
        let mut v = Values::from_start(Plant::VARIABLES);
        setup(&mut v);
        let mut log = Log::capture(Plant::INFO.log_categories);
        assert!(log.set("logEvents", true));
        let mut plant = Plant::new();
        plant.initialize(&mut v, t0, &mut log)?;
        Ok(Sim {
            plant,
            v,
            log,
            t: t0,
        })
    }

    fn new(setup: impl FnOnce(&mut Values)) -> Sim {
        Self::try_new(0.0, setup).expect("initialize")
    }

    fn try_step(&mut self, h: f64) -> Result<(), ModelError> {
        self.plant.do_step(&mut self.v, self.t, h, &mut self.log)?;
        self.t += h;
        Ok(())
    }

    fn step(&mut self, h: f64) {
        self.try_step(h).expect("step");
    }

    fn get(&self, name: &str) -> f64 {
        self.v.raw(vref(name))
    }

    fn set(&mut self, name: &str, x: f64) {
        self.v.set_raw(vref(name), x);
        self.plant
            .update_outputs(&mut self.v, self.t, &mut self.log)
            .expect("update_outputs");
    }

    fn events(&self) -> Vec<String> {
        self.log
            .captured()
            .iter()
            .filter(|(_, c, _)| c == "logEvents")
            .map(|(_, _, m)| m.clone())
            .collect()
    }
}

fn set(v: &mut Values, name: &str, x: f64) {
    v.set_raw(vref(name), x);
}

fn set_omegas(v: &mut Values, w: [f64; 4]) {
    for (i, wi) in w.iter().enumerate() {
        set(v, &format!("omega{}", i + 1), *wi);
    }
}

const STATE: [&str; 12] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "phi",
    "theta",
    "psi",
    "phi_dot",
    "theta_dot",
    "psi_dot",
];

fn hover() -> f64 {
    (M * G / (4.0 * B)).sqrt()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------------------------------
// Table and description

#[test]
fn variable_table_is_consistent() {
    let vars = Plant::VARIABLES;
    for (i, v) in vars.iter().enumerate() {
        assert_eq!(v.vr as usize, i, "{} has vr {} at index {i}", v.name, v.vr);
        assert!(!v.description.is_empty(), "{} has no description", v.name);
        assert_eq!(
            vars.iter().filter(|w| w.name == v.name).count(),
            1,
            "{} twice",
            v.name
        );
        if v.ty == VarType::Real
            && !v.name.starts_with("dist_gain_")
            && v.role != Role::EventIndicator
        {
            let u = v.unit.unwrap_or_else(|| panic!("{} has no unit", v.name));
            let allowed = [
                "m", "m/s", "m/s2", "rad", "rad/s", "rad/s2", "s", "kg", "kg.m2", "kg/s", "N",
                "N.m", "N.s2", "N.m.s2",
            ];
            assert!(allowed.contains(&u), "{}: unit {u}", v.name);
        }
        if v.causality == Causality::Parameter && !v.name.starts_with("dist_gain_") {
            assert_eq!(v.variability, Variability::Fixed, "{}", v.name);
        }
        // Model Exchange: an output or a derivative depends on inputs and states
        let is_state = |r: u32| states_of(vars).any(|(s, _)| s == r);
        for &d in v.depends_on {
            assert!(
                vars[d as usize].causality == Causality::Input || is_state(d),
                "{} depends on {d}, neither an input nor a state",
                v.name
            );
        }
        assert!(
            v.depends_on.windows(2).all(|w| w[0] < w[1]),
            "{}: dependencies not sorted by value reference",
            v.name
        );
    }
    // The docs/interface.md contract, by causality.
    let check = |names: &[&str], c: Causality| {
        for n in names {
            let v = find_var(vars, n).unwrap_or_else(|| panic!("missing {n}"));
            assert_eq!(v.causality, c, "{n}");
        }
    };
    check(
        &[
            "omega1",
            "omega2",
            "omega3",
            "omega4",
            "d_ext_x",
            "d_ext_y",
            "d_ext_z",
            "d_ext_phi",
            "d_ext_theta",
            "d_ext_psi",
        ],
        Causality::Input,
    );
    check(&STATE, Causality::Output);
    check(
        &[
            "meas_x",
            "meas_y",
            "meas_z",
            "meas_phi",
            "meas_theta",
            "meas_psi",
            "d_x",
            "d_y",
            "d_z",
            "d_phi",
            "d_theta",
            "d_psi",
            "U_p",
            "U_phi",
            "U_theta",
            "U_psi",
            "Omega_r",
            "f1",
            "f2",
            "f3",
            "f4",
            "tau1",
            "tau2",
            "tau3",
            "tau4",
        ],
        Causality::Output,
    );
    check(
        &[
            "mass",
            "arm_length",
            "thrust_coeff",
            "torque_coeff",
            "rotor_inertia",
            "Ix",
            "Iy",
            "Iz",
            "Ax",
            "Ay",
            "Az",
            "g",
            "x0",
            "y0",
            "z0",
            "phi0",
            "theta0",
            "psi0",
            "vx0",
            "vy0",
            "vz0",
            "phi_dot0",
            "theta_dot0",
            "psi_dot0",
            "disturbances",
            "dist_gain_x",
            "dist_gain_y",
            "dist_gain_z",
            "dist_gain_phi",
            "dist_gain_theta",
            "dist_gain_psi",
            "disturbance_seed",
            "noise_std_pos",
            "noise_std_att",
            "noise_seed",
            "omega_max",
            "ground_contact",
            "max_internal_step",
        ],
        Causality::Parameter,
    );
    // Types and direct dependencies.
    for n in ["disturbances", "ground_contact"] {
        assert_eq!(find_var(vars, n).unwrap().ty, VarType::Boolean, "{n}");
    }
    for n in ["disturbance_seed", "noise_seed"] {
        assert_eq!(find_var(vars, n).unwrap().ty, VarType::Integer, "{n}");
    }
    // the mixing's terms (docs/model.md, rotor mixing): exactly the inputs each one contains,
    // and the rotor states of the same rotors (applied when motor_tau > 0: a superset)
    let w = [vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4];
    let r = [
        vref("omega1_rotor"),
        vref("omega2_rotor"),
        vref("omega3_rotor"),
        vref("omega4_rotor"),
    ];
    let all = [w[0], w[1], w[2], w[3], r[0], r[1], r[2], r[3]];
    for n in ["U_p", "U_psi", "Omega_r"] {
        assert_eq!(find_var(vars, n).unwrap().depends_on, &all, "{n}");
    }
    assert_eq!(
        find_var(vars, "U_phi").unwrap().depends_on,
        &[w[1], w[3], r[1], r[3]]
    );
    assert_eq!(
        find_var(vars, "U_theta").unwrap().depends_on,
        &[w[0], w[2], r[0], r[2]]
    );
    for (i, wi) in w.iter().enumerate() {
        for n in [
            format!("f{}", i + 1),
            format!("tau{}", i + 1),
            format!("omega{}_applied", i + 1),
        ] {
            assert_eq!(find_var(vars, &n).unwrap().depends_on, &[*wi, r[i]], "{n}");
        }
    }
    for c in ["x", "y", "z", "phi", "theta", "psi"] {
        let d = find_var(vars, &format!("d_{c}")).unwrap();
        assert_eq!(d.depends_on, &[vref(&format!("d_ext_{c}"))], "d_{c}");
        // an ideal sensor is continuous in Model Exchange: its true state
        assert_eq!(
            find_var(vars, &format!("meas_{c}")).unwrap().depends_on,
            &[vref(c)],
            "meas_{c}"
        );
    }
    for n in STATE {
        assert!(find_var(vars, n).unwrap().depends_on.is_empty(), "{n}");
    }
    // The vr constants name the right variables.
    let pairs = [
        ("omega1", vr::OMEGA1),
        ("omega4", vr::OMEGA4),
        ("d_ext_psi", vr::D_EXT_PSI),
        ("x", vr::X),
        ("psi_dot", vr::PSI_DOT),
        ("meas_psi", vr::MEAS_PSI),
        ("d_psi", vr::D_PSI),
        ("U_p", vr::U_P),
        ("Omega_r", vr::OMEGA_R),
        ("tau4", vr::TAU4),
        ("mass", vr::MASS),
        ("g", vr::G),
        ("psi_dot0", vr::PSI_DOT0),
        ("disturbances", vr::DISTURBANCES),
        ("dist_gain_psi", vr::DIST_GAIN_PSI),
        ("disturbance_seed", vr::DISTURBANCE_SEED),
        ("noise_seed", vr::NOISE_SEED),
        ("omega_max", vr::OMEGA_MAX),
        ("ground_contact", vr::GROUND_CONTACT),
        ("max_internal_step", vr::MAX_INTERNAL_STEP),
        ("on_ground", vr::ON_GROUND),
    ];
    for (n, r) in pairs {
        assert_eq!(vref(n), r, "{n}");
    }
}

#[test]
fn start_values() {
    let start = |n: &str| find_var(Plant::VARIABLES, n).unwrap().start.unwrap();
    let expect = [
        ("mass", M),
        ("arm_length", L),
        ("thrust_coeff", B),
        ("torque_coeff", D),
        ("rotor_inertia", JR),
        ("Ix", IX),
        ("Iy", IY),
        ("Iz", IZ),
        ("Ax", A_DRAG),
        ("Ay", A_DRAG),
        ("Az", A_DRAG),
        ("g", G),
        ("x0", 0.0),
        ("y0", 2.0),
        ("z0", 0.0),
        ("disturbances", 1.0),
        ("dist_gain_x", 1.0),
        ("dist_gain_psi", 1.0),
        ("disturbance_seed", 1.0),
        ("noise_std_pos", 0.0),
        ("noise_std_att", 0.0),
        ("noise_seed", 2.0),
        ("omega_max", 1500.0),
        ("ground_contact", 1.0),
        ("max_internal_step", 1e-3),
        ("d_ext_z", 0.0),
    ];
    for (n, x) in expect {
        assert_eq!(start(n), x, "{n}");
    }
    for n in ["noise_std_pos", "noise_std_att"] {
        assert_eq!(find_var(Plant::VARIABLES, n).unwrap().min, Some(0.0));
    }
}

#[test]
fn parameter_reader_reads_the_declared_defaults() {
    use fmi_cs::Parameters;
    use fmu_plant::PlantParameters;
    let s = PlantParameters::start();
    assert_eq!(
        PlantParameters::read(&Values::from_start(Plant::VARIABLES)),
        Ok(s)
    );
    let p = s.p;
    assert_eq!(
        [p.m, p.l, p.b, p.d, p.jr, p.ix, p.iy, p.iz, p.ax, p.ay, p.az, p.g],
        [M, L, B, D, JR, IX, IY, IZ, A_DRAG, A_DRAG, A_DRAG, G]
    );
    assert!(p.ground_contact && s.disturbances);
    assert_eq!((s.disturbance_seed, s.noise_seed), (1, 2));
    assert_eq!(s.x0[8], 2.0, "y0 in the paper's state order");
    // the step checks the tunable gains for finiteness only: they have no bounds
    for &r in &vr::DIST_GAINS {
        let g = &Plant::VARIABLES[r as usize];
        assert!(g.min.is_none() && g.max.is_none(), "{}", g.name);
    }
    // strict bounds (> 0) where the model divides by the parameter or needs it positive,
    // inclusive ones (>= 0) elsewhere; both with min = 0 in the XML
    for n in Plant::VARIABLES.iter().filter(|v| v.min.is_some()) {
        let strict = [
            "mass",
            "arm_length",
            "thrust_coeff",
            "torque_coeff",
            "Ix",
            "Iy",
            "Iz",
            "omega_max",
            "max_internal_step",
            "max_pitch",
            "sensor_period",
        ]
        .contains(&n.name);
        assert_eq!(n.min, Some(0.0), "{}", n.name);
        assert_eq!(n.min_exclusive, strict, "{}", n.name);
    }
}

#[test]
fn hover_speed_literal_matches_formula() {
    let formula = (M * G / (4.0 * B)).sqrt();
    assert!(
        rel(HOVER_OMEGA, formula) < 1e-12,
        "{HOVER_OMEGA} vs {formula}"
    );
    for i in 1..=4 {
        let s = find_var(Plant::VARIABLES, &format!("omega{i}"))
            .unwrap()
            .start
            .unwrap();
        assert_eq!(s, HOVER_OMEGA);
    }
}

#[test]
fn model_info() {
    let info = Plant::INFO;
    assert_eq!(info.model_name, "QuadrotorPlant");
    assert_eq!(info.model_identifier, "QuadrotorPlant");
    assert_eq!(
        (
            info.default_start_time,
            info.default_stop_time,
            info.default_step_size
        ),
        (0.0, 120.0, 0.001)
    );
    assert!(info.log_categories.iter().any(|c| c.name == "logEvents"));
    let doc = info.documentation_html;
    assert!(!doc.contains("<html") && !doc.contains("<body"));
    assert!(doc.contains("<h2>") && doc.contains("<pre>"));
}

// ---------------------------------------------------------------------------------------
// Initialization

#[test]
fn outputs_at_start() {
    let s = Sim::new(|_| {});
    assert_eq!((s.get("x"), s.get("y"), s.get("z")), (0.0, 2.0, 0.0));
    for n in [
        "vx",
        "vy",
        "vz",
        "phi",
        "theta",
        "psi",
        "phi_dot",
        "theta_dot",
        "psi_dot",
    ] {
        assert_eq!(s.get(n), 0.0, "{n}");
    }
    for c in ["x", "y", "z", "phi", "theta", "psi"] {
        assert_eq!(s.get(&format!("meas_{c}")), s.get(c), "meas_{c}");
    }
    assert_eq!(s.get("on_ground"), 1.0);
    assert!(rel(s.get("U_p"), M * G) < 1e-12);
    assert!(
        s.get("U_phi").abs() < 1e-18
            && s.get("U_theta").abs() < 1e-18
            && s.get("U_psi").abs() < 1e-18
    );
    assert_eq!(s.get("Omega_r"), 0.0);
    assert_eq!(s.get("d_x"), 0.0);
    assert_eq!(s.get("d_y"), 0.0);
    assert!((s.get("d_z") - 0.1).abs() < 1e-15);
    // d_phi is a Gaussian sample around 0.75, d_theta in [-0.5, 0.5]
    assert!(s.get("d_phi") != 0.0 && s.get("d_phi").abs() < 3.0);
    assert!(s.get("d_theta").abs() <= 0.5);
}

#[test]
fn initialize_is_idempotent() {
    let mut s = Sim::new(|v| set(v, "noise_std_pos", 0.1));
    let (p0, v0) = (s.plant.clone(), s.v.clone());
    s.plant.initialize(&mut s.v, 0.0, &mut s.log).unwrap();
    assert_eq!(s.plant, p0);
    assert_eq!(s.v, v0);
    // after a flight, initializing again gives the fresh instance again
    for _ in 0..100 {
        s.step(0.01);
    }
    assert_ne!(s.v, v0);
    s.plant.initialize(&mut s.v, 0.0, &mut s.log).unwrap();
    assert_eq!(s.plant, p0);
    assert_eq!(s.v, v0);
}

#[test]
fn invalid_parameters_are_named() {
    let cases: &[(&str, f64, &str)] = &[
        ("mass", -1.0, "mass = -1 must be > 0"),
        ("mass", 0.0, "must be > 0"),
        ("arm_length", 0.0, "must be > 0"),
        ("thrust_coeff", -1e-6, "must be > 0"),
        ("torque_coeff", 0.0, "must be > 0"),
        ("Ix", 0.0, "must be > 0"),
        ("Iy", -1.0, "must be > 0"),
        ("Iz", 0.0, "must be > 0"),
        ("omega_max", 0.0, "must be > 0"),
        ("max_internal_step", 0.0, "must be > 0"),
        ("max_internal_step", -1e-3, "must be > 0"),
        ("rotor_inertia", -1.0, "must be >= 0"),
        ("Ax", -0.1, "must be >= 0"),
        ("Ay", -0.1, "must be >= 0"),
        ("Az", -0.1, "must be >= 0"),
        ("g", -9.81, "must be >= 0"),
        ("noise_std_pos", -1.0, "must be >= 0"),
        ("noise_std_att", -1.0, "must be >= 0"),
        ("mass", f64::NAN, "must be finite"),
        ("Ix", f64::INFINITY, "must be finite"),
        ("x0", f64::NAN, "must be finite"),
        ("psi_dot0", f64::NEG_INFINITY, "must be finite"),
        ("dist_gain_theta", f64::NAN, "must be finite"),
        ("z0", -0.5, "must be >= 0 when ground_contact"),
    ];
    for &(name, x, msg) in cases {
        let err = Sim::try_new(0.0, |v| set(v, name, x))
            .err()
            .unwrap_or_else(|| panic!("{name} = {x} accepted"));
        assert!(!err.discard);
        assert!(
            err.message.starts_with(&format!("{name} = ")),
            "{name}: {}",
            err.message
        );
        assert!(err.message.contains(msg), "{name}: {}", err.message);
    }
    // zero is fine where >= 0 is asked, and z0 < 0 without ground contact
    for name in ["rotor_inertia", "Ax", "Ay", "Az", "g", "noise_std_pos"] {
        assert!(Sim::try_new(0.0, |v| set(v, name, 0.0)).is_ok(), "{name}");
    }
    assert!(Sim::try_new(0.0, |v| {
        set(v, "ground_contact", 0.0);
        set(v, "z0", -1.0);
    })
    .is_ok());
}

// ---------------------------------------------------------------------------------------
// Dynamics

fn airborne_quiet(v: &mut Values) {
    set(v, "disturbances", 0.0);
    set(v, "z0", 1.0);
}

#[test]
fn hover_equilibrium() {
    let mut s = Sim::new(airborne_quiet);
    for _ in 0..10_000 {
        s.step(1e-3);
    }
    assert!((s.t - 10.0).abs() < 1e-9);
    let expect = [0.0, 2.0, 1.0];
    for (i, n) in ["x", "y", "z"].iter().enumerate() {
        assert!((s.get(n) - expect[i]).abs() < 1e-9, "{n} = {}", s.get(n));
    }
    for n in &STATE[3..] {
        assert!(s.get(n).abs() < 1e-9, "{n} = {}", s.get(n));
    }
    assert_eq!(s.get("on_ground"), 0.0);
}

#[test]
fn roll_pitch_yaw_torques_give_the_angular_accelerations() {
    let wh = hover();
    let delta = 5.0;
    let h = 1e-3;
    // roll: w4 up, w2 down -> U_phi = b (w4^2 - w2^2) = 4 b wh delta, phi_ddot = l/Ix U_phi
    let mut s = Sim::new(|v| {
        airborne_quiet(v);
        set_omegas(v, [wh, wh - delta, wh, wh + delta]);
    });
    let u_phi = B * ((wh + delta).powi(2) - (wh - delta).powi(2));
    assert!(rel(s.get("U_phi"), u_phi) < 1e-12);
    s.step(h);
    let alpha = L / IX * u_phi;
    assert!(
        rel(s.get("phi_dot") / h, alpha) < 1e-9,
        "{} vs {alpha}",
        s.get("phi_dot") / h
    );
    assert!(rel(s.get("phi"), 0.5 * alpha * h * h) < 1e-9);

    // pitch: w3 up, w1 down -> U_theta = 4 b wh delta, theta_ddot = l/Iy U_theta (Omega_r = 0)
    let mut s = Sim::new(|v| {
        airborne_quiet(v);
        set_omegas(v, [wh - delta, wh, wh + delta, wh]);
    });
    assert_eq!(s.get("Omega_r"), 0.0);
    s.step(h);
    let alpha = L / IY * B * ((wh + delta).powi(2) - (wh - delta).powi(2));
    assert!(rel(s.get("theta_dot") / h, alpha) < 1e-12);
    assert!(rel(s.get("theta"), 0.5 * alpha * h * h) < 1e-12);

    // yaw: w1, w3 up, w2, w4 down -> U_psi = 2 d ((wh+delta)^2 - (wh-delta)^2), psi_ddot = U_psi/Iz
    let mut s = Sim::new(|v| {
        airborne_quiet(v);
        set_omegas(v, [wh + delta, wh - delta, wh + delta, wh - delta]);
    });
    let u_psi = 2.0 * D * ((wh + delta).powi(2) - (wh - delta).powi(2));
    assert!(rel(s.get("U_psi"), u_psi) < 1e-12);
    s.step(h);
    let alpha = u_psi / IZ;
    assert!(rel(s.get("psi_dot") / h, alpha) < 1e-12);
    assert!(rel(s.get("psi"), 0.5 * alpha * h * h) < 1e-12);
}

#[test]
fn gyroscopic_coupling() {
    // Omega_r != 0 with a pitch rate gives phi_ddot = theta_dot Omega_r Jr / Ix; the yaw
    // torque of the same rotor speeds is cancelled by an equal and opposite d_ext_psi.
    let wh = hover();
    for sign in [1.0, -1.0] {
        let delta = 20.0 * sign;
        let theta_dot0 = 0.5;
        let mut s = Sim::new(|v| {
            airborne_quiet(v);
            set(v, "theta_dot0", theta_dot0);
            set_omegas(v, [wh + delta, wh - delta, wh + delta, wh - delta]);
        });
        let omega_r = 4.0 * delta;
        assert_eq!(s.get("Omega_r"), omega_r);
        let u_psi = s.get("U_psi");
        s.set("d_ext_psi", -u_psi / IZ);
        assert_eq!(s.get("d_psi"), -u_psi / IZ);
        let h = 1e-4;
        s.step(h);
        let alpha = theta_dot0 * omega_r * JR / IX;
        assert!(
            rel(s.get("phi_dot") / h, alpha) < 1e-6,
            "{} vs {alpha}",
            s.get("phi_dot") / h
        );
        assert!(s.get("psi_dot").abs() < 1e-12);
    }
}

#[test]
fn free_fall() {
    let z0 = 100.0;
    let mut s = Sim::new(|v| {
        set(v, "disturbances", 0.0);
        set(v, "z0", z0);
        for n in ["Ax", "Ay", "Az"] {
            set(v, n, 0.0);
        }
        set_omegas(v, [0.0; 4]);
    });
    for k in 1..=3000 {
        s.step(1e-3);
        let t = k as f64 * 1e-3;
        assert!(
            (s.get("z") - (z0 - 0.5 * G * t * t)).abs() < 1e-9,
            "z at {t}"
        );
        assert!((s.get("vz") + G * t).abs() < 1e-9, "vz at {t}");
    }
    assert_eq!(s.get("x"), 0.0);
    assert_eq!(s.get("phi"), 0.0);
}

#[test]
fn drag_decay() {
    let vx0 = 2.0;
    let mut s = Sim::new(|v| {
        airborne_quiet(v);
        set(v, "z0", 10.0);
        set(v, "vx0", vx0);
    });
    let k = A_DRAG / M;
    for n in 1..=5000 {
        s.step(1e-3);
        let t = n as f64 * 1e-3;
        let e = (-k * t).exp();
        assert!(rel(s.get("vx"), vx0 * e) < 1e-9, "vx at {t}");
        assert!(rel(s.get("x"), vx0 / k * (1.0 - e)) < 1e-9, "x at {t}");
    }
    assert!((s.get("z") - 10.0).abs() < 1e-9);
}

#[test]
fn mixing_outputs_hand_computed() {
    let mut s = Sim::new(|_| {});
    for (i, w) in [400.0, 500.0, 600.0, 700.0].iter().enumerate() {
        s.set(&format!("omega{}", i + 1), *w);
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs();
    assert!(close(s.get("U_p"), 3.7548));
    assert!(close(s.get("U_phi"), 0.7152));
    assert!(close(s.get("U_theta"), 0.596));
    assert!(close(s.get("U_psi"), -0.165));
    assert_eq!(s.get("Omega_r"), -200.0);
    for (i, (f, tau)) in [
        (0.4768, 0.12),
        (0.745, 0.1875),
        (1.0728, 0.27),
        (1.4602, 0.3675),
    ]
    .iter()
    .enumerate()
    {
        assert!(close(s.get(&format!("f{}", i + 1)), *f), "f{}", i + 1);
        assert!(close(s.get(&format!("tau{}", i + 1)), *tau), "tau{}", i + 1);
    }
    // the applied speeds are clamped to [0, omega_max]
    s.set("omega1", 2000.0);
    s.set("omega2", -100.0);
    assert!(close(s.get("f1"), B * 1500.0 * 1500.0));
    assert_eq!(s.get("f2"), 0.0);
    assert_eq!(s.get("Omega_r"), 1500.0 - 0.0 + 600.0 - 700.0);
    // state outputs are untouched by an input set
    assert_eq!(s.get("z"), 0.0);
}

// ---------------------------------------------------------------------------------------
// Disturbances

/// On the ground with the rotors off: the state is frozen, so the profiles can be read for
/// the whole mission cheaply.
fn parked(v: &mut Values) {
    set_omegas(v, [0.0; 4]);
}

#[test]
fn disturbance_profile_values_and_holding() {
    let mut s = Sim::new(parked);
    let h = 0.25;
    let (mut prev_phi, mut prev_theta, mut prev_psi) =
        (s.get("d_phi"), s.get("d_theta"), s.get("d_psi"));
    let (mut changes_phi, mut changes_psi) = (0, 0);
    for n in 1..=480 {
        s.step(h);
        let t = n as f64 * h;
        assert!((s.get("d_x") - (0.1 * t).sin()).abs() < 1e-12, "d_x at {t}");
        assert_eq!(
            s.get("d_y"),
            if t >= 50.0 { 1.0 } else { 0.0 },
            "d_y at {t}"
        );
        let dz = if t < 100.0 { 0.1 + 0.01 * t } else { 0.0 };
        assert!((s.get("d_z") - dz).abs() < 1e-12, "d_z at {t}");
        let new_15 = (t / 15.0).fract() == 0.0;
        let new_1 = t.fract() == 0.0;
        let (phi, theta, psi) = (s.get("d_phi"), s.get("d_theta"), s.get("d_psi"));
        assert_eq!(phi != prev_phi, new_15, "d_phi at {t}");
        assert_eq!(theta != prev_theta, new_15, "d_theta at {t}");
        assert_eq!(psi != prev_psi, new_1, "d_psi at {t}");
        assert!(theta.abs() <= 0.5);
        changes_phi += (phi != prev_phi) as u32;
        changes_psi += (psi != prev_psi) as u32;
        (prev_phi, prev_theta, prev_psi) = (phi, theta, psi);
    }
    assert_eq!((changes_phi, changes_psi), (8, 120));
    // parked: the ground held the vehicle exactly
    assert_eq!((s.get("x"), s.get("y"), s.get("z")), (0.0, 2.0, 0.0));
    for n in &STATE[3..] {
        assert_eq!(s.get(n), 0.0, "{n}");
    }
    assert!(s.events().is_empty());
}

#[test]
fn gains_external_inputs_and_switch() {
    let gains = [2.0, -1.0, 3.0, 0.5, 4.0, -2.0];
    let names = ["x", "y", "z", "phi", "theta", "psi"];
    let mut base = Sim::new(parked);
    let mut scaled = Sim::new(|v| {
        parked(v);
        for (n, g) in names.iter().zip(gains) {
            set(v, &format!("dist_gain_{n}"), g);
        }
    });
    let mut off = Sim::new(|v| {
        parked(v);
        set(v, "disturbances", 0.0);
    });
    for _ in 0..60 {
        base.step(1.0);
        scaled.step(1.0);
        off.step(1.0);
    }
    for (i, n) in names.iter().enumerate() {
        let ext = 0.1 * (i + 1) as f64;
        scaled.set(&format!("d_ext_{n}"), ext);
        off.set(&format!("d_ext_{n}"), ext);
        let d = format!("d_{n}");
        assert!(
            (scaled.get(&d) - (gains[i] * base.get(&d) + ext)).abs() < 1e-14,
            "{d}"
        );
        assert_eq!(off.get(&d), ext, "{d} with disturbances off");
    }
    // the gains are tunable: a new gain is reported at once
    scaled.set("dist_gain_y", 5.0);
    assert!((scaled.get("d_y") - (5.0 + 0.2)).abs() < 1e-14);
}

#[test]
fn d_y_jumps_exactly_at_50_s_on_any_grid() {
    // Only d_y acts: vy' = -(Ay/m) vy + d_y, so vy = (m/Ay) (1 - exp(-(Ay/m) (t - 50))) after 50 s.
    let setup = |v: &mut Values| {
        set(v, "z0", 10.0);
        for n in ["x", "z", "phi", "theta", "psi"] {
            set(v, &format!("dist_gain_{n}"), 0.0);
        }
    };
    let k = A_DRAG / M;
    let vy = |t: f64| {
        if t <= 50.0 {
            0.0
        } else {
            (1.0 - (-k * (t - 50.0)).exp()) / k
        }
    };
    let y = |t: f64| {
        if t <= 50.0 {
            2.0
        } else {
            2.0 + (t - 50.0) / k - (1.0 - (-k * (t - 50.0)).exp()) / (k * k)
        }
    };
    for h in [0.7, 0.5, 0.3, 0.013] {
        let mut s = Sim::new(setup);
        let mut n = 0u32;
        while s.t < 55.0 {
            s.step(h);
            n += 1;
            let t = n as f64 * h;
            assert!(
                (s.get("vy") - vy(t)).abs() < 1e-9,
                "h = {h}: vy at {t}: {} vs {}",
                s.get("vy"),
                vy(t)
            );
            assert!((s.get("y") - y(t)).abs() < 1e-9, "h = {h}: y at {t}");
            if t > 45.0 {
                assert_eq!(
                    s.get("d_y"),
                    if t >= 50.0 - 1e-9 { 1.0 } else { 0.0 },
                    "h = {h}: d_y at {t}"
                );
            }
        }
    }
}

#[test]
fn step_across_100_s_equals_steps_split_at_100_s() {
    // Start at t0 = 99.3 (sample instants at 99.3 + k), all profiles on, flying.
    let setup = |v: &mut Values| {
        set(v, "z0", 5.0);
        set(v, "noise_std_pos", 0.01);
    };
    let mut one = Sim::try_new(99.3, setup).unwrap();
    let mut two = Sim::try_new(99.3, setup).unwrap();
    one.step(1.3);
    two.step(0.7);
    assert!((two.t - 100.0).abs() < 1e-12);
    two.step(0.6);
    for n in STATE {
        let (a, b) = (one.get(n), two.get(n));
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{n}: {a} vs {b}");
    }
    assert_eq!(one.get("d_z"), 0.0);
    // and the ramp did act until 100 s: z rose faster than without it
    let mut no_ramp = Sim::try_new(99.3, |v| {
        setup(v);
        set(v, "dist_gain_z", 0.0);
    })
    .unwrap();
    no_ramp.step(1.3);
    assert!(one.get("vz") - no_ramp.get("vz") > 0.5);
}

#[test]
fn same_seed_same_flight_bit_for_bit() {
    let fly = |seed: i32, noise_seed: i32| {
        let mut s = Sim::new(|v| {
            set(v, "z0", 5.0);
            set(v, "disturbance_seed", seed as f64);
            set(v, "noise_seed", noise_seed as f64);
            set(v, "noise_std_pos", 0.01);
            set(v, "noise_std_att", 0.001);
            // open loop the paper's disturbances tumble the vehicle past pi/2 after ~2.4 s:
            // let eq. 1 run on (this test is about the random streams)
            set(v, "max_pitch", 1e3);
        });
        for _ in 0..2000 {
            s.step(0.01);
        }
        s
    };
    let a = fly(1, 2);
    let b = fly(1, 2);
    assert_eq!(a.plant, b.plant);
    for v in Plant::VARIABLES {
        assert_eq!(
            a.v.raw(v.vr).to_bits(),
            b.v.raw(v.vr).to_bits(),
            "{}",
            v.name
        );
    }
    let c = fly(7, 2);
    assert_ne!(a.get("d_phi"), c.get("d_phi"));
    assert_ne!(a.get("phi"), c.get("phi"));
    let d = fly(1, 3);
    for n in STATE {
        assert_eq!(
            a.get(n).to_bits(),
            d.get(n).to_bits(),
            "{n}: the noise seed changes the flight"
        );
    }
    assert_ne!(a.get("meas_x"), d.get("meas_x"));
    // negative seeds are legal and distinct
    let e = fly(-1, 2);
    assert_ne!(a.get("d_psi"), e.get("d_psi"));
}

#[test]
fn random_sequence_independent_of_the_communication_grid() {
    let mut fine = Sim::new(parked);
    let mut coarse = Sim::new(parked);
    let mut compared = 0;
    for n in 1..=5000 {
        for _ in 0..7 {
            fine.step(1e-3);
        }
        coarse.step(7e-3);
        for d in ["d_phi", "d_theta", "d_psi"] {
            assert_eq!(
                fine.get(d).to_bits(),
                coarse.get(d).to_bits(),
                "{d} at step {n} (t = {})",
                coarse.t
            );
        }
        compared += 1;
    }
    assert_eq!(compared, 5000);
    assert!((coarse.t - 35.0).abs() < 1e-9);
    assert_eq!(fine.plant.profiles(), coarse.plant.profiles());
    assert_eq!(fine.plant.profiles().samplers()[2].index(), 35);
}

// ---------------------------------------------------------------------------------------
// Sensor

#[test]
fn sensor_noise() {
    let mut quiet = Sim::new(|v| set(v, "z0", 3.0));
    for _ in 0..200 {
        quiet.step(0.01);
        for c in ["x", "y", "z", "phi", "theta", "psi"] {
            assert_eq!(
                quiet.get(&format!("meas_{c}")).to_bits(),
                quiet.get(c).to_bits(),
                "meas_{c}"
            );
        }
    }
    let (sp, sa) = (0.02, 0.003);
    let mut noisy = Sim::new(|v| {
        set(v, "z0", 3.0);
        set(v, "noise_std_pos", sp);
        set(v, "noise_std_att", sa);
    });
    let n = 4000;
    let (mut e_pos, mut e_att) = (0.0, 0.0);
    for _ in 0..n {
        noisy.step(1e-3);
        e_pos += (noisy.get("meas_y") - noisy.get("y")).powi(2);
        e_att += (noisy.get("meas_theta") - noisy.get("theta")).powi(2);
    }
    let (std_pos, std_att) = ((e_pos / n as f64).sqrt(), (e_att / n as f64).sqrt());
    assert!((std_pos / sp - 1.0).abs() < 0.05, "{std_pos}");
    assert!((std_att / sa - 1.0).abs() < 0.05, "{std_att}");
    // a set of an input at a communication point does not redraw the noise
    let m = noisy.get("meas_x");
    noisy.set("omega1", 700.0);
    assert_eq!(noisy.get("meas_x"), m);
}

// ---------------------------------------------------------------------------------------
// Ground contact

#[test]
fn rests_exactly_on_the_ground_with_rotors_off() {
    let mut s = Sim::new(|v| {
        parked(v);
        set(v, "disturbances", 0.0);
    });
    let before = s.v.clone();
    for _ in 0..10_000 {
        s.step(1e-3);
    }
    for n in STATE {
        assert_eq!(s.get(n).to_bits(), before.raw(vref(n)).to_bits(), "{n}");
    }
    assert_eq!(s.get("on_ground"), 1.0);
    // just below the weight: still resting
    let mut s = Sim::new(|v| set_omegas(v, [hover() * 0.99; 4]));
    s.set("dist_gain_z", 0.0);
    for _ in 0..1000 {
        s.step(1e-3);
    }
    assert_eq!(s.get("z"), 0.0);
    assert!(s.events().is_empty());
}

#[test]
fn lifts_off_smoothly_when_thrust_exceeds_weight() {
    let wh = hover();
    let mut s = Sim::new(|v| {
        set(v, "disturbances", 0.0);
        set(v, "Az", 0.0);
        set_omegas(v, [1.05 * wh; 4]);
    });
    assert_eq!(s.get("on_ground"), 1.0);
    let a = (1.05f64 * 1.05 - 1.0) * G; // (U_p - m g)/m from rest
    for n in 1..=1000 {
        s.step(1e-3);
        let t = n as f64 * 1e-3;
        assert!((s.get("z") - 0.5 * a * t * t).abs() < 1e-9, "z at {t}");
        assert!((s.get("vz") - a * t).abs() < 1e-9, "vz at {t}");
    }
    assert_eq!(s.get("on_ground"), 0.0);
    let ev = s.events();
    assert_eq!(ev.len(), 1, "{ev:?}");
    assert!(ev[0].starts_with("lift-off at t = 0.001 s"), "{}", ev[0]);
}

#[test]
fn touchdown_clamps_to_the_ground() {
    let mut s = Sim::new(|v| {
        set(v, "disturbances", 0.0);
        set(v, "z0", 0.5);
        set(v, "vx0", 0.3);
        set(v, "phi_dot0", 0.1);
        set_omegas(v, [0.0; 4]);
    });
    assert_eq!(s.get("on_ground"), 0.0);
    let mut landed_at = None;
    for n in 1..=1000 {
        s.step(1e-3);
        if landed_at.is_none() && s.get("on_ground") == 1.0 {
            landed_at = Some(n);
            assert_eq!(s.get("z"), 0.0);
            for v in ["vx", "vy", "vz", "phi_dot", "theta_dot", "psi_dot"] {
                assert_eq!(s.get(v), 0.0, "{v} after touchdown");
            }
        }
        assert!(s.get("z") >= 0.0);
    }
    // free fall with drag from 0.5 m: touchdown after sqrt(2 0.5 / g) = 0.319 s and a little
    let n = landed_at.expect("landed");
    assert!((320..=330).contains(&n), "landed at step {n}");
    let x_landed = s.get("x");
    assert!(x_landed > 0.09 && x_landed < 0.1);
    let ev = s.events();
    assert_eq!(ev.len(), 1, "{ev:?}");
    assert!(ev[0].starts_with("touchdown at t = "), "{}", ev[0]);
    // without ground contact it falls through
    let mut s = Sim::new(|v| {
        set(v, "disturbances", 0.0);
        set(v, "ground_contact", 0.0);
        set(v, "z0", 0.5);
        set_omegas(v, [0.0; 4]);
    });
    for _ in 0..1000 {
        s.step(1e-3);
    }
    assert!(s.get("z") < -3.0);
    assert_eq!(s.get("on_ground"), 0.0);
}

#[test]
fn events_are_not_delivered_when_the_category_is_off() {
    let mut v = Values::from_start(Plant::VARIABLES);
    set(&mut v, "disturbances", 0.0);
    set_omegas(&mut v, [1.1 * hover(); 4]);
    let mut log = Log::capture(Plant::INFO.log_categories);
    let mut p = Plant::new();
    p.initialize(&mut v, 0.0, &mut log).unwrap();
    p.do_step(&mut v, 0.0, 0.1, &mut log).unwrap();
    assert!(!p.on_ground());
    assert!(log.captured().is_empty());
}

// ---------------------------------------------------------------------------------------
// Errors

#[test]
fn non_finite_state_is_named() {
    // disturbances off: every other rate stays exactly 0, so only psi_dot overflows
    let mut s = Sim::new(airborne_quiet);
    s.set("d_ext_psi", f64::MAX);
    let err = s.try_step(1e-3).unwrap_err();
    assert!(err.discard, "a numerical failure discards the step");
    assert_eq!(
        err.message,
        "state psi_dot = inf at t = 0.001 s: the flight diverged"
    );
}

#[test]
fn state_out_of_bounds_is_named() {
    let mut s = Sim::new(airborne_quiet);
    s.step(1.0);
    // psi_dot passes 1e4 rad/s after 1e4 / 1.5e6 = 6.7 ms (yaw has no validity limit)
    s.set("d_ext_psi", 1.5e6);
    let err = s.try_step(0.5).unwrap_err();
    assert!(err.discard);
    assert!(
        err.message.starts_with("state psi_dot = "),
        "{}",
        err.message
    );
    assert!(err.message.contains("at t = 1.007 s"), "{}", err.message);
    assert!(err.message.contains("diverged"));
    let mut s = Sim::new(|v| set(v, "z0", 1.0));
    s.set("d_ext_x", 1e9);
    let err = s.try_step(1e-3).unwrap_err();
    assert!(err.message.starts_with("state vx = "), "{}", err.message);
}

#[test]
fn non_finite_input_is_named() {
    for name in ["omega2", "d_ext_theta"] {
        let mut s = Sim::new(|_| {});
        s.v.set_raw(vref(name), f64::NAN);
        let err = s.try_step(1e-3).unwrap_err();
        assert!(err.message.contains(name), "{}", err.message);
    }
}

#[test]
fn huge_step_is_refused() {
    let mut s = Sim::new(|_| {});
    let before = s.plant.clone();
    let err = s.try_step(1e5).unwrap_err();
    assert!(err.message.contains("max_internal_step"), "{}", err.message);
    assert!(err.message.contains("100000"), "{}", err.message);
    assert_eq!(s.plant, before);
    // the limit itself is fine (not run: 10 s at 1 us would be slow); a coarser internal step
    // makes the big step legal
    let mut s = Sim::new(|v| {
        parked(v);
        set(v, "max_internal_step", 0.5);
    });
    s.step(1e5 / 2.0);
    assert_eq!(s.get("z"), 0.0);
    let err = s.try_step(-1.0).unwrap_err();
    assert!(err.message.contains("h = -1"), "{}", err.message);
}

// ---------------------------------------------------------------------------------------
// FMU state

#[test]
fn serialized_state_resumes_bit_for_bit() {
    let mut a = Sim::new(|v| {
        set(v, "z0", 2.0);
        set(v, "noise_std_att", 0.01);
    });
    for _ in 0..1234 {
        a.step(0.01);
    }
    let bytes = postcard::to_allocvec(&a.plant).unwrap();
    let restored: Plant = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(restored, a.plant);
    let mut b = Sim {
        plant: restored,
        v: a.v.clone(),
        log: Log::silent(Plant::INFO.log_categories),
        t: a.t,
    };
    for _ in 0..1000 {
        a.step(0.01);
        b.step(0.01);
    }
    assert_eq!(a.plant, b.plant);
    assert_eq!(a.v, b.v);
    assert_eq!(
        a.log
            .captured()
            .iter()
            .filter(|m| m.0 != LogStatus::Ok)
            .count(),
        0
    );
}
