//! The position and attitude sensor: true value plus seeded Gaussian noise
//! (docs/interface.md: `meas_* = true + optional seeded noise`).
//!
//! One ChaCha8 generator (seeded from `noise_seed`, its own stream) draws six standard
//! normal numbers per communication point, in the fixed order
//! `x, y, z, phi, theta, psi`, whatever the standard deviations, so each channel's sequence
//! does not depend on whether another channel is noisy.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// ChaCha8 stream of the sensor noise (distinct from the disturbance streams 0..2, so equal
/// seeds still give independent sequences).
pub const STREAM_NOISE: u64 = 3;

/// Measurement noise of one instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    rng: ChaCha8Rng,
    std_pos: f64,
    std_att: f64,
    /// Standard normal samples for the current communication point.
    n: [f64; 6],
}

impl Sensor {
    /// A sensor seeded from `seed`, with the noise of the first communication point drawn.
    pub fn new(seed: i32, std_pos: f64, std_att: f64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(i64::from(seed) as u64);
        rng.set_stream(STREAM_NOISE);
        let mut s = Sensor {
            rng,
            std_pos,
            std_att,
            n: [0.0; 6],
        };
        s.draw();
        s
    }

    /// Draw the noise of the next communication point.
    pub fn draw(&mut self) {
        for ni in self.n.iter_mut() {
            *ni = StandardNormal.sample(&mut self.rng);
        }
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

#[cfg(test)]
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
    fn seeds() {
        let a = Sensor::new(5, 1.0, 1.0);
        let b = Sensor::new(5, 1.0, 1.0);
        let c = Sensor::new(6, 1.0, 1.0);
        assert_eq!(a.measure(&TRUTH), b.measure(&TRUTH));
        assert_ne!(a.measure(&TRUTH), c.measure(&TRUTH));
    }
}
