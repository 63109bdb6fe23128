//! Built-in disturbance profiles (docs/model.md, Plant: built-in profiles and timing; paper
//! section 4.1), their jump instants, and the random held samples.
//!
//! Channel order everywhere: `x, y, z, phi, theta, psi`. The deterministic profiles use the
//! absolute time `t`; the held random profiles count their sample instants from the start
//! time `t0`: sample `k` covers `[t0 + k Ts, t0 + (k + 1) Ts)`. Every profile is
//! right-continuous.

use rand::distr::{Distribution, Uniform};
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// `d_y` steps from 0 to 1 here [s] (docs/model.md: `d_y = 1 for t >= 50 s`).
pub const D_Y_STEP_TIME: f64 = 50.0;
/// `d_z` ramps until here, then is 0 [s] (docs/model.md: `d_z = 0.1 + 0.01 t for t < 100 s`).
pub const D_Z_END_TIME: f64 = 100.0;
/// Sample time of `d_phi` [s].
pub const TS_PHI: f64 = 15.0;
/// Sample time of `d_theta` [s].
pub const TS_THETA: f64 = 15.0;
/// Sample time of `d_psi` [s].
pub const TS_PSI: f64 = 1.0;
/// `d_phi` Gaussian mean [rad/s^2] and variance [(rad/s^2)^2].
pub const PHI_MEAN: f64 = 0.75;
pub const PHI_VARIANCE: f64 = 0.1;
/// `d_theta` uniform bounds [rad/s^2].
pub const THETA_LOW: f64 = -0.5;
pub const THETA_HIGH: f64 = 0.5;
/// `d_psi` band-limited white noise power [(rad/s^2)^2 s].
pub const PSI_NOISE_POWER: f64 = 0.05;

/// ChaCha8 stream numbers of the three random channels (one stream each, same seed).
pub const STREAM_PHI: u64 = 0;
pub const STREAM_THETA: u64 = 1;
pub const STREAM_PSI: u64 = 2;

/// How far before the channels' next sample instant a segment start must lie for
/// [`Profiles::segment`] to take the last segment's samples without computing the sample
/// indices [s]: far beyond the rounding of `sample_index` (about `1e-16` of the time), so the
/// index there is certainly the last one's.
const SAME_SAMPLES: f64 = 1e-6;

/// Time tolerance [s] for comparing `t` to a jump instant: a time within this of an instant
/// counts as that instant (accumulated communication steps, `14.999999999999` is `15`).
#[inline]
pub fn time_tol(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Index `k` of the held sample acting at `t` (right-continuous, robust to rounding).
#[inline]
pub fn sample_index(t: f64, t0: f64, ts: f64) -> u64 {
    // k = floor((t - t0 + tol) / ts), 0 below 1: for q >= 1 the conversion's truncation is
    // the floor (and saturates where the floor's does), NaN and q < 1 give 0 (no call of floor)
    let q = (t - t0 + time_tol(t)) / ts;
    if q >= 1.0 {
        q as u64
    } else {
        0
    }
}

/// The distribution of one held random profile.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Kind {
    /// Gaussian, mean 0.75, variance 0.1 (Simulink Random Number block).
    Gaussian,
    /// Uniform on [-0.5, 0.5] (Simulink Uniform Random Number block).
    Uniform,
    /// Band-limited white noise, `sqrt(power / Ts) N(0, 1)` (Simulink block).
    BandLimited,
}

/// Where a ChaCha8 stream stands: seed, stream number and word position, all that decides
/// its coming output. The generator itself carries a 256-byte block buffer that the layer
/// would copy before every step; a held sample draws once per sample time, so it keeps only
/// this and rebuilds the generator to draw. Its fields are the ones `ChaCha8Rng` serializes,
/// in the same order: the FMU state keeps its format.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct StreamPos {
    seed: [u8; 32],
    stream: u64,
    word_pos: u128,
}

impl StreamPos {
    /// The position of `rng`.
    pub(crate) fn of(rng: &ChaCha8Rng) -> Self {
        StreamPos {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos(),
        }
    }

