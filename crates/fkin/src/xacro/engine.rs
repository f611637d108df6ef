//! The expansion: a walk over the tree that follows the ROS 2 xacro
//! processor step by step (attributes first, then children in order; a
//! replaced node's content is not walked again).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::dom::{self, Element, Node, Pos};
use super::expr::{self, Host};
use super::scope::{self, Entry, Macro, MacroEntry, Macros, MacrosRef, Scope, ScopeRef};
use super::value::{parse_py_float, parse_py_int, Value};
use super::{ErrorKind, Frame, Location, Options, Warning, WarningKind, XacroError};

/// The result of an expansion.
#[derive(Clone, Debug)]
pub struct Expansion {
    /// The URDF (or other XML) text.
    pub xml: String,
    /// Warnings, in the order met.
    pub warnings: Vec<Warning>,
    /// Every file read (the top file first, then includes and YAML files).
    pub files: Vec<PathBuf>,
    /// Where each part of `xml` came from.
    pub source_map: SourceMap,
}

/// Output offsets of [`Expansion::xml`] → places in the xacro sources, so
/// that a fault found in the URDF can be shown where it was written.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    entries: Vec<(usize, Pos, u32)>,
    contexts: Vec<Vec<Frame>>,
    files: Vec<(String, std::sync::Arc<str>)>,
}

impl SourceMap {
    /// The source place of the output at byte `offset`: the element,
    /// attribute value or text that produced it (for text a macro wrote,
    /// its place in the macro).
    pub fn locate(&self, offset: usize) -> Option<Location> {
        self.locate_with_stack(offset).map(|(l, _)| l)
    }

    /// Like [`SourceMap::locate`], with the macros and includes that
    /// produced it, innermost first.
    pub fn locate_with_stack(&self, offset: usize) -> Option<(Location, Vec<Frame>)> {
        let k = self.entries.partition_point(|(o, _, _)| *o <= offset);
        let (_, pos, ctx) = self.entries.get(k.checked_sub(1)?)?;
        let (name, text) = self.files.get(pos.file as usize)?;
        let stack = match ctx {
            0 => Vec::new(),
            c => self
                .contexts
                .get(*c as usize - 1)
                .cloned()
                .unwrap_or_default(),
        };
        Some((locate(name, text, pos.offset as usize), stack))
    }

    /// Moves `l`, a place in the expansion, to where the xacro source wrote
    /// it, and returns the macros and includes that produced it as lines
    /// (`"\n  in macro …"`, innermost first); leaves `l` and returns `""`
    /// where the map has no entry.
    pub fn relocate(&self, l: &mut Location) -> String {
        match self.locate_with_stack(l.offset) {
            Some((found, stack)) => {
                *l = found;
                stack.iter().map(|f| format!("\n  {f}")).collect()
            }
            None => String::new(),
        }
    }

    /// [`SourceMap::relocate`] for an error found in the expansion: its
    /// place, and the first definition it names (a duplicate name, a second
    /// parent), move to the xacro source; returns the macros and includes
    /// around its place, then those around the first definition
    /// (`"\n  (first definition in macro …)"`).
    pub fn relocate_error(&self, e: &mut crate::urdf::UrdfError) -> String {
        let mut first_stack = String::new();
        if let Some(first) = e.kind.first_definition_mut() {
            if let Some((found, stack)) = self.locate_with_stack(first.offset) {
                *first = found;
                first_stack = stack
                    .iter()
                    .map(|f| format!("\n  (first definition {f})"))
                    .collect();
            }
        }
        self.relocate(&mut e.location) + &first_stack
    }
}

struct FileInfo {
    path: PathBuf,
    name: String,
    text: String,
}

type R<T> = Result<T, XacroError>;

pub struct Engine {
    options: Options,
    args: HashMap<String, String>,
    files: Vec<FileInfo>,
    file_stack: Vec<u32>,
    frames: Vec<(Frame, bool)>,
    macro_depth: usize,
    nodes: usize,
    /// Frames held by `contexts`, all together.
    context_frames: usize,
    /// Bytes of attribute values and text produced so far.
    text_bytes: usize,
    /// Macro and include stacks that produced elements (`Element::ctx` - 1).
    contexts: Vec<Vec<Frame>>,
    warnings: Vec<Warning>,
    package_paths: Vec<PathBuf>,
    /// Arguments the file declares (`<xacro:arg>`) or reads (`$(arg)`).
    known_args: std::collections::HashSet<String>,
    /// Non-zero while an attribute or text of the output is evaluated (not
    /// inside an expression, where an `inf` may be compared or clamped).
    writing: u32,
}

impl Engine {
    pub fn new(options: &Options, args: HashMap<String, String>) -> Engine {
        let package_paths =
            crate::urdf::resources::Resolver::new(None, &options.package_paths).package_paths;
        Engine {
            options: options.clone(),
            args,
            files: Vec::new(),
            file_stack: Vec::new(),
            frames: Vec::new(),
            macro_depth: 0,
            nodes: 0,
            context_frames: 0,
            text_bytes: 0,
            contexts: Vec::new(),
            warnings: Vec::new(),
            writing: 0,
            package_paths,
            known_args: std::collections::HashSet::new(),
        }
    }

