//! Which DH convention a table is in, judged against a reference: known end
//! poses at some configurations (a datasheet, a measurement) or a second
//! description of the same robot.
//!
//! [`detect`] evaluates the table's numbers under every combination of the
//! usual readings and mistakes, simplest first:
//!
//! - the convention: as labelled, or the other one;
//! - `a` and `α` shifted by one row (`α_{i−1}` written where `α_i` belongs,
//!   or the reverse);
//! - the `a` and `d` columns swapped;
//! - angles in degrees read as radians;
//! - joints turning the other way (the sign of `q_i`);
//! - a missing constant base or tool transform, fitted to the reference in
//!   closed form (rotations by quaternion averaging, alternated; then the
//!   two translations by linear least squares). A fit needs full poses at
//!   three or more configurations.
//!
//! Each reading is scored by its worst position error (m) and rotation
//! error (rad) over the samples. The report lists every reading within the
//! tolerance, fewest changes first, and the best one otherwise, so that
//! what no reading explains is stated with its size.

use std::fmt;

use crate::dh::{Convention, DhTable};
use crate::math::{self, Quaternion, Rotation, Transform};

/// A reference pose: the end pose at configuration `q`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Joint values, one per table row.
    pub q: Vec<f64>,
    /// The known end pose (the table's base frame to its end frame).
    pub pose: Transform,
    /// Whether the orientation is known (else only the position is compared).
    pub orientation: bool,
}

/// One reading of a table.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// Convention the numbers are evaluated in.
    pub convention: Convention,
    /// `a` and `α` of row i taken from row `i + shift` (0 where out of range).
    pub shift: i32,
    /// `a` and `d` columns exchanged.
    pub swap_a_d: bool,
    /// Angles converted from degrees.
    pub degrees: bool,
    /// Rows whose joint value enters with the opposite sign (0-based).
    pub flipped: Vec<usize>,
    /// A constant base and tool transform were fitted.
    pub fitted: bool,
}

impl Reading {
    /// Number of departures from the table as written.
    pub fn changes(&self, labelled: Convention) -> usize {
        usize::from(self.convention != labelled)
            + usize::from(self.shift != 0)
            + usize::from(self.swap_a_d)
            + usize::from(self.degrees)
            + self.flipped.len()
            + usize::from(self.fitted)
    }

    /// The reading in words, relative to the label.
    pub fn describe(&self, labelled: Convention) -> String {
        let mut parts = Vec::new();
        if self.convention == labelled {
            parts.push(format!("{} DH as labelled", self.convention.as_str()));
        } else {
            parts.push(format!(
                "{} DH (the table is labelled {})",
                self.convention.as_str(),
                labelled.as_str()
            ));
        }
        match self.shift {
            1 => parts.push(
                "a and α shifted up one row (each row's a, α belong to the row above)".into(),
            ),
            -1 => parts.push(
                "a and α shifted down one row (each row's a, α belong to the row below)".into(),
            ),
            _ => {}
        }
        if self.swap_a_d {
            parts.push("a and d columns swapped".into());
        }
        if self.degrees {
            parts.push("angles are degrees, not radians".into());
        }
        if !self.flipped.is_empty() {
            let j: Vec<String> = self.flipped.iter().map(|i| format!("q{}", i + 1)).collect();
            parts.push(format!("joint direction reversed for {}", j.join(", ")));
        }
        if self.fitted {
            parts.push("with a fitted constant base and tool transform".into());
        }
        parts.join("; ")
    }
}

/// A reading, the table it gives, and how well it matches the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// The reading.
    pub reading: Reading,
    /// The table under this reading (fitted base and tool included).
    pub table: DhTable,
    /// Worst position error over the samples (m).
    pub position_error: f64,
    /// Worst rotation error over the samples with orientation (rad).
    pub rotation_error: f64,
}

impl Candidate {
    /// `max(position error in m, rotation error in rad)`.
    pub fn score(&self) -> f64 {
        self.position_error.max(self.rotation_error)
    }
}

