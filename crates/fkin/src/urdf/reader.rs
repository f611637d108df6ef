//! roxmltree → [`Document`]: attribute syntax, numbers and counts, required
//! elements. Structure (names, tree, mimic) is checked in `validate`.

use std::collections::HashMap;

use roxmltree::Node;

use super::document::*;
use super::{ErrorKind, RawError, RawWarning, WarningKind};
use crate::math;

type Res<T> = Result<T, RawError>;

struct Reader {
    warnings: Vec<RawWarning>,
    // Skipped element kinds in order of first appearance, with their counts;
    // the index map keeps 10^5 distinct kinds linear.
    skipped: Vec<(String, usize)>,
    skipped_index: HashMap<String, usize>,
    first_skipped: Option<usize>,
}

impl Reader {
    fn warn(&mut self, offset: usize, kind: WarningKind) {
        self.warnings.push(RawWarning { offset, kind });
    }

    fn skip(&mut self, node: Node) {
        let name = node.tag_name().name();
        self.first_skipped.get_or_insert(node.range().start);
        match self.skipped_index.get(name) {
            Some(&i) => self.skipped[i].1 += 1,
            None => {
                self.skipped_index
                    .insert(name.to_string(), self.skipped.len());
                self.skipped.push((name.to_string(), 1));
            }
        }
    }

    /// The warnings, with one line for every skipped element kind.
    fn finish(mut self) -> Vec<RawWarning> {
        if let Some(at) = self.first_skipped {
            let skipped = std::mem::take(&mut self.skipped);
            self.warn(at, WarningKind::Skipped(skipped));
            self.warnings.sort_by_key(|w| w.offset);
        }
        self.warnings
    }

    // The first child element of this name; later copies are warned about.
    fn child<'a, 'i>(&mut self, node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
        let mut found = None;
        for c in node.children().filter(|c| c.is_element()) {
            if c.tag_name().name() == name {
                if found.is_none() {
                    found = Some(c);
                } else {
                    self.warn(
                        c.range().start,
                        WarningKind::Repeated {
                            element: name.to_string(),
                            parent: node.tag_name().name().to_string(),
                        },
                    );
                }
            }
        }
        found
    }
}

fn attr<'a>(node: Node<'a, '_>, name: &str) -> Option<(&'a str, usize)> {
    node.attribute_node(name)
        .map(|a| (a.value(), a.range_value().start))
}

fn req_attr<'a>(node: Node<'a, '_>, name: &'static str) -> Res<(&'a str, usize)> {
    attr(node, name).ok_or_else(|| {
        RawError::new(
            node.range().start,
            ErrorKind::MissingAttribute {
                element: node.tag_name().name().to_string(),
                attribute: name,
            },
        )
    })
}

fn bad_number(name: &str, value: &str, token: &str, at: usize) -> RawError {
    RawError::new(
        at,
        ErrorKind::BadNumber {
            attribute: name.to_string(),
            value: value.to_string(),
            token: token.to_string(),
        },
    )
}

fn parse_f64(name: &str, value: &str, token: &str, at: usize) -> Res<f64> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad_number(name, value, token, at)),
    }
}

/// `N` whitespace-separated finite numbers, exactly.
fn numbers<const N: usize>(node: Node, name: &str) -> Res<Option<[f64; N]>> {
    let Some((value, at)) = attr(node, name) else {
        return Ok(None);
    };
    let mut out = [0.0; N];
    let mut count = 0;
    for token in value.split_ascii_whitespace() {
        let off = at + (token.as_ptr() as usize - value.as_ptr() as usize);
        let v = parse_f64(name, value, token, off)?;
        if count < N {
            out[count] = v;
        }
        count += 1;
    }
    if count != N {
        return Err(RawError::new(
            at,
            ErrorKind::WrongCount {
                attribute: name.to_string(),
                value: value.to_string(),
                expected: N,
                found: count,
            },
        ));
    }
    Ok(Some(out))
}