    pub fn run(mut self, text: &str, path: &Path) -> R<Expansion> {
        let file = self.add_file(path, text.to_string());
        self.file_stack.push(file);
        let mut root = self.parse(file)?;
        self.nodes = root.count();
        let macros = Macros::child(None);
        let symbols = Scope::child(None, false);
        if let Some(ns) = root.attr("xacro:targetNamespace").map(|a| a.value.clone()) {
            root.remove_attr("xacro:targetNamespace");
            root.set_attr("xmlns", ns, root.pos);
        }
        let given: Vec<String> = self.args.keys().cloned().collect();
        self.eval_all(&mut root, &macros, &symbols)?;
        // A mistyped name:=value is silently unused (as in xacro): say so.
        let mut unused: Vec<String> = given
            .into_iter()
            .filter(|a| !self.known_args.contains(a))
            .collect();
        unused.sort();
        if !unused.is_empty() {
            let mut declared: Vec<&String> = self.known_args.iter().collect();
            declared.sort();
            self.warn(
                format!(
                    "argument{} {} given but neither declared nor read by the file (its \
                     arguments: {})",
                    if unused.len() == 1 { "" } else { "s" },
                    unused
                        .iter()
                        .map(|a| format!("'{a}'"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    if declared.is_empty() {
                        "none".to_string()
                    } else {
                        declared
                            .iter()
                            .map(|a| a.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ),
                Some(root.pos),
            );
        }
        let banner = [
            format!(" {} ", "=".repeat(83)),
            format!(
                " |    This document was autogenerated by xacro from {:<30} | ",
                path.display()
            ),
            format!(
                " |    EDITING THIS FILE BY HAND IS NOT RECOMMENDED  {:<30} | ",
                ""
            ),
            format!(" {} ", "=".repeat(83)),
        ];
        let mut xml = String::new();
        let mut entries = Vec::new();
        let outer = dom::outer_comments(&self.files[file as usize].text);
        dom::write_document(&root, &banner, &outer, &mut xml, &mut entries);
        if xml.len() > self.options.max_output_bytes {
            return Err(XacroError {
                kind: ErrorKind::Limit,
                message: format!(
                    "the expansion is {} bytes, more than the limit of {}",
                    xml.len(),
                    self.options.max_output_bytes
                ),
                location: None,
                stack: Vec::new(),
            });
        }
        let source_map = SourceMap {
            entries,
            contexts: std::mem::take(&mut self.contexts),
            files: self
                .files
                .iter()
                .map(|f| (f.name.clone(), std::sync::Arc::from(f.text.as_str())))
                .collect(),
        };
        Ok(Expansion {
            xml,
            warnings: self.warnings,
            files: self.files.into_iter().map(|f| f.path).collect(),
            source_map,
        })
    }

    fn add_file(&mut self, path: &Path, text: String) -> u32 {
        self.files.push(FileInfo {
            path: path.to_path_buf(),
            name: path.display().to_string(),
            text,
        });
        (self.files.len() - 1) as u32
    }

    fn parse(&mut self, file: u32) -> R<Element> {
        let f = &self.files[file as usize];
        dom::parse(&f.text, file).map_err(|(msg, off)| {
            let pos = Pos {
                file,
                offset: off as u32,
            };
            self.error(ErrorKind::Xml, format!("not well-formed XML: {msg}"), pos)
        })
    }

    fn location(&self, pos: Pos) -> Location {
        let f = &self.files[pos.file as usize];
        let mut off = (pos.offset as usize).min(f.text.len());
        // Offsets inside decoded values may fall inside a character.
        while !f.text.is_char_boundary(off) {
            off -= 1;
        }
        let before = &f.text[..off];
        let line_start = before.rfind('\n').map_or(0, |k| k + 1);
        let line_end = f.text[off..].find('\n').map_or(f.text.len(), |k| off + k);
        let column = f.text[line_start..off].chars().count() + 1;
        let (source_line, excerpt_column) =
            crate::diagnostic::excerpt(f.text[line_start..line_end].trim_end_matches('\r'), column);
        Location {
            file: f.name.clone(),
            offset: off,
            line: before.matches('\n').count() + 1,
            column,
            source_line,
            excerpt_column,
        }
    }

    fn error(&self, kind: ErrorKind, message: String, pos: Pos) -> XacroError {
        XacroError {
            kind,
            message,
            location: Some(self.location(pos)),
            stack: self.frames.iter().rev().map(|(f, _)| f.clone()).collect(),
        }
    }

    /// The current stack as a context id for [`dom::stamp`].
    fn context(&mut self, pos: Pos) -> R<u32> {
        let frames: Vec<Frame> = self.frames.iter().rev().map(|(f, _)| f.clone()).collect();
        if self.contexts.last() != Some(&frames) {
            // Each context keeps its whole call stack (a few hundred bytes
            // a frame): a quarter of the node budget in frames, or a macro
            // that calls itself twice per level fills the memory with call
            // stacks before the nodes run out.
            self.context_frames += frames.len();
            let most = self.options.max_nodes / 4;
            if self.context_frames > most {
                return Err(self.error(
                    ErrorKind::Limit,
                    format!(
                        "the expansion's macro calls, each counted with its callers, exceed \
                         {most} (a macro that multiplies itself?)"
                    ),
                    pos,
                ));
            }
            self.contexts.push(frames);
        }
        Ok(u32::try_from(self.contexts.len()).unwrap_or(u32::MAX))
    }

    fn warn(&mut self, message: String, pos: Option<Pos>) {
        self.warn_kind(message, pos, WarningKind::Other);
    }

    fn warn_kind(&mut self, message: String, pos: Option<Pos>, kind: WarningKind) {
        let location = pos.map(|p| self.location(p));
        self.warnings.push(Warning {
            message,
            location,
            kind,
        });
    }

    fn current_file(&self) -> &FileInfo {
        let i = self.file_stack.last().copied().unwrap_or(0);
        &self.files[i as usize]
    }

    fn current_dir(&self) -> PathBuf {
        self.current_file()
            .path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    }

    // ---- text evaluation -------------------------------------------------

    /// `eval_text`: `${...}`, `$(...)`, `$${` / `$$(` escapes and plain text;
    /// a single piece keeps its type.
    fn eval_text(&mut self, text: &str, scope: &ScopeRef, pos: Pos) -> R<Value> {
        if !text.contains('$') {
            return Ok(Value::str(text));
        }
        let mut parts: Vec<Value> = Vec::new();
        let mut rest = text;
        while !rest.is_empty() {
            let at = |r: &str| Pos {
                file: pos.file,
                offset: pos.offset + (text.len() - r.len()) as u32,
            };
            let b = rest.as_bytes();
            if b[0] != b'$' {
                let n = rest.find('$').unwrap_or(rest.len());
                parts.push(Value::str(&rest[..n]));
                rest = &rest[n..];
                continue;
            }
            let dollars = b.iter().take_while(|c| **c == b'$').count();
            if dollars >= 2 && matches!(b.get(dollars), Some(b'{' | b'(')) {
                parts.push(Value::str(&rest[1..=dollars]));
                rest = &rest[dollars + 1..];
                continue;
            }
            if dollars == 1 && matches!(b.get(1), Some(b'{' | b'(')) {
                let close = if b[1] == b'{' { '}' } else { ')' };
                let Some(end) = rest.find(close) else {
                    return Err(self.error(
                        ErrorKind::Expression,
                        format!("'{}' is not closed by '{close}'", &rest[..2]),
                        at(rest),
                    ));
                };
                let inner = &rest[2..end];
                let p = at(rest);
                let v = if b[1] == b'{' {
                    let v = self.expression(inner, scope, p)?;
                    if let (Value::Float(f), true) = (&v, self.writing > 0) {
                        if !f.is_finite() {
                            let (expression, value) = (format!("${{{inner}}}"), v.to_py_str());
                            self.warn_kind(
                                format!(
                                    "'{expression}' is {value}, written as xacro writes it; no \
                                     URDF reader takes a non-finite number as a length, angle or \
                                     limit"
                                ),
                                Some(p),
                                WarningKind::NonFiniteNumber { expression, value },
                            );
                        }
                    }
                    v
                } else {
                    let inner = self.eval_text(inner, scope, p)?.to_py_str();
                    Value::str(&self.substitution(&inner, scope, p)?)
                };
                parts.push(v);
                rest = &rest[end + 1..];
                continue;
            }
            if dollars == 1 && rest.len() > 1 {
                let n = rest[1..].find('$').map_or(rest.len(), |k| k + 1);
                parts.push(Value::str(&rest[..n]));
                rest = &rest[n..];
                continue;
            }
            if rest == "$" {
                parts.push(Value::str("$"));
                break;
            }
            return Err(self.error(
                ErrorKind::Expression,
                format!("invalid expression: {rest} (write '$${{' or '$$(' for a literal '${{' or '$(')"),
                at(rest),
            ));
        }
        if parts.len() == 1 {
            return Ok(parts.pop().unwrap_or(Value::None));
        }
        let mut s = String::new();
        for p in &parts {
            s.push_str(&p.to_py_str());
        }
        if s.len() > expr::MAX_LEN {
            return Err(self.error(
                ErrorKind::Limit,
                format!("text longer than {} bytes", expr::MAX_LEN),
                pos,
            ));
        }
        Ok(Value::str(&s))
    }

    /// An attribute or text of the output, evaluated (a non-finite number
    /// written into it is warned about, see [`Engine::eval_text`]).
    fn eval_output(&mut self, text: &str, scope: &ScopeRef, pos: Pos) -> R<String> {
        self.writing += 1;
        let v = self.eval_text(text, scope, pos);
        self.writing -= 1;
        Ok(v?.to_py_str())
    }

    fn expression(&mut self, src: &str, scope: &ScopeRef, pos: Pos) -> R<Value> {
        let writing = std::mem::take(&mut self.writing);
        let v = self.expression_value(src, scope, pos);
        self.writing = writing;
        v
    }

    fn expression_value(&mut self, src: &str, scope: &ScopeRef, pos: Pos) -> R<Value> {
        let src = self.eval_text(src, scope, pos)?.to_py_str();
        let mut ctx = Ctx {
            eng: self,
            scope: scope.clone(),
            inner: None,
            pos,
            eval_args: false,
        };
        match expr::eval(src.trim(), &mut ctx) {
            Ok(v) => Ok(v),
            Err(msg) => match ctx.inner.take() {
                Some(e) => Err(e),
                None => Err(self.error(
                    ErrorKind::Expression,
                    format!("{msg} (in expression '${{{src}}}')"),
                    pos,
                )),
            },
        }
    }

    /// `$(command args)`.
    fn substitution(&mut self, inner: &str, scope: &ScopeRef, pos: Pos) -> R<String> {
        if inner == "cwd" {
            return Ok(std::env::current_dir()
                .map(|p| p.display().to_string())
                .unwrap_or_default());
        }
        if let Some(e) = inner.strip_prefix("eval ") {
            let mut ctx = Ctx {
                eng: self,
                scope: scope.clone(),
                inner: None,
                pos,
                eval_args: true,
            };
            return match expr::eval(e.trim(), &mut ctx) {
                Ok(v) => Ok(v.to_py_str()),
                Err(msg) => match ctx.inner.take() {
                    Some(e) => Err(e),
                    None => Err(self.error(
                        ErrorKind::Expression,
                        format!("{msg} (in '$({inner})')"),
                        pos,
                    )),
                },
            };
        }
        let words: Vec<&str> = inner.split(' ').filter(|w| !w.is_empty()).collect();
        let bad = |eng: &Engine, msg: String| eng.error(ErrorKind::Substitution, msg, pos);
        let Some((cmd, args)) = words.split_first() else {
            return Err(bad(self, "empty substitution '$()'".into()));
        };
        match *cmd {
            "arg" => match args {
                [name] => {
                    self.known_args.insert((*name).to_string());
                    self.args.get(*name).cloned().ok_or_else(|| {
                    bad(
                        self,
                        format!(
                            "undefined argument '{name}' in '$({inner})': give {name}:=VALUE or declare <xacro:arg name=\"{name}\" default=\"...\"/>"
                        ),
                    )
                    })
                }
                _ => Err(bad(self, format!("'$(arg NAME)' takes one name: '$({inner})'"))),
            },
            "env" => match args {
                [name] => std::env::var(name).map_err(|_| {
                    bad(self, format!("environment variable '{name}' is not set ('$({inner})')"))
                }),
                _ => Err(bad(self, format!("'$(env NAME)' takes one name: '$({inner})'"))),
            },
            "optenv" => match args.split_first() {
                Some((name, default)) => {
                    Ok(std::env::var(name).unwrap_or_else(|_| default.join(" ")))
                }
                None => Err(bad(self, "'$(optenv NAME [DEFAULT])' needs a name".into())),
            },
            "find" => match args {
                [pkg] => self.find_package(pkg).map_err(|why| bad(self, why)),
                _ => Err(bad(self, format!("'$(find PKG)' takes one package: '$({inner})'"))),
            },
            "dirname" => Ok(absolute(&self.current_dir()).display().to_string()),
            other => Err(bad(
                self,
                format!(
                    "unknown substitution command '{other}' in '$({inner})'; valid commands are find, env, optenv, dirname, arg, eval, cwd"
                ),
            )),
        }
    }

    fn find_package(&self, name: &str) -> Result<String, String> {
        if self.package_paths.is_empty() {
            return Err(format!(
                "package '{name}' not found: no package folders (give --package-path DIR, or set ROS_PACKAGE_PATH or AMENT_PREFIX_PATH)"
            ));
        }
        for dir in &self.package_paths {
            // Absolute, as ament's share directories are.
            let c = dir.join(name);
            if c.is_dir() {
                return Ok(absolute(&c).display().to_string());
            }
            if dir.file_name().is_some_and(|f| f == name) && dir.is_dir() {
                return Ok(absolute(dir).display().to_string());
            }
        }
        // As rospack finds packages: by the name in a package.xml below.
        for dir in &self.package_paths {
            if let Some(p) = crate::urdf::resources::crawled_package(dir, name) {
                return Ok(absolute(&p).display().to_string());
            }
        }
        let dirs: Vec<String> = self
            .package_paths
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        Err(format!(
            "package '{name}' not found in the package folders ({}), as a folder of that name or by a package.xml up to 6 levels below; add its parent folder with --package-path DIR",
            dirs.join(", ")
        ))
    }

    /// `get_boolean_value`.
    fn boolean(&self, v: &Value, text: &str, pos: Pos) -> R<bool> {
        let ok = match v {
            Value::Str(s) => match &**s {
                "true" | "True" => Some(true),
                "false" | "False" => Some(false),
                // As the reference's `bool(float(value))`: any number.
                s if !s.contains('_') => parse_py_float(s).map(|f| f != 0.0),
                _ => None,
            },
            v => Some(v.truthy()),
        };
        ok.ok_or_else(|| {
            self.error(
                ErrorKind::Condition,
                format!(
                    "condition \"{text}\" evaluated to \"{}\", which is not a boolean (true, false or a number)",
                    v.to_py_str()
                ),
                pos,
            )
        })
    }

    // ---- symbols -----------------------------------------------------------

    /// A symbol's value, evaluating a lazy one in the table that holds it.
    fn lookup(&mut self, scope: &ScopeRef, name: &str, pos: Pos) -> R<Option<Value>> {
        let Some(holder) = scope::holder(scope, name) else {
            return Ok(None);
        };
        let entry = holder.borrow().vars.get(name).cloned();
        match entry {
            Some(Entry::Value(v)) => Ok(Some(v)),
            Some(Entry::Block(_)) | None => Ok(None),
            Some(Entry::Lazy(text, at)) => {
                if holder.borrow().resolving.iter().any(|n| n == name) {
                    let chain = {
                        let h = holder.borrow();
                        let mut c = h.resolving.clone();
                        c.push(name.to_string());
                        c.join(" -> ")
                    };
                    return Err(self.error(
                        ErrorKind::Property,
                        format!("circular property definition: {chain} (or give the property lazy_eval=\"false\")"),
                        at,
                    ));
                }
                let _ = pos;
                holder.borrow_mut().resolving.push(name.to_string());
                let r = self.eval_text(&text, &holder, at);
                holder.borrow_mut().resolving.retain(|n| n != name);
                let v = literal(r?);
                holder
                    .borrow_mut()
                    .vars
                    .insert(name.to_string(), Entry::Value(v.clone()));
                Ok(Some(v))
            }
        }
    }

    fn block(&self, scope: &ScopeRef, name: &str) -> Option<Rc<Element>> {
        let holder = scope::holder(scope, name)?;
        let h = holder.borrow();
        match h.vars.get(name) {
            Some(Entry::Block(b)) => Some(b.clone()),
            _ => None,
        }
    }

    fn set(&mut self, table: &ScopeRef, name: &str, value: Value, lazy_pos: Option<Pos>, pos: Pos) {
        if is_global(name) {
            self.warn(
                format!(
                    "redefining global symbol: {name} (xacro expressions have a built-in of \
                     this name, which this definition hides; rename the property or parameter \
                     to keep it)"
                ),
                Some(pos),
            );
        }
        let entry = match (literal(value), lazy_pos) {
            (Value::Str(s), Some(at)) => Entry::Lazy(s.to_string(), at),
            (v, _) => Entry::Value(v),
        };
        table.borrow_mut().vars.insert(name.to_string(), entry);
    }

    // ---- the walk ----------------------------------------------------------

    fn check_attrs(
        &mut self,
        el: &Element,
        required: &[&str],
        optional: &[&str],
    ) -> R<Vec<Option<(String, Pos)>>> {
        let mut out = Vec::new();
        for r in required {
            match el.attr(r) {
                Some(a) => out.push(Some((a.value.clone(), a.pos))),
                None => {
                    return Err(self.error(
                        ErrorKind::Tag,
                        format!("<{}> lacks the attribute '{r}'", el.name),
                        el.pos,
                    ))
                }
            }
        }
        for o in optional {
            out.push(el.attr(o).map(|a| (a.value.clone(), a.pos)));
        }
        let extra: Vec<&str> = el
            .attrs
            .iter()
            .filter(|a| {
                !required.contains(&a.name.as_str())
                    && !optional.contains(&a.name.as_str())
                    && !a.name.starts_with("xmlns:")
            })
            .map(|a| a.name.as_str())
            .collect();
        if !extra.is_empty() {
            let msg = format!("{}: unknown attribute(s): {}", el.name, extra.join(", "));
            self.warn(msg, Some(el.pos));
        }
        Ok(out)
    }

    /// Counts produced text against the output bound, so that memory stays
    /// bounded before the output is written.
    fn produced(&mut self, n: usize, pos: Pos) -> R<()> {
        self.text_bytes += n;
        if self.text_bytes > self.options.max_output_bytes {
            return Err(self.error(
                ErrorKind::Limit,
                format!(
                    "the expansion produces more than {} bytes of text",
                    self.options.max_output_bytes
                ),
                pos,
            ));
        }
        Ok(())
    }

    fn grow(&mut self, n: usize, pos: Pos) -> R<()> {
        self.nodes += n;
        if self.nodes > self.options.max_nodes {
            return Err(self.error(
                ErrorKind::Limit,
                format!(
                    "the expansion has more than {} XML nodes (a macro that multiplies itself?)",
                    self.options.max_nodes
                ),
                pos,
            ));
        }
        Ok(())
    }

    fn eval_all(&mut self, el: &mut Element, macros: &MacrosRef, symbols: &ScopeRef) -> R<()> {
        el.attrs.retain(|a| !a.name.starts_with("xacro:"));
        for i in 0..el.attrs.len() {
            let (value, pos) = (el.attrs[i].value.clone(), el.attrs[i].pos);
            el.attrs[i].value = self.eval_output(&value, symbols, pos)?;
            self.produced(el.attrs[i].value.len(), pos)?;
        }
        el.remove_attr("xmlns:xacro");
        let children = std::mem::take(&mut el.children);
        let mut out: Vec<Node> = Vec::with_capacity(children.len());
        let mut eval_comments = false;
        let mut queue: std::collections::VecDeque<Node> = children.into();
        while let Some(node) = queue.pop_front() {
            match node {
                Node::Element(mut c) => {
                    eval_comments = false;
                    let name = c.name.clone();
                    match name.as_str() {
                        "xacro:insert_block" => {
                            let attrs = self.check_attrs(&c, &["name"], &[])?;
                            let (bname, _) = attrs[0].clone().unwrap_or_default();
                            let (block, content_only) =
                                if let Some(b) = self.block(symbols, &format!("**{bname}")) {
                                    (b, true)
                                } else if let Some(b) = self.block(symbols, &format!("*{bname}")) {
                                    (b, false)
                                } else {
                                    return Err(self.error(
                                        ErrorKind::Macro,
                                        format!("undefined block '{bname}'"),
                                        c.pos,
                                    ));
                                };
                            let mut b = (*block).clone();
                            self.grow(b.count(), c.pos)?;
                            self.eval_all(&mut b, macros, symbols)?;
                            if content_only {
                                out.extend(b.children);
                            } else {
                                out.push(Node::Element(b));
                            }
                        }
                        "xacro:include" => {
                            remove_previous_comments(&mut out);
                            self.include(&c, el, macros, symbols, &mut out)?;
                        }
                        "xacro:property" => {
                            remove_previous_comments(&mut out);
                            self.property(c, symbols)?;
                        }
                        "xacro:macro" => {
                            remove_previous_comments(&mut out);
                            self.define_macro(c, macros)?;
                        }
                        "xacro:arg" => {
                            let a = self.check_attrs(&c, &["name", "default"], &[])?;
                            let (n, _) = a[0].clone().unwrap_or_default();
                            let (d, dpos) = a[1].clone().unwrap_or_default();
                            self.known_args.insert(n.clone());
                            if !self.args.contains_key(&n) {
                                let v = self.eval_text(&d, symbols, dpos)?.to_py_str();
                                self.args.insert(n, v);
                            }
                            remove_previous_comments(&mut out);
                        }
                        "xacro:element" => {
                            let Some(a) = c.attr("xacro:name").cloned() else {
                                return Err(self.error(
                                    ErrorKind::Tag,
                                    "<xacro:element> lacks the attribute 'xacro:name'".into(),
                                    c.pos,
                                ));
                            };
                            let n = self.eval_text(&a.value, symbols, a.pos)?.to_py_str();
                            if n.is_empty() {
                                return Err(self.error(
                                    ErrorKind::Tag,
                                    "xacro:element: empty name".into(),
                                    a.pos,
                                ));
                            }
                            if !is_xml_name(&n) {
                                return Err(self.error(
                                    ErrorKind::Tag,
                                    format!("xacro:element: invalid element name '{n}'"),
                                    a.pos,
                                ));
                            }
                            c.remove_attr("xacro:name");
                            c.name = n;
                            queue.push_front(Node::Element(c));
                        }
                        "xacro:attribute" => {
                            let mut vals = Vec::new();
                            for k in ["name", "value"] {
                                let Some(a) = c.attr(k).cloned() else {
                                    return Err(self.error(
                                        ErrorKind::Tag,
                                        format!("<xacro:attribute> lacks the attribute '{k}'"),
                                        c.pos,
                                    ));
                                };
                                vals.push(self.eval_text(&a.value, symbols, a.pos)?.to_py_str());
                            }
                            if vals[0].is_empty() {
                                return Err(self.error(
                                    ErrorKind::Tag,
                                    "xacro:attribute: empty name".into(),
                                    c.pos,
                                ));
                            }
                            if !is_xml_name(&vals[0]) {
                                let at = c.attr("name").map_or(c.pos, |a| a.pos);
                                return Err(self.error(
                                    ErrorKind::Tag,
                                    format!(
                                        "xacro:attribute: invalid attribute name '{}'",
                                        vals[0]
                                    ),
                                    at,
                                ));
                            }
                            el.set_attr(&vals[0], vals[1].clone(), c.pos);
                        }
                        "xacro:if" | "xacro:unless" => {
                            remove_previous_comments(&mut out);
                            let a = self.check_attrs(&c, &["value"], &[])?;
                            let (cond, cpos) = a[0].clone().unwrap_or_default();
                            let v = self.eval_text(&cond, symbols, cpos)?;
                            let mut keep = self.boolean(&v, &cond, cpos)?;
                            if name == "xacro:unless" {
                                keep = !keep;
                            }
                            if keep {
                                // The condition's own attributes are not output.
                                c.attrs.clear();
                                self.eval_all(&mut c, macros, symbols)?;
                                out.extend(c.children);
                            }
                        }
                        _ if name.starts_with("xacro:") => {
                            remove_previous_comments(&mut out);
                            self.call(c, macros, symbols, el, &mut out)?;
                        }
                        _ => {
                            self.unprefixed(&c);
                            self.eval_all(&mut c, macros, symbols)?;
                            out.push(Node::Element(c));
                        }
                    }
                }
                Node::Text(t, pos) => {
                    let v = self.eval_output(&t, symbols, pos)?;
                    self.produced(v.len(), pos)?;
                    if !v.trim().is_empty() {
                        eval_comments = false;
                    }
                    out.push(Node::Text(v, pos));
                }
                Node::Comment(t) => {
                    if t.contains("xacro:eval-comments") {
                        eval_comments = !t.contains("xacro:eval-comments:off");
                    } else if eval_comments {
                        let v = self.eval_text(&t, symbols, el.pos)?.to_py_str();
                        out.push(Node::Comment(v));
                    } else {
                        out.push(Node::Comment(t));
                    }
                }
            }
        }
        el.children = out;
        Ok(())
    }

    /// Tags that were xacro's without a prefix long ago: ROS 2 xacro leaves
    /// them in the output; say so.
    fn unprefixed(&mut self, c: &Element) {
        let looks = match c.name.as_str() {
            "property" => {
                c.attr("name").is_some()
                    && (c.attr("value").is_some() || c.attr("default").is_some())
            }
            "macro" => c.attr("name").is_some() && c.attr("params").is_some(),
            "include" => {
                c.attr("filename").is_some()
                    && !c.children.iter().any(|n| matches!(n, Node::Element(_)))
            }
            "insert_block" => c.attr("name").is_some(),
            "if" | "unless" => c.attr("value").is_some(),
            "arg" => c.attr("name").is_some() && c.attr("default").is_some(),
            _ => false,
        };
        if looks {
            self.warn(
                format!(
                    "<{0}> without the 'xacro:' prefix is not a xacro tag (deprecated; ROS 2 xacro copies it to the output as it is): write <xacro:{0}>",
                    c.name
                ),
                Some(c.pos),
            );
        }
    }

    fn property(&mut self, c: Element, symbols: &ScopeRef) -> R<()> {
        let a = self.check_attrs(
            &c,
            &["name"],
            &["value", "default", "remove", "scope", "lazy_eval"],
        )?;
        let (name_text, npos) = a[0].clone().unwrap_or_default();
        let name = self.eval_text(&name_text, symbols, npos)?.to_py_str();
        if !is_identifier(&name) {
            return Err(self.error(
                ErrorKind::Property,
                format!("property names must be valid Python identifiers: '{name}'"),
                npos,
            ));
        }
        if name.starts_with("__") {
            return Err(self.error(
                ErrorKind::Property,
                format!("property names must not start with a double underscore: '{name}'"),
                npos,
            ));
        }
        let remove = match &a[3] {
            Some((t, p)) => {
                let v = self.eval_text(t, symbols, *p)?;
                self.boolean(&v, t, *p)?
            }
            None => false,
        };
        let mut value = a[1].clone();
        let default = a[2].clone();
        let scope_attr = a[4].clone().map(|(s, _)| s);
        if usize::from(value.is_some()) + usize::from(default.is_some()) + usize::from(remove) > 1 {
            return Err(self.error(
                ErrorKind::Property,
                format!("property '{name}': value, default and remove exclude each other"),
                c.pos,
            ));
        }
        if remove {
            // Removed from this table and every one above (globals stay).
            let mut s = Some(symbols.clone());
            while let Some(cur) = s {
                cur.borrow_mut().vars.remove(&name);
                s = cur.borrow().parent.clone();
            }
            return Ok(());
        }
        if let Some(d) = default {
            if scope_attr.is_some() {
                self.warn(
                    format!("{name}: default property value can only be defined on local scope"),
                    Some(c.pos),
                );
            }
            if scope::holder(symbols, &name).is_some() {
                return Ok(());
            }
            value = Some(d);
        }
        let lazy = match &a[5] {
            Some((t, p)) => {
                let v = self.eval_text(t, symbols, *p)?;
                self.boolean(&v, t, *p)?
            }
            None => true,
        };
        let (target, lazy) = match scope_attr.as_deref() {
            Some("global") => (scope::top(symbols), false),
            Some("parent") => {
                let parent = symbols.borrow().parent.clone();
                match parent {
                    None => {
                        self.warn(
                            format!("{name}: no parent scope at global scope"),
                            Some(c.pos),
                        );
                        return Ok(());
                    }
                    Some(mut p) => {
                        if !symbols.borrow().namespace {
                            loop {
                                let next = {
                                    let b = p.borrow();
                                    if b.namespace {
                                        b.parent.clone()
                                    } else {
                                        None
                                    }
                                };
                                match next {
                                    Some(n) => p = n,
                                    None => break,
                                }
                            }
                        }
                        (p, false)
                    }
                }
            }
            _ => (symbols.clone(), lazy),
        };
        match value {
            None => {
                let key = format!("**{name}");
                let body = Rc::new(c);
                target.borrow_mut().vars.insert(key, Entry::Block(body));
            }
            Some((text, vpos)) => {
                if lazy {
                    self.set(&target, &name, Value::str(&text), Some(vpos), vpos);
                } else {
                    let v = self.eval_text(&text, symbols, vpos)?;
                    self.set(&target, &name, v, None, vpos);
                }
            }
        }
        Ok(())
    }

    fn define_macro(&mut self, c: Element, macros: &MacrosRef) -> R<()> {
        let a = self.check_attrs(&c, &["name"], &["params"])?;
        let (mut name, npos) = a[0].clone().unwrap_or_default();
        if name == "call" {
            return Err(self.error(
                ErrorKind::Macro,
                "invalid use of macro name 'call'".into(),
                npos,
            ));
        }
        if name.contains('.') {
            return Err(self.error(
                ErrorKind::Macro,
                format!("macro names must not contain '.' (reserved for namespaces): '{name}'"),
                npos,
            ));
        }
        if let Some(n) = name.strip_prefix("xacro:") {
            self.warn(
                format!("macro names must not contain prefix 'xacro:': {name}"),
                Some(npos),
            );
            name = n.to_string();
        }
        let mut params = Vec::new();
        let mut defaults = HashMap::new();
        let mut rest = a[1].clone().map(|(p, _)| p).unwrap_or_default();
        while !rest.trim().is_empty() {
            let (p, d, r) = parse_macro_arg(&rest);
            if let Some(d) = d {
                defaults.insert(p.clone(), d);
            }
            params.push(p);
            rest = r;
        }
        let m = Macro {
            name: name.clone(),
            params,
            defaults,
            body: Rc::new(c),
        };
        macros
            .borrow_mut()
            .map
            .insert(name, MacroEntry::Macro(Rc::new(m)));
        Ok(())
    }

    fn call(
        &mut self,
        mut c: Element,
        macros: &MacrosRef,
        symbols: &ScopeRef,
        parent: &mut Element,
        out: &mut Vec<Node>,
    ) -> R<()> {
        let mut full = c.name["xacro:".len()..].to_string();
        if full == "call" {
            let Some(a) = c.attr("macro").cloned() else {
                return Err(self.error(
                    ErrorKind::Tag,
                    "<xacro:call> lacks the attribute 'macro'".into(),
                    c.pos,
                ));
            };
            full = self.eval_text(&a.value, symbols, a.pos)?.to_py_str();
            c.remove_attr("macro");
        }
        let Some((m, ns_symbols)) = self.resolve_macro(&full, macros, symbols) else {
            return Err(self.error(
                ErrorKind::Macro,
                format!("unknown macro name: xacro:{full} (define it with <xacro:macro name=\"{full}\" ...> before use, or include the file that does)"),
                c.pos,
            ));
        };
        if self.macro_depth >= self.options.max_macro_depth {
            return Err(self.error(
                ErrorKind::Limit,
                format!(
                    "macro calls nested deeper than {} (macro '{}' calls itself without end?)",
                    self.options.max_macro_depth, m.name
                ),
                c.pos,
            ));
        }
        let frame = Frame::Macro {
            name: m.name.clone(),
            call: self.location(c.pos),
        };
        let scoped = Scope::child(Some(ns_symbols), false);
        let scoped_macros = Macros::child(Some(macros_of(&full, macros)));
        let mut params = m.params.clone();
        self.frames.push((frame, true));
        self.macro_depth += 1;
        let r = (|| -> R<()> {
            for a in c.attrs.clone() {
                if a.name.starts_with("xmlns") {
                    continue;
                }
                let Some(k) = params.iter().position(|p| *p == a.name) else {
                    return Err(self.error(
                        ErrorKind::Macro,
                        format!(
                            "invalid parameter \"{}\" of macro '{}' (its parameters: {})",
                            a.name,
                            m.name,
                            m.params.join(" ")
                        ),
                        a.pos,
                    ));
                };
                params.remove(k);
                let v = self.eval_text(&a.value, symbols, a.pos)?;
                self.set(&scoped, &a.name, v, None, a.pos);
                c.set_attr(&a.name, String::new(), a.pos);
            }
            // Blocks are evaluated in the caller's scope first.
            self.frames.pop();
            let r = self.eval_all(&mut c, macros, symbols);
            let frame = Frame::Macro {
                name: m.name.clone(),
                call: self.location(c.pos),
            };
            self.frames.push((frame, true));
            r?;
            let mut blocks = c.children.iter().filter_map(|n| match n {
                Node::Element(e) => Some(e),
                _ => None,
            });
            for p in params.clone() {
                if p.starts_with('*') {
                    let Some(b) = blocks.next() else {
                        return Err(self.error(
                            ErrorKind::Macro,
                            format!(
                                "not enough blocks: macro '{}' takes {}",
                                m.name,
                                block_params(&m)
                            ),
                            c.pos,
                        ));
                    };
                    scoped
                        .borrow_mut()
                        .vars
                        .insert(p.clone(), Entry::Block(Rc::new(b.clone())));
                    params.retain(|q| *q != p);
                }
            }
            if let Some(b) = blocks.next() {
                return Err(self.error(
                    ErrorKind::Macro,
                    format!(
                        "unused block \"{}\" (macro '{}' takes {})",
                        b.name,
                        m.name,
                        block_params(&m)
                    ),
                    b.pos,
                ));
            }
            for p in params.clone() {
                if p.starts_with('*') {
                    continue;
                }
                let Some((forward, default)) = m.defaults.get(&p).cloned() else {
                    continue;
                };
                let v = if forward {
                    match self.lookup(symbols, &p, c.pos)? {
                        Some(v) => v,
                        None => match &default {
                            Some(d) => self.eval_text(d, symbols, c.pos)?,
                            None => {
                                return Err(self.error(
                                    ErrorKind::Macro,
                                    format!("undefined property to forward: {p} (parameter '{p}^' of macro '{}')", m.name),
                                    c.pos,
                                ))
                            }
                        },
                    }
                } else {
                    self.eval_text(default.as_deref().unwrap_or(""), symbols, c.pos)?
                };
                self.set(&scoped, &p, v, None, c.pos);
                params.retain(|q| *q != p);
            }
            if !params.is_empty() {
                return Err(self.error(
                    ErrorKind::Macro,
                    format!(
                        "undefined parameters [{}] of macro '{}': give them as attributes of the call",
                        params.join(","),
                        m.name
                    ),
                    c.pos,
                ));
            }
            let mut body = (*m.body).clone();
            self.grow(body.count(), c.pos)?;
            // The macro element's own attributes (name, params) are not output.
            body.attrs.retain(|a| a.name.starts_with("xmlns:"));
            self.eval_all(&mut body, &scoped_macros, &scoped)?;
            for a in &body.attrs {
                import_namespace(parent, a);
            }
            let ctx = self.context(c.pos)?;
            dom::stamp(&mut body.children, ctx);
            out.extend(body.children);
            Ok(())
        })();
        self.macro_depth -= 1;
        self.frames.pop();
        r
    }

    fn resolve_macro(
        &self,
        full: &str,
        macros: &MacrosRef,
        symbols: &ScopeRef,
    ) -> Option<(Rc<Macro>, ScopeRef)> {
        if let Some(MacroEntry::Macro(m)) = scope::lookup_macro(macros, full) {
            return Some((m, symbols.clone()));
        }
        let mut parts: Vec<&str> = full.split('.').collect();
        let name = parts.pop()?;
        if parts.is_empty() {
            return None;
        }
        let mut ms = macros.clone();
        let mut ss = symbols.clone();
        for ns in parts {
            let MacroEntry::Namespace(next) = scope::lookup_macro(&ms, ns)? else {
                return None;
            };
            ms = next;
            let holder = scope::holder(&ss, ns)?;
            let v = holder.borrow().vars.get(ns).cloned();
            let Some(Entry::Value(Value::Namespace(s))) = v else {
                return None;
            };
            ss = s;
        }
        match scope::lookup_macro(&ms, name)? {
            MacroEntry::Macro(m) => Some((m, ss)),
            MacroEntry::Namespace(_) => None,
        }
    }

    fn include(
        &mut self,
        c: &Element,
        parent: &mut Element,
        macros: &MacrosRef,
        symbols: &ScopeRef,
        out: &mut Vec<Node>,
    ) -> R<()> {
        let a = self.check_attrs(c, &["filename"], &["ns", "optional"])?;
        let (spec, spos) = a[0].clone().unwrap_or_default();
        let (ns_macros, ns_symbols) = match &a[1] {
            Some((ns, p)) if !ns.is_empty() => {
                let ns = self.eval_text(ns, symbols, *p)?.to_py_str();
                let m = Macros::child(None);
                let s = Scope::child(Some(symbols.clone()), true);
                macros
                    .borrow_mut()
                    .map
                    .insert(ns.clone(), MacroEntry::Namespace(m.clone()));
                symbols
                    .borrow_mut()
                    .vars
                    .insert(ns, Entry::Value(Value::Namespace(s.clone())));
                (m, s)
            }
            _ => (macros.clone(), symbols.clone()),
        };
        let optional = match &a[2] {
            Some((t, p)) => self.boolean(&Value::str(t), t, *p)?,
            None => false,
        };
        if c.children.iter().any(|n| matches!(n, Node::Element(_))) {
            self.warn(
                "child elements of a <xacro:include> tag are ignored".into(),
                Some(c.pos),
            );
        }
        let spec = self.eval_text(&spec, symbols, spos)?.to_py_str();
        let path = {
            let p = PathBuf::from(&spec);
            if p.is_absolute() {
                p
            } else {
                self.current_dir().join(p)
            }
        };
        let files = if spec.contains(['*', '?', '[']) {
            let found = glob(&path);
            if found.is_empty() {
                self.warn(
                    format!(
                        "include tag's filename spec \"{}\" matched no files",
                        path.display()
                    ),
                    Some(c.pos),
                );
            }
            found
        } else {
            vec![path]
        };
        for file in files {
            if self.file_stack.len() > self.options.max_include_depth {
                return Err(self.error(
                    ErrorKind::Limit,
                    format!(
                        "includes nested deeper than {} (a file that includes itself?)",
                        self.options.max_include_depth
                    ),
                    c.pos,
                ));
            }
            let text = match crate::files::read_text_bounded(&file, super::MAX_FILE_BYTES) {
                Ok(t) => t,
                Err(_) if optional => continue,
                Err(e) => {
                    return Err(self.error(
                        ErrorKind::Io,
                        format!("cannot read included file '{}': {e}", file.display()),
                        spos,
                    ))
                }
            };
            let idx = self.add_file(&file, text);
            let frame = Frame::Include {
                file: file.display().to_string(),
                include: self.location(c.pos),
            };
            self.frames.push((frame, false));
            self.file_stack.push(idx);
            let r = (|| -> R<Element> {
                let mut root = self.parse(idx)?;
                self.grow(root.count(), c.pos)?;
                self.eval_all(&mut root, &ns_macros, &ns_symbols)?;
                let ctx = self.context(c.pos)?;
                dom::stamp(&mut root.children, ctx);
                Ok(root)
            })();
            self.file_stack.pop();
            self.frames.pop();
            let root = r?;
            for a in &root.attrs {
                import_namespace(parent, a);
            }
            out.extend(root.children);
        }
        Ok(())
    }

    fn load_yaml(&mut self, file: &str, pos: Pos) -> Result<Value, XacroError> {
        let p = PathBuf::from(file);
        let path = if p.is_absolute() {
            p
        } else {
            self.current_dir().join(p)
        };
        let text = crate::files::read_text_bounded(&path, super::MAX_FILE_BYTES).map_err(|e| {
            self.error(
                ErrorKind::Io,
                format!("xacro.load_yaml: cannot read '{}': {e}", path.display()),
                pos,
            )
        })?;
        self.files.push(FileInfo {
            path: path.clone(),
            name: path.display().to_string(),
            text: String::new(),
        });
        let y: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).map_err(|e| {
            self.error(
                ErrorKind::Yaml,
                format!("xacro.load_yaml('{}'): {e}", path.display()),
                pos,
            )
        })?;
        yaml_value(&y).map_err(|m| {
            self.error(
                ErrorKind::Yaml,
                format!("xacro.load_yaml('{}'): {m}", path.display()),
                pos,
            )
        })
    }
}

/// Line, column and line text of byte `offset` of `text`.
fn locate(name: &str, text: &str, offset: usize) -> Location {
    let mut off = offset.min(text.len());
    // Offsets inside decoded values may fall inside a character.
    while !text.is_char_boundary(off) {
        off -= 1;
    }
    let before = &text[..off];
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    let line_end = text[off..].find('\n').map_or(text.len(), |k| off + k);
    let column = text[line_start..off].chars().count() + 1;
    let (source_line, excerpt_column) =
        crate::diagnostic::excerpt(text[line_start..line_end].trim_end_matches('\r'), column);
    Location {
        file: name.to_string(),
        offset: off,
        line: before.matches('\n').count() + 1,
        column,
        source_line,
        excerpt_column,
    }
}

fn block_params(m: &Macro) -> String {
    let b: Vec<&str> = m
        .params
        .iter()
        .filter(|p| p.starts_with('*'))
        .map(String::as_str)
        .collect();
    if b.is_empty() {
        "no blocks".into()
    } else {
        b.join(" ")
    }
}

/// The macro table a namespaced macro's body sees: its namespace's.
fn macros_of(full: &str, macros: &MacrosRef) -> MacrosRef {
    if scope::lookup_macro(macros, full).is_some() {
        return macros.clone();
    }
    let parts: Vec<&str> = full.split('.').collect();
    let mut ms = macros.clone();
    for ns in &parts[..parts.len().saturating_sub(1)] {
        match scope::lookup_macro(&ms, ns) {
            Some(MacroEntry::Namespace(n)) => ms = n,
            _ => return macros.clone(),
        }
    }
    ms
}

fn import_namespace(parent: &mut Element, a: &dom::Attr) {
    if a.name.starts_with("xmlns:") && parent.attr(&a.name).is_none() {
        parent.set_attr(&a.name, a.value.clone(), a.pos);
    }
}

/// `remove_previous_comments`: comments right before a xacro tag (a lone
/// line break between them allowed) describe it and go with it.
fn remove_previous_comments(out: &mut Vec<Node>) {
    let mut k = out.len();
    loop {
        if k > 0 {
            if let Node::Text(t, _) = &out[k - 1] {
                if t.trim().is_empty() && t.matches('\n').count() <= 1 {
                    k -= 1;
                }
            }
        }
        if k > 0 && matches!(out[k - 1], Node::Comment(_)) {
            out.remove(k - 1);
            k -= 1;
        } else {
            return;
        }
    }
}

/// `Table._eval_literal`: a quoted string loses its quotes; numbers and
/// booleans written as text become numbers and booleans.
fn literal(v: Value) -> Value {
    let Value::Str(s) = &v else { return v };
    if s.len() >= 2 && s.starts_with('\'') && s.ends_with('\'') {
        return Value::str(&s[1..s.len() - 1]);
    }
    if s.contains('_') {
        return v;
    }
    if let Some(i) = parse_py_int(s) {
        return Value::Int(i);
    }
    if let Some(f) = parse_py_float(s) {
        return Value::Float(f);
    }
    match &**s {
        "true" | "True" => Value::Bool(true),
        "false" | "False" => Value::Bool(false),
        _ => v,
    }
}

/// Python identifiers that are not keywords (nor True/False/None).
fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_alphabetic() || f == '_')
        && c.all(|x| x.is_alphanumeric() || x == '_')
        && !expr::KEYWORDS.contains(&s)
}

fn is_global(name: &str) -> bool {
    matches!(
        name,
        "list"
            | "dict"
            | "map"
            | "len"
            | "str"
            | "float"
            | "int"
            | "bool"
            | "True"
            | "False"
            | "min"
            | "max"
            | "round"
            | "sorted"
            | "range"
            | "python"
            | "math"
            | "xacro"
            | "load_yaml"
            | "abs_filename"
            | "dotify"
            | "pi"
            | "e"
            | "tau"
            | "inf"
            | "nan"
            | "sin"
            | "cos"
            | "tan"
            | "sqrt"
            | "radians"
            | "degrees"
            | "pow"
            | "exp"
            | "log"
    )
}

fn absolute(p: &Path) -> PathBuf {
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| p.to_path_buf(), |d| d.join(p))
    }
}

