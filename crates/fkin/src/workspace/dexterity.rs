//! A fixed, equal-area discretisation of directions on the unit sphere, for
//! the dexterous workspace: which approach directions of the tool's z axis
//! are reached in each voxel.
//!
//! With `b` bands, the sphere is cut into `b` bands of equal height in
//! `z = cos θ` (so of equal area, by Archimedes' hat-box theorem), each
//! split into `2b` equal sectors of azimuth: `2b²` bins of `4π / (2b²)`
//! steradians each.

use crate::math::Vec3;

/// Largest number of bands: `2·5² = 50` bins fit a 64-bit mask.
pub const MAX_BANDS: u32 = 5;

/// The direction bins of a sphere cut into `bands` bands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DirectionBins {
    bands: u32,
}

impl DirectionBins {
    /// Bins for `bands` in `1..=MAX_BANDS`; `None` outside.
    pub fn new(bands: u32) -> Option<Self> {
        (1..=MAX_BANDS)
            .contains(&bands)
            .then_some(DirectionBins { bands })
    }

    /// Number of bands in `cos θ`.
    pub fn bands(&self) -> u32 {
        self.bands
    }

    /// Total number of bins, `2·bands²`.
    pub fn count(&self) -> u32 {
        2 * self.bands * self.bands
    }

    /// Solid angle of one bin, in steradians.
    pub fn solid_angle(&self) -> f64 {
        4.0 * std::f64::consts::PI / f64::from(self.count())
    }

    /// The angular size of a bin: the side of a square of the same solid
    /// angle, in degrees.
    pub fn resolution_deg(&self) -> f64 {
        self.solid_angle().sqrt().to_degrees()
    }

    /// The bin of unit direction `d`.
    #[inline]
    pub fn bin(&self, d: Vec3) -> u32 {
        let b = self.bands;
        let z = d[2].clamp(-1.0, 1.0);
        let band = (((z + 1.0) * 0.5 * f64::from(b)) as u32).min(b - 1);
        let sectors = 2 * b;
        let phi = d[1].atan2(d[0]) + std::f64::consts::PI;
        let sector = ((phi / std::f64::consts::TAU * f64::from(sectors)) as u32).min(sectors - 1);
        band * sectors + sector
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    #[test]
    fn bins_have_equal_area() {
        // Uniform directions (normalised Gaussians) fill every bin equally.
        let bins = DirectionBins::new(4).unwrap();
        let mut counts = vec![0u32; bins.count() as usize];
        let mut rng = SplitMix64::new(7);
        let n = 200_000;
        for _ in 0..n {
            let g = |r: &mut SplitMix64| {
                let u1 = 1.0 - r.next_f64();
                let u2 = r.next_f64();
                (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
            };
            let v = [g(&mut rng), g(&mut rng), g(&mut rng)];
            let d = crate::math::normalize(v).unwrap();
            counts[bins.bin(d) as usize] += 1;
        }
        let expect = f64::from(n) / f64::from(bins.count());
        for (i, &c) in counts.iter().enumerate() {
            let rel = (f64::from(c) - expect).abs() / expect;
            assert!(rel < 0.05, "bin {i}: {c} vs {expect}");
        }
    }

    #[test]
    fn poles_and_limits() {
        let bins = DirectionBins::new(5).unwrap();
        assert_eq!(bins.count(), 50);
        assert!(bins.bin([0.0, 0.0, 1.0]) < 50);
        assert!(bins.bin([0.0, 0.0, -1.0]) < 10);
        assert!(bins.bin([-1.0, -1e-300, 0.0]) < 50);
        assert!(DirectionBins::new(0).is_none());
        assert!(DirectionBins::new(6).is_none());
    }
}