    /// The generator at this position (the same output as the one it was taken from).
    pub(crate) fn rng(&self) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// A random profile held over `[t0 + k Ts, t0 + (k + 1) Ts)`, drawn sequentially from its
/// own generator so the sequence does not depend on the communication grid.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeldSampler {
    /// The generator's position ([`StreamPos`]).
    rng: StreamPos,
    kind: Kind,
    ts: f64,
    /// Index of the sample in `value`.
    k: u64,
    value: f64,
}

impl HeldSampler {
    /// A generator seeded from `seed` on `stream`, with sample 0 drawn.
    pub fn new(kind: Kind, ts: f64, seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        let value = draw(kind, ts, &mut rng);
        HeldSampler {
            rng: StreamPos::of(&rng),
            kind,
            ts,
            k: 0,
            value,
        }
    }

    /// Draw forward until the held sample is sample `k` (never goes back).
    #[inline]
    pub fn advance_to(&mut self, k: u64) {
        if self.k < k {
            self.draw_to(k);
        }
    }

    /// [`Self::advance_to`] when there is something to draw (once per sample time).
    #[inline(never)]
    fn draw_to(&mut self, k: u64) {
        let mut rng = self.rng.rng();
        while self.k < k {
            self.value = draw(self.kind, self.ts, &mut rng);
            self.k += 1;
        }
        self.rng = StreamPos::of(&rng);
    }

    /// The sample index currently held.
    pub fn index(&self) -> u64 {
        self.k
    }

    /// The sample value currently held.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Sample time [s].
    pub fn ts(&self) -> f64 {
        self.ts
    }
}

fn draw(kind: Kind, ts: f64, rng: &mut impl Rng) -> f64 {
    match kind {
        Kind::Gaussian => {
            // docs/model.md: d_phi Gaussian, mean 0.75, variance 0.1 (= Normal(0.75, sqrt 0.1))
            let n = portable_normal::standard_normal(rng);
            PHI_MEAN + PHI_VARIANCE.sqrt() * n
        }
        Kind::Uniform => {
            // docs/model.md: d_theta uniform on [-0.5, 0.5]
            match Uniform::new_inclusive(THETA_LOW, THETA_HIGH) {
                Ok(u) => u.sample(rng),
                Err(_) => 0.0, // unreachable: constant, valid bounds
            }
        }
        Kind::BandLimited => {
            // docs/model.md: d_psi = sqrt(power / Ts) N(0, 1), Simulink band-limited white noise
            let n = portable_normal::standard_normal(rng);
            (PSI_NOISE_POWER / ts).sqrt() * n
        }
    }
}

/// The built-in profiles of one instance: switch, start time and the three random channels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profiles {
    enabled: bool,
    t0: f64,
    /// `d_phi, d_theta, d_psi`.
    samplers: [HeldSampler; 3],
    /// The last segment asked for (a cache: not part of the FMU state).
    #[serde(skip)]
    last: LastSegment,
}

/// What [`Profiles::segment`] found for the start `a` of its last call: asked again for the
/// same `a` (the plant asks three times per step for two instants) it is the same, as
/// nothing but `segment` moves the samplers. Rebuilt after a state restore (`a: None`).
#[derive(Clone, Copy, Debug, Default)]
struct LastSegment {
    /// The bits of `a`.
    a: Option<u64>,
    held: [f64; 3],
    y_step: f64,
    z_ramp: bool,
    /// `sin(0.1 a)` of `d_x` (with the profiles on).
    sin_a: f64,
    /// [`Profiles::next_jump`] of `a`.
    next_jump: f64,
    /// The first sample instant of any random channel after its sample at `a` (the channels'
    /// part of `next_jump`).
    channel_next: f64,
    /// `(bits of t, sin(0.1 t))` of the last stage of the step that ends here (noted by
    /// [`Profiles::note_sin`]): the next segment's `sin_a` when it starts at that `t`.
    sin_note: Option<(u64, f64)>,
}

/// A cache compares equal whatever it holds: it is not part of the state.
impl PartialEq for LastSegment {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The disturbance acting on one segment between jump instants: the held parts fixed, the
/// continuous parts (`d_x`, the `d_z` ramp) evaluated at any time inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    enabled: bool,
    gains: [f64; 6],
    ext: [f64; 6],
    /// `d_y` profile value on this segment (0 or 1).
    y_step: f64,
    /// Whether the `d_z` ramp is on (before 100 s) on this segment.
    z_ramp: bool,
    /// `d_phi, d_theta, d_psi` held samples on this segment.
    held: [f64; 3],
    /// The bits of the segment's start `a`, and `sin(0.1 a)` there.
    a: u64,
    sin_a: f64,
}