/// `parse_macro_arg`: `name`, `name:=default`, `name=default`, `name:=^`,
/// `name:=^|default`; defaults may be `${...}`, `$(...)` or quoted text.
/// Returns (name, (forward, default), rest).
#[allow(clippy::type_complexity)]
fn parse_macro_arg(s: &str) -> (String, Option<(bool, Option<String>)>, String) {
    let t = s.trim_start();
    let name_len = t
        .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
        .unwrap_or(t.len());
    let after = t[name_len..].trim_start();
    let after = after.strip_prefix(':').unwrap_or(after);
    if name_len > 0 {
        if let Some(d) = after.strip_prefix('=') {
            let d = d.trim_start();
            let (forward, d) = match d.strip_prefix('^') {
                Some(r) => (true, r.strip_prefix('|').unwrap_or(r)),
                None => (false, d),
            };
            if let Some(n) = default_len(d) {
                let default = &d[..n];
                let rest = d[n..].trim_start();
                let rest = rest.split('\n').next().unwrap_or("");
                let default = (!default.is_empty()).then(|| default.to_string());
                return (
                    t[..name_len].to_string(),
                    Some((forward, default)),
                    rest.to_string(),
                );
            }
        }
    }
    let mut it = t.splitn(2, char::is_whitespace);
    let name = it.next().unwrap_or("").to_string();
    (name, None, it.next().unwrap_or("").to_string())
}

