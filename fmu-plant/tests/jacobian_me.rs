//! Model Exchange's Jacobian (docs/model-exchange.md "The Jacobian"): the analytic partial
//! derivatives of the 16 derivatives and of every Real output with respect to the 16 states and
//! the 13 Real inputs, against central finite differences of the model's own derivatives and
//! outputs at 1 000 random flying states and inputs (both rotor regimes, disturbances on and
//! off, wind), and the declared `ModelStructure` dependencies against the Jacobian's non-zero
//! pattern.

use fmi_cs::{find_var, Causality, Log, Model, Role, Values, Var, VarType};
use fmu_plant::{vr, Plant, N_STATES};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One random point: a plant initialized, then states and inputs set at random (flying: z
/// well above the ground; |theta| well below the pitch limit; rotor commands inside or well
/// outside the clamp, never within a finite-difference step of a kink).
struct Point {
    plant: Plant,
    v: Values,
    t: f64,
}

fn var(name: &str) -> &'static Var {
    find_var(Plant::VARIABLES, name).unwrap_or_else(|| panic!("no variable {name}"))
}

fn random_point(rng: &mut ChaCha8Rng, motor_tau: f64, disturbances: bool) -> Point {
    let mut v = Values::from_start(Plant::VARIABLES);
    v.set_real(var("motor_tau").vr, motor_tau);
    v.set_bool(var("disturbances").vr, disturbances);
    // Ix != Iy (Table 1 has them equal, which cancels a term of der(psi_dot)), Jr > 0
    v.set_real(var("Iy").vr, 8.1e-3);
    v.set_real(var("z0").vr, 5.0);
    let mut log = Log::capture(Plant::INFO.log_categories);
    let mut plant = Plant::new();
    plant.initialize(&mut v, 0.0, &mut log).expect("initialize");
    let mut e = fmi_cs::EventUpdate::default();
    let t = rng.random_range(0.0..120.0);
    // the event at t (the disturbance segment there), as an importer's event iteration
    let _ = &mut e;
    e = plant.event_update(&mut v, t, &mut log).expect("event");
    assert!(!e.terminate_simulation);
    let mut x = [0.0; N_STATES];
    for (k, xk) in x.iter_mut().enumerate().take(12) {
        *xk = match k {
            0 | 4 => rng.random_range(-1.0..1.0),     // phi, psi
            2 => rng.random_range(-1.0..1.0),         // theta
            1 | 3 | 5 => rng.random_range(-2.0..2.0), // Euler rates
            6 | 8 => rng.random_range(-10.0..10.0),   // x, y
            10 => rng.random_range(0.5..10.0),        // z: flying
            _ => rng.random_range(-3.0..3.0),         // velocities
        };
    }
    for xk in x.iter_mut().skip(12) {
        *xk = rng.random_range(300.0..1200.0);
    }
    plant.set_continuous_states(&x);
    for r in vr::OMEGAS {
        // inside (0, omega_max) mostly; sometimes beyond omega_max = 1500 (slope 0)
        let w = if rng.random_bool(0.1) {
            rng.random_range(1600.0..2000.0)
        } else {
            rng.random_range(300.0..1200.0)
        };
        v.set_real(r, w);
    }
    for r in vr::D_EXTS {
        v.set_real(r, rng.random_range(-1.0..1.0));
    }
    for r in vr::WINDS {
        v.set_real(r, rng.random_range(-5.0..5.0));
    }
    Point { plant, v, t }
}

/// The knowns: every continuous state and every Real input.
fn knowns() -> Vec<u32> {
    let mut k: Vec<u32> = fmi_cs::states_of(Plant::VARIABLES)
        .map(|(s, _)| s)
        .collect();
    k.extend(
        Plant::VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input && v.ty == VarType::Real)
            .map(|v| v.vr),
    );
    k
}

/// The unknowns: every derivative and every Real output.
fn unknowns() -> Vec<u32> {
    Plant::VARIABLES
        .iter()
        .filter(|v| {
            v.ty == VarType::Real
                && (matches!(v.role, Role::Derivative { .. }) || v.causality == Causality::Output)
        })
        .map(|v| v.vr)
        .collect()
}

/// The derivatives and the Real outputs at the point, as the layer computes them (derivatives
/// from the model, outputs from its continuous outputs).
fn evaluate(p: &mut Point, out: &[u32]) -> Vec<f64> {
    let mut dx = [0.0; N_STATES];
    p.plant
        .derivatives(&p.v, p.t, &mut dx)
        .expect("derivatives");
    p.plant
        .continuous_outputs(&mut p.v, p.t)
        .expect("continuous outputs");
    out.iter()
        .map(|&u| match Plant::VARIABLES[u as usize].role {
            Role::Derivative { .. } => dx[vr::DERS.iter().position(|&d| d == u).unwrap()],
            _ => p.v.raw(u),
        })
        .collect()
}