fn number(node: Node, name: &str) -> Res<Option<f64>> {
    let Some((value, at)) = attr(node, name) else {
        return Ok(None);
    };
    let token = value.trim_matches(|c: char| c.is_ascii_whitespace());
    let lead = value.len()
        - value
            .trim_start_matches(|c: char| c.is_ascii_whitespace())
            .len();
    if token.split_ascii_whitespace().count() > 1 {
        return Err(RawError::new(
            at,
            ErrorKind::WrongCount {
                attribute: name.to_string(),
                value: value.to_string(),
                expected: 1,
                found: token.split_ascii_whitespace().count(),
            },
        ));
    }
    parse_f64(name, value, token, at + lead).map(Some)
}

fn req_number(node: Node, name: &'static str) -> Res<f64> {
    number(node, name)?.ok_or_else(|| {
        RawError::new(
            node.range().start,
            ErrorKind::MissingAttribute {
                element: node.tag_name().name().to_string(),
                attribute: name,
            },
        )
    })
}

fn origin(r: &mut Reader, parent: Node) -> Res<Origin> {
    let Some(o) = r.child(parent, "origin") else {
        return Ok(Origin::default());
    };
    let rpy = numbers::<3>(o, "rpy")?.unwrap_or([0.0; 3]);
    // 90 where π/2 was meant: beyond a full turn, warn (one per origin).
    if let Some(&angle) = rpy.iter().find(|a| a.abs() > std::f64::consts::TAU + 1e-6) {
        if let Some((value, at)) = attr(o, "rpy") {
            r.warn(
                at,
                WarningKind::AngleInDegrees {
                    value: value.chars().take(60).collect(),
                    angle,
                    radians: angle.to_radians(),
                },
            );
        }
    }
    Ok(Origin {
        xyz: numbers::<3>(o, "xyz")?.unwrap_or([0.0; 3]),
        rpy,
    })
}