/// Length of a default value at the start of `d` that is followed by
/// whitespace or the end.
fn default_len(d: &str) -> Option<usize> {
    let ends = |n: usize| d[n..].is_empty() || d[n..].starts_with(char::is_whitespace);
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if d.starts_with(open) {
            let line = d.split('\n').next().unwrap_or(d);
            for (k, ch) in line.char_indices().skip(2) {
                if ch == close && ends(k + 1) {
                    return Some(k + 1);
                }
            }
        }
    }
    // Quoted pieces and unquoted runs, one after another.
    let b = d.as_bytes();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            q @ (b'\'' | b'"') => match d[i + 1..].find(q as char) {
                Some(k) if !d[i + 1..i + 1 + k].contains('\n') => i += k + 2,
                _ => break,
            },
            c if c.is_ascii_whitespace() => break,
            _ => i += 1,
        }
    }
    if ends(i) {
        Some(i)
    } else if ends(0) {
        Some(0)
    } else {
        None
    }
}

/// Files matching `pattern` (wildcards `*`, `?`, `[...]` in any component),
/// sorted.
fn glob(pattern: &Path) -> Vec<PathBuf> {
    let mut current = vec![PathBuf::new()];
    for comp in pattern.components() {
        let s = comp.as_os_str().to_string_lossy().to_string();
        let mut next = Vec::new();
        for base in &current {
            if s.contains(['*', '?', '[']) {
                let dir = if base.as_os_str().is_empty() {
                    PathBuf::from(".")
                } else {
                    base.clone()
                };
                if let Ok(rd) = std::fs::read_dir(&dir) {
                    for e in rd.flatten() {
                        let n = e.file_name().to_string_lossy().to_string();
                        if !n.starts_with('.') && wildcard(&s, &n) {
                            next.push(base.join(n));
                        }
                    }
                }
            } else {
                next.push(base.join(&s));
            }
        }
        current = next;
    }
    let mut out: Vec<PathBuf> = current.into_iter().filter(|p| p.is_file()).collect();
    out.sort();
    out
}

