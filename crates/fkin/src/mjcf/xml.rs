//! The MJCF element tree: every file parsed by roxmltree, `<include>`
//! elements replaced by the children of the included `<mujoco>`, each
//! element and attribute remembering the file and byte offset it came from.

use std::path::{Path, PathBuf};

use super::{ErrorKind, MjcfError, Raw};

/// Deepest element nesting accepted (real models need a few dozen).
pub const MAX_NESTING: usize = 200;
/// Deepest chain of includes accepted.
pub const MAX_INCLUDE_DEPTH: usize = 16;
/// Most files one model may read (the main one and its includes).
pub const MAX_FILES: usize = 512;
/// Largest file read (bytes), and largest total over a model's files.
pub const MAX_FILE_BYTES: u64 = 64 << 20;
/// Largest total over a model's files (bytes).
pub const MAX_TOTAL_BYTES: u64 = 256 << 20;

/// Where something is: a file of [`Files`] and a byte offset in its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Loc {
    /// Index into [`Files::list`].
    pub file: usize,
    /// Byte offset in that file's text.
    pub offset: usize,
}

/// One file read.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// As shown in messages.
    pub display: String,
    /// On disk (for resolving its includes), when it came from disk.
    pub path: Option<PathBuf>,
    /// Its text.
    pub text: String,
    /// The `<include>` that read it.
    pub included_from: Option<Loc>,
}

/// Every file of one model.
#[derive(Clone, Debug, Default)]
pub struct Files {
    /// In the order read; 0 is the main file.
    pub list: Vec<SourceFile>,
    total: u64,
}

/// An attribute.
#[derive(Clone, Debug)]
pub struct Attr {
    pub name: String,
    pub value: String,
    /// Of the value.
    pub loc: Loc,
}

/// An element, with includes expanded.
#[derive(Clone, Debug)]
pub struct Elem {
    pub name: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<Elem>,
    pub loc: Loc,
}

impl Elem {
    /// The attribute called `name`.
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// Child elements called `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Elem> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

impl Files {
    /// Reads the main file from `text` (named `display`, on disk at `path`
    /// when given) and every file it includes.
    pub fn load(
        text: String,
        display: String,
        path: Option<PathBuf>,
    ) -> Result<(Files, Elem), (Files, Raw)> {
        let mut files = Files {
            total: text.len() as u64,
            ..Files::default()
        };
        files.list.push(SourceFile {
            display,
            path,
            text,
            included_from: None,
        });
        let root = match files.parse(0, &mut vec![0], 0) {
            Ok(root) => root,
            Err(e) => return Err((files, e)),
        };
        if root.name != "mujoco" {
            let e = Raw::new(root.loc, ErrorKind::NotMujoco(root.name.clone()));
            return Err((files, e));
        }
        Ok((files, root))
    }

    /// The error of a main file that is not UTF-8, at its first bad byte.
    pub fn not_utf8(display: String, path: &Path, e: std::string::FromUtf8Error) -> MjcfError {
        let (text, offset, kind) = lossy(e);
        let files = Files {
            list: vec![SourceFile {
                display,
                path: Some(path.to_path_buf()),
                text,
                included_from: None,
            }],
            total: 0,
        };
        Raw::new(Loc { file: 0, offset }, kind).locate(&files)
    }

    /// Parses file `index` into an element tree, expanding includes;
    /// `stack` holds the files being included, outermost first, and
    /// `depth` the nesting of the element that includes it (nesting counts
    /// across files).
    fn parse(&mut self, index: usize, stack: &mut Vec<usize>, depth: usize) -> Result<Elem, Raw> {
        let text = self.list[index].text.clone();
        let at = |offset: usize| Loc {
            file: index,
            offset,
        };
        if let Some(p) = text.bytes().position(|b| b == 0) {
            return Err(Raw::new(at(p), ErrorKind::NotText));
        }
        // The XML parser recurses per element: refuse deep nesting first.
        if let Some(p) = too_deep(&text, MAX_NESTING + depth.min(MAX_NESTING)) {
            return Err(Raw::new(at(p), ErrorKind::TooDeep(MAX_NESTING)));
        }
        let options = roxmltree::ParsingOptions {
            allow_dtd: false,
            nodes_limit: 20_000_000,
        };
        let doc = roxmltree::Document::parse_with_options(&text, options).map_err(|e| {
            // A file cut short is reported where its text ends, not at 1:1.
            let end = crate::xml_depth::end_of_text_error(&text, &e);
            let pos = e.pos();
            Raw::new(
                at(end.unwrap_or_else(|| offset_of(&text, pos.row as usize, pos.col as usize))),
                ErrorKind::Xml(strip_position(&crate::xml_depth::message(&e))),
            )
        })?;
        self.convert(doc.root_element(), index, stack, depth)
    }

