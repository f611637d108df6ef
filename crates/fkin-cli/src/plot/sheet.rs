//! The workspace picture: three orthographic density projections, voxel
//! slices, the volume-convergence curve and a dexterity map on one sheet;
//! and the overlay of several designs for `--compare`.

use fkin::dh::people_number as people;
use fkin::workspace::Workspace;

use super::{colormap, Anchor, Item, Rgba, Scene, BLACK, GREY};

const AXES: [&str; 3] = ["x", "y", "z"];
const SLOT_W: f64 = 460.0;
const SLOT_H: f64 = 470.0;
const HEADER: f64 = 56.0;

/// Distinct colours for overlaid designs.
pub const PALETTE: [Rgba; 6] = [
    [31, 119, 180, 255],
    [214, 39, 40, 255],
    [44, 160, 44, 255],
    [148, 103, 189, 255],
    [255, 127, 14, 255],
    [23, 190, 207, 255],
];

/// Round tick positions over `[lo, hi]`, about `n` of them.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    let span = (hi - lo).abs().max(1e-12);
    let raw = span / n.max(1) as f64;
    let base = 10f64.powf(raw.log10().floor());
    let m = raw / base;
    let step = base
        * if m < 1.5 {
            1.0
        } else if m < 3.5 {
            2.0
        } else if m < 7.5 {
            5.0
        } else {
            10.0
        };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    ((first..=last).map(|k| k as f64 * step).collect(), step)
}

/// A tick label with as many decimals as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    let dec = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
    };
    let s = format!("{v:.dec$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A plot area mapping data `(u, v)` to pixels, v up.
#[derive(Clone, Copy)]
struct Frame {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
    u: (f64, f64),
    v: (f64, f64),
}

impl Frame {
    fn px(&self, u: f64, v: f64) -> (f64, f64) {
        (
            self.x + (u - self.u.0) / (self.u.1 - self.u.0) * self.w,
            self.y + self.h - (v - self.v.0) / (self.v.1 - self.v.0) * self.h,
        )
    }

    /// Equal-aspect window over a data box, centred, with a margin.
    fn square(x: f64, y: f64, side: f64, u: (f64, f64), v: (f64, f64)) -> Frame {
        let span = (u.1 - u.0).max(v.1 - v.0).max(1e-9) * 1.08;
        let cu = 0.5 * (u.0 + u.1);
        let cv = 0.5 * (v.0 + v.1);
        Frame {
            x,
            y,
            w: side,
            h: side,
            u: (cu - span / 2.0, cu + span / 2.0),
            v: (cv - span / 2.0, cv + span / 2.0),
        }
    }

    fn axes(&self, s: &mut Scene, ulabel: &str, vlabel: &str, log_u: bool) {
        s.items.push(Item::Rect {
            x: self.x,
            y: self.y,
            w: self.w,
            h: self.h,
            fill: None,
            stroke: Some(BLACK),
        });
        let (tu, su) = ticks(self.u.0, self.u.1, 5);
        for t in tu {
            let (px, _) = self.px(t, self.v.0);
            s.items.push(Item::Line {
                points: vec![(px, self.y + self.h), (px, self.y + self.h + 4.0)],
                color: BLACK,
                width: 1.0,
            });
            let label = if log_u {
                short_count(2f64.powf(t))
            } else {
                tick_label(t, su)
            };
            s.text(px, self.y + self.h + 7.0, 1, label, Anchor::Middle);
        }
        let (tv, sv) = ticks(self.v.0, self.v.1, 5);
        for t in tv {
            let (_, py) = self.px(self.u.0, t);
            s.items.push(Item::Line {
                points: vec![(self.x - 4.0, py), (self.x, py)],
                color: BLACK,
                width: 1.0,
            });
            s.text(self.x - 6.0, py - 4.0, 1, tick_label(t, sv), Anchor::End);
        }
        s.text(
            self.x + self.w / 2.0,
            self.y + self.h + 20.0,
            1,
            ulabel,
            Anchor::Middle,
        );
        s.text(self.x - 6.0, self.y - 12.0, 1, vlabel, Anchor::End);
    }
}

/// Samples as a count with k/M suffix.
pub fn short_count(n: f64) -> String {
    if n >= 1e6 {
        format!("{}M", trim(n / 1e6))
    } else if n >= 1e3 {
        format!("{}k", trim(n / 1e3))
    } else {
        format!("{n:.0}")
    }
}

fn trim(v: f64) -> String {
    if v >= 10.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}").trim_end_matches(".0").to_string()
    }
}