fn wildcard(p: &str, s: &str) -> bool {
    let p: Vec<char> = p.chars().collect();
    let s: Vec<char> = s.chars().collect();
    fn go(p: &[char], s: &[char]) -> bool {
        match p.first() {
            None => s.is_empty(),
            Some('*') => (0..=s.len()).any(|k| go(&p[1..], &s[k..])),
            Some('?') => !s.is_empty() && go(&p[1..], &s[1..]),
            Some('[') => {
                let Some(end) = p.iter().position(|c| *c == ']') else {
                    return s.first() == Some(&'[') && go(&p[1..], &s[1..]);
                };
                let Some(c) = s.first() else { return false };
                let set = &p[1..end];
                let (neg, set) = match set.first() {
                    Some('!') => (true, &set[1..]),
                    _ => (false, set),
                };
                let mut hit = false;
                let mut k = 0;
                while k < set.len() {
                    if k + 2 < set.len() && set[k + 1] == '-' {
                        hit |= set[k] <= *c && *c <= set[k + 2];
                        k += 3;
                    } else {
                        hit |= set[k] == *c;
                        k += 1;
                    }
                }
                hit != neg && go(&p[end + 1..], &s[1..])
            }
            Some(c) => s.first() == Some(c) && go(&p[1..], &s[1..]),
        }
    }
    go(&p, &s)
}

