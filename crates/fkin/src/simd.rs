//! The vector instruction sets the batched engine and the workspace stages
//! run with on x86-64, chosen at run time.
//!
//! Those loops are written once, on four `f64` lanes, for an AVX2 + FMA
//! context (pulp's `V3` token). Where the CPU also has AVX-512 (F, VL, DQ,
//! BW, CD), the same code is compiled a second time with those features
//! enabled: the lanes stay four wide, but the compiler has 32 vector
//! registers instead of 16, so the 12 entries of a pose in lanes spill far
//! less, and AVX-512VL's forms of the same operations. The arithmetic is
//! the same operations in the same order (IEEE results, no contraction
//! beyond the explicit multiply-adds), so both contexts give the same bits;
//! a test holds them to it.
//!
//! [`limit`] lowers the level for the whole process (to compare the two,
//! or to rule one out); it never raises it above what the CPU has.

use std::sync::atomic::{AtomicU8, Ordering};

/// A vector instruction set of this module, from the least to the most.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum InstructionSet {
    /// Portable code, which the compiler vectorises for the build's
    /// baseline (SSE2 on the generic x86-64 build), multiply-adds rounded
    /// twice.
    Portable,
    /// AVX2 and FMA, four `f64` lanes.
    Avx2,
    /// The AVX2 code compiled with AVX-512 enabled: four lanes, 32 registers.
    Avx512,
}

impl InstructionSet {
    /// Its name as [`crate::batch::instruction_set`] prints it.
    pub fn name(self) -> &'static str {
        match self {
            InstructionSet::Portable => "portable",
            InstructionSet::Avx2 => "AVX2+FMA",
            InstructionSet::Avx512 => "AVX2+FMA in AVX-512 registers",
        }
    }
}

/// The cap set by [`limit`] (as `InstructionSet as u8`; none: `u8::MAX`).
static LIMIT: AtomicU8 = AtomicU8::new(u8::MAX);

/// Runs the batched engine and the workspace stages with at most `max`
/// from now on, in every thread (`None`: the best the CPU has). Results
/// under [`InstructionSet::Avx2`] and [`InstructionSet::Avx512`] are
/// bit-identical; [`InstructionSet::Portable`] rounds each multiply-add
/// twice, so it differs by rounding.
pub fn limit(max: Option<InstructionSet>) {
    LIMIT.store(max.map_or(u8::MAX, |m| m as u8), Ordering::Relaxed);
}

/// The instruction set the loops of this module run with now: the best the
/// CPU has, within [`limit`].
pub fn current() -> InstructionSet {
    detected().min(cap())
}

/// The level [`limit`] allows.
fn cap() -> InstructionSet {
    match LIMIT.load(Ordering::Relaxed) {
        0 => InstructionSet::Portable,
        1 => InstructionSet::Avx2,
        _ => InstructionSet::Avx512,
    }
}

/// The best instruction set of this CPU and build.
fn detected() -> InstructionSet {
    #[cfg(all(target_arch = "x86_64", feature = "simd"))]
    {
        if pulp::x86::V4::try_new().is_some() {
            return InstructionSet::Avx512;
        }
        if pulp::x86::V3::try_new().is_some() {
            return InstructionSet::Avx2;
        }
    }
    InstructionSet::Portable
}

/// A loop written for the AVX2 context: `call` gets its token. It is
/// instantiated once per context (`AVX512`), so that the two share no
/// function: a closure inside `call` that both contexts called was left
/// out of line and compiled without the features, its intrinsics calls.
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
pub(crate) trait Avx2Fn {
    type Output;
    fn call<const AVX512: bool>(self, simd: pulp::x86::V3) -> Self::Output;
}

/// Runs `f` in the best context that the CPU has and [`limit`] allows
/// (AVX-512 or AVX2, what [`current`] says); gives it back when that is
/// portable.
#[cfg(all(target_arch = "x86_64", feature = "simd"))]
#[inline(always)]
pub(crate) fn avx2<F: Avx2Fn>(f: F) -> Result<F::Output, F> {
    struct In<F, const AVX512: bool>(F, pulp::x86::V3);
    impl<F: Avx2Fn, const AVX512: bool> pulp::NullaryFnOnce for In<F, AVX512> {
        type Output = F::Output;
        #[inline(always)]
        fn call(self) -> F::Output {
            self.0.call::<AVX512>(self.1)
        }
    }
    // The token's own detection is the CPU's check: no `current()` first.
    let level = cap();
    if level == InstructionSet::Avx512 {
        if let Some(v4) = pulp::x86::V4::try_new() {
            return Ok(v4.vectorize(In::<F, true>(f, *v4)));
        }
    }
    if level >= InstructionSet::Avx2 {
        if let Some(v3) = pulp::x86::V3::try_new() {
            return Ok(v3.vectorize(In::<F, false>(f, v3)));
        }
    }
    Err(f)
}
