//! Headless pictures: a small scene of rasters, lines, rectangles and text,
//! rendered to PNG by `tiny-skia` (antialiased) with text from the DejaVu
//! Sans font that the `dejavu` crate embeds (rasterised by `ab_glyph`, so
//! nothing depends on the fonts of the machine), or to SVG as native vector
//! elements: `<text>`, `<polyline>`, `<rect>` (rasters as runs of equal
//! cells), with the font named and generic fallbacks.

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

/// The embedded font.
fn font() -> Option<ab_glyph::FontRef<'static>> {
    ab_glyph::FontRef::try_from_slice(dejavu::sans::regular()).ok()
}

/// Font size in pixels for a text scale (1: labels, 2: headings).
pub fn font_px(scale: u32) -> f32 {
    6.0 + 6.0 * scale as f32
}

/// Width of `text` at `scale`, pixels.
pub fn text_width(text: &str, scale: u32) -> f64 {
    use ab_glyph::{Font, ScaleFont};
    let Some(f) = font() else {
        return 0.6 * f64::from(font_px(scale)) * text.chars().count() as f64;
    };
    let sf = f.as_scaled(font_px(scale));
    let mut w = 0.0f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, id);
        }
        w += sf.h_advance(id);
        prev = Some(id);
    }
    f64::from(w)
}

/// Distance from the top of a line to its baseline at `scale`, pixels.
fn ascent(scale: u32) -> f64 {
    use ab_glyph::{Font, ScaleFont};
    font().map_or(0.8 * f64::from(font_px(scale)), |f| {
        f64::from(f.as_scaled(font_px(scale)).ascent())
    })
}

fn text_left(x: f64, text: &str, scale: u32, anchor: Anchor) -> f64 {
    let w = text_width(text, scale);
    match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - w / 2.0,
        Anchor::End => x - w,
    }
}

fn paint(c: Rgba) -> tiny_skia::Paint<'static> {
    let mut p = tiny_skia::Paint::default();
    p.set_color_rgba8(c[0], c[1], c[2], c[3]);
    p.anti_alias = true;
    p
}

/// Blends `c` with coverage `a` (0–1) into an opaque pixel of `px`.
fn blend(px: &mut tiny_skia::Pixmap, x: i64, y: i64, c: Rgba, a: f32) {
    let (w, h) = (i64::from(px.width()), i64::from(px.height()));
    if x < 0 || y < 0 || x >= w || y >= h || a <= 0.0 {
        return;
    }
    let i = ((y * w + x) * 4) as usize;
    let data = px.data_mut();
    let a = a.min(1.0) * f32::from(c[3]) / 255.0;
    for k in 0..3 {
        let old = f32::from(data[i + k]);
        data[i + k] = (f32::from(c[k]) * a + old * (1.0 - a)).round() as u8;
    }
    data[i + 3] = 255;
}

fn draw_text(px: &mut tiny_skia::Pixmap, x: f64, top: f64, scale: u32, text: &str, c: Rgba) {
    use ab_glyph::{Font, ScaleFont};
    let Some(f) = font() else {
        return;
    };
    let sf = f.as_scaled(font_px(scale));
    let base = top as f32 + sf.ascent();
    let mut pen = x as f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            pen += sf.kern(p, id);
        }
        let g = id.with_scale_and_position(sf.scale(), ab_glyph::point(pen, base));
        pen += sf.h_advance(id);
        prev = Some(id);
        if let Some(o) = f.outline_glyph(g) {
            let bb = o.px_bounds();
            o.draw(|gx, gy, cov| {
                blend(
                    px,
                    bb.min.x as i64 + i64::from(gx),
                    bb.min.y as i64 + i64::from(gy),
                    c,
                    cov,
                );
            });
        }
    }
}