impl Segment {
    /// Total disturbance `[d_x, d_y, d_z, d_phi, d_theta, d_psi]` at time `t` inside the
    /// segment: gain times built-in profile, plus the external input.
    #[inline]
    pub fn at(&self, t: f64) -> [f64; 6] {
        self.at_noting(t, |_, _| {})
    }

    /// [`Segment::at`], handing `note` the `(bits of t, sin(0.1 t))` it computes, if it computes
    /// one.
    #[inline]
    pub fn at_noting(&self, t: f64, note: impl Fn(u64, f64)) -> [f64; 6] {
        if !self.enabled {
            return self.ext;
        }
        let g = &self.gains;
        let e = &self.ext;
        [
            // docs/model.md, built-in profiles: d_x = sin(0.1 t)
            g[0] * if t.to_bits() == self.a {
                self.sin_a
            } else {
                let s = libm::sin(0.1 * t);
                note(t.to_bits(), s);
                s
            } + e[0],
            // docs/model.md: d_y = 1 for t >= 50 s, else 0
            g[1] * self.y_step + e[1],
            // docs/model.md: d_z = 0.1 + 0.01 t for t < 100 s, else 0
            g[2] * if self.z_ramp { 0.1 + 0.01 * t } else { 0.0 } + e[2],
            // docs/model.md: d_phi, d_theta, d_psi held samples
            g[3] * self.held[0] + e[3],
            g[4] * self.held[1] + e[4],
            g[5] * self.held[2] + e[5],
        ]
    }
}

impl Profiles {
    /// Profiles for start time `t0`, the random channels seeded from `seed` and sample 0
    /// drawn for each.
    pub fn new(enabled: bool, seed: i32, t0: f64) -> Self {
        // Any i32 seed maps to a distinct u64 (sign-extended).
        let seed = i64::from(seed) as u64;
        Profiles {
            enabled,
            t0,
            samplers: [
                HeldSampler::new(Kind::Gaussian, TS_PHI, seed, STREAM_PHI),
                HeldSampler::new(Kind::Uniform, TS_THETA, seed, STREAM_THETA),
                HeldSampler::new(Kind::BandLimited, TS_PSI, seed, STREAM_PSI),
            ],
            last: LastSegment::default(),
        }
    }

    /// Whether the built-in profiles are on.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The random channels `d_phi, d_theta, d_psi` (for inspection).
    pub fn samplers(&self) -> &[HeldSampler; 3] {
        &self.samplers
    }

    /// The first instant after `a` (beyond the tolerance) where a built-in profile jumps;
    /// infinity when the profiles are off.
    pub fn next_jump(&self, a: f64) -> f64 {
        if self.last.a == Some(a.to_bits()) {
            return self.last.next_jump;
        }
        let k = self.sample_indices(a);
        self.next_jump_of(a, &k)
    }

    /// The sample index `k` of each random channel at `a` ([`sample_index`]).
    fn sample_indices(&self, a: f64) -> [u64; 3] {
        std::array::from_fn(|i| sample_index(a, self.t0, self.samplers[i].ts))
    }

    /// [`Profiles::next_jump`] of `a`, with `k` the channels' sample indices there.
    fn next_jump_of(&self, a: f64, k: &[u64; 3]) -> f64 {
        self.next_jump_after(a, self.channel_next_of(k))
    }

    /// The first sample instant after the samples `k` of the channels (infinity when the
    /// profiles are off).
    fn channel_next_of(&self, k: &[u64; 3]) -> f64 {
        if !self.enabled {
            return f64::INFINITY;
        }
        let mut next = f64::INFINITY;
        for (s, &k) in self.samplers.iter().zip(k) {
            next = next.min(self.t0 + (k + 1) as f64 * s.ts);
        }
        next
    }

