//! The position and attitude sensor: true value plus seeded Gaussian noise
//! (docs/interface.md: `meas_* = true + optional seeded noise`), optionally delayed by a
//! whole number of communication points ([`DelayLine`]).
//!
//! One ChaCha8 generator (seeded from `noise_seed`, its own stream) draws six standard
//! normal numbers per communication point, in the fixed order
//! `x, y, z, phi, theta, psi`, whatever the standard deviations, so each channel's sequence
//! does not depend on whether another channel is noisy.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::disturbance::StreamPos;

/// ChaCha8 stream of the sensor noise (distinct from the disturbance streams 0..2, so equal
/// seeds still give independent sequences).
pub const STREAM_NOISE: u64 = 3;

/// Measurement noise of one instance.
///
/// The generator's state is its position ([`StreamPos`], the fields `ChaCha8Rng` serializes,
/// in its order: the FMU state keeps its format); the generator itself, with its 256-byte
/// block buffer, is a cache beside it that the layer's backup before every step does not
/// copy. A draw uses the cache when it is at the position (every step of a flight), else
/// rebuilds it there (after a restore).
#[derive(Debug, Serialize, Deserialize)]
pub struct Sensor {
    rng: StreamPos,
    std_pos: f64,
    std_att: f64,
    /// Standard normal samples for the current communication point.
    n: [f64; 6],
    /// The generator, at `rng` when it is used (a cache: not part of the FMU state).
    #[serde(skip)]
    live: Option<ChaCha8Rng>,
}

impl Clone for Sensor {
    fn clone(&self) -> Self {
        Sensor {
            rng: self.rng,
            std_pos: self.std_pos,
            std_att: self.std_att,
            n: self.n,
            live: None,
        }
    }

    /// The state without the cache (which stays as it is: [`Sensor::draw`] checks its position).
    fn clone_from(&mut self, source: &Self) {
        let Sensor {
            rng,
            std_pos,
            std_att,
            n,
            live: _,
        } = source;
        self.rng = *rng;
        self.std_pos = *std_pos;
        self.std_att = *std_att;
        self.n = *n;
    }
}

/// The state compared, not the cache.
impl PartialEq for Sensor {
    fn eq(&self, other: &Self) -> bool {
        self.rng == other.rng
            && self.std_pos == other.std_pos
            && self.std_att == other.std_att
            && self.n == other.n
    }
}

impl Sensor {
    /// A sensor seeded from `seed`, with the noise of the first communication point drawn.
    pub fn new(seed: i32, std_pos: f64, std_att: f64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(i64::from(seed) as u64);
        rng.set_stream(STREAM_NOISE);
        let mut s = Sensor {
            rng: StreamPos::of(&rng),
            std_pos,
            std_att,
            n: [0.0; 6],
            live: Some(rng),
        };
        s.draw();
        s
    }

    /// Draw the noise of the next communication point. Without noise (both standard
    /// deviations 0, fixed for the instance's life) nothing is drawn: [`Self::measure`]
    /// would use none of it.
    #[inline]
    pub fn draw(&mut self) {
        if !self.is_noiseless() {
            self.draw_noise();
        }
    }

    /// [`Self::draw`] with noise.
    #[inline(never)]
    fn draw_noise(&mut self) {
        let rng = match &mut self.live {
            Some(r) if StreamPos::of(r) == self.rng => r,
            live => live.insert(self.rng.rng()),
        };
        for ni in self.n.iter_mut() {
            *ni = portable_normal::standard_normal(rng);
        }
        self.rng = StreamPos::of(rng);
    }

    /// Whether the sensor adds no noise (both standard deviations 0): its measurement is the
    /// true value exactly.
    #[inline]
    pub fn is_noiseless(&self) -> bool {
        self.std_pos == 0.0 && self.std_att == 0.0
    }

    /// The measurement of `truth = [x, y, z, phi, theta, psi]`: `truth + std N(0, 1)`; a zero
    /// standard deviation returns the true value exactly.
    pub fn measure(&self, truth: &[f64; 6]) -> [f64; 6] {
        let mut out = *truth;
        for (i, o) in out.iter_mut().enumerate() {
            let std = if i < 3 { self.std_pos } else { self.std_att };
            if std != 0.0 {
                *o += std * self.n[i];
            }
        }
        out
    }
}

