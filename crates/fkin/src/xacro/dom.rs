//! A small mutable XML tree with source positions, read through roxmltree,
//! and the writer (the layout of xacro's output: attributes sorted, two-space
//! indentation, lone text children inline).

use std::fmt::Write as _;

/// Where a node came from: file index and byte offset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pos {
    /// Index into the engine's file table.
    pub file: u32,
    /// Byte offset in that file.
    pub offset: u32,
}

/// An attribute as written (qualified name).
#[derive(Clone, Debug)]
pub struct Attr {
    /// `prefix:name` or `name`.
    pub name: String,
    /// The value, entities decoded.
    pub value: String,
    /// Where the value starts.
    pub pos: Pos,
}

/// An element.
#[derive(Clone, Debug)]
pub struct Element {
    /// `prefix:name` or `name`, as written.
    pub name: String,
    /// Attributes (namespace declarations included) in source order.
    pub attrs: Vec<Attr>,
    /// Children.
    pub children: Vec<Node>,
    /// Where the start tag begins.
    pub pos: Pos,
    /// The macro and include stack that produced it (an index into the
    /// engine's list, 0: the top file).
    pub ctx: u32,
}

/// A node.
#[derive(Clone, Debug)]
pub enum Node {
    /// An element.
    Element(Element),
    /// Character data.
    Text(String, Pos),
    /// A comment.
    Comment(String),
}

/// Marks the elements of `nodes` (and below) that have no stack yet with
/// stack `ctx`.
pub fn stamp(nodes: &mut [Node], ctx: u32) {
    for n in nodes {
        if let Node::Element(e) = n {
            if e.ctx == 0 {
                e.ctx = ctx;
                stamp(&mut e.children, ctx);
            }
        }
    }
}

impl Element {
    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// Sets (or adds) attribute `name`.
    pub fn set_attr(&mut self, name: &str, value: String, pos: Pos) {
        match self.attrs.iter_mut().find(|a| a.name == name) {
            Some(a) => a.value = value,
            None => self.attrs.push(Attr {
                name: name.to_string(),
                value,
                pos,
            }),
        }
    }

    /// Removes attribute `name`.
    pub fn remove_attr(&mut self, name: &str) {
        self.attrs.retain(|a| a.name != name);
    }

    /// Number of nodes in this subtree (for the output bound).
    pub fn count(&self) -> usize {
        1 + self
            .children
            .iter()
            .map(|c| match c {
                Node::Element(e) => e.count(),
                _ => 1,
            })
            .sum::<usize>()
    }
}

/// Parses `text`; on failure the message and byte offset.
///
/// Prefixes used without a declaration (minidom, which the reference uses,
/// does not check them) are declared on the root element before a second
/// try, with offsets mapped back to the file.
pub fn parse(text: &str, file: u32) -> Result<Element, (String, usize)> {
    // Deeper nesting would overflow the parser's stack and make the
    // output's indentation grow as its square.
    if let Some(at) = crate::xml_depth::first_too_deep(text, super::MAX_NESTING) {
        return Err((
            format!(
                "elements are nested more than {} levels deep",
                super::MAX_NESTING
            ),
            at,
        ));
    }
    let mut injected: Vec<String> = Vec::new();
    loop {
        let (src, at, extra) = if injected.is_empty() {
            (std::borrow::Cow::Borrowed(text), 0, 0)
        } else {
            let at = root_name_end(text).ok_or(("no root element".to_string(), 0))?;
            let decl: String = injected
                .iter()
                .map(|p| format!(" xmlns:{p}=\"urn:undeclared:{p}\""))
                .collect();
            let mut s = String::with_capacity(text.len() + decl.len());
            s.push_str(&text[..at]);
            s.push_str(&decl);
            s.push_str(&text[at..]);
            let n = decl.len();
            (std::borrow::Cow::Owned(s), at, n)
        };
        let map = move |o: usize| {
            if extra == 0 || o < at {
                o
            } else if o >= at + extra {
                o - extra
            } else {
                at
            }
        };
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        };
        match roxmltree::Document::parse_with_options(&src, opts) {
            Ok(doc) => {
                let root = doc.root_element();
                return Ok(convert(&src, root, file, &map, true));
            }
            Err(roxmltree::Error::UnknownNamespace(prefix, _))
                if injected.len() < 16 && !injected.contains(&prefix) =>
            {
                injected.push(prefix);
            }
            Err(e) => {
                // The end of the stream has no position of its own: where
                // the text ends, not 1:1.
                let off = crate::xml_depth::end_of_text_error(text, &e).unwrap_or_else(|| {
                    let p = e.pos();
                    map(offset_of(&src, p.row as usize, p.col as usize))
                });
                let msg = match &e {
                    roxmltree::Error::UnknownNamespace(..) => e.to_string(),
                    _ => {
                        let s = crate::xml_depth::message(&e);
                        // roxmltree appends " at R:C"; the location is reported separately.
                        match s.rfind(" at ") {
                            Some(i) => s[..i].to_string(),
                            None => s,
                        }
                    }
                };
                return Err((msg, off));
            }
        }
    }
}