fn yaml_value(y: &serde_yaml_ng::Value) -> Result<Value, String> {
    use serde_yaml_ng::Value as Y;
    Ok(match y {
        Y::Null => Value::None,
        Y::Bool(b) => Value::Bool(*b),
        Y::Number(n) => match n.as_i64() {
            Some(i) => Value::Int(i),
            None => Value::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        Y::String(s) => Value::str(s),
        Y::Sequence(s) => Value::List(Rc::new(s.iter().map(yaml_value).collect::<Result<_, _>>()?)),
        Y::Mapping(m) => Value::Dict(Rc::new(
            m.iter()
                .map(|(k, v)| Ok((yaml_value(k)?, yaml_value(v)?)))
                .collect::<Result<_, String>>()?,
        )),
        Y::Tagged(t) => {
            let tag = t.tag.to_string();
            let factor = match tag.trim_start_matches('!') {
                "radians" | "meters" => 1.0,
                "degrees" => std::f64::consts::PI / 180.0,
                "millimeters" => 0.001,
                "foot" => 0.3048,
                "inches" => 0.0254,
                _ => return Err(format!("unknown YAML tag '{tag}'")),
            };
            let x = match &t.value {
                Y::Number(n) => n.as_f64().unwrap_or(f64::NAN),
                Y::String(s) => {
                    // Unit values may be expressions (`!degrees 90/2`).
                    let mut h = Plain;
                    expr::eval(s, &mut h)?
                        .as_f64()
                        .ok_or_else(|| format!("'{tag} {s}' is not a number"))?
                }
                _ => return Err(format!("'{tag}' takes a number")),
            };
            Value::Float(x * factor)
        }
    })
}

/// A host with no symbols (for YAML unit expressions).
struct Plain;
impl Host for Plain {
    fn lookup(&mut self, _: &str) -> Result<Option<Value>, String> {
        Ok(None)
    }
    fn lookup_in(&mut self, _: &ScopeRef, _: &str) -> Result<Option<Value>, String> {
        Ok(None)
    }
    fn xacro_call(&mut self, name: &str, _: &[Value]) -> Result<Value, String> {
        Err(format!("xacro.{name}() is not available here"))
    }
}

/// The interpreter's view of the engine while it evaluates one expression.
struct Ctx<'a> {
    eng: &'a mut Engine,
    scope: ScopeRef,
    /// An error met inside (a lazy property), reported as it is.
    inner: Option<XacroError>,
    pos: Pos,
    /// `$(eval ...)`: names are arguments, plus arg(), env(), find(), ...
    eval_args: bool,
}

