//! Co-Simulation is unchanged by Model Exchange, bit for bit: a digest of every output, local
//! and message of a few Co-Simulation flights (noise, delay, rotor lag, wind, clamping,
//! disturbance jumps, touchdown and lift-off, a discarded step), over the variables that
//! existed before Model Exchange (value references up to `wind_z`), equals the digest that
//! this same file printed when built against the commit before Model Exchange (089571b,
//! `git archive 089571b | tar -x -C /tmp/old` and `cargo test -p fmu-plant --test
//! cs_unchanged -- --nocapture` there).

#![allow(clippy::disallowed_methods)] // std's sin for the test's inputs

use fmi_cs::{find_var, Log, Model, Values};
use fmu_plant::{Plant, HOVER_OMEGA};

/// The digest of [`digest_of_flights`] at commit 089571b (before Model Exchange).
const DIGEST_BEFORE_ME: u64 = 0xdf8f_4f67_0337_52c8;

fn vref(name: &str) -> u32 {
    find_var(Plant::VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// FNV-1a over 64-bit words.
struct Fnv(u64);

impl Fnv {
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
    fn text(&mut self, s: &str) {
        for b in s.bytes() {
            self.word(u64::from(b));
        }
    }
}

/// One flight: parameters `setup`, then `n` steps of `h` with the inputs of `inputs(k, v)`
/// set before step `k`; every value of the old table after every step goes into the digest.
fn flight(
    h: f64,
    n: usize,
    setup: impl FnOnce(&mut Values),
    inputs: impl Fn(usize, &mut Values),
    d: &mut Fnv,
    seen: &mut Vec<String>,
) {
    let old = vref("wind_z") as usize + 1;
    let mut v = Values::from_start(Plant::VARIABLES);
    setup(&mut v);
    let mut log = Log::capture(Plant::INFO.log_categories);
    assert!(log.set("logEvents", true));
    let mut p = Plant::new();
    p.initialize(&mut v, 0.0, &mut log).expect("initialize");
    let mut t = 0.0;
    let snap = |v: &Values, d: &mut Fnv| {
        for r in 0..old {
            d.word(v.raw(r as u32).to_bits());
        }
    };
    snap(&v, d);
    for k in 0..n {
        inputs(k, &mut v);
        p.update_outputs(&mut v, t, &mut log).expect("update");
        snap(&v, d);
        match p.do_step(&mut v, t, h, &mut log) {
            Ok(()) => {}
            Err(e) => {
                d.text(&e.message);
                seen.push(e.message.clone());
                break;
            }
        }
        t += h;
        snap(&v, d);
    }
    for (s, c, m) in log.captured() {
        d.text(&format!("{s:?} {c} {m}"));
        seen.push(m.clone());
    }
}

/// The digest, and the messages of the flights (what they went through).
fn digest_of_flights() -> (u64, Vec<String>) {
    let mut d = Fnv(0xcbf2_9ce4_8422_2325);
    let mut seen = Vec::new();
    let set = |v: &mut Values, n: &str, x: f64| v.set_raw(vref(n), x);
    // 1. The defaults: on the ground, hover command, the profiles lift it off.
    flight(0.01, 2000, |_| {}, |_, _| {}, &mut d, &mut seen);
    // 2. Noise, delay, rotor lag, wind, varying and clamped commands, substeps, a thrust cut
    //    that lands it and a burst that lifts it off again.
    flight(
        1e-3,
        20_000,
        |v| {
            set(v, "z0", 1.0);
            set(v, "noise_std_pos", 0.01);
            set(v, "noise_std_att", 0.002);
            set(v, "sensor_delay_samples", 3.0);
            set(v, "motor_tau", 0.05);
            set(v, "max_internal_step", 4e-4);
            set(v, "wind_x", 1.0);
            set(v, "wind_y", -0.5);
            set(v, "wind_z", 0.2);
        },
        |k, v| {
            let t = k as f64 * 1e-3;
            let base = if (4.0..6.0).contains(&t) {
                0.0
            } else if (8.0..8.5).contains(&t) {
                2000.0
            } else {
                HOVER_OMEGA
            };
            for (i, n) in ["omega1", "omega2", "omega3", "omega4"].iter().enumerate() {
                let w = base * (1.0 + 0.002 * (t + i as f64).sin());
                v.set_raw(vref(n), w);
            }
            v.set_raw(vref("d_ext_x"), 0.1 * (0.3 * t).sin());
        },
        &mut d,
        &mut seen,
    );
    // 3. A pitch disturbance until the step is discarded at max_pitch.
    flight(
        0.01,
        1000,
        |v| {
            set(v, "z0", 5.0);
            set(v, "ground_contact", 0.0);
            set(v, "max_pitch", 0.5);
        },
        |_, v| v.set_raw(vref("d_ext_theta"), 3.0),
        &mut d,
        &mut seen,
    );
    (d.0, seen)
}

#[test]
fn co_simulation_outputs_are_those_before_model_exchange() {
    let (got, seen) = digest_of_flights();
    // the flights go through what they are meant to
    for what in ["touchdown", "lift-off", "clamped", "max_pitch"] {
        assert!(seen.iter().any(|m| m.contains(what)), "{what}: {seen:?}");
    }
    println!("CS digest: {got:#018x}");
    if DIGEST_BEFORE_ME != 0 {
        assert_eq!(got, DIGEST_BEFORE_ME, "Co-Simulation outputs changed");
    }
}