    fn convert(
        &mut self,
        node: roxmltree::Node<'_, '_>,
        file: usize,
        stack: &mut Vec<usize>,
        depth: usize,
    ) -> Result<Elem, Raw> {
        let loc = Loc {
            file,
            offset: node.range().start,
        };
        if depth > MAX_NESTING {
            return Err(Raw::new(loc, ErrorKind::TooDeep(MAX_NESTING)));
        }
        let attrs = node
            .attributes()
            .map(|a| Attr {
                name: a.name().to_string(),
                value: a.value().to_string(),
                loc: Loc {
                    file,
                    offset: a.range_value().start,
                },
            })
            .collect();
        let mut elem = Elem {
            name: node.tag_name().name().to_string(),
            attrs,
            children: Vec::new(),
            loc,
        };
        for child in node.children().filter(|c| c.is_element()) {
            if child.tag_name().name() == "include" {
                let included = self.include(child, file, stack, depth)?;
                elem.children.extend(included);
            } else {
                let c = self.convert(child, file, stack, depth + 1)?;
                elem.children.push(c);
            }
        }
        Ok(elem)
    }

    /// The children of the `<mujoco>` of the file `node` includes.
    fn include(
        &mut self,
        node: roxmltree::Node<'_, '_>,
        file: usize,
        stack: &mut Vec<usize>,
        depth: usize,
    ) -> Result<Vec<Elem>, Raw> {
        let loc = Loc {
            file,
            offset: node.range().start,
        };
        let Some(attr) = node.attributes().find(|a| a.name() == "file") else {
            return Err(Raw::new(loc, ErrorKind::Missing("file")));
        };
        let vloc = Loc {
            file,
            offset: attr.range_value().start,
        };
        if stack.len() > MAX_INCLUDE_DEPTH {
            return Err(Raw::new(vloc, ErrorKind::IncludeDepth(MAX_INCLUDE_DEPTH)));
        }
        if self.list.len() >= MAX_FILES {
            return Err(Raw::new(vloc, ErrorKind::TooManyFiles(MAX_FILES)));
        }
        let path = self.resolve(file, attr.value());
        let Some(path) = path else {
            // Something is there but is not a file to read: say what.
            let tried = self.candidates(file, attr.value());
            if let Some(p) = tried.iter().find(|p| std::fs::symlink_metadata(p).is_ok()) {
                let message = match std::fs::metadata(p) {
                    Err(e) => e.to_string(),
                    Ok(m) if m.is_dir() => "is a folder, not a file".to_string(),
                    Ok(_) => "is not a regular file".to_string(),
                };
                return Err(Raw::new(
                    vloc,
                    ErrorKind::Io {
                        path: p.display().to_string(),
                        message,
                    },
                ));
            }
            return Err(Raw::new(
                vloc,
                ErrorKind::IncludeMissing {
                    file: attr.value().to_string(),
                    tried: self.candidates(file, attr.value()),
                },
            ));
        };
        let canonical = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        let cycle: Vec<usize> = stack
            .iter()
            .copied()
            .skip_while(|&f| {
                self.list[f]
                    .path
                    .as_ref()
                    .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()))
                    != Some(canonical.clone())
            })
            .collect();
        if !cycle.is_empty() {
            let mut names: Vec<String> = cycle
                .iter()
                .map(|&f| self.list[f].display.clone())
                .collect();
            names.push(path.display().to_string());
            return Err(Raw::new(vloc, ErrorKind::IncludeCycle(names)));
        }
        let io = |message: String| {
            Raw::new(
                vloc,
                ErrorKind::Io {
                    path: path.display().to_string(),
                    message,
                },
            )
        };
        let bytes = read_bounded(&path).map_err(|e| io(e.to_string()))?;
        let Some(bytes) = bytes.filter(|b| self.total + b.len() as u64 <= MAX_TOTAL_BYTES) else {
            return Err(Raw::new(
                vloc,
                ErrorKind::TooLarge(path.display().to_string()),
            ));
        };
        self.total += bytes.len() as u64;
        let index = self.list.len();
        let (text, not_utf8) = match String::from_utf8(bytes) {
            Ok(text) => (text, None),
            Err(e) => {
                let (text, offset, kind) = lossy(e);
                (
                    text,
                    Some(Raw::new(
                        Loc {
                            file: index,
                            offset,
                        },
                        kind,
                    )),
                )
            }
        };
        self.list.push(SourceFile {
            display: path.display().to_string(),
            path: Some(path),
            text,
            included_from: Some(vloc),
        });
        if let Some(e) = not_utf8 {
            return Err(e);
        }
        stack.push(index);
        let root = self.parse(index, stack, depth);
        stack.pop();
        let root = root?;
        // Older models call an included file's top element <mujocoinclude>.
        if root.name != "mujoco" && root.name != "mujocoinclude" {
            return Err(Raw::new(root.loc, ErrorKind::NotMujoco(root.name.clone())));
        }
        Ok(root.children)
    }

    /// Where an include of `name` from file `from` may be: relative to the
    /// including file's folder, then to the main file's folder (MuJoCo's
    /// rule), as given when absolute; `\` is read as `/` on systems where
    /// it is not a separator.
    fn candidates(&self, from: usize, name: &str) -> Vec<PathBuf> {
        let dir = |f: usize| {
            self.list[f]
                .path
                .as_ref()
                .and_then(|p| p.parent().map(Path::to_path_buf))
                .unwrap_or_default()
        };
        // Windows separators, as some models write them (metaworld), too.
        let slashed = name.replace('\\', "/");
        let mut names = vec![name];
        if slashed != name {
            names.push(&slashed);
        }
        let mut out: Vec<PathBuf> = Vec::new();
        for n in names {
            let p = Path::new(n);
            let tries = if p.is_absolute() {
                vec![p.to_path_buf()]
            } else {
                vec![dir(from).join(p), dir(0).join(p)]
            };
            for t in tries {
                if !out.contains(&t) {
                    out.push(t);
                }
            }
        }
        out
    }

    fn resolve(&self, from: usize, name: &str) -> Option<PathBuf> {
        self.candidates(from, name)
            .into_iter()
            .find(|p| p.is_file())
    }

    /// 1-based line and column of a location, and the line's text.
    pub fn line_col(&self, loc: Loc) -> (usize, usize, String) {
        let text = &self.list[loc.file].text;
        let offset = loc.offset.min(text.len());
        let mut offset = offset;
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
        let end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
        let line = text[..start].matches('\n').count() + 1;
        let column = text[start..offset].chars().count() + 1;
        (
            line,
            column,
            text[start..end].trim_end_matches('\r').to_string(),
        )
    }
}