/// Parses URDF text into a [`Document`] without the structural checks of
/// [`super::validate`]. Errors and warnings carry byte offsets.
///
/// # Errors
/// A [`RawError`] for malformed XML, bad numbers or missing attributes.
pub fn parse_unchecked(text: &str) -> Result<(Document, Vec<RawWarning>), RawError> {
    // Not text: a NUL or another control byte (XML allows tab, newline, return).
    if let Some(at) = text
        .bytes()
        .position(|b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'))
    {
        return Err(RawError::new(at, ErrorKind::NotText(text.as_bytes()[at])));
    }
    let body = text.trim_start_matches(['\u{feff}', ' ', '\t', '\n', '\r']);
    let lead = text.len() - body.len();
    if !body.is_empty() && !body.starts_with('<') {
        return Err(RawError::new(lead, ErrorKind::NotXml));
    }
    check_nesting(text)?;
    let mut early = Vec::new();
    let mut patched: Option<String> = None;
    // Whitespace before `<?xml ...?>` (XML wants the declaration first):
    // blank the declaration out, which keeps every offset.
    if !text[..lead].trim_start_matches('\u{feff}').is_empty() && is_declaration(body) {
        let end = body.find("?>").map_or(text.len(), |e| lead + e + 2);
        let mut t = text.to_string();
        t.replace_range(lead..end, &" ".repeat(end - lead));
        patched = Some(t);
        early.push(RawWarning {
            offset: lead,
            kind: WarningKind::SpaceBeforeDeclaration,
        });
    }
    // Undeclared namespace prefixes (Drake's `drake:`): read as plain
    // names `drake_...`, which are skipped, with one warning per prefix.
    let xml_error = |e: roxmltree::Error| {
        // The end of the stream has no position of its own: it is where the
        // text ends (the last non-blank character), not 1:1.
        let at = crate::xml_depth::end_of_text_error(text, &e).unwrap_or_else(|| {
            let pos = e.pos();
            offset_of(text, pos.row as usize, pos.col as usize)
        });
        RawError::new(
            at,
            ErrorKind::Xml(without_positions(&crate::xml_depth::message(&e))),
        )
    };
    let source = patched.as_deref().unwrap_or(text);
    let masked_text: String;
    let xml = match roxmltree::Document::parse(source) {
        Ok(xml) => xml,
        Err(roxmltree::Error::UnknownNamespace(..)) => {
            let mut t = source.to_string();
            let mut masked: Vec<String> = Vec::new();
            loop {
                match roxmltree::Document::parse(&t) {
                    Ok(_) => break,
                    Err(roxmltree::Error::UnknownNamespace(prefix, pos)) => {
                        let at = offset_of(text, pos.row as usize, pos.col as usize);
                        if prefix == "xacro" {
                            return Err(RawError::new(at, ErrorKind::Xacro("xacro:".into())));
                        }
                        if masked.contains(&prefix) {
                            return Err(RawError::new(
                                at,
                                ErrorKind::Xml(format!("an unknown namespace prefix '{prefix}'")),
                            ));
                        }
                        early.push(RawWarning {
                            offset: at,
                            kind: WarningKind::UndeclaredPrefix(prefix.clone()),
                        });
                        t = mask_prefix(&t, &prefix);
                        masked.push(prefix);
                    }
                    Err(e) => return Err(xml_error(e)),
                }
            }
            masked_text = t;
            roxmltree::Document::parse(&masked_text).map_err(xml_error)?
        }
        Err(e) => return Err(xml_error(e)),
    };
    if let Some(x) = xml.descendants().find(|n| {
        n.is_element()
            && n.tag_name()
                .namespace()
                .is_some_and(|u| u.contains("xacro"))
    }) {
        return Err(RawError::new(
            x.range().start,
            ErrorKind::Xacro(format!("xacro:{}", x.tag_name().name())),
        ));
    }
    let root = xml.root_element();
    if root.tag_name().name() != "robot" {
        return Err(RawError::new(
            root.range().start,
            ErrorKind::NotRobot(root.tag_name().name().to_string()),
        ));
    }
    let mut r = Reader {
        warnings: early,
        skipped: Vec::new(),
        skipped_index: HashMap::new(),
        first_skipped: None,
    };
    let mut doc = Document {
        name: attr(root, "name")
            .map(|a| a.0.to_string())
            .unwrap_or_default(),
        offset: root.range().start,
        ..Document::default()
    };
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => doc.links.push(link(&mut r, node)?),
            "joint" => doc.joints.push(joint(&mut r, node)?),
            "material" => {
                let m = material(&mut r, node)?;
                if let Some(first) = doc.materials.iter().find(|g| g.name == m.name) {
                    let first_line = 1 + text[..first.offset.min(text.len())].matches('\n').count();
                    r.warn(
                        m.offset,
                        WarningKind::DuplicateMaterial {
                            name: m.name.clone(),
                            first_line,
                        },
                    );
                } else {
                    doc.materials.push(m);
                }
            }
            _ => r.skip(node),
        }
    }
    if doc.links.is_empty() {
        let name = if doc.name.is_empty() {
            "(unnamed)".to_string()
        } else {
            doc.name.clone()
        };
        return Err(RawError::new(root.range().start, ErrorKind::NoLinks(name)));
    }
    if attr(root, "name").is_none() {
        req_attr(root, "name")?;
    }
    Ok((doc, r.finish()))
}

/// Whether `s` starts with an XML declaration `<?xml ...?>`.
fn is_declaration(s: &str) -> bool {
    s.strip_prefix("<?xml")
        .and_then(|r| r.chars().next())
        .is_some_and(|c| c.is_ascii_whitespace() || c == '?')
}

/// A parser message without its ` at LINE:COL` (the location is shown once,
/// in front of the message).
fn without_positions(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(i) = rest.find(" at ") {
        let tail = &rest[i + 4..];
        let digits = |s: &str| s.len() - s.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let a = digits(tail);
        let b = tail[a..].strip_prefix(':').map_or(0, digits);
        out.push_str(&rest[..i]);
        if a > 0 && b > 0 {
            rest = &tail[a + 1 + b..];
        } else {
            out.push_str(" at ");
            rest = tail;
        }
    }
    out.push_str(rest);
    out
}