fn slot(col: usize, row: usize) -> (f64, f64, f64) {
    // Plot square inside a slot: room for ticks at left and below, title above.
    let x = col as f64 * SLOT_W + 70.0;
    let y = HEADER + row as f64 * SLOT_H + 40.0;
    (x, y, SLOT_W - 100.0)
}

fn title(s: &mut Scene, x: f64, y: f64, w: f64, t: &str) {
    s.text(x + w / 2.0, y - 30.0, 1, t, Anchor::Middle);
}

/// The density plane of axes `(a, b)`: 0 xy, 1 xz, 2 yz.
fn plane_of(a: usize, b: usize) -> usize {
    match (a, b) {
        (0, 1) => 0,
        (0, 2) => 1,
        _ => 2,
    }
}

/// Sample counts of the projection on axes `(a, b)`, resampled to `n × n`
/// cells over the frame's window (row 0 at the top). From the density
/// projections when the run kept them, else from the occupied voxels.
fn counts_in(ws: &Workspace, a: usize, b: usize, f: &Frame, n: usize) -> Vec<f64> {
    let mut counts = vec![0.0; n * n];
    let mut put = |u: f64, v: f64, c: f64| {
        let i = ((u - f.u.0) / (f.u.1 - f.u.0) * n as f64).floor();
        let j = ((f.v.1 - v) / (f.v.1 - f.v.0) * n as f64).floor();
        if i >= 0.0 && j >= 0.0 && i < n as f64 && j < n as f64 {
            counts[j as usize * n + i as usize] += c;
        }
    };
    match &ws.density {
        Some(d) => {
            // Each cell the mean of the density bins whose centres fall in
            // it (the bin under its centre when none does): a sum would
            // alternate between cells holding one bin and cells holding
            // two, stripes that are not in the samples. The mean stays
            // fractional: with few samples most bins hold 0 or 1, and a
            // rounded mean would blank every cell but the densest.
            let plane = plane_of(a, b);
            let bins = d.bins as f64;
            let width = 2.0 * d.bound / bins;
            let bin_at = |x: f64| ((x + d.bound) / width).floor().clamp(0.0, bins - 1.0) as usize;
            // The bins of cell k on an axis spanning `(lo, hi)`.
            let span = |lo: f64, hi: f64, k: usize| {
                let step = (hi - lo) / n as f64;
                let (c0, c1) = (lo + k as f64 * step, lo + (k + 1) as f64 * step);
                let first = ((c0 + d.bound) / width - 0.5).ceil().max(0.0) as usize;
                let last = ((c1 + d.bound) / width - 0.5).ceil().min(bins) as usize;
                let mid = 0.5 * (c0 + c1);
                if first < last {
                    first..last
                } else if mid.abs() > d.bound {
                    // Beyond the bins (the picture's margin): no samples.
                    0..0
                } else {
                    let b = bin_at(mid);
                    b..b + 1
                }
            };
            let us: Vec<std::ops::Range<usize>> = (0..n).map(|ci| span(f.u.0, f.u.1, ci)).collect();
            for cj in 0..n {
                // Row 0 at the top: v from its high end.
                let vs = span(f.v.0, f.v.1, n - 1 - cj);
                for (ci, us) in us.iter().enumerate() {
                    let (mut sum, mut k) = (0u64, 0u64);
                    for i in us.clone() {
                        for j in vs.clone() {
                            sum += d.count(plane, i, j);
                            k += 1;
                        }
                    }
                    counts[cj * n + ci] = sum as f64 / k.max(1) as f64;
                }
            }
        }
        None => {
            for c in ws.voxels.cells() {
                put(
                    (f64::from(c[a]) + 0.5) * ws.voxel,
                    (f64::from(c[b]) + 0.5) * ws.voxel,
                    1.0,
                );
            }
        }
    }
    counts
}

