//! Headless pictures: a small scene of rasters, lines, rectangles and text,
//! rendered to PNG (by the `png` crate) or SVG (hand-written). Text is drawn
//! from the public-domain 8×8 bitmap font of `font8x8`, as pixels in the PNG
//! and as rectangles in the SVG, so no font needs to be installed to read
//! either file.

pub mod sheet;

use std::io::Write;

/// An RGBA colour.
pub type Rgba = [u8; 4];

/// Black.
pub const BLACK: Rgba = [0, 0, 0, 255];
/// Mid grey.
pub const GREY: Rgba = [150, 150, 150, 255];

/// Horizontal anchor of a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Text starts at x.
    Start,
    /// Text is centred on x.
    Middle,
    /// Text ends at x.
    End,
}

/// One thing to draw; coordinates in pixels, y down.
#[derive(Clone, Debug)]
pub enum Item {
    /// A grid of `cols × rows` cells (row 0 at the top) stretched over a rectangle.
    Raster {
        /// Left.
        x: f64,
        /// Top.
        y: f64,
        /// Width.
        w: f64,
        /// Height.
        h: f64,
        /// Cells per row.
        cols: usize,
        /// Rows.
        rows: usize,
        /// `rows · cols` colours, row-major.
        cells: Vec<Rgba>,
    },
    /// A polyline.
    Line {
        /// Vertices.
        points: Vec<(f64, f64)>,
        /// Colour.
        color: Rgba,
        /// Width in pixels.
        width: f64,
    },
    /// A rectangle.
    Rect {
        /// Left.
        x: f64,
        /// Top.
        y: f64,
        /// Width.
        w: f64,
        /// Height.
        h: f64,
        /// Fill colour.
        fill: Option<Rgba>,
        /// Outline colour.
        stroke: Option<Rgba>,
    },
    /// A filled square marker centred on a point.
    Dot {
        /// Centre x.
        x: f64,
        /// Centre y.
        y: f64,
        /// Half side.
        r: f64,
        /// Colour.
        color: Rgba,
    },
    /// Text in the 8×8 font at an integer `scale`, top at `y`.
    Text {
        /// Anchor x.
        x: f64,
        /// Top.
        y: f64,
        /// Pixel scale of the 8×8 glyphs.
        scale: u32,
        /// The text.
        text: String,
        /// Colour.
        color: Rgba,
        /// Horizontal anchor.
        anchor: Anchor,
    },
}

/// A picture.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Drawn in order.
    pub items: Vec<Item>,
}

/// The glyph of a character (rows top to bottom, bit 0 leftmost).
fn glyph(c: char) -> [u8; 8] {
    let u = c as u32;
    if u < 128 {
        font8x8::legacy::BASIC_LEGACY[u as usize]
    } else if (0xA0..0x100).contains(&u) {
        font8x8::legacy::LATIN_LEGACY[(u - 0xA0) as usize]
    } else {
        font8x8::legacy::BASIC_LEGACY[b'?' as usize]
    }
}

fn text_left(x: f64, text: &str, scale: u32, anchor: Anchor) -> f64 {
    let w = (text.chars().count() as u32 * 8 * scale) as f64;
    match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - w / 2.0,
        Anchor::End => x - w,
    }
}

struct Canvas {
    w: i64,
    h: i64,
    px: Vec<u8>,
}

impl Canvas {
    fn blend(&mut self, x: i64, y: i64, c: Rgba) {
        if x < 0 || y < 0 || x >= self.w || y >= self.h {
            return;
        }
        let i = ((y * self.w + x) * 4) as usize;
        let a = u32::from(c[3]);
        for k in 0..3 {
            let old = u32::from(self.px[i + k]);
            self.px[i + k] = ((u32::from(c[k]) * a + old * (255 - a)) / 255) as u8;
        }
        self.px[i + 3] = 255;
    }

    fn fill(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, c: Rgba) {
        let (xa, xb) = (x0.round() as i64, x1.round() as i64);
        let (ya, yb) = (y0.round() as i64, y1.round() as i64);
        for y in ya.max(0)..yb.min(self.h) {
            for x in xa.max(0)..xb.min(self.w) {
                self.blend(x, y, c);
            }
        }
    }

