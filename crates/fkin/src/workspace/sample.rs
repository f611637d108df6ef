//! The sampling stage: configuration `i` of a run is drawn from its own
//! SplitMix64 stream `for_index(seed, i)`, so any chunk of samples can be
//! drawn by any thread, in any order, with the same result.

use crate::model::{Model, VariableKind};
use crate::random::SplitMix64;

/// How one variable is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Draw {
    Uniform(f64, f64),
    /// First of four quaternion components.
    Quaternion,
    /// Filled by the preceding `Quaternion`.
    Skip,
}

/// Draws configurations: each variable uniformly in its `[lo, hi)` range,
/// a floating joint's quaternion uniformly on the unit sphere.
#[derive(Clone, Debug)]
pub struct Sampler {
    draws: Vec<Draw>,
    /// `(lo, width)` per variable when every draw is uniform (no floating
    /// joint): the common case, drawn without the per-variable match.
    uniform: Option<Vec<(f64, f64)>>,
    /// Of those, per variable, whether it is drawn, when some are held
    /// ([`Sampler::holding`], which sets the others' width to 0): each
    /// drawn one takes the draw it would take if every variable were
    /// drawn, so the values are the same.
    draw: Option<Vec<bool>>,
    seed: u64,
}

impl Sampler {
    /// A sampler over `ranges` (one per variable of `model`, quaternion
    /// components ignored) with `seed`.
    pub fn new(model: &Model, ranges: &[(f64, f64)], seed: u64) -> Self {
        let vars = model.variables();
        let mut draws = Vec::with_capacity(vars.len());
        let mut k = 0;
        while k < vars.len() {
            if vars[k].kind == VariableKind::Quaternion {
                draws.extend([Draw::Quaternion, Draw::Skip, Draw::Skip, Draw::Skip]);
                k += 4;
            } else {
                let (lo, hi) = ranges.get(k).copied().unwrap_or((0.0, 0.0));
                draws.push(Draw::Uniform(lo, hi - lo));
                k += 1;
            }
        }
        draws.truncate(vars.len());
        let uniform = draws
            .iter()
            .map(|d| match *d {
                Draw::Uniform(lo, width) => Some((lo, width)),
                _ => None,
            })
            .collect();
        Sampler {
            draws,
            uniform,
            draw: None,
            seed,
        }
    }

    /// The same sampler, drawing only the variables with `draw[k]` true and
    /// holding each other one at its range's midpoint: for a workspace, the
    /// variables that cannot move the frame
    /// ([`moving_variables`](super::moving_variables)), which change no
    /// position. Every drawn variable keeps the value [`Sampler::new`]'s
    /// draw gives it (the generator jumps over the others' draws), so the
    /// positions are those of the full draw. A model with a floating joint
    /// (whose draws are not of a fixed count) is drawn in full.
    pub fn holding(mut self, draw: &[bool]) -> Self {
        let Some(u) = &self.uniform else {
            return self;
        };
        if draw.len() != u.len() || draw.iter().all(|&d| d) {
            return self;
        }
        self.draw = Some(draw.to_vec());
        self.uniform = Some(
            u.iter()
                .zip(draw)
                .map(|(&(lo, width), &d)| {
                    if d {
                        (lo, width)
                    } else {
                        (lo + 0.5 * width, 0.0)
                    }
                })
                .collect(),
        );
        self
    }

    /// Variables per configuration.
    pub fn nq(&self) -> usize {
        self.draws.len()
    }

    /// Configuration `i` into `q` (`nq` values).
    #[inline]
    pub fn configuration(&self, i: u64, q: &mut [f64]) {
        if self.draw.is_some() {
            self.fill(i, &mut q[..self.nq()]);
            return;
        }
        let mut rng = SplitMix64::for_index(self.seed, i);
        for (k, d) in self.draws.iter().enumerate() {
            match *d {
                Draw::Uniform(lo, width) => q[k] = lo + width * rng.next_f64(),
                Draw::Quaternion => {
                    let mut n2 = 0.0;
                    while n2 < 1e-12 {
                        for c in &mut q[k..k + 4] {
                            *c = normal(&mut rng);
                        }
                        n2 = q[k..k + 4].iter().map(|c| c * c).sum::<f64>();
                    }
                    let inv = 1.0 / n2.sqrt();
                    for c in &mut q[k..k + 4] {
                        *c *= inv;
                    }
                }
                Draw::Skip => {}
            }
        }
    }