/// Move the known `k` of the point by `h` (a state through the states, an input in the values).
fn nudge(p: &mut Point, k: u32, h: f64) {
    let states: Vec<u32> = fmi_cs::states_of(Plant::VARIABLES)
        .map(|(s, _)| s)
        .collect();
    if let Some(i) = states.iter().position(|&s| s == k) {
        let mut x = [0.0; N_STATES];
        p.plant.continuous_states(&mut x);
        x[i] += h;
        p.plant.set_continuous_states(&x);
    } else {
        let x = p.v.real(k);
        p.v.set_real(k, x + h);
    }
}

fn value_of(p: &Point, k: u32) -> f64 {
    let states: Vec<u32> = fmi_cs::states_of(Plant::VARIABLES)
        .map(|(s, _)| s)
        .collect();
    match states.iter().position(|&s| s == k) {
        Some(i) => {
            let mut x = [0.0; N_STATES];
            p.plant.continuous_states(&mut x);
            x[i]
        }
        None => p.v.real(k),
    }
}

#[test]
fn the_jacobian_equals_central_differences_at_1000_random_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let (ks, us) = (knowns(), unknowns());
    assert_eq!(ks.len(), 16 + 13, "16 states, 13 Real inputs");
    let mut checked = 0usize;
    let mut worst = 0.0f64;
    for n in 0..1000 {
        let tau = if n % 2 == 0 { 0.0 } else { 0.05 };
        let mut p = random_point(&mut rng, tau, n % 3 != 0);
        for &k in &ks {
            let h = 1e-6 * value_of(&p, k).abs().max(1.0);
            let (mut a, mut b) = (
                Point {
                    plant: p.plant.clone(),
                    v: p.v.clone(),
                    t: p.t,
                },
                Point {
                    plant: p.plant.clone(),
                    v: p.v.clone(),
                    t: p.t,
                },
            );
            nudge(&mut a, k, h);
            nudge(&mut b, k, -h);
            let (fa, fb) = (evaluate(&mut a, &us), evaluate(&mut b, &us));
            for (i, &u) in us.iter().enumerate() {
                let j = p
                    .plant
                    .partial_derivative(&p.v, p.t, u, k)
                    .expect("partial");
                let fd = (fa[i] - fb[i]) / (2.0 * h);
                // 1e-6 relative, plus the rounding of the difference quotient itself
                let round = 4.0 * f64::EPSILON * (fa[i].abs() + fb[i].abs()) / (2.0 * h);
                let err = (j - fd).abs();
                let tol = 1e-6 * j.abs().max(fd.abs()) + round + 1e-12;
                assert!(
                    err <= tol,
                    "point {n}: d {} / d {} = {j}, central difference {fd} (|diff| {err:e} > {tol:e})",
                    Plant::VARIABLES[u as usize].name,
                    Plant::VARIABLES[k as usize].name
                );
                if j.abs() > 1e-3 && round <= 1e-8 * j.abs() {
                    // where the difference quotient's own rounding is negligible
                    worst = worst.max(err / j.abs());
                }
                checked += 1;
            }
        }
    }
    assert!(
        checked > 1000 * 29 * 50,
        "{checked} partial derivatives checked"
    );
    assert!(worst < 1e-6, "worst relative difference {worst:e}");
}

/// `ModelStructure`: the declared dependencies of every derivative and every Real output are
/// exactly the knowns whose partial derivative is non-zero at some of 200 random points (the
/// union over both rotor regimes: the mixing follows the commands with `motor_tau = 0`, the
/// rotor states with `motor_tau > 0`).
#[test]
fn the_declared_dependencies_are_the_jacobians_pattern() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let (ks, us) = (knowns(), unknowns());
    let mut seen = vec![vec![false; ks.len()]; us.len()];
    for n in 0..200 {
        let tau = if n % 2 == 0 { 0.0 } else { 0.05 };
        // the ideal sensor (continuous meas_*), as the declaration says
        let mut p = random_point(&mut rng, tau, true);
        for (i, &u) in us.iter().enumerate() {
            for (j, &k) in ks.iter().enumerate() {
                if p.plant.partial_derivative(&p.v, p.t, u, k).unwrap() != 0.0 {
                    seen[i][j] = true;
                }
            }
        }
    }
    for (i, &u) in us.iter().enumerate() {
        let var = &Plant::VARIABLES[u as usize];
        let mut pattern: Vec<u32> = ks
            .iter()
            .zip(&seen[i])
            .filter(|(_, &s)| s)
            .map(|(&k, _)| k)
            .collect();
        pattern.sort_unstable();
        // a state output is its own state: FMI lists no dependency of a variable on itself
        pattern.retain(|&k| k != u);
        assert_eq!(
            pattern,
            var.depends_on.to_vec(),
            "{}: the Jacobian's pattern (left) is not the declared dependencies (right)",
            var.name
        );
    }
}