/// The outcome of [`detect`].
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// The convention the table is labelled with.
    pub labelled: Convention,
    /// Readings within the tolerance, fewest changes first.
    pub fits: Vec<Candidate>,
    /// The best reading: the first fit, or the lowest score when none fits.
    pub best: Candidate,
    /// The table as labelled, without changes.
    pub as_labelled: Candidate,
    /// The tolerance used.
    pub tolerance: f64,
    /// Whether base/tool fits were possible (full poses at ≥ 3 configurations).
    pub fit_possible: bool,
    /// Whether any sample gives an orientation: without one, every rotation
    /// error is 0 because nothing was compared, and the text leaves it out.
    pub oriented: bool,
}

impl Detection {
    /// Whether some reading explains the reference within the tolerance.
    pub fn explained(&self) -> bool {
        !self.fits.is_empty()
    }
}

impl fmt::Display for Detection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = self.labelled;
        let err = |c: &Candidate| {
            let position = format!(
                "position error {} m",
                crate::dh::people_error(c.position_error)
            );
            if self.oriented {
                format!(
                    "{position}, rotation error {} rad",
                    crate::dh::people_error(c.rotation_error)
                )
            } else {
                position
            }
        };
        writeln!(
            f,
            "as labelled ({} DH): {}",
            l.as_str(),
            err(&self.as_labelled)
        )?;
        if self.explained() {
            let b = &self.best;
            if b.reading.changes(l) == 0 {
                writeln!(f, "verdict: the table is {} DH, as labelled", l.as_str())?;
            } else {
                writeln!(f, "verdict: {}", b.reading.describe(l))?;
            }
            writeln!(f, "  {}", err(b))?;
            let shifted_twin = self.fits.iter().any(|c| {
                c.reading.shift != 0
                    && c.reading.convention != b.reading.convention
                    && c.reading.changes(l) == b.reading.changes(l)
            });
            if shifted_twin {
                writeln!(
                    f,
                    "  (equivalently, the other convention with a and α moved by one row: \
                     the two conventions differ by exactly that shift when a0 = α0 = 0 and an = αn = 0)"
                )?;
            }
            // Other fits, leaving out the best reading plus a (needless) fit.
            let padded = Reading {
                fitted: true,
                ..b.reading.clone()
            };
            let others: Vec<&Candidate> = self
                .fits
                .iter()
                .skip(1)
                .filter(|c| c.reading != padded)
                .take(5)
                .collect();
            if !others.is_empty() {
                writeln!(f, "other readings that also fit (more changes):")?;
                for c in others {
                    writeln!(f, "  - {} ({})", c.reading.describe(l), err(c))?;
                }
            }
        } else {
            writeln!(
                f,
                "verdict: no reading explains the reference within {}",
                crate::dh::people_error(self.tolerance)
            )?;
            writeln!(f, "closest: {}", self.best.reading.describe(l))?;
            writeln!(f, "  {} remain", err(&self.best))?;
            if !self.fit_possible {
                writeln!(
                    f,
                    "  (a base/tool fit needs full poses at 3 or more configurations)"
                )?;
            }
        }
        Ok(())
    }
}

/// Options of [`detect`].
#[derive(Clone, Debug, PartialEq)]
pub struct DetectOptions {
    /// A reading fits when its score is at most this (default 1e-6).
    pub tolerance: f64,
    /// Try reversed joint directions (greedily, one joint at a time while
    /// the error at least halves; default true).
    pub flips: bool,
}

impl Default for DetectOptions {
    fn default() -> Self {
        DetectOptions {
            tolerance: 1e-6,
            flips: true,
        }
    }
}