/// Byte offset just after the root element's name.
fn root_name_end(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'<' {
            match b.get(i + 1) {
                Some(b'?') => i = text[i..].find("?>").map(|k| i + k + 2)?,
                Some(b'!') => {
                    if text[i..].starts_with("<!--") {
                        i = text[i..].find("-->").map(|k| i + k + 3)?;
                    } else {
                        // DOCTYPE: skip to the matching '>' (internal subset in brackets).
                        let mut depth = 0;
                        let mut j = i + 2;
                        while j < b.len() {
                            match b[j] {
                                b'[' => depth += 1,
                                b']' => depth -= 1,
                                b'>' if depth <= 0 => break,
                                _ => {}
                            }
                            j += 1;
                        }
                        i = j + 1;
                    }
                }
                _ => {
                    let mut j = i + 1;
                    while j < b.len() && !matches!(b[j], b' ' | b'\t' | b'\r' | b'\n' | b'/' | b'>')
                    {
                        j += 1;
                    }
                    return Some(j);
                }
            }
        } else {
            i += 1;
        }
    }
    None
}

/// Byte offset of a 1-based row and column (in characters).
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut off = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i + 1 == row {
            return off
                + line
                    .char_indices()
                    .nth(col.saturating_sub(1))
                    .map_or(line.len(), |(k, _)| k);
        }
        off += line.len();
    }
    text.len()
}

fn convert(
    src: &str,
    node: roxmltree::Node<'_, '_>,
    file: u32,
    map: &dyn Fn(usize) -> usize,
    root: bool,
) -> Element {
    let pos = |o: usize| Pos {
        file,
        offset: u32::try_from(map(o)).unwrap_or(u32::MAX),
    };
    let start = node.range().start;
    let name_end = src[start + 1..]
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .map_or(src.len(), |k| start + 1 + k);
    let name = src[start + 1..name_end].to_string();
    let mut attrs = Vec::new();
    // Namespace declarations made on this element (roxmltree lists the
    // ones in scope); the injected ones are dropped.
    let parent_ns: Vec<(Option<&str>, &str)> = node
        .parent_element()
        .map(|p| p.namespaces().map(|n| (n.name(), n.uri())).collect())
        .unwrap_or_default();
    for ns in node.namespaces() {
        if ns.uri().starts_with("urn:undeclared:") || ns.name() == Some("xml") {
            continue;
        }
        if !root && parent_ns.contains(&(ns.name(), ns.uri())) {
            continue;
        }
        let aname = match ns.name() {
            Some(p) => format!("xmlns:{p}"),
            None => "xmlns".to_string(),
        };
        // Position of the declaration, if it can be found in the start tag.
        let tag_end = src[start..].find('>').map_or(src.len(), |k| start + k);
        let at = src[start..tag_end]
            .find(&format!("{aname}="))
            .map_or(start, |k| start + k);
        attrs.push(Attr {
            name: aname,
            value: ns.uri().to_string(),
            pos: pos(at),
        });
    }
    for a in node.attributes() {
        attrs.push(Attr {
            name: src[a.range_qname()].to_string(),
            value: a.value().to_string(),
            pos: pos(a.range_value().start),
        });
    }
    let mut children = Vec::new();
    for c in node.children() {
        match c.node_type() {
            roxmltree::NodeType::Element => {
                children.push(Node::Element(convert(src, c, file, map, false)));
            }
            roxmltree::NodeType::Text => {
                let t = c.text().unwrap_or_default().to_string();
                children.push(Node::Text(t, pos(c.range().start)));
            }
            roxmltree::NodeType::Comment => {
                children.push(Node::Comment(c.text().unwrap_or_default().to_string()));
            }
            _ => {}
        }
    }
    Element {
        name,
        attrs,
        children,
        pos: pos(start),
        ctx: 0,
    }
}