const FAILED: &str = "\u{0}";

impl Ctx<'_> {
    fn keep(&mut self, e: XacroError) -> String {
        self.inner = Some(e);
        FAILED.into()
    }
}

impl Host for Ctx<'_> {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, String> {
        if self.eval_args {
            return Ok(match name {
                "true" | "True" => Some(Value::Bool(true)),
                "false" | "False" => Some(Value::Bool(false)),
                "arg" | "env" | "optenv" | "find" | "dirname" => Some(Value::Func(match name {
                    "arg" => "xacro.$arg",
                    "env" => "xacro.$env",
                    "optenv" => "xacro.$optenv",
                    "find" => "xacro.$find",
                    _ => "xacro.$dirname",
                })),
                _ => self.eng.args.get(name).map(|v| auto_value(v)),
            });
        }
        let scope = self.scope.clone();
        self.eng
            .lookup(&scope, name, self.pos)
            .map_err(|e| self.keep(e))
    }

    fn lookup_in(&mut self, ns: &ScopeRef, name: &str) -> Result<Option<Value>, String> {
        self.eng
            .lookup(ns, name, self.pos)
            .map_err(|e| self.keep(e))
    }

    fn xacro_call(&mut self, name: &str, args: &[Value]) -> Result<Value, String> {
        let s = |i: usize| -> Result<String, String> {
            match args.get(i) {
                Some(v) => Ok(v.to_py_str()),
                None => Err(format!("{name}() missing an argument")),
            }
        };
        let pos = self.pos;
        match name {
            "load_yaml" => {
                let f = s(0)?;
                self.eng.load_yaml(&f, pos).map_err(|e| self.keep(e))
            }
            "abs_filename" => {
                let f = s(0)?;
                let p = PathBuf::from(&f);
                Ok(Value::str(
                    &if p.is_absolute() {
                        p
                    } else {
                        self.eng.current_dir().join(p)
                    }
                    .display()
                    .to_string(),
                ))
            }
            "arg" | "$arg" => {
                let n = s(0)?;
                self.eng.known_args.insert(n.clone());
                match self.eng.args.get(&n) {
                    Some(v) if name == "$arg" => Ok(auto_value(v)),
                    Some(v) => Ok(Value::str(v)),
                    None => Err(format!("undefined argument '{n}'")),
                }
            }
            "$env" => {
                let n = s(0)?;
                std::env::var(&n)
                    .map(|v| Value::str(&v))
                    .map_err(|_| format!("environment variable '{n}' is not set"))
            }
            "$optenv" => {
                let n = s(0)?;
                Ok(Value::str(&std::env::var(&n).unwrap_or(
                    match args.get(1) {
                        Some(v) => v.to_py_str(),
                        None => String::new(),
                    },
                )))
            }
            "$find" => {
                let n = s(0)?;
                self.eng.find_package(&n).map(|p| Value::str(&p))
            }
            "$dirname" => Ok(Value::str(
                &absolute(&self.eng.current_dir()).display().to_string(),
            )),
            "message" | "warning" | "error" | "print_location" => {
                let text: Vec<String> = args.iter().map(Value::to_py_str).collect();
                let t = text.join(" ");
                if name != "print_location" {
                    self.eng.warn(format!("xacro.{name}: {t}"), Some(pos));
                }
                Ok(Value::str(""))
            }
            "fatal" => {
                let text: Vec<String> = args.iter().map(Value::to_py_str).collect();
                let e = self.eng.error(
                    ErrorKind::Fatal,
                    format!("xacro.fatal: {}", text.join(" ")),
                    pos,
                );
                Err(self.keep(e))
            }
            _ => Err(format!("xacro.{name}() is not supported")),
        }
    }
}