fn escape(t: &str) -> String {
    let mut o = String::with_capacity(t.len());
    for ch in t.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c if (c as u32) < 0x20 => o.push(' '),
            c => o.push(c),
        }
    }
    o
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

    /// The rendered picture (antialiased).
    ///
    /// # Errors
    /// When the size is zero or too large for a pixmap.
    pub fn render(&self) -> Result<tiny_skia::Pixmap, String> {
        use tiny_skia::{FillRule, PathBuilder, Pixmap, PixmapPaint, Rect, Stroke, Transform};
        if u64::from(self.width) * u64::from(self.height) > 1 << 26 {
            return Err(format!(
                "a picture of {} × {} pixels is too large",
                self.width, self.height
            ));
        }
        let mut px = Pixmap::new(self.width, self.height)
            .ok_or_else(|| format!("cannot make a {} × {} picture", self.width, self.height))?;
        px.fill(tiny_skia::Color::WHITE);
        let id = Transform::identity();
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
                    let (Ok(cw), Ok(ch)) = (u32::try_from(*cols), u32::try_from(*rows)) else {
                        continue;
                    };
                    let Some(mut img) = Pixmap::new(cw, ch) else {
                        continue;
                    };
                    for (k, c) in cells.iter().enumerate().take(cols * rows) {
                        let a = u16::from(c[3]);
                        let pre = |v: u8| ((u16::from(v) * a + 127) / 255) as u8;
                        img.data_mut()[4 * k..4 * k + 4].copy_from_slice(&[
                            pre(c[0]),
                            pre(c[1]),
                            pre(c[2]),
                            c[3],
                        ]);
                    }
                    let t = Transform::from_row(
                        (*w / *cols as f64) as f32,
                        0.0,
                        0.0,
                        (*h / *rows as f64) as f32,
                        *x as f32,
                        *y as f32,
                    );
                    let paint = PixmapPaint {
                        quality: tiny_skia::FilterQuality::Nearest,
                        ..PixmapPaint::default()
                    };
                    px.draw_pixmap(0, 0, img.as_ref(), &paint, t, None);
                }
                Item::Line {
                    points,
                    color,
                    width,
                } => {
                    let mut pb = PathBuilder::new();
                    for (i, (x, y)) in points.iter().enumerate() {
                        if i == 0 {
                            pb.move_to(*x as f32, *y as f32);
                        } else {
                            pb.line_to(*x as f32, *y as f32);
                        }
                    }
                    if let Some(path) = pb.finish() {
                        let stroke = Stroke {
                            width: *width as f32,
                            ..Stroke::default()
                        };
                        px.stroke_path(&path, &paint(*color), &stroke, id, None);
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
                    let Some(r) = Rect::from_xywh(*x as f32, *y as f32, *w as f32, *h as f32)
                    else {
                        continue;
                    };
                    if let Some(f) = fill {
                        px.fill_rect(r, &paint(*f), id, None);
                    }
                    if let Some(c) = stroke {
                        let path = PathBuilder::from_rect(r);
                        px.stroke_path(&path, &paint(*c), &Stroke::default(), id, None);
                    }
                }
                Item::Dot { x, y, r, color } => {
                    if let Some(path) = PathBuilder::from_circle(*x as f32, *y as f32, *r as f32) {
                        px.fill_path(&path, &paint(*color), FillRule::Winding, id, None);
                    }
                }
                Item::Text {
                    x,
                    y,
                    scale,
                    text,
                    color,
                    anchor,
                } => {
                    let left = text_left(*x, text, *scale, *anchor);
                    draw_text(&mut px, left, *y, *scale, text, *color);
                }
            }
        }
        Ok(px)
    }

    /// Writes the scene as an 8-bit RGBA PNG.
    ///
    /// # Errors
    /// An I/O or encoding error.
    pub fn write_png(&self, mut out: impl Write) -> Result<(), String> {
        let png = self.render()?.encode_png().map_err(|e| e.to_string())?;
        out.write_all(&png).map_err(|e| e.to_string())
    }

    /// Writes the scene as SVG 1.1, every item a vector element.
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
                    // Each row as runs of equal cells, one rectangle per run.
                    let (cw, ch) = (*w / *cols as f64, *h / *rows as f64);
                    s.push_str("<g shape-rendering=\"crispEdges\">");
                    for r in 0..*rows {
                        let row = &cells[r * cols..(r + 1) * cols];
                        let mut c0 = 0;
                        while c0 < *cols {
                            let colour = row[c0];
                            let mut c1 = c0 + 1;
                            while c1 < *cols && row[c1] == colour {
                                c1 += 1;
                            }
                            if colour[3] > 0 {
                                let op = if colour[3] == 255 {
                                    String::new()
                                } else {
                                    format!(" fill-opacity=\"{:.3}\"", f64::from(colour[3]) / 255.0)
                                };
                                s.push_str(&format!(
                                    "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\"{op}/>",
                                    x + c0 as f64 * cw,
                                    y + r as f64 * ch,
                                    (c1 - c0) as f64 * cw,
                                    ch,
                                    hex(colour)
                                ));
                            }
                            c0 = c1;
                        }
                    }
                    s.push_str("</g>\n");
                }
                Item::Line {
                    points,
                    color,
                    width,
                } => {
                    let pts: Vec<String> = points
                        .iter()
                        .map(|(x, y)| format!("{x:.1},{y:.1}"))
                        .collect();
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
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r:.1}\" fill=\"{}\"/>\n",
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
                    let a = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    s.push_str(&format!(
                        "<text x=\"{x:.1}\" y=\"{:.1}\" font-family=\"DejaVu Sans, Verdana, Arial, sans-serif\" \
                         font-size=\"{}\" text-anchor=\"{a}\" fill=\"{}\">{}</text>\n",
                        y + ascent(*scale),
                        font_px(*scale),
                        hex(*color),
                        escape(text)
                    ));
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
    fn text_is_antialiased_in_png_and_native_in_svg() {
        let mut s = Scene::new(120, 30);
        s.text(4.0, 4.0, 1, "m³ <a&b>", Anchor::Start);
        let px = s.render().unwrap();
        let data = px.data();
        let dark = data.chunks(4).filter(|p| p[0] < 100).count();
        // Antialiased: partly covered pixels between black and white.
        let grey = data.chunks(4).filter(|p| p[0] > 60 && p[0] < 200).count();
        assert!(dark > 20 && grey > 10, "{dark} {grey}");
        let mut svg = Vec::new();
        s.write_svg(&mut svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        assert!(svg.contains(">m³ &lt;a&amp;b&gt;</text>"), "{svg}");
        assert_eq!(svg.matches("<rect").count(), 1, "only the background");
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        // Measured text: wider for more characters.
        assert!(text_width("mmmm", 1) > 1.9 * text_width("mm", 1));
    }

    #[test]
    fn rasters_become_runs_of_rects() {
        let mut s = Scene::new(20, 20);
        let red = [255, 0, 0, 255];
        s.items.push(Item::Raster {
            x: 0.0,
            y: 0.0,
            w: 20.0,
            h: 20.0,
            cols: 4,
            rows: 2,
            cells: vec![red, red, red, [0, 0, 0, 0], red, BLACK, BLACK, BLACK],
        });
        let mut svg = Vec::new();
        s.write_svg(&mut svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        // Background + (3 red) + (1 red, 3 black).
        assert_eq!(svg.matches("<rect").count(), 4, "{svg}");
        let px = s.render().unwrap();
        assert_eq!(px.pixel(1, 1).unwrap().red(), 255);
        assert_eq!(px.pixel(17, 17).unwrap().red(), 0);
    }
}