    /// [`Profiles::next_jump`] of `a`, the channels' next sample at `channel_next`.
    fn next_jump_after(&self, a: f64, channel_next: f64) -> f64 {
        if !self.enabled {
            return f64::INFINITY;
        }
        let tol = time_tol(a);
        let mut next = channel_next;
        for tj in [D_Y_STEP_TIME, D_Z_END_TIME] {
            if a + tol < tj {
                next = next.min(tj);
            }
        }
        next
    }

    /// The disturbance acting on the segment that starts at `a` (right-continuous): the
    /// random channels are advanced to the sample covering `a`.
    pub fn segment(&mut self, a: f64, gains: &[f64; 6], ext: &[f64; 6]) -> Segment {
        if self.last.a != Some(a.to_bits()) {
            self.last = match self.last.a {
                // a little later than the last segment's start, far from the channels' next
                // sample: the same samples ([`SAME_SAMPLES`])
                Some(b)
                    if self.enabled
                        && a > f64::from_bits(b)
                        && a + time_tol(a) + SAME_SAMPLES < self.last.channel_next =>
                {
                    self.later_segment(a)
                }
                _ => self.find_segment(a),
            };
        }
        let l = &self.last;
        Segment {
            enabled: self.enabled,
            gains: *gains,
            ext: *ext,
            y_step: l.y_step,
            z_ramp: l.z_ramp,
            held: l.held,
            a: a.to_bits(),
            sin_a: l.sin_a,
        }
    }

    /// Note `sin(0.1 t)` of the bits `t` ([`Segment::at_noting`]): the segment that starts at
    /// `t` takes it as its `sin_a` (the same function of the same argument).
    pub fn note_sin(&mut self, (t, sin): (u64, f64)) {
        self.last.sin_note = Some((t, sin));
    }

    /// The profile parts of the segment that starts at `a`, the random channels advanced to
    /// the sample covering `a`.
    fn find_segment(&mut self, a: f64) -> LastSegment {
        let mut held = [0.0; 3];
        let k = if self.enabled {
            self.sample_indices(a)
        } else {
            [0; 3]
        };
        if self.enabled {
            for ((h, s), &k) in held.iter_mut().zip(self.samplers.iter_mut()).zip(&k) {
                s.advance_to(k);
                *h = s.value;
            }
        }
        let channel_next = self.channel_next_of(&k);
        self.segment_of(a, held, channel_next)
    }

    /// [`Profiles::find_segment`] for `a` later than the last segment's start and more than
    /// [`SAME_SAMPLES`] before the channels' next sample: every channel's sample index is that
    /// of the last segment (the index is monotone in `a`), so the samples held are its samples
    /// and only what depends on `a` itself is computed.
    fn later_segment(&mut self, a: f64) -> LastSegment {
        let (held, channel_next) = (self.last.held, self.last.channel_next);
        self.segment_of(a, held, channel_next)
    }