/// `text` with every element and attribute name `PREFIX:name` turned into
/// `PREFIX_name` (same length, so offsets stay); attribute values, comments
/// and text are left alone.
fn mask_prefix(text: &str, prefix: &str) -> String {
    let mut b = text.as_bytes().to_vec();
    let pat = format!("{prefix}:");
    let pat = pat.as_bytes();
    let at_name = |b: &mut Vec<u8>, i: usize| {
        if b[i..].starts_with(pat) {
            b[i + pat.len() - 1] = b'_';
        }
    };
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        let skip_to = |b: &[u8], from: usize, end: &[u8]| {
            b[from..]
                .windows(end.len())
                .position(|w| w == end)
                .map_or(b.len(), |p| from + p + end.len())
        };
        if rest.starts_with(b"<!--") {
            i = skip_to(&b, i + 4, b"-->");
            continue;
        }
        if rest.starts_with(b"<![CDATA[") {
            i = skip_to(&b, i + 9, b"]]>");
            continue;
        }
        if rest.starts_with(b"<?") || rest.starts_with(b"<!") {
            i = skip_to(&b, i + 2, b">");
            continue;
        }
        i += 1;
        if b.get(i) == Some(&b'/') {
            i += 1;
        }
        at_name(&mut b, i);
        // Attributes: a name starts after whitespace, outside quotes.
        let mut quote = None;
        while i < b.len() {
            let c = b[i];
            match quote {
                Some(q) if c == q => quote = None,
                Some(_) => {}
                None if c == b'"' || c == b'\'' => quote = Some(c),
                None if c == b'>' => break,
                None if c.is_ascii_whitespace() => at_name(&mut b, i + 1),
                None => {}
            }
            i += 1;
        }
    }
    // Only ASCII ':' was replaced by ASCII '_': still UTF-8.
    String::from_utf8(b).unwrap_or_else(|_| text.to_string())
}

/// Deepest element nesting accepted; URDF needs about six levels.
pub const MAX_NESTING: usize = 128;

/// Rejects element nesting deeper than [`MAX_NESTING`] before the XML
/// parser sees it (see [`crate::xml_depth`]).
fn check_nesting(text: &str) -> Res<()> {
    match crate::xml_depth::first_too_deep(text, MAX_NESTING) {
        Some(start) => Err(RawError::new(start, ErrorKind::TooDeep(MAX_NESTING))),
        None => Ok(()),
    }
}

/// Byte offset of a 1-based row and column (in characters).
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut start = 0;
    for _ in 1..row {
        match text[start..].find('\n') {
            Some(i) => start += i + 1,
            None => break,
        }
    }
    text[start..]
        .char_indices()
        .nth(col.saturating_sub(1))
        .map_or(text.len(), |(i, _)| start + i)
}

fn link(r: &mut Reader, node: Node) -> Res<Link> {
    let (name, _) = req_attr(node, "name")?;
    let mut link = Link {
        name: name.to_string(),
        offset: node.range().start,
        ..Link::default()
    };
    let mut seen_inertial = false;
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "inertial" if seen_inertial => r.warn(
                c.range().start,
                WarningKind::Repeated {
                    element: "inertial".into(),
                    parent: "link".into(),
                },
            ),
            "inertial" => {
                seen_inertial = true;
                link.inertial = Some(inertial(r, c, name)?);
            }
            "visual" => {
                let origin = origin(r, c)?;
                let Some(geometry) = geometry(r, c, name)? else {
                    continue;
                };
                let material = match r.child(c, "material") {
                    Some(m) => Some(material(r, m)?),
                    None => None,
                };
                link.visuals.push(Visual {
                    name: attr(c, "name").map(|a| a.0.to_string()),
                    origin,
                    geometry,
                    material,
                    offset: c.range().start,
                });
            }
            "collision" => {
                let origin = origin(r, c)?;
                let Some(geometry) = geometry(r, c, name)? else {
                    continue;
                };
                link.collisions.push(Collision {
                    name: attr(c, "name").map(|a| a.0.to_string()),
                    origin,
                    geometry,
                    offset: c.range().start,
                })
            }
            _ => r.skip(c),
        }
    }
    Ok(link)
}