/// A vertical colour scale at `(x, y)`, `h` high, for log counts up to `max`.
fn colour_scale(s: &mut Scene, x: f64, y: f64, h: f64, max: u64) {
    let steps = 64usize;
    let top = (1.0 + max as f64).ln();
    s.items.push(Item::Raster {
        x,
        y,
        w: 10.0,
        h,
        cols: 1,
        rows: steps,
        cells: (0..steps)
            .map(|r| colormap(1.0 - (r as f64 + 0.5) / steps as f64))
            .collect(),
    });
    s.items.push(Item::Rect {
        x,
        y,
        w: 10.0,
        h,
        fill: None,
        stroke: Some(GREY),
    });
    // Ticks at powers of ten.
    let mut t = 1u64;
    loop {
        let frac = (1.0 + t as f64).ln() / top.max(1e-12);
        if frac > 1.0 {
            break;
        }
        let ty = y + h * (1.0 - frac);
        s.items.push(Item::Line {
            points: vec![(x + 10.0, ty), (x + 14.0, ty)],
            color: BLACK,
            width: 1.0,
        });
        s.text(x + 16.0, ty - 5.0, 1, short_count(t as f64), Anchor::Start);
        match t.checked_mul(10) {
            Some(n) => t = n,
            None => break,
        }
    }
    s.text(x + 5.0, y - 16.0, 1, "samples", Anchor::Middle);
}

fn density_panel(s: &mut Scene, ws: &Workspace, a: usize, b: usize, col: usize) {
    let (x, y, side) = slot(col, 0);
    let side = side - 40.0;
    let f = Frame::square(
        x,
        y,
        side,
        (ws.bbox[0][a], ws.bbox[1][a]),
        (ws.bbox[0][b], ws.bbox[1][b]),
    );
    let n = 160usize;
    let counts = counts_in(ws, a, b, &f, n);
    let max = counts.iter().copied().fold(1.0, f64::max);
    let cells = counts
        .iter()
        .map(|&c| {
            if c == 0.0 {
                [0, 0, 0, 0]
            } else {
                // 32 levels: smooth to the eye, and runs of equal cells
                // keep the SVG small. A cell with any sample is at least
                // the first level, never blank.
                let t = (1.0 + c).ln() / (1.0 + max).ln();
                colormap(((t * 31.0).round() / 31.0).max(1.0 / 31.0))
            }
        })
        .collect();
    s.items.push(Item::Raster {
        x,
        y,
        w: side,
        h: side,
        cols: n,
        rows: n,
        cells,
    });
    let (ua, ub) = (AXES[a], AXES[b]);
    f.axes(s, &format!("{ua} (m)"), &format!("{ub} (m)"), false);
    colour_scale(s, x + side + 8.0, y, side, max.ceil() as u64);
    title(
        s,
        x,
        y,
        side,
        &format!(
            "{} projection, sample density (log)",
            format!("{ua}{ub}").to_uppercase()
        ),
    );
    // Base origin.
    let (ox, oy) = f.px(0.0, 0.0);
    s.items.push(Item::Line {
        points: vec![(ox - 5.0, oy), (ox + 5.0, oy)],
        color: [220, 0, 0, 255],
        width: 1.5,
    });
    s.items.push(Item::Line {
        points: vec![(ox, oy - 5.0), (ox, oy + 5.0)],
        color: [220, 0, 0, 255],
        width: 1.5,
    });
}

/// Most picture cells per slice side: finer voxels are merged (a cell is
/// shown occupied when any of its voxels is).
const SLICE_CELLS: i32 = 120;

