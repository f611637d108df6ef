//! Small, reproducible random numbers for sampling configurations.
//!
//! [`SplitMix64`] is counter-friendly: seeding one generator per sample index
//! (`SplitMix64::new(seed ^ index)` or [`SplitMix64::for_index`]) gives the
//! same samples whatever the number of threads.

use crate::model::{FkError, Model};

/// The increment of [`SplitMix64`]'s counter.
pub(crate) const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
/// The multiplier of the sample index in [`SplitMix64::for_index`].
pub(crate) const INDEX_STEP: u64 = 0xD1B5_4A32_D192_ED03;
/// The multipliers of SplitMix64's output function.
pub(crate) const MIX: [u64; 2] = [0xBF58_476D_1CE4_E5B9, 0x94D0_49BB_1331_11EB];

/// SplitMix64's output function.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(MIX[0]);
    z = (z ^ (z >> 27)).wrapping_mul(MIX[1]);
    z ^ (z >> 31)
}

/// 64 random bits as a double uniform in [0, 1).
#[inline]
fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The SplitMix64 generator (Steele, Lea and Flood, 2014).
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The generator of sample `index` in stream `seed`: independent of how
    /// samples are split between threads.
    pub fn for_index(seed: u64, index: u64) -> Self {
        let mut g = SplitMix64::new(seed ^ index.wrapping_mul(INDEX_STEP));
        g.next_u64();
        g
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GAMMA);
        mix(self.state)
    }

    /// What the `k + 1`-th call of [`SplitMix64::next_u64`] from here would
    /// return (`k = 0`: the next), without advancing: the generator is a
    /// counter, so a draw can be taken without the ones before it.
    pub fn peek(&self, k: u64) -> u64 {
        mix(self
            .state
            .wrapping_add(k.wrapping_add(1).wrapping_mul(GAMMA)))
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        unit(self.next_u64())
    }

    /// What the `k + 1`-th call of [`SplitMix64::next_f64`] from here would
    /// return, without advancing.
    pub fn peek_f64(&self, k: u64) -> f64 {
        unit(self.peek(k))
    }

    /// Uniform in [lo, hi) for finite bounds. Bounds like ±1e308, whose
    /// difference overflows, are drawn as a weighted mean, which stays finite.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = self.next_f64();
        let span = hi - lo;
        if span.is_finite() {
            return lo + span * u;
        }
        let v = lo * (1.0 - u) + hi * u;
        // Rounding may land on `hi` itself.
        if v >= hi {
            lo
        } else {
            v
        }
    }
}

/// Fills `q` with a configuration drawn uniformly within the limits; an
/// unbounded angle is drawn from [−π, π), an unbounded length from [−1, 1) m,
/// and a floating joint's quaternion uniformly on the unit sphere.
///
/// # Errors
/// [`FkError::ConfigurationLength`] when `q.len() != model.nq()`.
pub fn uniform_configuration(
    model: &Model,
    rng: &mut SplitMix64,
    q: &mut [f64],
) -> Result<(), FkError> {
    use crate::model::VariableKind;
    let vars = model.variables();
    if q.len() != vars.len() {
        return Err(FkError::ConfigurationLength {
            expected: vars.len(),
            got: q.len(),
        });
    }
    let mut i = 0;
    while i < vars.len() {
        let v = &vars[i];
        if v.kind == VariableKind::Quaternion {
            // Four normals → uniform unit quaternion (x y z w order).
            let mut quat = [0.0; 4];
            let mut n2 = 0.0;
            while n2 < 1e-12 {
                for c in quat.iter_mut() {
                    *c = normal(rng);
                }
                n2 = quat.iter().map(|c| c * c).sum::<f64>();
            }
            let n = n2.sqrt();
            for (k, c) in quat.iter().enumerate() {
                q[i + k] = c / n;
            }
            i += 4;
            continue;
        }
        let (lo, hi) = if v.lower.is_finite() && v.upper.is_finite() {
            (v.lower, v.upper)
        } else if v.kind == VariableKind::Angle {
            (-std::f64::consts::PI, std::f64::consts::PI)
        } else {
            (-1.0, 1.0)
        };
        q[i] = rng.uniform(lo, hi);
        i += 1;
    }
    Ok(())
}

fn normal(rng: &mut SplitMix64) -> f64 {
    // Box–Muller.
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `n` configurations drawn by [`uniform_configuration`] from `seed`.
pub fn configurations(model: &Model, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let mut q = model.neutral();
            // `neutral` has the model's length, which is all this checks.
            let _ = uniform_configuration(model, &mut rng, &mut q);
            q
        })
        .collect()
}