/// Why detection could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DetectError {
    /// No reference samples.
    #[error("no reference poses given")]
    NoSamples,
    /// The reference model's chain cannot be matched to the table's rows.
    #[error("reference model: {0}")]
    Reference(String),
    /// A sample's configuration has the wrong length.
    #[error("reference configuration {} has {got} values, the table has {rows} rows", .index + 1)]
    Length {
        /// Index of the sample.
        index: usize,
        /// Values given.
        got: usize,
        /// Rows of the table.
        rows: usize,
    },
}

/// The table's numbers under a reading (before any fit).
fn read(table: &DhTable, r: &Reading) -> DhTable {
    let n = table.rows.len();
    let mut t = table.clone();
    t.convention = r.convention;
    for i in 0..n {
        let src = i as i64 + i64::from(r.shift);
        let (a, alpha) = if (0..n as i64).contains(&src) {
            let s = &table.rows[src as usize];
            (s.a, s.alpha)
        } else {
            (0.0, 0.0)
        };
        let row = &mut t.rows[i];
        row.a = a;
        row.alpha = alpha;
        if r.swap_a_d {
            std::mem::swap(&mut row.a, &mut row.d);
        }
        if r.degrees {
            row.alpha = row.alpha.to_radians();
            row.theta = row.theta.to_radians();
            // The limits of a revolute row were written in degrees too.
            if row.joint == crate::dh::DhJoint::Revolute {
                row.limits = row
                    .limits
                    .map(|(lo, hi)| (lo.to_radians(), hi.to_radians()));
            }
        }
    }
    t
}

/// The end pose, or `None` when the table's FK fails (a reading whose
/// numbers overflow): such a candidate cannot explain anything.
fn end_pose(t: &DhTable, q: &[f64], flipped: &[usize]) -> Option<Transform> {
    let mut q = q.to_vec();
    for &i in flipped {
        if let Some(v) = q.get_mut(i) {
            *v = -*v;
        }
    }
    t.forward_kinematics(&q).ok()?.last().copied()
}

fn rotation_angle(a: &Rotation, b: &Rotation) -> f64 {
    let r = (a.transpose() * *b).0;
    let tr = r[0][0] + r[1][1] + r[2][2];
    // atan2 keeps small angles accurate (acos near 1 does not).
    let s = math::norm([r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]]) / 2.0;
    s.atan2((tr - 1.0) / 2.0)
}

fn errors(t: &DhTable, flipped: &[usize], samples: &[Sample]) -> (f64, f64) {
    let (mut p, mut r): (f64, f64) = (0.0, 0.0);
    for s in samples {
        let Some(got) = end_pose(t, &s.q, flipped) else {
            return (f64::INFINITY, f64::INFINITY);
        };
        p = p.max(math::norm(math::sub(got.translation, s.pose.translation)));
        if s.orientation {
            r = r.max(rotation_angle(&got.rotation, &s.pose.rotation));
        }
    }
    (p, r)
}

fn average_rotation(rs: &[Rotation]) -> Rotation {
    let mut acc = [0.0; 4];
    let first = rs
        .first()
        .map(|r| r.to_quaternion())
        .unwrap_or(Quaternion::IDENTITY);
    for r in rs {
        let q = r.to_quaternion();
        let s = if q.w * first.w + q.x * first.x + q.y * first.y + q.z * first.z < 0.0 {
            -1.0
        } else {
            1.0
        };
        acc[0] += s * q.w;
        acc[1] += s * q.x;
        acc[2] += s * q.y;
        acc[3] += s * q.z;
    }
    Quaternion {
        w: acc[0],
        x: acc[1],
        y: acc[2],
        z: acc[3],
    }
    .normalized()
    .unwrap_or(Quaternion::IDENTITY)
    .to_rotation()
}