fn slices_panel(s: &mut Scene, ws: &Workspace) {
    let (x, y, side) = slot(0, 1);
    title(s, x, y, side, "Voxel slices (XY, z levels)");
    if ws.voxels.count() == 0 {
        return;
    }
    let (mut lo, mut hi) = ([i32::MAX; 3], [i32::MIN; 3]);
    for c in ws.voxels.cells() {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    let (kmin, kmax) = (lo[2], hi[2]);
    let levels: Vec<i32> = if kmax - kmin < 6 {
        (kmin..=kmax).collect()
    } else {
        (0..6)
            .map(|i| kmin + ((kmax - kmin) as f64 * (i as f64 + 0.5) / 6.0) as i32)
            .collect()
    };
    let span = (hi[0] - lo[0] + 1).max(hi[1] - lo[1] + 1);
    let merge = (span + SLICE_CELLS - 1) / SLICE_CELLS;
    let nc = ((hi[0] - lo[0]) / merge + 1) as usize;
    let nr = ((hi[1] - lo[1]) / merge + 1) as usize;
    let mini = side / 3.0 - 8.0;
    let scale = mini / nc.max(nr) as f64;
    for (li, &k) in levels.iter().enumerate() {
        let mx = x + (li % 3) as f64 * (side / 3.0);
        let my = y + (li / 3) as f64 * (side / 2.0) + 14.0;
        let mut cells = vec![[0u8, 0, 0, 0]; nc * nr];
        for c in ws.voxels.cells().filter(|c| c[2] == k) {
            let i = ((c[0] - lo[0]) / merge) as usize;
            let j = ((hi[1] - c[1]) / merge) as usize;
            cells[j * nc + i] = [40, 70, 160, 255];
        }
        let (w, h) = (nc as f64 * scale, nr as f64 * scale);
        s.items.push(Item::Rect {
            x: mx,
            y: my,
            w: mini,
            h: mini,
            fill: Some([240, 240, 240, 255]),
            stroke: Some(GREY),
        });
        s.items.push(Item::Raster {
            x: mx + (mini - w) / 2.0,
            y: my + (mini - h) / 2.0,
            w,
            h,
            cols: nc,
            rows: nr,
            cells,
        });
        let z = (f64::from(k) + 0.5) * ws.voxel;
        s.text(
            mx + mini / 2.0,
            my - 13.0,
            1,
            format!("z = {z:.3} m"),
            Anchor::Middle,
        );
    }
    // A scale bar: a round length near a third of a slice.
    let metres_per_px = ws.voxel * f64::from(merge) / scale;
    let (bar, _) = ticks(0.0, mini / 3.0 * metres_per_px, 1);
    let len = bar.get(1).copied().unwrap_or(mini / 3.0 * metres_per_px);
    let bar_px = len / metres_per_px;
    let by = y + side + 2.0;
    s.items.push(Item::Line {
        points: vec![(x, by), (x + bar_px, by)],
        color: BLACK,
        width: 3.0,
    });
    s.text(
        x + bar_px + 6.0,
        by - 6.0,
        1,
        format!(
            "{} m;  voxel {} m{}; x right, y up",
            trim_len(len),
            people(ws.voxel, 6),
            if merge > 1 {
                format!(", shown {merge}× merged")
            } else {
                String::new()
            }
        ),
        Anchor::Start,
    );
}

fn trim_len(v: f64) -> String {
    let t = format!("{v:.6}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn convergence_panel(s: &mut Scene, ws: &Workspace) {
    let (x, y, side) = slot(1, 1);
    let planar = ws.plane.is_some();
    title(
        s,
        x,
        y,
        side,
        if planar {
            "Area against samples"
        } else {
            "Voxel volume against samples"
        },
    );
    let pts: Vec<(f64, f64)> = ws
        .convergence
        .iter()
        .map(|c| ((c.samples as f64).log2(), c.measure))
        .collect();
    if pts.is_empty() {
        return;
    }
    let u0 = pts[0].0 - 0.5;
    let u1 = pts[pts.len() - 1].0 + 0.5;
    let vmax = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
    let f = Frame {
        x,
        y,
        w: side,
        h: side,
        u: (u0, u1.max(u0 + 1.0)),
        v: (0.0, vmax.max(1e-12)),
    };
    let line: Vec<(f64, f64)> = pts.iter().map(|p| f.px(p.0, p.1)).collect();
    for &(px, py) in &line {
        s.items.push(Item::Dot {
            x: px,
            y: py,
            r: 3.0,
            color: PALETTE[0],
        });
    }
    s.items.push(Item::Line {
        points: line,
        color: PALETTE[0],
        width: 2.0,
    });
    f.axes(
        s,
        "samples (log scale)",
        if planar { "area (m²)" } else { "volume (m³)" },
        true,
    );
}

fn dexterity_panel(s: &mut Scene, ws: &Workspace) {
    let (x, y, side) = slot(2, 1);
    let Some(d) = &ws.dexterity else {
        title(s, x, y, side, "Dexterity map");
        s.text(
            x + side / 2.0,
            y + side / 2.0,
            1,
            "not computed (use --dexterity)",
            Anchor::Middle,
        );
        return;
    };
    title(
        s,
        x,
        y,
        side,
        "Dexterity: z-axis bins reached (XZ, max over y)",
    );
    if d.cells.is_empty() {
        return;
    }
    let imin = d.cells.iter().map(|c| c.0[0]).min().unwrap_or(0);
    let imax = d.cells.iter().map(|c| c.0[0]).max().unwrap_or(0);
    let kmin = d.cells.iter().map(|c| c.0[2]).min().unwrap_or(0);
    let kmax = d.cells.iter().map(|c| c.0[2]).max().unwrap_or(0);
    let nc = (imax - imin + 1) as usize;
    let nr = (kmax - kmin + 1) as usize;
    let mut best = vec![-1.0f64; nc * nr];
    for (c, m) in &d.cells {
        let i = (c[0] - imin) as usize;
        let j = (kmax - c[2]) as usize;
        let v = d.coverage(*m);
        if v > best[j * nc + i] {
            best[j * nc + i] = v;
        }
    }
    let vs = d.voxel;
    let u = (f64::from(imin) * vs, f64::from(imax + 1) * vs);
    let v = (f64::from(kmin) * vs, f64::from(kmax + 1) * vs);
    let f = Frame::square(x, y, side - 40.0, u, v);
    let (x0, y0) = f.px(u.0, v.1);
    let (x1, y1) = f.px(u.1, v.0);
    s.items.push(Item::Raster {
        x: x0,
        y: y0,
        w: x1 - x0,
        h: y1 - y0,
        cols: nc,
        rows: nr,
        cells: best
            .iter()
            .map(|&b| if b < 0.0 { [0, 0, 0, 0] } else { colormap(b) })
            .collect(),
    });
    f.axes(s, "x (m)", "z (m)", false);
    // Colour bar 0 … 1.
    let bx = x + side - 28.0;
    let n = 50;
    s.items.push(Item::Raster {
        x: bx,
        y,
        w: 14.0,
        h: side - 40.0,
        cols: 1,
        rows: n,
        cells: (0..n)
            .map(|i| colormap(1.0 - i as f64 / (n - 1) as f64))
            .collect(),
    });
    s.text(bx + 7.0, y - 12.0, 1, "1", Anchor::Middle);
    s.text(bx + 7.0, y + side - 36.0, 1, "0", Anchor::Middle);
    s.text(
        x + side / 2.0,
        y + side + 7.0,
        1,
        format!(
            "{} bins of {:.0} deg, voxel {} m, threshold {}",
            d.spec.bins.count(),
            d.spec.bins.resolution_deg(),
            people(vs, 6),
            d.spec.threshold
        ),
        Anchor::Middle,
    );
}

/// The workspace sheet.
pub fn workspace_sheet(heading: &str, ws: &Workspace) -> Scene {
    let mut s = Scene::new((3.0 * SLOT_W) as u32, (HEADER + 2.0 * SLOT_H) as u32);
    s.text(SLOT_W * 1.5, 12.0, 2, heading, Anchor::Middle);
    let sub = match (&ws.plane, &ws.hull) {
        (Some(p), _) => format!(
            "{} samples, reach {}..{} m, area {} m² (pixel {} m)",
            ws.samples,
            people(ws.reach[0], 4),
            people(ws.reach[1], 4),
            people(p.area, 4),
            people(ws.voxel, 6)
        ),
        (None, h) => format!(
            "{} samples, reach {}..{} m, voxel volume {} m³ (voxel {} m){}",
            ws.samples,
            people(ws.reach[0], 4),
            people(ws.reach[1], 4),
            people(ws.voxel_volume, 4),
            people(ws.voxel, 6),
            h.map_or(String::new(), |h| format!(
                ", hull {} m³",
                people(h.measure, 4)
            ))
        ),
    };
    s.text(SLOT_W * 1.5, 34.0, 1, sub, Anchor::Middle);
    density_panel(&mut s, ws, 0, 1, 0);
    density_panel(&mut s, ws, 0, 2, 1);
    density_panel(&mut s, ws, 1, 2, 2);
    slices_panel(&mut s, ws);
    convergence_panel(&mut s, ws);
    dexterity_panel(&mut s, ws);
    s
}

/// Overlay of several designs: occupancy outlines in XY, XZ and YZ, one
/// colour per design, with a legend.
pub fn compare_sheet(heading: &str, designs: &[(String, &Workspace)]) -> Scene {
    let legend_h = 18.0 * designs.len() as f64 + 20.0;
    let mut s = Scene::new((3.0 * SLOT_W) as u32, (HEADER + SLOT_H + legend_h) as u32);
    s.text(SLOT_W * 1.5, 12.0, 2, heading, Anchor::Middle);
    s.text(
        SLOT_W * 1.5,
        34.0,
        1,
        "occupied area of each design's projection; outlines in the design's colour",
        Anchor::Middle,
    );
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (_, ws) in designs {
        for k in 0..3 {
            lo[k] = lo[k].min(ws.bbox[0][k]);
            hi[k] = hi[k].max(ws.bbox[1][k]);
        }
    }
    for (col, (a, b)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
        let (x, y, side) = slot(col, 0);
        let f = Frame::square(x, y, side, (lo[a], hi[a]), (lo[b], hi[b]));
        let n = 150usize;
        for (di, (_, ws)) in designs.iter().enumerate() {
            let occ: Vec<bool> = counts_in(ws, a, b, &f, n)
                .iter()
                .map(|&c| c > 0.0)
                .collect();
            // Closing (dilate, then erode) fills pixels that few samples missed.
            let occ = morph(&morph(&occ, n, true), n, false);
            let c = PALETTE[di % PALETTE.len()];
            let fill = [c[0], c[1], c[2], 40];
            let cells = (0..n * n)
                .map(|k| {
                    if !occ[k] {
                        return [0, 0, 0, 0];
                    }
                    let (i, j) = (k % n, k / n);
                    let edge = i == 0
                        || j == 0
                        || i == n - 1
                        || j == n - 1
                        || !occ[k - 1]
                        || !occ[k + 1]
                        || !occ[k - n]
                        || !occ[k + n];
                    if edge {
                        c
                    } else {
                        fill
                    }
                })
                .collect();
            s.items.push(Item::Raster {
                x,
                y,
                w: side,
                h: side,
                cols: n,
                rows: n,
                cells,
            });
        }
        let (ua, ub) = (AXES[a], AXES[b]);
        f.axes(&mut s, &format!("{ua} (m)"), &format!("{ub} (m)"), false);
        title(
            &mut s,
            x,
            y,
            side,
            &format!("{} projection", format!("{ua}{ub}").to_uppercase()),
        );
    }
    let ly = HEADER + SLOT_H + 6.0;
    for (di, (name, ws)) in designs.iter().enumerate() {
        let yy = ly + 18.0 * di as f64;
        s.items.push(Item::Rect {
            x: 70.0,
            y: yy,
            w: 24.0,
            h: 10.0,
            fill: Some(PALETTE[di % PALETTE.len()]),
            stroke: None,
        });
        let measure = match &ws.plane {
            Some(p) => format!("area {} m²", people(p.area, 4)),
            None => format!("volume {} m³", people(ws.voxel_volume, 4)),
        };
        s.text(
            102.0,
            yy + 1.0,
            1,
            format!("{name}: {measure}, max reach {} m", people(ws.reach[1], 4)),
            Anchor::Start,
        );
    }
    s
}

/// One 3×3 dilation (`grow`) or erosion of an `n × n` mask.
fn morph(m: &[bool], n: usize, grow: bool) -> Vec<bool> {
    let mut out = vec![false; n * n];
    for j in 0..n {
        for i in 0..n {
            let mut any = false;
            let mut all = true;
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let (x, y) = (i as i64 + di, j as i64 + dj);
                    let v = x >= 0
                        && y >= 0
                        && x < n as i64
                        && y < n as i64
                        && m[y as usize * n + x as usize];
                    any |= v;
                    all &= v;
                }
            }
            out[j * n + i] = if grow { any } else { all };
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        let (t, step) = ticks(-0.93, 0.87, 5);
        assert_eq!(step, 0.5);
        assert_eq!(t, vec![-0.5, 0.0, 0.5]);
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(short_count(4096.0), "4.1k");
        assert_eq!(short_count(1048576.0), "1M");
    }

    #[test]
    fn few_samples_still_fill_the_density_picture_where_they_fall() {
        // planar2 reaches the ring 0.5 m ≤ r ≤ 1.5 m. With 10⁴ samples most
        // density bins hold 0 or 1; every picture cell with a sample in it
        // must still show, and none outside the ring may.
        let model = fkin::robots::planar2().to_model().unwrap();
        let mut spec = fkin::workspace::WorkspaceSpec::new(&model).unwrap();
        spec.samples = 10_000;
        spec.density = true;
        spec.hull = false;
        spec.keep_points = true;
        let ws = fkin::workspace::analyse(&model, &spec, &|_| {}).unwrap();
        let n = 160;
        let f = Frame::square(0.0, 0.0, 400.0, (-1.5, 1.5), (-1.5, 1.5));
        let counts = counts_in(&ws, 0, 1, &f, n);
        let shown = counts.iter().filter(|&&c| c > 0.0).count();
        // The cells the samples fall in, at the picture's resolution.
        let cell = |x: f64, lo: f64, hi: f64| ((x - lo) / (hi - lo) * n as f64).floor() as usize;
        let mut hit = vec![false; n * n];
        for p in &ws.points {
            let (i, j) = (
                cell(p[0], f.u.0, f.u.1),
                cell(f.v.1 - p[1], 0.0, f.v.1 - f.v.0),
            );
            hit[j.min(n - 1) * n + i.min(n - 1)] = true;
        }
        let hits = hit.iter().filter(|&&h| h).count();
        assert!(
            shown * 10 >= hits * 9,
            "{shown} cells shown for {hits} with samples"
        );
        let size = (f.u.1 - f.u.0) / n as f64;
        for (k, _) in counts.iter().enumerate().filter(|(_, &c)| c > 0.0) {
            let (i, j) = (k % n, k / n);
            let (x, y) = (
                f.u.0 + (i as f64 + 0.5) * size,
                f.v.1 - (j as f64 + 0.5) * size,
            );
            let r = x.hypot(y);
            assert!(
                r < 1.5 + 2.0 * size && r > 0.5 - 2.0 * size,
                "cell at r = {r}"
            );
        }
    }
}