    /// Configurations `start, start + 1, …` into `q`, row-major (`q.len() /
    /// nq` rows).
    pub fn fill(&self, start: u64, q: &mut [f64]) {
        let nq = self.nq();
        if nq == 0 {
            return;
        }
        if let Some(u) = &self.uniform {
            // Where the CPU has AVX2, whole blocks of four rows in lanes;
            // the rest (and everything elsewhere) row by row below.
            #[cfg(all(target_arch = "x86_64", feature = "simd"))]
            let (start, q) = match fill_uniform_avx2(self.seed, start, u, self.draw.as_deref(), q) {
                Ok((rows, q)) => (start.wrapping_add(rows as u64), &mut q[rows * nq..]),
                Err(q) => (start, q),
            };
            for (r, row) in q.chunks_exact_mut(nq).enumerate() {
                let index = start.wrapping_add(r as u64);
                match &self.draw {
                    Some(draw) => {
                        for (v, &(lo, _)) in row.iter_mut().zip(u) {
                            *v = lo;
                        }
                        let rng = SplitMix64::for_index(self.seed, index);
                        for k in (0..nq).filter(|&k| draw[k]) {
                            let (lo, width) = u[k];
                            row[k] = lo + width * rng.peek_f64(k as u64);
                        }
                    }
                    // The same draws as `configuration`, in the same order.
                    None => {
                        let mut rng = SplitMix64::for_index(self.seed, index);
                        for (v, &(lo, width)) in row.iter_mut().zip(u) {
                            *v = lo + width * rng.next_f64();
                        }
                    }
                }
            }
            return;
        }
        for (r, row) in q.chunks_exact_mut(nq).enumerate() {
            self.configuration(start + r as u64, row);
        }
    }
}