/// The rotation `R` that best maps reference vectors onto observed ones,
/// given `B = Σ b rᵀ` (Davenport's q-method: the eigenvector of the largest
/// eigenvalue of a 4×4 symmetric matrix, by Jacobi rotations).
fn davenport(b: &[[f64; 3]; 3]) -> Rotation {
    let sigma = b[0][0] + b[1][1] + b[2][2];
    let z = [b[1][2] - b[2][1], b[2][0] - b[0][2], b[0][1] - b[1][0]];
    let mut k = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            k[i][j] = b[i][j] + b[j][i] - if i == j { sigma } else { 0.0 };
        }
        k[i][3] = z[i];
        k[3][i] = z[i];
    }
    k[3][3] = sigma;
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _ in 0..50 {
        let off: f64 = (0..4)
            .flat_map(|i| ((i + 1)..4).map(move |j| (i, j)))
            .map(|(i, j)| k[i][j] * k[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..4 {
            for r in (p + 1)..4 {
                if k[p][r].abs() < 1e-300 {
                    continue;
                }
                let theta = (k[r][r] - k[p][p]) / (2.0 * k[p][r]);
                let t = if theta == 0.0 {
                    1.0
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in k.iter_mut() {
                    let (x, y) = (row[p], row[r]);
                    row[p] = c * x - s * y;
                    row[r] = s * x + c * y;
                }
                let (kp, kr) = (k[p], k[r]);
                for i in 0..4 {
                    k[p][i] = c * kp[i] - s * kr[i];
                    k[r][i] = s * kp[i] + c * kr[i];
                }
                for row in v.iter_mut() {
                    let (x, y) = (row[p], row[r]);
                    row[p] = c * x - s * y;
                    row[r] = s * x + c * y;
                }
            }
        }
    }
    let best = (0..4)
        .max_by(|&a, &b| k[a][a].total_cmp(&k[b][b]))
        .unwrap_or(3);
    // Eigenvector (x, y, z, w) in column `best`.
    Quaternion {
        w: v[3][best],
        x: v[0][best],
        y: v[1][best],
        z: v[2][best],
    }
    .normalized()
    .unwrap_or(Quaternion::IDENTITY)
    .to_rotation()
}

/// Solves the 6×6 system `m x = b` by Gaussian elimination with pivoting.
fn solve6(mut m: [[f64; 6]; 6], mut b: [f64; 6]) -> [f64; 6] {
    for c in 0..6 {
        let p = (c..6)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap_or(c);
        m.swap(c, p);
        b.swap(c, p);
        if m[c][c].abs() < 1e-14 {
            continue;
        }
        let pivot = m[c];
        for r in (c + 1)..6 {
            let f = m[r][c] / pivot[c];
            for (x, p) in m[r][c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 6];
    for c in (0..6).rev() {
        if m[c][c].abs() < 1e-14 {
            continue;
        }
        let s: f64 = ((c + 1)..6).map(|k| m[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / m[c][c];
    }
    x
}

/// Fits constant `B`, `T` with `B · F(q) · T ≈ P(q)` over full-pose samples.
fn fit_base_tool(t: &DhTable, flipped: &[usize], samples: &[Sample]) -> (Transform, Transform) {
    // A failing reading fits nothing; `errors` then rates it infinite.
    let f: Vec<Transform> = samples
        .iter()
        .map(|s| end_pose(t, &s.q, flipped).unwrap_or(Transform::IDENTITY))
        .collect();
    let targets: Vec<Transform> = samples.iter().map(|s| s.pose).collect();
    fit_to_poses(&f, &targets)
}

/// Fits constant `B`, `T` with `B · f[i] · T ≈ targets[i]`.
fn fit_to_poses(f: &[Transform], targets: &[Transform]) -> (Transform, Transform) {
    let samples = targets;
    // Closed form for R_B: R_P(i) R_P(j)ᵀ = R_B · R_F(i) R_F(j)ᵀ · R_Bᵀ, so
    // R_B maps the rotation vectors of the model's relative motions onto the
    // reference's (Davenport's q-method; vectors scaled by sin θ / θ, which
    // keeps rotations near π from voting with the wrong sign).
    let mut bmat = [[0.0; 3]; 3];
    let vote = |r: &Rotation| {
        let w = math::log_so3(r);
        let th = math::norm(w);
        if th < 1e-12 {
            w
        } else {
            math::scale(w, th.sin() / th)
        }
    };
    for i in 0..samples.len() {
        for j in [0, i.saturating_sub(1)] {
            if j >= i {
                continue;
            }
            let a = samples[i].rotation * samples[j].rotation.transpose();
            let c = f[i].rotation * f[j].rotation.transpose();
            let (b, r) = (vote(&a), vote(&c));
            for (row, bv) in bmat.iter_mut().zip(b) {
                for (x, rv) in row.iter_mut().zip(r) {
                    *x += bv * rv;
                }
            }
        }
    }
    let mut rb = davenport(&bmat);
    let mut rt = {
        let ts: Vec<Rotation> = samples
            .iter()
            .zip(f)
            .map(|(s, fi)| fi.rotation.transpose() * rb.transpose() * s.rotation)
            .collect();
        average_rotation(&ts)
    };
    for _ in 0..30 {
        let (rb0, rt0) = (rb, rt);
        let bs: Vec<Rotation> = samples
            .iter()
            .zip(f)
            .map(|(s, fi)| s.rotation * rt.transpose() * fi.rotation.transpose())
            .collect();
        rb = average_rotation(&bs);
        let ts: Vec<Rotation> = samples
            .iter()
            .zip(f)
            .map(|(s, fi)| fi.rotation.transpose() * rb.transpose() * s.rotation)
            .collect();
        rt = average_rotation(&ts);
        let moved = |a: &Rotation, b: &Rotation| {
            a.0.iter()
                .flatten()
                .zip(b.0.iter().flatten())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        if moved(&rb, &rb0).max(moved(&rt, &rt0)) < 1e-15 {
            break;
        }
    }
    // p_P − R_B p_F = t_B + R_B R_F t_T, least squares in (t_B, t_T).
    let mut m = [[0.0; 6]; 6];
    let mut rhs = [0.0; 6];
    for (s, fi) in samples.iter().zip(f) {
        let a = (rb * fi.rotation).0;
        let b = math::sub(s.translation, rb.apply(fi.translation));
        // Row block [I | a] for each of the 3 coordinates.
        for k in 0..3 {
            let mut row = [0.0; 6];
            row[k] = 1.0;
            row[3..6].copy_from_slice(&a[k]);
            for i in 0..6 {
                for j in 0..6 {
                    m[i][j] += row[i] * row[j];
                }
                rhs[i] += row[i] * b[k];
            }
        }
    }
    let x = solve6(m, rhs);
    (
        Transform::new(rb, [x[0], x[1], x[2]]),
        Transform::new(rt, [x[3], x[4], x[5]]),
    )
}

/// How many single-flip candidates of a fitted reading get a full fit.
const FITTED_CANDIDATES: usize = 6;

/// The invariants of a rigid motion under conjugation (`X⁻¹ D X` for any
/// X): its rotation angle and its translation along the rotation axis (the
/// length of the translation for a pure translation).
fn motion_invariants(d: &Transform) -> (f64, f64) {
    let angle = rotation_angle(&Rotation::IDENTITY, &d.rotation);
    let r = d.rotation.0;
    let w = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let along = match math::normalize(w) {
        Some(axis) if angle > 1e-6 && angle < std::f64::consts::PI - 1e-6 => {
            math::dot(axis, d.translation).abs()
        }
        _ => math::norm(d.translation),
    };
    (angle, along)
}

/// How far the relative motions between full-pose samples of the poses `f`
/// are from the reference's, by quantities that a constant base and tool
/// leave unchanged: zero when a base and tool explain them, and cheap.
fn motion_mismatch(f: &[Transform], samples: &[Sample], full: &[usize]) -> f64 {
    let mut worst: f64 = 0.0;
    for w in full.windows(2) {
        let (i, j) = (w[0], w[1]);
        let pairs = [
            (
                f[i].inverse() * f[j],
                samples[i].pose.inverse() * samples[j].pose,
            ),
            (
                f[i] * f[j].inverse(),
                samples[i].pose * samples[j].pose.inverse(),
            ),
        ];
        for (a, b) in pairs {
            let (ta, da) = motion_invariants(&a);
            let (tb, db) = motion_invariants(&b);
            worst = worst.max((ta - tb).abs()).max((da - db).abs());
        }
    }
    worst
}

/// The joint whose reversal, on top of `flipped`, gives the smallest score,
/// and that score (fitted base and tool over the samples `fit` when given).
///
/// Near-linear in the rows: per sample, the products of the link transforms
/// before and after every row are formed once, so each candidate's end pose
/// costs two products instead of a pass over the table. Candidates go in
/// blocks so that memory stays bounded by the block times the samples.
fn best_single_flip(
    t: &DhTable,
    flipped: &[usize],
    samples: &[Sample],
    fit: Option<&[usize]>,
) -> Option<(usize, f64)> {
    let n = t.rows.len();
    let candidates: Vec<usize> = (0..n).filter(|j| !flipped.contains(j)).collect();
    let block = (1 << 18) / samples.len().max(1);
    let block = block.clamp(1, candidates.len().max(1));
    let tool = t.tool.unwrap_or(Transform::IDENTITY);
    let targets: Vec<Transform> = fit
        .unwrap_or(&[])
        .iter()
        .map(|&i| samples[i].pose)
        .collect();
    let mut best: Option<(usize, f64)> = None;
    let mut prefix = vec![Transform::IDENTITY; n + 1];
    let mut suffix = vec![Transform::IDENTITY; n + 1];
    let mut links = vec![Transform::IDENTITY; n];
    for chunk in candidates.chunks(block) {
        // poses[c * samples + s]: the end pose with chunk[c] also reversed.
        let mut poses = vec![Transform::IDENTITY; chunk.len() * samples.len()];
        for (si, s) in samples.iter().enumerate() {
            let mut q = s.q.clone();
            for &i in flipped {
                if let Some(v) = q.get_mut(i) {
                    *v = -*v;
                }
            }
            for k in 0..n {
                links[k] = t.link_transform(k, q[k]).ok()?;
            }
            prefix[0] = t.base;
            for k in 0..n {
                prefix[k + 1] = prefix[k] * links[k];
            }
            suffix[n] = tool;
            for k in (0..n).rev() {
                suffix[k] = links[k] * suffix[k + 1];
            }
            for (c, &j) in chunk.iter().enumerate() {
                poses[c * samples.len() + si] =
                    prefix[j] * t.link_transform(j, -q[j]).ok()? * suffix[j + 1];
            }
        }
        let chosen: Vec<usize> = match fit {
            None => (0..chunk.len()).collect(),
            Some(full) => {
                // A fit per candidate costs far more than its poses: fit
                // only the few whose motions between samples (which no
                // base or tool changes) match the reference's best.
                let mut ranked: Vec<(f64, usize)> = (0..chunk.len())
                    .map(|c| {
                        let f = &poses[c * samples.len()..(c + 1) * samples.len()];
                        (motion_mismatch(f, samples, full), c)
                    })
                    .collect();
                ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
                ranked.iter().take(FITTED_CANDIDATES).map(|r| r.1).collect()
            }
        };
        for c in chosen {
            let j = chunk[c];
            let f = &poses[c * samples.len()..(c + 1) * samples.len()];
            let (b, tl) = match fit {
                Some(full) => {
                    let fs: Vec<Transform> = full.iter().map(|&i| f[i]).collect();
                    fit_to_poses(&fs, &targets)
                }
                None => (Transform::IDENTITY, Transform::IDENTITY),
            };
            let (mut p, mut r): (f64, f64) = (0.0, 0.0);
            for (s, fi) in samples.iter().zip(f) {
                let got = if fit.is_some() { b * *fi * tl } else { *fi };
                p = p.max(math::norm(math::sub(got.translation, s.pose.translation)));
                if s.orientation {
                    r = r.max(rotation_angle(&got.rotation, &s.pose.rotation));
                }
            }
            let score = p.max(r);
            if best.is_none_or(|(_, b)| score < b) {
                best = Some((j, score));
            }
        }
    }
    best
}

/// Judges which reading of `table` explains the reference `samples`.
///
/// # Errors
/// [`DetectError`] for no samples or configurations of the wrong length.
///
/// ```
/// use fkin::detect::{detect, DetectOptions, Sample};
/// let truth = fkin::robots::panda();
/// let mut mislabelled = truth.clone();
/// mislabelled.convention = fkin::dh::Convention::Standard;
/// let q = [0.1, -0.4, 0.3, -1.9, 0.2, 1.5, 0.6];
/// let pose = *truth.forward_kinematics(&q).unwrap().last().unwrap();
/// let s = vec![Sample { q: q.to_vec(), pose, orientation: true }];
/// let d = detect(&mislabelled, &s, &DetectOptions::default()).unwrap();
/// assert_eq!(d.best.reading.convention, fkin::dh::Convention::Modified);
/// ```
pub fn detect(
    table: &DhTable,
    samples: &[Sample],
    options: &DetectOptions,
) -> Result<Detection, DetectError> {
    if samples.is_empty() {
        return Err(DetectError::NoSamples);
    }
    let n = table.rows.len();
    for (i, s) in samples.iter().enumerate() {
        if s.q.len() != n {
            return Err(DetectError::Length {
                index: i,
                got: s.q.len(),
                rows: n,
            });
        }
    }
    let full: Vec<Sample> = samples.iter().filter(|s| s.orientation).cloned().collect();
    let full_index: Vec<usize> = (0..samples.len())
        .filter(|&i| samples[i].orientation)
        .collect();
    let fit_possible = full.len() >= 3;
    let other = match table.convention {
        Convention::Standard => Convention::Modified,
        Convention::Modified => Convention::Standard,
    };
    let mut all: Vec<Candidate> = Vec::new();
    let evaluate = |t: &DhTable, reading: &Reading, flipped: &[usize]| -> Candidate {
        let reading = Reading {
            flipped: flipped.to_vec(),
            ..reading.clone()
        };
        if reading.fitted {
            let (b, tool) = fit_base_tool(t, flipped, &full);
            let mut ft = t.clone();
            ft.base = b * t.base;
            ft.tool = Some(t.tool.unwrap_or(Transform::IDENTITY) * tool);
            let (p, r) = errors(&ft, flipped, samples);
            Candidate {
                reading,
                table: ft,
                position_error: p,
                rotation_error: r,
            }
        } else {
            let (p, r) = errors(t, flipped, samples);
            Candidate {
                reading,
                table: t.clone(),
                position_error: p,
                rotation_error: r,
            }
        }
    };
    for convention in [table.convention, other] {
        for shift in [0, 1, -1] {
            for swap_a_d in [false, true] {
                for degrees in [false, true] {
                    for fitted in [false, true] {
                        if fitted && !fit_possible {
                            continue;
                        }
                        let reading = Reading {
                            convention,
                            shift,
                            swap_a_d,
                            degrees,
                            flipped: Vec::new(),
                            fitted,
                        };
                        let t = read(table, &reading);
                        let mut current = evaluate(&t, &reading, &[]);
                        all.push(current.clone());
                        // Reversed joints, greedily: add the flip that helps most
                        // while it at least halves the error.
                        while options.flips && current.score() > options.tolerance {
                            let best = best_single_flip(
                                &t,
                                &current.reading.flipped,
                                samples,
                                fitted.then_some(full_index.as_slice()),
                            );
                            match best {
                                Some((j, score)) if score < 0.5 * current.score() => {
                                    let mut f = current.reading.flipped.clone();
                                    f.push(j);
                                    f.sort_unstable();
                                    let b = evaluate(&t, &reading, &f);
                                    all.push(b.clone());
                                    current = b;
                                }
                                _ => break,
                            }
                        }
                    }
                }
            }
        }
    }
    let as_labelled = all[0].clone();
    let labelled = table.convention;
    let mut fits: Vec<Candidate> = all
        .iter()
        .filter(|c| c.score() <= options.tolerance)
        .cloned()
        .collect();
    // Fewest changes first; a changed convention before a row shift (for
    // tables with a0 = α0 = 0 and an = αn = 0 the two are the same thing).
    fits.sort_by(|a, b| {
        a.reading
            .changes(labelled)
            .cmp(&b.reading.changes(labelled))
            .then((a.reading.shift != 0).cmp(&(b.reading.shift != 0)))
            .then(a.score().total_cmp(&b.score()))
    });
    let best = match fits.first() {
        Some(c) => c.clone(),
        None => all
            .iter()
            .min_by(|a, b| a.score().total_cmp(&b.score()))
            .cloned()
            .unwrap_or_else(|| as_labelled.clone()),
    };
    Ok(Detection {
        labelled,
        fits,
        best,
        as_labelled,
        tolerance: options.tolerance,
        fit_possible,
        oriented: samples.iter().any(|s| s.orientation),
    })
}

/// Reference samples from another description: `reference(q)` at the
/// zero configuration and `count` random configurations within the
/// table's limits (±π where it has none), reproducibly from `seed`.
///
/// # Errors
/// The first error of `reference`.
pub fn samples_from<E>(
    table: &DhTable,
    count: usize,
    seed: u64,
    mut reference: impl FnMut(&[f64]) -> Result<Transform, E>,
) -> Result<Vec<Sample>, E> {
    let n = table.rows.len();
    let mut out = vec![Sample {
        q: vec![0.0; n],
        pose: reference(&vec![0.0; n])?,
        orientation: true,
    }];
    for k in 0..count {
        let mut rng = crate::random::SplitMix64::for_index(seed, k as u64);
        let q: Vec<f64> = table
            .rows
            .iter()
            .map(|r| {
                let (lo, hi) = r
                    .limits
                    .unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                let (lo, hi) = (lo.max(-10.0), hi.min(10.0));
                rng.uniform(lo, hi)
            })
            .collect();
        out.push(Sample {
            pose: reference(&q)?,
            q,
            orientation: true,
        });
    }
    Ok(out)
}

/// Reference samples from a [`Model`](crate::Model) of the same robot (a URDF, say): the
/// pose of `tip` in `base` with the chain's variables set, in chain order,
/// to the table's joint values (other variables at their neutral values).
///
/// # Errors
/// [`DetectError::Reference`] when the chain from `base` to `tip` is not a
/// serial chain of revolute and prismatic joints with one joint per row.
pub fn samples_from_model(
    table: &DhTable,
    model: &crate::model::Model,
    base: crate::model::FrameId,
    tip: crate::model::FrameId,
    count: usize,
    seed: u64,
) -> Result<Vec<Sample>, DetectError> {
    let (_, variables, _) = crate::dh_extract::serial_chain(model, base, tip)
        .map_err(|e| DetectError::Reference(e.to_string()))?;
    if variables.len() != table.rows.len() {
        return Err(DetectError::Reference(format!(
            "the chain has {} joints, the table {} rows",
            variables.len(),
            table.rows.len()
        )));
    }
    let neutral = model.neutral();
    let mut data = crate::model::Data::new(model);
    samples_from(table, count, seed, |q| {
        let mut full = neutral.clone();
        for (&i, &v) in variables.iter().zip(q) {
            full[i] = v;
        }
        let fail = |e: crate::model::FkError| DetectError::Reference(e.to_string());
        crate::model::forward_kinematics_frames(model, &mut data, &full).map_err(fail)?;
        let world_from_base = data.frame(base).map_err(fail)?;
        Ok(world_from_base.inverse() * *data.frame(tip).map_err(fail)?)
    })
}