/// The offset of the first start tag nested deeper than `max`.
fn too_deep(text: &str, max: usize) -> Option<usize> {
    crate::xml_depth::first_too_deep(text, max)
}

/// The file's bytes, or `None` when it is larger than [`MAX_FILE_BYTES`]
/// (read at most one byte past the limit, whatever the file claims).
pub fn read_bounded(path: &Path) -> std::io::Result<Option<Vec<u8>>> {
    crate::files::read_bounded(path, MAX_FILE_BYTES)
}

/// A file that is not UTF-8: its text read lossily (for the line a message
/// shows; the same as the file's up to the first bad byte), the offset of
/// that byte and the error there.
fn lossy(e: std::string::FromUtf8Error) -> (String, usize, ErrorKind) {
    let (_, _, what) = crate::diagnostic::not_utf8(&e);
    let offset = e.utf8_error().valid_up_to();
    let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
    (text, offset, ErrorKind::NotUtf8(what))
}

/// Byte offset of 1-based `row`, `col` (characters) in `text`.
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i + 1 == row {
            return offset
                + line
                    .char_indices()
                    .nth(col.saturating_sub(1))
                    .map_or(line.len(), |(k, _)| k);
        }
        offset += line.len();
    }
    text.len()
}

/// roxmltree's message without its trailing "at 3:5" (the location is
/// given in front).
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at ") {
        Some(i) if msg[i + 4..].chars().all(|c| c.is_ascii_digit() || c == ':') => {
            msg[..i].to_string()
        }
        _ => msg.to_string(),
    }
}