fn missing(node: Node, child: &'static str, hint: &'static str) -> RawError {
    RawError::new(
        node.range().start,
        ErrorKind::MissingElement {
            element: node.tag_name().name().to_string(),
            child,
            hint,
        },
    )
}

fn inertial(r: &mut Reader, node: Node, link: &str) -> Res<Inertial> {
    let origin = origin(r, node)?;
    let mass = r
        .child(node, "mass")
        .ok_or_else(|| missing(node, "mass", ""))?;
    let inertia = match r.child(node, "inertia") {
        Some(i) => Inertia {
            ixx: req_number(i, "ixx")?,
            ixy: req_number(i, "ixy")?,
            ixz: req_number(i, "ixz")?,
            iyy: req_number(i, "iyy")?,
            iyz: req_number(i, "iyz")?,
            izz: req_number(i, "izz")?,
        },
        // urdfdom reads this as zero inertia; kinematics does not use it.
        None => {
            r.warn(
                node.range().start,
                WarningKind::InertiaMissing(link.to_string()),
            );
            Inertia::default()
        }
    };
    Ok(Inertial {
        origin,
        mass: req_number(mass, "value")?,
        inertia,
        offset: node.range().start,
    })
}

/// The shape of a visual or collision; `None` (warned) for a shape outside
/// the specification.
fn geometry(r: &mut Reader, parent: Node, link: &str) -> Res<Option<Geometry>> {
    let g = r
        .child(parent, "geometry")
        .ok_or_else(|| missing(parent, "geometry", ""))?;
    let Some(shape) = g.children().find(|c| c.is_element()) else {
        return Err(RawError::new(
            g.range().start,
            ErrorKind::BadGeometry(String::new()),
        ));
    };
    Ok(Some(match shape.tag_name().name() {
        "box" => Geometry::Box {
            size: numbers::<3>(shape, "size")?.ok_or_else(|| {
                RawError::new(
                    shape.range().start,
                    ErrorKind::MissingAttribute {
                        element: "box".into(),
                        attribute: "size",
                    },
                )
            })?,
        },
        "cylinder" => Geometry::Cylinder {
            radius: req_number(shape, "radius")?,
            length: req_number(shape, "length")?,
        },
        "sphere" => Geometry::Sphere {
            radius: req_number(shape, "radius")?,
        },
        "mesh" => Geometry::Mesh {
            filename: req_attr(shape, "filename")?.0.to_string(),
            scale: mesh_scale(r, shape)?,
            offset: shape.range().start,
        },
        other => {
            r.warn(
                shape.range().start,
                WarningKind::UnknownGeometry {
                    link: link.to_string(),
                    element: if parent.tag_name().name() == "visual" {
                        "visual"
                    } else {
                        "collision"
                    },
                    shape: other.to_string(),
                },
            );
            return Ok(None);
        }
    }))
}

/// A mesh `scale`: three numbers; one number is read as a uniform scale
/// and any other count ignored, each with a warning.
fn mesh_scale(r: &mut Reader, shape: Node) -> Res<Option<[f64; 3]>> {
    let Some((value, at)) = attr(shape, "scale") else {
        return Ok(None);
    };
    let mut v = Vec::new();
    for token in value.split_ascii_whitespace() {
        let off = at + (token.as_ptr() as usize - value.as_ptr() as usize);
        v.push(parse_f64("scale", value, token, off)?);
    }
    let (scale, used) = match v.as_slice() {
        [x, y, z] => return Ok(Some([*x, *y, *z])),
        [s] => (Some([*s; 3]), "read as a uniform scale"),
        _ => (None, "ignored (scale 1)"),
    };
    r.warn(
        at,
        WarningKind::ScaleCount {
            value: value.to_string(),
            found: v.len(),
            used,
        },
    );
    Ok(scale)
}