/// [`Sampler::fill`] for uniform draws only (`u`: `(lo, width)` per
/// variable; of them only those with `draw[k]` when given, the others at
/// their `lo`),
/// for the whole blocks of four rows of `q` (returns how many rows), each
/// block in AVX2 lanes: the same integer and
/// floating-point operations as [`SplitMix64::for_index`] and
/// [`SplitMix64::next_f64`] (the 64-bit products from three 32-bit ones,
/// the 53-bit integer to a double as its exact high and low halves; the
/// range as a product and a sum, not fused), so the same values.
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
fn fill_uniform_avx2<'q>(
    seed: u64,
    start: u64,
    u: &[(f64, f64)],
    draw: Option<&[bool]>,
    q: &'q mut [f64],
) -> Result<(usize, &'q mut [f64]), &'q mut [f64]> {
    struct Job<'a, 'q>(
        u64,
        u64,
        &'a [(f64, f64)],
        Option<&'a [bool]>,
        &'q mut [f64],
    );
    impl<'q> crate::simd::Avx2Fn for Job<'_, 'q> {
        type Output = (usize, &'q mut [f64]);
        #[inline(always)]
        fn call<const AVX512: bool>(self, simd: pulp::x86::V3) -> (usize, &'q mut [f64]) {
            let Job(seed, start, u, draw, q) = self;
            use crate::random::{GAMMA, INDEX_STEP, MIX};
            use pulp::cast;
            let (avx, avx2) = (simd.avx, simd.avx2);
            let nq = u.len();
            let splat = |x: u64| -> pulp::u64x4 { cast([x; 4]) };
            // a · b mod 2⁶⁴, lane by lane.
            let mul = |a: pulp::u64x4, b: u64| -> pulp::u64x4 {
                let (a, b) = (cast(a), cast(splat(b)));
                let lo = avx2._mm256_mul_epu32(a, b);
                let cross = avx2._mm256_add_epi64(
                    avx2._mm256_mul_epu32(avx2._mm256_srli_epi64::<32>(a), b),
                    avx2._mm256_mul_epu32(a, avx2._mm256_srli_epi64::<32>(b)),
                );
                cast(avx2._mm256_add_epi64(lo, avx2._mm256_slli_epi64::<32>(cross)))
            };
            let add = |a: pulp::u64x4, b: pulp::u64x4| -> pulp::u64x4 {
                cast(avx2._mm256_add_epi64(cast(a), cast(b)))
            };
            // z ^ (z >> S).
            macro_rules! xorshift {
                ($z:expr, $s:literal) => {{
                    let z = cast($z);
                    let z: pulp::u64x4 =
                        cast(avx2._mm256_xor_si256(z, avx2._mm256_srli_epi64::<$s>(z)));
                    z
                }};
            }
            let mix = |z: pulp::u64x4| -> pulp::u64x4 {
                let z = mul(xorshift!(z, 30), MIX[0]);
                let z = mul(xorshift!(z, 27), MIX[1]);
                xorshift!(z, 31)
            };
            // The top 53 bits as a double in [0, 1): each 32-bit half
            // exactly, through the bits of 2⁵² + half.
            let exp: pulp::u64x4 = splat(0x4330_0000_0000_0000);
            let two52: pulp::f64x4 = cast([4_503_599_627_370_496.0f64; 4]);
            let unit = |z: pulp::u64x4| -> pulp::f64x4 {
                let x = avx2._mm256_srli_epi64::<11>(cast(z));
                let hi = avx2._mm256_or_si256(avx2._mm256_srli_epi64::<32>(x), cast(exp));
                let lo = avx2._mm256_or_si256(
                    avx2._mm256_and_si256(x, cast(splat(0xFFFF_FFFF))),
                    cast(exp),
                );
                let hi = avx._mm256_sub_pd(cast(hi), cast(two52));
                let lo = avx._mm256_sub_pd(cast(lo), cast(two52));
                let x = avx._mm256_add_pd(avx._mm256_mul_pd(hi, cast([4_294_967_296.0f64; 4])), lo);
                cast(avx._mm256_mul_pd(x, cast([1.0 / (1u64 << 53) as f64; 4])))
            };
            let mut blocks = 0;
            let mut r = start;
            for four in q.chunks_exact_mut(4 * nq) {
                let index: pulp::u64x4 = cast([0, 1, 2, 3].map(|l| r.wrapping_add(l)));
                // `for_index`: the state after its first draw.
                let state: pulp::u64x4 =
                    cast(avx2._mm256_xor_si256(cast(splat(seed)), cast(mul(index, INDEX_STEP))));
                let mut state = add(state, splat(GAMMA));
                for (k, &(lo, width)) in u.iter().enumerate() {
                    let draw = draw.is_none_or(|d| d[k]);
                    // Variable k takes each stream's draw k.
                    state = add(state, splat(GAMMA));
                    let v: [f64; 4] = if draw {
                        cast(avx._mm256_add_pd(
                            cast([lo; 4]),
                            avx._mm256_mul_pd(cast([width; 4]), cast(unit(mix(state)))),
                        ))
                    } else {
                        [lo; 4]
                    };
                    for (l, v) in v.iter().enumerate() {
                        four[l * nq + k] = *v;
                    }
                }
                r = r.wrapping_add(4);
                blocks += 1;
            }
            (4 * blocks, q)
        }
    }
    crate::simd::avx2(Job(seed, start, u, draw, q)).map_err(|j| j.4)
}

fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn chunks_equal_single_draws_and_stay_in_range() {
        let model = crate::robots::by_name("puma560").unwrap();
        let ranges: Vec<(f64, f64)> = (0..6).map(|k| (-0.1 * k as f64, 0.2)).collect();
        let s = Sampler::new(&model, &ranges, 42);
        let mut block = vec![0.0; 6 * 100];
        s.fill(1000, &mut block);
        for r in 0..100 {
            let mut one = [0.0; 6];
            s.configuration(1000 + r as u64, &mut one);
            assert_eq!(&block[6 * r..6 * r + 6], &one);
            for (k, v) in one.iter().enumerate() {
                assert!(*v >= ranges[k].0 && *v < ranges[k].1, "{k}: {v}");
            }
        }
        // Blocks of four rows and the rest, from any start (the last rows
        // of the index range too), and seeds with high bits: the same draws.
        for (seed, start, rows) in [(7, 3, 7), (u64::MAX, u64::MAX - 9, 9), (1 << 63, 0, 1)] {
            let s = Sampler::new(&model, &ranges, seed);
            let mut block = vec![0.0; 6 * rows];
            s.fill(start, &mut block);
            for r in 0..rows {
                let mut one = [0.0; 6];
                s.configuration(start.wrapping_add(r as u64), &mut one);
                assert_eq!(&block[6 * r..6 * r + 6], &one, "{seed} {start} {r}");
            }
        }
        // Another seed, other samples.
        let mut other = vec![0.0; 6 * 100];
        Sampler::new(&model, &ranges, 43).fill(1000, &mut other);
        assert_ne!(block, other);
    }

    #[test]
    fn held_variables_sit_at_their_midpoint_and_the_others_keep_their_draws() {
        let model = crate::robots::by_name("puma560").unwrap();
        let ranges: Vec<(f64, f64)> = (0..6).map(|k| (-0.1 * k as f64, 0.3)).collect();
        let full = Sampler::new(&model, &ranges, 9);
        let draw = [true, false, true, true, false, false];
        let held = Sampler::new(&model, &ranges, 9).holding(&draw);
        let (mut a, mut b) = (vec![0.0; 6 * 50], vec![0.0; 6 * 50]);
        full.fill(300, &mut a);
        held.fill(300, &mut b);
        for (ra, rb) in a.chunks(6).zip(b.chunks(6)) {
            for k in 0..6 {
                if draw[k] {
                    assert_eq!(ra[k].to_bits(), rb[k].to_bits(), "{k}");
                } else {
                    let (lo, hi) = ranges[k];
                    assert_eq!(rb[k], lo + 0.5 * (hi - lo), "{k}");
                }
            }
        }
        let mut one = [0.0; 6];
        held.configuration(301, &mut one);
        assert_eq!(&one, &b[6..12]);
        // The jump over draws is the sequential generator's.
        let mut rng = SplitMix64::for_index(9, 12);
        let ahead = rng.clone();
        for k in 0..10 {
            assert_eq!(ahead.peek_f64(k).to_bits(), rng.next_f64().to_bits());
        }
        // Drawing everything is drawing everything.
        let all = Sampler::new(&model, &ranges, 9).holding(&[true; 6]);
        let mut c = vec![0.0; 6 * 50];
        all.fill(300, &mut c);
        assert_eq!(a, c);
    }

    #[test]
    fn floating_orientation_is_a_unit_quaternion() {
        use crate::model::{JointSpec, JointType, ModelBuilder};
        let mut b = ModelBuilder::new("f", "base");
        let spec = JointSpec::new(
            "free",
            JointType::Floating,
            crate::math::Transform::IDENTITY,
        );
        b.add_body(b.root(), spec, "body").unwrap();
        let model = b.compile().unwrap();
        assert_eq!(model.nq(), 7);
        let ranges = vec![(-1.0, 1.0); model.nq()];
        let s = Sampler::new(&model, &ranges, 1);
        let mut q = vec![0.0; model.nq()];
        let mut w_sum = 0.0;
        for i in 0..2000 {
            s.configuration(i, &mut q);
            let n: f64 = q[3..7].iter().map(|c| c * c).sum();
            assert!((n - 1.0).abs() < 1e-12);
            assert!(q[..3].iter().all(|v| (-1.0..1.0).contains(v)));
            w_sum += q[6];
        }
        // Uniform on the sphere: the mean component is near zero.
        assert!((w_sum / 2000.0).abs() < 0.05, "{w_sum}");
    }
}