/// The sensor delay (docs/model.md "Sensor delay"): a ring of the last `N + 1`
/// measurements, allocated once at initialization; a push stores the measurement of the
/// current communication point and returns the one taken `N` points earlier (the first
/// measurement while fewer than `N + 1` exist). `N = 0` keeps no buffer and returns the
/// measurement itself. Part of the FMU state.
#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    /// `N + 1` slots (empty for `N = 0`).
    buf: Vec<[f64; 6]>,
    /// The slot the next push writes.
    head: usize,
    /// Slots written so far (at most `buf.len()`).
    filled: usize,
}

impl Clone for DelayLine {
    fn clone(&self) -> Self {
        DelayLine {
            buf: self.buf.clone(),
            head: self.head,
            filled: self.filled,
        }
    }

    /// Reuses the buffer: the layer's backup before every step allocates nothing once its
    /// buffer has the length of the source's.
    fn clone_from(&mut self, source: &Self) {
        self.buf.clone_from(&source.buf);
        self.head = source.head;
        self.filled = source.filled;
    }
}

impl DelayLine {
    /// A delay of `n` communication points.
    pub fn new(n: usize) -> Self {
        DelayLine {
            buf: if n == 0 {
                Vec::new()
            } else {
                vec![[0.0; 6]; n + 1]
            },
            head: 0,
            filled: 0,
        }
    }

    /// The delay `N` in samples (communication points).
    pub fn samples(&self) -> usize {
        self.buf.len().saturating_sub(1)
    }

    /// Store the measurement `m` of this communication point and return the delayed one.
    pub fn push(&mut self, m: [f64; 6]) -> [f64; 6] {
        let len = self.buf.len();
        if len == 0 {
            return m;
        }
        self.buf[self.head % len] = m;
        self.head = (self.head + 1) % len;
        self.filled = (self.filled + 1).min(len);
        // docs/model.md, Sensor delay: meas(t_k) = measurement(t_{k-N}), the first one until k >= N
        if self.filled < len {
            self.buf[0]
        } else {
            self.buf[self.head]
        }
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;

    const TRUTH: [f64; 6] = [1.0, -2.0, 3.0, 0.1, -0.2, 0.3];

    #[test]
    fn zero_std_is_exact() {
        let mut s = Sensor::new(2, 0.0, 0.0);
        for _ in 0..10 {
            assert_eq!(s.measure(&TRUTH), TRUTH);
            assert_eq!(s.measure(&[-0.0; 6])[0].to_bits(), (-0.0f64).to_bits());
            s.draw();
        }
    }

    #[test]
    fn noise_statistics_and_channel_independence() {
        let mut a = Sensor::new(5, 0.01, 0.002);
        let mut b = Sensor::new(5, 0.0, 0.002); // position noise off: attitude noise unchanged
        let n = 20_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let ma = a.measure(&TRUTH);
            let mb = b.measure(&TRUTH);
            assert_eq!(&ma[3..], &mb[3..]);
            assert_eq!(&mb[..3], &TRUTH[..3]);
            s1 += (ma[0] - TRUTH[0]).powi(2);
            s2 += (ma[4] - TRUTH[4]).powi(2);
            a.draw();
            b.draw();
        }
        let std_pos = (s1 / n as f64).sqrt();
        let std_att = (s2 / n as f64).sqrt();
        assert!((std_pos / 0.01 - 1.0).abs() < 0.03, "{std_pos}");
        assert!((std_att / 0.002 - 1.0).abs() < 0.03, "{std_att}");
    }

    #[test]
    fn delay_line() {
        let m = |k: usize| [k as f64; 6];
        let mut d0 = DelayLine::new(0);
        assert_eq!(d0.push(m(7)), m(7));
        let mut d = DelayLine::new(3);
        for k in 0..20 {
            assert_eq!(d.push(m(k)), m(k.saturating_sub(3)), "{k}");
        }
        let mut c = DelayLine::new(0);
        c.clone_from(&d);
        assert_eq!(c, d);
        assert_eq!(c.push(m(20)), d.push(m(20)));
    }

    #[test]
    fn seeds() {
        let a = Sensor::new(5, 1.0, 1.0);
        let b = Sensor::new(5, 1.0, 1.0);
        let c = Sensor::new(6, 1.0, 1.0);
        assert_eq!(a.measure(&TRUTH), b.measure(&TRUTH));
        assert_ne!(a.measure(&TRUTH), c.measure(&TRUTH));
    }
}