    fn segment(&mut self, a: (f64, f64), b: (f64, f64), width: f64, c: Rgba) {
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let steps = (len * 2.0).ceil().max(1.0) as i64;
        let r = (width / 2.0).max(0.5);
        let mut last = (i64::MIN, i64::MIN);
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let x = a.0 + (b.0 - a.0) * t;
            let y = a.1 + (b.1 - a.1) * t;
            let key = (x.round() as i64, y.round() as i64);
            if key == last {
                continue;
            }
            last = key;
            // Opaque stamps; overlap within one segment does not darken.
            let (xa, xb) = ((x - r).round() as i64, (x + r).round() as i64);
            let (ya, yb) = ((y - r).round() as i64, (y + r).round() as i64);
            for yy in ya..yb.max(ya + 1) {
                for xx in xa..xb.max(xa + 1) {
                    if xx >= 0 && yy >= 0 && xx < self.w && yy < self.h {
                        let i = ((yy * self.w + xx) * 4) as usize;
                        self.px[i..i + 4].copy_from_slice(&c);
                    }
                }
            }
        }
    }
}

impl Scene {
    /// A blank scene.
    pub fn new(width: u32, height: u32) -> Self {
        Scene {
            width,
            height,
            items: Vec::new(),
        }
    }

    /// Adds text.
    pub fn text(&mut self, x: f64, y: f64, scale: u32, text: impl Into<String>, anchor: Anchor) {
        self.items.push(Item::Text {
            x,
            y,
            scale,
            text: text.into(),
            color: BLACK,
            anchor,
        });
    }