fn escape(s: &str, attr: bool, out: &mut String) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' if attr => out.push_str("&#10;"),
            '\r' if attr => out.push_str("&#13;"),
            '\t' if attr => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
}

/// The comments of a well-formed `text` outside its root element: those
/// before it (a licence header) and those after it, which the reference
/// writes around the root as they are.
pub fn outer_comments(text: &str) -> (Vec<String>, Vec<String>) {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let (mut before, mut after) = (Vec::new(), Vec::new());
    if let Ok(doc) = roxmltree::Document::parse_with_options(text, opts) {
        let mut seen_root = false;
        for n in doc.root().children() {
            if n.is_element() {
                seen_root = true;
            } else if n.is_comment() {
                let c = n.text().unwrap_or_default().to_string();
                if seen_root {
                    after.push(c)
                } else {
                    before.push(c)
                }
            }
        }
    }
    (before, after)
}

/// Writes `root` as a document, after `banner` comments and the comments
/// `outer` holds before and after it; `map` gets the output offset of
/// every element, attribute value and text with the source position it
/// came from, in output order.
pub fn write_document(
    root: &Element,
    banner: &[String],
    outer: &(Vec<String>, Vec<String>),
    out: &mut String,
    map: &mut Vec<(usize, Pos, u32)>,
) {
    out.push_str("<?xml version=\"1.0\" ?>\n");
    for b in banner.iter().chain(&outer.0) {
        let _ = writeln!(out, "<!--{b}-->");
    }
    write_element(root, "", out, map);
    for c in &outer.1 {
        let _ = writeln!(out, "<!--{c}-->");
    }
}

fn write_element(e: &Element, indent: &str, out: &mut String, map: &mut Vec<(usize, Pos, u32)>) {
    out.push_str(indent);
    map.push((out.len(), e.pos, e.ctx));
    out.push('<');
    out.push_str(&e.name);
    let mut attrs: Vec<&Attr> = e.attrs.iter().collect();
    attrs.sort_by(|a, b| a.name.cmp(&b.name));
    for a in attrs {
        out.push(' ');
        out.push_str(&a.name);
        out.push_str("=\"");
        map.push((out.len(), a.pos, e.ctx));
        escape(&a.value, true, out);
        out.push('"');
    }
    if e.children.is_empty() {
        out.push_str("/>\n");
        return;
    }
    if let [Node::Text(t, p)] = e.children.as_slice() {
        out.push('>');
        map.push((out.len(), *p, e.ctx));
        escape(t, false, out);
        let _ = writeln!(out, "</{}>", e.name);
        return;
    }
    out.push_str(">\n");
    let inner = format!("{indent}  ");
    for c in &e.children {
        match c {
            Node::Element(c) => write_element(c, &inner, out, map),
            Node::Text(t, p) => {
                if !t.trim().is_empty() {
                    out.push_str(&inner);
                    map.push((out.len(), *p, e.ctx));
                    escape(t, false, out);
                    out.push('\n');
                }
            }
            Node::Comment(t) => {
                let _ = writeln!(out, "{inner}<!--{t}-->");
            }
        }
    }
    let _ = writeln!(out, "{indent}</{}>", e.name);
}
