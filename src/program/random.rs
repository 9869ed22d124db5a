//! The seeded random numbers of duet: one small deterministic generator
//! (SplitMix64), for the sensors' noise in a run and for drawing plants
//! from a script's `uncertainty` block. The same seed gives the same
//! numbers on every machine and whatever the number of threads: nothing
//! here reads a clock or a thread's state.

/// A small deterministic generator (SplitMix64).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rng(u64);

/// The increment of SplitMix64 (2⁶⁴ over the golden ratio, odd).
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's finalizer: a bijection of 64-bit words that mixes every
/// input bit into every output bit.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ GOLDEN)
    }

    /// The generator of stream `stream` of `seed`: a sequence of its own,
    /// made from the pair alone, so that stream `k` is the same whether or
    /// not any other stream was drawn before it, and in any order (the
    /// draw of sample `k` of a Monte Carlo set, the noise of a sensor that
    /// must not disturb another's). Distinct pairs give unrelated
    /// sequences.
    pub fn stream(seed: u64, stream: u64) -> Rng {
        Rng(mix(seed ^ GOLDEN).wrapping_add(mix(stream.wrapping_add(1).wrapping_mul(GOLDEN))))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GOLDEN);
        mix(self.0)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Uniform in [0, 1): 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi] (`lo` when the two are equal).
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        let u = self.unit();
        // lo + (hi − lo)·u can round past hi by an ulp.
        (lo + (hi - lo) * u).clamp(lo.min(hi), hi.max(lo))
    }

    /// A standard normal deviate (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_given_spread_and_depends_on_the_seed() {
        let mut rng = Rng::new(7);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        assert_ne!(Rng::new(7).normal(), Rng::new(8).normal());
        assert_eq!(Rng::new(7).normal(), Rng::new(7).normal());
    }

    /// The sequence a run's sensor noise has always had: a run's trace
    /// stays the same for the same seed.
    #[test]
    fn the_generator_is_splitmix64() {
        // SplitMix64 from state 0: the reference sequence (the seed is
        // xored with the increment, so this seed starts at state 0).
        let mut rng = Rng::new(GOLDEN);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn streams_are_their_own_and_uniform_in_their_range() {
        let draw = |seed, stream| Rng::stream(seed, stream).next_u64();
        assert_eq!(draw(1, 5), draw(1, 5));
        let firsts: std::collections::HashSet<u64> = (0..1000)
            .map(|k| draw(1, k))
            .chain((0..1000).map(|s| draw(s + 2, 0)))
            .collect();
        assert_eq!(firsts.len(), 2000, "two pairs made the same stream");
        assert_ne!(draw(1, 0), Rng::new(1).next_u64());
        // The means of uniform draws: 1/2 within 4 standard errors.
        let mut rng = Rng::stream(3, 0);
        let n = 20_000;
        let mean = (0..n).map(|_| rng.unit()).sum::<f64>() / n as f64;
        assert!(
            (mean - 0.5).abs() < 4.0 * (1.0 / 12.0 / n as f64).sqrt(),
            "{mean}"
        );
        let mut rng = Rng::stream(3, 1);
        for _ in 0..1000 {
            let v = rng.between(-2.0, 3.0);
            assert!((-2.0..=3.0).contains(&v), "{v}");
        }
        assert_eq!(Rng::new(0).between(0.25, 0.25), 0.25);
    }
}