    /// RGBA pixels, row-major.
    pub fn rasterize(&self) -> Vec<u8> {
        let mut c = Canvas {
            w: i64::from(self.width),
            h: i64::from(self.height),
            px: vec![255; (self.width * self.height * 4) as usize],
        };
        for item in &self.items {
            match item {
                Item::Raster {
                    x,
                    y,
                    w,
                    h,
                    cols,
                    rows,
                    cells,
                } => {
                    let (x0, y0) = (x.round() as i64, y.round() as i64);
                    let (x1, y1) = ((x + w).round() as i64, (y + h).round() as i64);
                    for py in y0.max(0)..y1.min(c.h) {
                        let r = ((py - y0) as f64 / (y1 - y0) as f64 * *rows as f64) as usize;
                        for px in x0.max(0)..x1.min(c.w) {
                            let k = ((px - x0) as f64 / (x1 - x0) as f64 * *cols as f64) as usize;
                            if let Some(col) = cells.get(r.min(rows - 1) * cols + k.min(cols - 1)) {
                                if col[3] > 0 {
                                    c.blend(px, py, *col);
                                }
                            }
                        }
                    }
                }
                Item::Line {
                    points,
                    color,
                    width,
                } => {
                    for w in points.windows(2) {
                        c.segment(w[0], w[1], *width, *color);
                    }
                }
                Item::Rect {
                    x,
                    y,
                    w,
                    h,
                    fill,
                    stroke,
                } => {
                    if let Some(f) = fill {
                        c.fill(*x, *y, x + w, y + h, *f);
                    }
                    if let Some(s) = stroke {
                        let (x0, y0, x1, y1) = (*x, *y, x + w, y + h);
                        for (a, b) in [
                            ((x0, y0), (x1, y0)),
                            ((x1, y0), (x1, y1)),
                            ((x1, y1), (x0, y1)),
                            ((x0, y1), (x0, y0)),
                        ] {
                            c.segment(a, b, 1.0, *s);
                        }
                    }
                }
                Item::Dot { x, y, r, color } => c.fill(x - r, y - r, x + r, y + r, *color),
                Item::Text {
                    x,
                    y,
                    scale,
                    text,
                    color,
                    anchor,
                } => {
                    let s = i64::from(*scale);
                    let left = text_left(*x, text, *scale, *anchor).round() as i64;
                    let top = y.round() as i64;
                    for (ci, ch) in text.chars().enumerate() {
                        let g = glyph(ch);
                        for (row, bits) in g.iter().enumerate() {
                            for col in 0..8 {
                                if bits >> col & 1 == 1 {
                                    let gx = left + (ci as i64 * 8 + col) * s;
                                    let gy = top + row as i64 * s;
                                    for dy in 0..s {
                                        for dx in 0..s {
                                            c.blend(gx + dx, gy + dy, *color);
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        c.px
    }

    /// Writes the scene as an 8-bit RGBA PNG.
    ///
    /// # Errors
    /// An I/O or encoding error.
    pub fn write_png(&self, out: impl Write) -> Result<(), String> {
        write_png_rgba(out, self.width, self.height, &self.rasterize())
    }

    /// Writes the scene as SVG 1.1 (rasters embedded as PNG data).
    ///
    /// # Errors
    /// An I/O or encoding error.
    pub fn write_svg(&self, mut out: impl Write) -> Result<(), String> {
        let mut s = String::new();
        s.push_str(&format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
             xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n",
            w = self.width,
            h = self.height
        ));
        for item in &self.items {
            match item {
                Item::Raster {
                    x,
                    y,
                    w,
                    h,
                    cols,
                    rows,
                    cells,
                } => {
                    // Cells replicated to about display size, so viewers that
                    // smooth images (and ignore `pixelated`) keep the cells sharp.
                    let fx = ((w / *cols as f64).ceil() as usize).clamp(1, 16);
                    let fy = ((h / *rows as f64).ceil() as usize).clamp(1, 16);
                    let mut px = Vec::with_capacity(cells.len() * 4 * fx * fy);
                    for r in 0..*rows {
                        for _ in 0..fy {
                            for c in &cells[r * cols..(r + 1) * cols] {
                                for _ in 0..fx {
                                    px.extend_from_slice(c);
                                }
                            }
                        }
                    }
                    let mut png = Vec::new();
                    write_png_rgba(&mut png, (*cols * fx) as u32, (*rows * fy) as u32, &px)?;
                    s.push_str(&format!(
                        "<image x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" \
                         preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" \
                         xlink:href=\"data:image/png;base64,{}\"/>\n",
                        base64(&png)
                    ));
                }
                Item::Line {
                    points,
                    color,
                    width,
                } => {
                    let pts: Vec<String> =
                        points.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
                    s.push_str(&format!(
                        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-opacity=\"{:.3}\" \
                         stroke-width=\"{width}\"/>\n",
                        pts.join(" "),
                        hex(*color),
                        f64::from(color[3]) / 255.0
                    ));
                }
                Item::Rect {
                    x,
                    y,
                    w,
                    h,
                    fill,
                    stroke,
                } => {
                    let f = fill.map_or("fill=\"none\"".to_string(), |c| {
                        format!(
                            "fill=\"{}\" fill-opacity=\"{:.3}\"",
                            hex(c),
                            f64::from(c[3]) / 255.0
                        )
                    });
                    let st = stroke.map_or(String::new(), |c| format!(" stroke=\"{}\"", hex(c)));
                    s.push_str(&format!(
                        "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" {f}{st}/>\n"
                    ));
                }
                Item::Dot { x, y, r, color } => s.push_str(&format!(
                    "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"/>\n",
                    x - r,
                    y - r,
                    2.0 * r,
                    2.0 * r,
                    hex(*color)
                )),
                Item::Text {
                    x,
                    y,
                    scale,
                    text,
                    color,
                    anchor,
                } => {
                    // The bitmap font as runs of pixels, so no font is needed.
                    let sc = f64::from(*scale);
                    let left = text_left(*x, text, *scale, *anchor);
                    s.push_str(&format!("<g fill=\"{}\">", hex(*color)));
                    for (ci, ch) in text.chars().enumerate() {
                        for (row, bits) in glyph(ch).iter().enumerate() {
                            let mut col = 0;
                            while col < 8 {
                                if bits >> col & 1 == 1 {
                                    let start = col;
                                    while col < 8 && bits >> col & 1 == 1 {
                                        col += 1;
                                    }
                                    s.push_str(&format!(
                                        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{}\" height=\"{}\"/>",
                                        left + (ci * 8 + start) as f64 * sc,
                                        y + row as f64 * sc,
                                        (col - start) as f64 * sc,
                                        sc
                                    ));
                                } else {
                                    col += 1;
                                }
                            }
                        }
                    }
                    s.push_str("</g>\n");
                }
            }
        }
        s.push_str("</svg>\n");
        out.write_all(s.as_bytes()).map_err(|e| e.to_string())
    }
}

fn hex(c: Rgba) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn write_png_rgba(out: impl Write, w: u32, h: u32, px: &[u8]) -> Result<(), String> {
    let mut enc = png::Encoder::new(out, w, h);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(px).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}

/// Standard base64 with padding.
pub fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(data.len().div_ceil(3) * 4);
    for ch in data.chunks(3) {
        let b = [ch[0], *ch.get(1).unwrap_or(&0), *ch.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= ch.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A perceptually ordered colour for `t` in [0, 1] (dark blue → yellow,
/// after the viridis stops).
pub fn colormap(t: f64) -> Rgba {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let mut c = [0u8, 0, 0, 255];
    for k in 0..3 {
        c[k] = (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8;
    }
    c
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }

    #[test]
    fn text_draws_pixels_and_svg_rects() {
        let mut s = Scene::new(40, 12);
        s.text(2.0, 2.0, 1, "A1", Anchor::Start);
        let px = s.rasterize();
        let dark = px.chunks(4).filter(|p| p[0] < 128).count();
        assert!(dark > 10, "{dark}");
        let mut svg = Vec::new();
        s.write_svg(&mut svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        assert!(svg.matches("<rect").count() > 8);
        assert!(!svg.contains("<text"));
    }
}