fn material(r: &mut Reader, node: Node) -> Res<Material> {
    let mut m = Material {
        name: attr(node, "name")
            .map(|a| a.0.to_string())
            .unwrap_or_default(),
        offset: node.range().start,
        ..Material::default()
    };
    if let Some(c) = r.child(node, "color") {
        m.color = Some(numbers::<4>(c, "rgba")?.ok_or_else(|| {
            RawError::new(
                c.range().start,
                ErrorKind::MissingAttribute {
                    element: "color".into(),
                    attribute: "rgba",
                },
            )
        })?);
    }
    if let Some(t) = r.child(node, "texture") {
        match attr(t, "filename") {
            Some((f, _)) => m.texture = Some(f.to_string()),
            None => {
                m.texture = Some(String::new());
                r.warn(t.range().start, WarningKind::TextureWithoutFile);
            }
        }
    }
    Ok(m)
}

fn joint(r: &mut Reader, node: Node) -> Res<Joint> {
    let (name, _) = req_attr(node, "name")?;
    let (kind_s, kind_at) = req_attr(node, "type")?;
    let kind = JointKind::parse(kind_s).ok_or_else(|| {
        RawError::new(
            kind_at,
            ErrorKind::UnknownJointType {
                joint: name.to_string(),
                kind: kind_s.to_string(),
            },
        )
    })?;
    let link_of = |r: &mut Reader, role: &'static str| -> Res<(String, usize)> {
        let e = r.child(node, role).ok_or_else(|| missing(node, role, ""))?;
        let (l, _) = req_attr(e, "link")?;
        Ok((l.to_string(), e.range().start))
    };
    let (parent, parent_at) = link_of(r, "parent")?;
    let (child, child_at) = link_of(r, "child")?;
    let mut j = Joint::new(name, kind, parent, child);
    j.offset = node.range().start;
    j.parent_at = parent_at;
    j.child_at = child_at;
    j.origin = origin(r, node)?;
    let first_origin = node
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "origin");
    j.origin_at = match first_origin {
        Some(o) => attr(o, "xyz").map_or(o.range().start, |x| x.1),
        None => j.offset,
    };
    if let Some(a) = r.child(node, "axis") {
        if let Some(axis) = numbers::<3>(a, "xyz")? {
            j.axis_given = true;
            j.axis = axis;
        }
        let needs_axis = !matches!(kind, JointKind::Fixed | JointKind::Floating);
        // Scaled by the largest component first: 1e308 components do not
        // overflow the norm, 1e-300 ones do not underflow it.
        let big = j.axis.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let unit = (big > 0.0)
            .then(|| math::normalize(j.axis.map(|v| v / big)))
            .flatten();
        match unit {
            // Leave unit axes as written, so that writing and reading again is exact.
            Some(_) if (math::norm(j.axis) - 1.0).abs() <= 4.0 * f64::EPSILON => {}
            Some(unit) => j.axis = unit,
            None if needs_axis => {
                let at = attr(a, "xyz").map_or(a.range().start, |x| x.1);
                return Err(RawError::new(
                    at,
                    ErrorKind::BadAxis {
                        joint: j.name.clone(),
                        axis: j.axis,
                    },
                ));
            }
            None => {}
        }
    }
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "origin" | "parent" | "child" | "axis" => {}
            "limit" if j.limit.is_none() => j.limit = Some(limit(r, c, &j.name, kind)?),
            "dynamics" if j.dynamics.is_none() => {
                let (damping, friction) = (number(c, "damping")?, number(c, "friction")?);
                if damping.is_none() && friction.is_none() {
                    r.warn(c.range().start, WarningKind::EmptyDynamics(j.name.clone()));
                }
                j.dynamics = Some(Dynamics {
                    damping: damping.unwrap_or(0.0),
                    friction: friction.unwrap_or(0.0),
                })
            }
            "mimic" if j.mimic.is_none() => {
                j.mimic = Some(Mimic {
                    joint: req_attr(c, "joint")?.0.to_string(),
                    multiplier: number(c, "multiplier")?.unwrap_or(1.0),
                    offset: number(c, "offset")?.unwrap_or(0.0),
                    at: c.range().start,
                })
            }
            "calibration" if j.calibration.is_none() => {
                j.calibration = Some(Calibration {
                    rising: number(c, "rising")?,
                    falling: number(c, "falling")?,
                })
            }
            "safety_controller" if j.safety_controller.is_none() => {
                j.safety_controller = Some(SafetyController {
                    soft_lower_limit: number(c, "soft_lower_limit")?.unwrap_or(0.0),
                    soft_upper_limit: number(c, "soft_upper_limit")?.unwrap_or(0.0),
                    k_position: number(c, "k_position")?.unwrap_or(0.0),
                    k_velocity: req_number(c, "k_velocity")?,
                })
            }
            "limit" | "dynamics" | "mimic" | "calibration" | "safety_controller" => r.warn(
                c.range().start,
                WarningKind::Repeated {
                    element: c.tag_name().name().to_string(),
                    parent: "joint".into(),
                },
            ),
            _ => r.skip(c),
        }
    }
    if matches!(kind, JointKind::Revolute | JointKind::Prismatic) && j.limit.is_none() {
        return Err(missing(
            node,
            "limit",
            if kind == JointKind::Revolute {
                " (required for revolute joints; use type=\"continuous\" for an unbounded rotation)"
            } else {
                " (required for prismatic joints)"
            },
        ));
    }
    Ok(j)
}