/// roslaunch's `convert_value(value, 'auto')`.
fn auto_value(v: &str) -> Value {
    if v.contains('.') {
        if let Some(f) = parse_py_float(v) {
            return Value::Float(f);
        }
    } else if let Some(i) = parse_py_int(v) {
        return Value::Int(i);
    }
    match v.to_ascii_lowercase().as_str() {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        _ => Value::str(v),
    }
}

/// Whether `s` is an XML name (XML 1.0: a letter, `_` or `:`, then
/// letters, digits, `-`, `.`, `_`, `:`; characters beyond ASCII are
/// taken as letters), as ROS xacro checks the names `xacro:element` and
/// `xacro:attribute` compute.
fn is_xml_name(s: &str) -> bool {
    let mut chars = s.chars();
    let start = |c: char| c.is_ascii_alphabetic() || c == '_' || c == ':' || !c.is_ascii();
    chars.next().is_some_and(start)
        && chars.all(|c| start(c) || c.is_ascii_digit() || c == '-' || c == '.')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn macro_params_parse_as_xacro_does() {
        let all = |s: &str| {
            let mut out = Vec::new();
            let mut rest = s.to_string();
            while !rest.trim().is_empty() {
                let (p, d, r) = parse_macro_arg(&rest);
                out.push(format!("{p}{d:?}"));
                rest = r;
            }
            out.join(" ")
        };
        // The reference's parse_macro_arg splits these the same way.
        assert_eq!(all("a b:=1 *c"), "aNone bSome((false, Some(\"1\"))) *cNone");
        assert_eq!(
            all("a:=^ b:=^|2"),
            "aSome((true, None)) bSome((true, Some(\"2\")))"
        );
        assert_eq!(
            all("a:='x y' b=${1 + 2}"),
            "aSome((false, Some(\"'x y'\"))) bSome((false, Some(\"${1 + 2}\")))"
        );
        assert_eq!(all("a:=${x}y c"), "aSome((false, Some(\"${x}y\"))) cNone");
    }

    #[test]
    fn globs_match_like_fnmatch() {
        assert!(wildcard("*.xacro", "arm.xacro"));
        assert!(wildcard("a?[0-9]", "ab7"));
        assert!(!wildcard("a[!0-9]", "a7"));
    }
}