    /// The segment that starts at `a` with the samples `held`, the channels' next sample at
    /// `channel_next`.
    fn segment_of(&self, a: f64, held: [f64; 3], channel_next: f64) -> LastSegment {
        let tol = time_tol(a);
        LastSegment {
            next_jump: self.next_jump_after(a, channel_next),
            channel_next,
            a: Some(a.to_bits()),
            held,
            y_step: if a + tol >= D_Y_STEP_TIME { 1.0 } else { 0.0 },
            z_ramp: a + tol < D_Z_END_TIME,
            // docs/model.md, built-in profiles: d_x = sin(0.1 t), at the start (noted by the
            // step that ended here, or computed)
            sin_a: if !self.enabled {
                0.0
            } else {
                match self.last.sin_note {
                    Some((t, sin)) if t == a.to_bits() => sin,
                    _ => libm::sin(0.1 * a),
                }
            },
            sin_note: None,
        }
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;
    use rand::RngCore;

    const ONES: [f64; 6] = [1.0; 6];
    const ZEROS: [f64; 6] = [0.0; 6];

    /// A segment taken from the last one's samples (a start a little later, far from the next
    /// sample) is the segment a fresh instance finds, over starts on two clocks of one grid
    /// (their bits differ now and then) across sample instants and the profile jumps.
    #[test]
    fn later_segments_are_the_segments_found_afresh() {
        let gains = [1.0, 2.0, 0.5, 1.5, 0.25, 3.0];
        let ext = [0.1, -0.2, 0.3, 0.0, 0.05, -0.01];
        for t0 in [0.0, 7.3] {
            let mut p = Profiles::new(true, 5, t0);
            let (mut acc, mut later) = (t0, 0);
            for k in 0..120_000u64 {
                let exact = t0 + k as f64 * 1e-3;
                for a in [exact, acc] {
                    let last = p.last;
                    let seg = p.segment(a, &gains, &ext);
                    if last.a.is_some_and(|b| a > f64::from_bits(b))
                        && a + time_tol(a) + SAME_SAMPLES < last.channel_next
                    {
                        later += 1;
                    }
                    if k % 97 == 0 || a + 1e-3 > last.channel_next {
                        let mut fresh = Profiles::new(true, 5, t0);
                        assert_eq!(seg, fresh.segment(a, &gains, &ext), "t0 {t0} a {a}");
                        assert_eq!(p.next_jump(a), fresh.next_jump(a), "t0 {t0} a {a}");
                    }
                }
                acc += 1e-3;
            }
            assert!(later > 100_000, "{later}"); // the path this test is about
        }
    }

    #[test]
    fn index_is_robust_to_rounding() {
        assert_eq!(sample_index(0.0, 0.0, 15.0), 0);
        assert_eq!(sample_index(14.9, 0.0, 15.0), 0);
        assert_eq!(sample_index(14.999999999999, 0.0, 15.0), 1);
        assert_eq!(sample_index(15.0, 0.0, 15.0), 1);
        assert_eq!(sample_index(29.999999, 0.0, 15.0), 1);
        assert_eq!(sample_index(30.0, 0.0, 15.0), 2);
        // accumulated 1 ms steps reach 1 s a hair short
        let mut t = 0.0;
        for _ in 0..1000 {
            t += 1e-3;
        }
        assert_ne!(t, 1.0);
        assert_eq!(sample_index(t, 0.0, 1.0), 1);
        // counted from t0
        assert_eq!(sample_index(12.0, 5.0, 1.0), 7);
        assert_eq!(sample_index(19.9, 5.0, 15.0), 0);
        assert_eq!(sample_index(20.0, 5.0, 15.0), 1);
        assert_eq!(sample_index(-1.0, 0.0, 1.0), 0);
    }

    #[test]
    fn deterministic_profiles() {
        let mut p = Profiles::new(true, 1, 0.0);
        for &t in &[0.0, 3.0, 49.9, 50.0, 77.7, 99.99, 100.0, 110.0] {
            let d = p.segment(t, &ONES, &ZEROS).at(t);
            assert!((d[0] - (0.1 * t).sin()).abs() < 1e-15, "d_x at {t}");
            assert_eq!(d[1], if t >= 50.0 { 1.0 } else { 0.0 }, "d_y at {t}");
            let dz = if t < 100.0 { 0.1 + 0.01 * t } else { 0.0 };
            assert!((d[2] - dz).abs() < 1e-15, "d_z at {t}");
        }
        // rounding a hair below an instant counts as the instant
        let t = 50.0 - 1e-12;
        assert_eq!(p.segment(t, &ONES, &ZEROS).at(t)[1], 1.0);
        // a segment starting before 100 s keeps the ramp up to its end (right-continuity is
        // per segment: the value at the segment's end instant belongs to this segment)
        let s = p.segment(99.5, &ONES, &ZEROS);
        assert!((s.at(100.0)[2] - 1.1).abs() < 1e-15);
    }

    #[test]
    fn gains_external_and_switch() {
        let mut p = Profiles::new(true, 1, 0.0);
        let gains = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let ext = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
        let t = 60.0;
        let d = p.segment(t, &gains, &ext).at(t);
        let base = p.segment(t, &ONES, &ZEROS).at(t);
        for i in 0..6 {
            assert!(
                (d[i] - (gains[i] * base[i] + ext[i])).abs() < 1e-14,
                "channel {i}"
            );
        }
        let mut off = Profiles::new(false, 1, 0.0);
        assert_eq!(off.segment(t, &gains, &ext).at(t), ext);
        assert_eq!(off.next_jump(0.0), f64::INFINITY);
    }

    #[test]
    fn jump_instants() {
        let p = Profiles::new(true, 1, 0.0);
        assert_eq!(p.next_jump(0.0), 1.0);
        assert_eq!(p.next_jump(0.5), 1.0);
        assert_eq!(p.next_jump(1.0 - 1e-12), 2.0);
        assert_eq!(p.next_jump(49.5), 50.0);
        let t0 = 0.25;
        let p = Profiles::new(true, 1, t0);
        assert_eq!(p.next_jump(49.5), 50.0);
        assert_eq!(p.next_jump(50.0), 50.25);
        assert_eq!(p.next_jump(50.25), 51.25);
        assert_eq!(p.next_jump(60.0), 60.25); // d_psi and the 15 s channels together
        assert_eq!(p.next_jump(99.9), 100.0);
        assert_eq!(p.next_jump(100.0), 100.25);
    }

    #[test]
    fn held_constant_then_new_sample() {
        let mut p = Profiles::new(true, 7, 0.0);
        let a = p.segment(0.0, &ONES, &ZEROS).at(0.0);
        let d = p.segment(0.999, &ONES, &ZEROS).at(0.999);
        assert_eq!(a[5], d[5]);
        let e = p.segment(1.0, &ONES, &ZEROS).at(1.0);
        assert_ne!(a[5], e[5]);
        let b = p.segment(14.99, &ONES, &ZEROS).at(14.99);
        assert_eq!(a[3], b[3]);
        assert_eq!(a[4], b[4]);
        let c = p.segment(15.0, &ONES, &ZEROS).at(15.0);
        assert_ne!(a[3], c[3]);
        assert_ne!(a[4], c[4]);
    }

    #[test]
    fn sequences_are_sequential_per_channel() {
        // Jumping straight to sample 5 gives the same value as visiting 0..5.
        let mut a = HeldSampler::new(Kind::BandLimited, 1.0, 3, STREAM_PSI);
        let mut b = a;
        for k in 0..=5 {
            a.advance_to(k);
        }
        b.advance_to(5);
        assert_eq!(a.value().to_bits(), b.value().to_bits());
        assert_eq!(a.index(), 5);
        // streams of the same seed differ
        let c = HeldSampler::new(Kind::BandLimited, 1.0, 3, STREAM_PHI);
        let d = HeldSampler::new(Kind::BandLimited, 1.0, 3, STREAM_PSI);
        assert_ne!(c.value(), d.value());
    }

    #[test]
    fn stream_position_is_the_generator() {
        // the rebuilt generator draws what the original draws, and serializes as it does
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        rng.set_stream(STREAM_PSI);
        for _ in 0..37 {
            rng.next_u32();
        }
        let pos = StreamPos::of(&rng);
        assert_eq!(
            postcard::to_allocvec(&pos).unwrap(),
            postcard::to_allocvec(&rng).unwrap()
        );
        let mut again = pos.rng();
        assert_eq!(again, rng);
        for _ in 0..200 {
            assert_eq!(again.next_u64(), rng.next_u64());
        }
    }

    #[test]
    fn distribution_statistics() {
        let n = 20_000u64;
        let stats = |kind: Kind, ts: f64| {
            let mut s = HeldSampler::new(kind, ts, 11, 0);
            let (mut sum, mut sq, mut lo, mut hi) = (0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..n {
                s.advance_to(k);
                let v = s.value();
                sum += v;
                sq += v * v;
                lo = lo.min(v);
                hi = hi.max(v);
            }
            let mean = sum / n as f64;
            (mean, sq / n as f64 - mean * mean, lo, hi)
        };
        let (mean, var, _, _) = stats(Kind::Gaussian, 15.0);
        assert!((mean - 0.75).abs() < 0.01, "{mean}");
        assert!((var - 0.1).abs() < 0.005, "{var}");
        let (mean, var, lo, hi) = stats(Kind::Uniform, 15.0);
        assert!(
            mean.abs() < 0.01 && (var - 1.0 / 12.0).abs() < 0.003,
            "{mean} {var}"
        );
        assert!((-0.5..=0.5).contains(&lo) && (-0.5..=0.5).contains(&hi));
        let (mean, var, _, _) = stats(Kind::BandLimited, 1.0);
        assert!(
            mean.abs() < 0.005 && (var - 0.05).abs() < 0.0025,
            "{mean} {var}"
        );
    }
}