fn limit(r: &mut Reader, node: Node, joint: &str, kind: JointKind) -> Res<Limit> {
    let (lower, upper) = (number(node, "lower")?, number(node, "upper")?);
    let l = Limit {
        lower: lower.unwrap_or(0.0),
        upper: upper.unwrap_or(0.0),
        effort: number(node, "effort")?,
        velocity: number(node, "velocity")?,
        offset: node.range().start,
    };
    if matches!(kind, JointKind::Revolute | JointKind::Prismatic) && l.lower == l.upper {
        let why = match (lower, upper) {
            (None, None) => "<limit> has no lower and upper, which means [0, 0]".to_string(),
            (None, Some(u)) => format!("<limit> has no lower (0) and upper {u}"),
            (Some(lo), None) => format!("<limit> has lower {lo} and no upper (0)"),
            (Some(lo), Some(_)) => format!("lower = upper = {lo}"),
        };
        r.warn(
            node.range().start,
            WarningKind::CannotMove {
                joint: joint.to_string(),
                why,
            },
        );
    }
    for (v, a) in [(l.effort, "effort"), (l.velocity, "velocity")] {
        if v.is_none() {
            r.warn(
                node.range().start,
                WarningKind::LimitMissing {
                    joint: joint.to_string(),
                    attribute: a,
                },
            );
        }
    }
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc_with_origin(xyz: &str) -> String {
        format!(
            "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"{xyz}\"/></joint></robot>"
        )
    }

    #[test]
    fn numbers_accept_any_ascii_whitespace_and_exponents() {
        let (d, _) = parse_unchecked(&doc_with_origin(" 1e-3\t-2.5\n+3 ")).expect("parse");
        assert_eq!(d.joints[0].origin.xyz, [1e-3, -2.5, 3.0]);
    }

    #[test]
    fn bad_token_offset_points_at_the_token() {
        let text = doc_with_origin("0.1 oops 0.2");
        let e = parse_unchecked(&text).expect_err("bad");
        assert_eq!(&text[e.offset..e.offset + 4], "oops");
    }

    #[test]
    fn nesting_scan_counts_only_real_elements() {
        assert!(check_nesting(&"<a>".repeat(MAX_NESTING)).is_ok());
        let e = check_nesting(&"<a>".repeat(MAX_NESTING + 1)).expect_err("deep");
        assert_eq!(e.offset, 3 * MAX_NESTING);
        let flat = format!(
            "<r>{}</r>",
            "<a/><b x='>'/><!-- <c> --><?p <d> ?>".repeat(1000)
        );
        assert!(check_nesting(&flat).is_ok());
    }

    #[test]
    fn row_and_column_map_back_to_offsets() {
        let text = "ab\ncdé\nf";
        assert_eq!(offset_of(text, 1, 1), 0);
        assert_eq!(offset_of(text, 2, 3), 5);
        assert_eq!(offset_of(text, 3, 1), text.len() - 1);
        assert_eq!(offset_of(text, 9, 9), text.len());
    }
}
