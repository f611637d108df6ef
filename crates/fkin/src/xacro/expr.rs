//! `${...}` and `$(eval ...)` expressions: an interpreter of the Python
//! subset xacro documents use — literals, lists, tuples, dicts, arithmetic,
//! comparisons, `and`/`or`/`not`, `a if c else b`, indexing and slicing,
//! attribute access, calls of a fixed set of built-ins (`math.*`, `len`,
//! `xacro.load_yaml`, ...). Nothing else runs: no imports, no attribute
//! walks into interpreter internals, no names starting with `__`.

use std::rc::Rc;

use super::value::{parse_py_float, parse_py_int, Module, Value};

/// Deepest nesting of an expression.
const MAX_DEPTH: usize = 64;
/// Longest string or list an expression may build.
pub const MAX_LEN: usize = 1 << 24;

/// What the interpreter asks its caller for.
pub trait Host {
    /// The value of a symbol visible here, if any.
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, String>;
    /// The value of `name` in an include namespace.
    fn lookup_in(
        &mut self,
        ns: &super::scope::ScopeRef,
        name: &str,
    ) -> Result<Option<Value>, String>;
    /// Calls an `xacro.*` function that touches the outside (files,
    /// arguments, messages).
    fn xacro_call(&mut self, name: &str, args: &[Value]) -> Result<Value, String>;
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Value),
    Str(String),
    Name(String),
    Op(&'static str),
}

impl PartialEq for Value {
    fn eq(&self, other: &Self) -> bool {
        self.py_eq(other)
    }
}

const OPS: [&str; 33] = [
    "**=", "//", "**", "==", "!=", "<=", ">=", "<<", ">>", "(", ")", "[", "]", "{", "}", ",", ":",
    ".", "+", "-", "*", "/", "%", "<", ">", "~", "&", "|", "^", "=", ";", "@", "!",
];

fn lex(s: &str) -> Result<Vec<Tok>, String> {
    let b = s.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let start = i;
            if c == b'0' && matches!(b.get(i + 1), Some(b'x' | b'X' | b'o' | b'O' | b'b' | b'B')) {
                let radix = match b[i + 1] {
                    b'x' | b'X' => 16,
                    b'o' | b'O' => 8,
                    _ => 2,
                };
                i += 2;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                let digits: String = s[start + 2..i].chars().filter(|c| *c != '_').collect();
                let v = i64::from_str_radix(&digits, radix)
                    .map_err(|_| format!("invalid number literal '{}'", &s[start..i]))?;
                out.push(Tok::Num(Value::Int(v)));
                continue;
            }
            let mut float = false;
            while i < b.len() {
                match b[i] {
                    b'0'..=b'9' | b'_' => i += 1,
                    b'.' if !float => {
                        float = true;
                        i += 1;
                    }
                    b'e' | b'E' => {
                        float = true;
                        i += 1;
                        if matches!(b.get(i), Some(b'+' | b'-')) {
                            i += 1;
                        }
                    }
                    _ => break,
                }
            }
            let text: String = s[start..i].chars().filter(|c| *c != '_').collect();
            if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
                return Err(format!("invalid syntax near '{}'", &s[start..]));
            }
            let v = if float {
                Value::Float(
                    text.parse()
                        .map_err(|_| format!("invalid number literal '{text}'"))?,
                )
            } else {
                match text.parse::<i64>() {
                    Ok(v) => Value::Int(v),
                    Err(_) => return Err(format!("integer literal '{text}' is too large")),
                }
            };
            out.push(Tok::Num(v));
            continue;
        }
        if c.is_ascii_alphabetic() || c == b'_' || c >= 0x80 {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] >= 0x80) {
                i += 1;
            }
            let word = &s[start..i];
            let raw = matches!(word, "r" | "R");
            if (raw || matches!(word, "u" | "U")) && matches!(b.get(i), Some(b'\'' | b'"')) {
                let (t, n) = string_lit(&s[i..], raw)?;
                out.push(Tok::Str(t));
                i += n;
                continue;
            }
            out.push(Tok::Name(word.to_string()));
            continue;
        }
        if c == b'\'' || c == b'"' {
            let (t, n) = string_lit(&s[i..], false)?;
            out.push(Tok::Str(t));
            i += n;
            continue;
        }
        match OPS.iter().find(|op| s[i..].starts_with(**op)) {
            Some(op) => {
                out.push(Tok::Op(op));
                i += op.len();
            }
            None => {
                let ch = s[i..].chars().next().unwrap_or('?');
                return Err(format!("invalid character '{ch}' in expression"));
            }
        }
    }
    Ok(out)
}

/// A quoted string at the start of `s`: its value and length.
fn string_lit(s: &str, raw: bool) -> Result<(String, usize), String> {
    let q = s.as_bytes()[0];
    let mut out = String::new();
    let mut chars = s.char_indices().skip(1);
    while let Some((i, c)) = chars.next() {
        if c as u32 == u32::from(q) {
            return Ok((out, i + 1));
        }
        if c == '\\' {
            let Some((_, e)) = chars.next() else { break };
            if raw {
                out.push('\\');
                out.push(e);
                continue;
            }
            match e {
                'n' => out.push('\n'),
                't' => out.push('\t'),
                'r' => out.push('\r'),
                '0' => out.push('\0'),
                '\\' => out.push('\\'),
                '\'' => out.push('\''),
                '"' => out.push('"'),
                'x' => {
                    let h: String = (0..2)
                        .filter_map(|_| chars.next().map(|(_, c)| c))
                        .collect();
                    let v = u32::from_str_radix(&h, 16)
                        .ok()
                        .and_then(char::from_u32)
                        .ok_or("invalid \\x escape")?;
                    out.push(v);
                }
                other => {
                    out.push('\\');
                    out.push(other);
                }
            }
        } else {
            out.push(c);
        }
    }
    Err("unterminated string literal".into())
}

/// A parsed expression.
#[derive(Clone, Debug)]
enum Expr {
    Const(Value),
    Name(String),
    List(Vec<Expr>),
    Tuple(Vec<Expr>),
    Dict(Vec<(Expr, Expr)>),
    Attr(Box<Expr>, String),
    Index(Box<Expr>, Box<Expr>),
    Slice(Box<Expr>, [Option<Box<Expr>>; 3]),
    Call(Box<Expr>, Vec<Expr>),
    Neg(Box<Expr>),
    Pos(Box<Expr>),
    Invert(Box<Expr>),
    Not(Box<Expr>),
    Bin(&'static str, Box<Expr>, Box<Expr>),
    Compare(Box<Expr>, Vec<(&'static str, Expr)>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    IfElse(Box<Expr>, Box<Expr>, Box<Expr>),
}

struct Parser {
    toks: Vec<Tok>,
    i: usize,
    depth: usize,
}

type PResult = Result<Expr, String>;

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i)
    }
    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }
    fn is_kw(&self, kw: &str) -> bool {
        matches!(self.peek(), Some(Tok::Name(n)) if n == kw)
    }
    fn eat_op(&mut self, op: &str) -> bool {
        if self.is_op(op) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn eat_kw(&mut self, kw: &str) -> bool {
        if self.is_kw(kw) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, op: &str) -> Result<(), String> {
        if self.eat_op(op) {
            Ok(())
        } else {
            Err(format!("invalid syntax: expected '{op}'{}", self.near()))
        }
    }
    fn near(&self) -> String {
        match self.peek() {
            None => " at the end".into(),
            Some(Tok::Op(o)) => format!(" before '{o}'"),
            Some(Tok::Name(n)) => format!(" before '{n}'"),
            Some(Tok::Str(s)) => format!(" before '{s}'"),
            Some(Tok::Num(v)) => format!(" before '{}'", v.to_py_str()),
        }
    }
    fn enter(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            Err(format!("expression nested deeper than {MAX_DEPTH} levels"))
        } else {
            Ok(())
        }
    }

    /// `a, b` (a tuple) or one expression.
    fn testlist(&mut self) -> PResult {
        let first = self.test()?;
        if !self.is_op(",") {
            return Ok(first);
        }
        let mut items = vec![first];
        while self.eat_op(",") {
            if self.at_close() {
                break;
            }
            items.push(self.test()?);
        }
        Ok(Expr::Tuple(items))
    }
    fn at_close(&self) -> bool {
        self.peek().is_none() || self.is_op(")") || self.is_op("]") || self.is_op("}")
    }
    fn test(&mut self) -> PResult {
        self.enter()?;
        if self.is_kw("lambda") {
            return Err("lambda expressions are not supported".into());
        }
        let e = self.or_test()?;
        let r = if self.eat_kw("if") {
            let cond = self.or_test()?;
            if !self.eat_kw("else") {
                return Err(format!("invalid syntax: expected 'else'{}", self.near()));
            }
            let other = self.test()?;
            Expr::IfElse(Box::new(cond), Box::new(e), Box::new(other))
        } else {
            e
        };
        self.depth -= 1;
        Ok(r)
    }
    fn or_test(&mut self) -> PResult {
        let mut e = self.and_test()?;
        while self.eat_kw("or") {
            e = Expr::Or(Box::new(e), Box::new(self.and_test()?));
        }
        Ok(e)
    }
    fn and_test(&mut self) -> PResult {
        let mut e = self.not_test()?;
        while self.eat_kw("and") {
            e = Expr::And(Box::new(e), Box::new(self.not_test()?));
        }
        Ok(e)
    }
    fn not_test(&mut self) -> PResult {
        if self.eat_kw("not") {
            self.enter()?;
            let e = Expr::Not(Box::new(self.not_test()?));
            self.depth -= 1;
            return Ok(e);
        }
        self.comparison()
    }
    fn comparison(&mut self) -> PResult {
        let first = self.bitor()?;
        let mut rest = Vec::new();
        loop {
            let op = match self.peek() {
                Some(Tok::Op(o)) if matches!(*o, "<" | ">" | "==" | "!=" | "<=" | ">=") => {
                    let o = *o;
                    self.i += 1;
                    o
                }
                Some(Tok::Name(n)) if n == "in" => {
                    self.i += 1;
                    "in"
                }
                Some(Tok::Name(n)) if n == "not" => {
                    if matches!(self.toks.get(self.i + 1), Some(Tok::Name(m)) if m == "in") {
                        self.i += 2;
                        "not in"
                    } else {
                        break;
                    }
                }
                Some(Tok::Name(n)) if n == "is" => {
                    self.i += 1;
                    if self.eat_kw("not") {
                        "is not"
                    } else {
                        "is"
                    }
                }
                _ => break,
            };
            rest.push((op, self.bitor()?));
        }
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Compare(Box::new(first), rest)
        })
    }
    fn binary(&mut self, ops: &[&'static str], next: fn(&mut Self) -> PResult) -> PResult {
        let mut e = next(self)?;
        loop {
            let Some(op) = ops.iter().find(|o| self.is_op(o)) else {
                return Ok(e);
            };
            self.i += 1;
            e = Expr::Bin(op, Box::new(e), Box::new(next(self)?));
        }
    }
    fn bitor(&mut self) -> PResult {
        self.binary(&["|"], Self::bitxor)
    }
    fn bitxor(&mut self) -> PResult {
        self.binary(&["^"], Self::bitand)
    }
    fn bitand(&mut self) -> PResult {
        self.binary(&["&"], Self::shift)
    }
    fn shift(&mut self) -> PResult {
        self.binary(&["<<", ">>"], Self::arith)
    }
    fn arith(&mut self) -> PResult {
        self.binary(&["+", "-"], Self::term)
    }
    fn term(&mut self) -> PResult {
        self.binary(&["*", "//", "/", "%"], Self::factor)
    }
    fn factor(&mut self) -> PResult {
        for (op, f) in [
            ("-", Expr::Neg as fn(Box<Expr>) -> Expr),
            ("+", Expr::Pos),
            ("~", Expr::Invert),
        ] {
            if self.eat_op(op) {
                self.enter()?;
                let e = f(Box::new(self.factor()?));
                self.depth -= 1;
                return Ok(e);
            }
        }
        self.power()
    }
    fn power(&mut self) -> PResult {
        let base = self.primary()?;
        if self.eat_op("**") {
            self.enter()?;
            let exp = self.factor()?;
            self.depth -= 1;
            return Ok(Expr::Bin("**", Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }
    fn primary(&mut self) -> PResult {
        let mut e = self.atom()?;
        loop {
            if self.eat_op(".") {
                match self.peek().cloned() {
                    Some(Tok::Name(n)) => {
                        self.i += 1;
                        e = Expr::Attr(Box::new(e), n);
                    }
                    _ => return Err(format!("invalid syntax after '.'{}", self.near())),
                }
            } else if self.eat_op("(") {
                let mut args = Vec::new();
                while !self.eat_op(")") {
                    if matches!(self.peek(), Some(Tok::Name(_)))
                        && matches!(self.toks.get(self.i + 1), Some(Tok::Op("=")))
                    {
                        return Err("keyword arguments are not supported".into());
                    }
                    args.push(self.test()?);
                    if !self.eat_op(",") {
                        self.expect(")")?;
                        break;
                    }
                }
                e = Expr::Call(Box::new(e), args);
            } else if self.eat_op("[") {
                let mut parts: [Option<Box<Expr>>; 3] = [None, None, None];
                let mut k = 0;
                let mut slice = false;
                loop {
                    if self.eat_op("]") {
                        break;
                    }
                    if self.eat_op(":") {
                        slice = true;
                        k += 1;
                        if k > 2 {
                            return Err("invalid slice".into());
                        }
                        continue;
                    }
                    if parts[k].is_some() {
                        return Err(format!("invalid syntax in subscript{}", self.near()));
                    }
                    parts[k] = Some(Box::new(self.testlist()?));
                }
                e = if slice {
                    Expr::Slice(Box::new(e), parts)
                } else {
                    match parts {
                        [Some(i), None, None] => Expr::Index(Box::new(e), i),
                        _ => return Err("invalid subscript".into()),
                    }
                };
            } else {
                return Ok(e);
            }
        }
    }
    fn atom(&mut self) -> PResult {
        self.enter()?;
        let tok = self
            .peek()
            .cloned()
            .ok_or_else(|| "invalid syntax: unexpected end of expression".to_string())?;
        self.i += 1;
        let e = match tok {
            Tok::Num(v) => Expr::Const(v),
            Tok::Str(mut s) => {
                while let Some(Tok::Str(t)) = self.peek() {
                    s.push_str(t);
                    self.i += 1;
                }
                Expr::Const(Value::str(&s))
            }
            Tok::Name(n) => match n.as_str() {
                "True" => Expr::Const(Value::Bool(true)),
                "False" => Expr::Const(Value::Bool(false)),
                "None" => Expr::Const(Value::None),
                k if KEYWORDS.contains(&k) => {
                    return Err(format!("invalid syntax: unexpected keyword '{k}'"))
                }
                _ => {
                    if n.starts_with("__") {
                        return Err(format!("use of invalid name '{n}'"));
                    }
                    Expr::Name(n)
                }
            },
            Tok::Op("(") => {
                if self.eat_op(")") {
                    Expr::Tuple(Vec::new())
                } else {
                    let e = self.testlist()?;
                    if self.is_kw("for") {
                        return Err("comprehensions are not supported".into());
                    }
                    self.expect(")")?;
                    e
                }
            }
            Tok::Op("[") => {
                let mut items = Vec::new();
                while !self.eat_op("]") {
                    items.push(self.test()?);
                    if self.is_kw("for") {
                        return Err("comprehensions are not supported".into());
                    }
                    if !self.eat_op(",") {
                        self.expect("]")?;
                        break;
                    }
                }
                Expr::List(items)
            }
            Tok::Op("{") => {
                let mut items = Vec::new();
                while !self.eat_op("}") {
                    let k = self.test()?;
                    self.expect(":")?;
                    let v = self.test()?;
                    items.push((k, v));
                    if !self.eat_op(",") {
                        self.expect("}")?;
                        break;
                    }
                }
                Expr::Dict(items)
            }
            Tok::Op(o) => return Err(format!("invalid syntax: unexpected '{o}'")),
        };
        self.depth -= 1;
        Ok(e)
    }
}

/// Python keywords: not usable as names.
pub const KEYWORDS: [&str; 35] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield",
];

/// Evaluates an expression.
pub fn eval(src: &str, host: &mut dyn Host) -> Result<Value, String> {
    let toks = lex(src)?;
    if toks.is_empty() {
        return Err("invalid syntax: empty expression".into());
    }
    let mut p = Parser {
        toks,
        i: 0,
        depth: 0,
    };
    let e = p.testlist()?;
    if p.i < p.toks.len() {
        return Err(format!("invalid syntax{}", p.near()));
    }
    Interp { host, depth: 0 }.eval(&e)
}

struct Interp<'h> {
    host: &'h mut dyn Host,
    depth: usize,
}

fn type_err(op: &str, a: &Value, b: &Value) -> String {
    format!(
        "unsupported operand type(s) for {op}: '{}' and '{}'",
        a.type_name(),
        b.type_name()
    )
}

fn overflow() -> String {
    "integer overflow (beyond 64 bits)".into()
}

fn check_len(n: usize) -> Result<(), String> {
    if n > MAX_LEN {
        Err(format!("result longer than {MAX_LEN} items"))
    } else {
        Ok(())
    }
}

/// `f`, the result of `what` on `args`: an error when it overflowed (an
/// infinity from finite arguments, where Python's float arithmetic writes
/// `inf`, which no URDF reader takes as a length). An infinite argument
/// gives its infinite result, as in Python (`inf / 2` is `inf`).
fn finite(f: f64, args: &[f64], what: &str) -> Result<Value, String> {
    if f.is_infinite() && args.iter().all(|a| a.is_finite()) {
        Err(format!("{what}: result too large"))
    } else {
        Ok(Value::Float(f))
    }
}

impl Interp<'_> {
    fn eval(&mut self, e: &Expr) -> Result<Value, String> {
        self.depth += 1;
        if self.depth > 4 * MAX_DEPTH {
            return Err("expression too deep".into());
        }
        let r = self.eval_inner(e);
        self.depth -= 1;
        r
    }

    fn eval_inner(&mut self, e: &Expr) -> Result<Value, String> {
        Ok(match e {
            Expr::Const(v) => v.clone(),
            Expr::Name(n) => match self.host.lookup(n)? {
                Some(v) => v,
                None => global(n).ok_or_else(|| format!("name '{n}' is not defined"))?,
            },
            Expr::List(items) => Value::List(Rc::new(self.all(items)?)),
            Expr::Tuple(items) => Value::Tuple(Rc::new(self.all(items)?)),
            Expr::Dict(items) => {
                let mut d: Vec<(Value, Value)> = Vec::new();
                for (k, v) in items {
                    let k = self.eval(k)?;
                    let v = self.eval(v)?;
                    match d.iter_mut().find(|(k2, _)| k2.py_eq(&k)) {
                        Some(slot) => slot.1 = v,
                        None => d.push((k, v)),
                    }
                }
                Value::Dict(Rc::new(d))
            }
            Expr::Attr(obj, name) => {
                if name.starts_with("__") {
                    return Err(format!("use of invalid name '{name}'"));
                }
                let v = self.eval(obj)?;
                self.attr(v, name)?
            }
            Expr::Index(obj, idx) => {
                let v = self.eval(obj)?;
                let i = self.eval(idx)?;
                index(&v, &i)?
            }
            Expr::Slice(obj, parts) => {
                let v = self.eval(obj)?;
                let mut p = [None, None, None];
                for (k, e) in parts.iter().enumerate() {
                    if let Some(e) = e {
                        let x = self.eval(e)?;
                        if !matches!(x, Value::None) {
                            p[k] = Some(x.as_int().ok_or(
                                "slice indices must be integers or None or have an __index__ method",
                            )?);
                        }
                    }
                }
                slice(&v, p)?
            }
            Expr::Call(f, args) => {
                let f = self.eval(f)?;
                let args = self.all(args)?;
                self.call(&f, &args)?
            }
            Expr::Neg(x) => match self.eval(x)? {
                Value::Float(f) => Value::Float(-f),
                v => match v.as_int() {
                    Some(i) => Value::Int(i.checked_neg().ok_or_else(overflow)?),
                    None => {
                        return Err(format!("bad operand type for unary -: '{}'", v.type_name()))
                    }
                },
            },
            Expr::Pos(x) => match self.eval(x)? {
                Value::Float(f) => Value::Float(f),
                v => Value::Int(
                    v.as_int()
                        .ok_or(format!("bad operand type for unary +: '{}'", v.type_name()))?,
                ),
            },
            Expr::Invert(x) => {
                let v = self.eval(x)?;
                Value::Int(
                    !v.as_int()
                        .ok_or(format!("bad operand type for unary ~: '{}'", v.type_name()))?,
                )
            }
            Expr::Not(x) => Value::Bool(!self.eval(x)?.truthy()),
            Expr::And(a, b) => {
                let a = self.eval(a)?;
                if a.truthy() {
                    self.eval(b)?
                } else {
                    a
                }
            }
            Expr::Or(a, b) => {
                let a = self.eval(a)?;
                if a.truthy() {
                    a
                } else {
                    self.eval(b)?
                }
            }
            Expr::IfElse(c, a, b) => {
                if self.eval(c)?.truthy() {
                    self.eval(a)?
                } else {
                    self.eval(b)?
                }
            }
            Expr::Bin(op, a, b) => {
                let a = self.eval(a)?;
                let b = self.eval(b)?;
                binary(op, &a, &b)?
            }
            Expr::Compare(first, rest) => {
                let mut left = self.eval(first)?;
                for (op, e) in rest {
                    let right = self.eval(e)?;
                    if !compare(op, &left, &right)? {
                        return Ok(Value::Bool(false));
                    }
                    left = right;
                }
                Value::Bool(true)
            }
        })
    }

    fn all(&mut self, items: &[Expr]) -> Result<Vec<Value>, String> {
        items.iter().map(|e| self.eval(e)).collect()
    }

    fn attr(&mut self, v: Value, name: &str) -> Result<Value, String> {
        match &v {
            Value::Module(m) => module_attr(*m, name)
                .ok_or_else(|| format!("module '{}' has no attribute '{name}'", module_name(*m))),
            Value::Namespace(ns) => {
                let ns = ns.clone();
                self.host
                    .lookup_in(&ns, name)?
                    .ok_or_else(|| format!("name '{name}' is not defined"))
            }
            Value::Dict(d) => {
                if matches!(name, "get" | "keys" | "values" | "items") {
                    return Ok(Value::Method(Rc::new(v.clone()), Rc::from(name)));
                }
                // Dotted access into dicts, as xacro.load_yaml and xacro.dotify give.
                d.iter()
                    .find(|(k, _)| matches!(k, Value::Str(s) if &**s == name))
                    .map(|(_, x)| x.clone())
                    .ok_or_else(|| format!("The yaml dictionary has no key '{name}'"))
            }
            Value::Str(_) if STR_METHODS.contains(&name) => {
                Ok(Value::Method(Rc::new(v.clone()), Rc::from(name)))
            }
            Value::List(_) if matches!(name, "index" | "count") => {
                Ok(Value::Method(Rc::new(v.clone()), Rc::from(name)))
            }
            Value::Float(f) if name == "is_integer" => Ok(Value::Bool(f.fract() == 0.0)),
            _ => Err(format!(
                "'{}' object has no attribute '{name}'",
                v.type_name()
            )),
        }
    }

    fn call(&mut self, f: &Value, args: &[Value]) -> Result<Value, String> {
        match f {
            Value::Func(name) => {
                if let Some(x) = name.strip_prefix("xacro.") {
                    if matches!(x, "tokenize") {
                        return builtin(name, args);
                    }
                    if x == "dotify" {
                        return match args {
                            [d @ Value::Dict(_)] => Ok(d.clone()),
                            _ => Err("dotify() takes a dict".into()),
                        };
                    }
                    return self.host.xacro_call(x, args);
                }
                builtin(name, args)
            }
            Value::Method(obj, name) => method(obj, name, args),
            _ => Err(format!("'{}' object is not callable", f.type_name())),
        }
    }
}

const STR_METHODS: [&str; 17] = [
    "upper",
    "lower",
    "strip",
    "lstrip",
    "rstrip",
    "split",
    "replace",
    "startswith",
    "endswith",
    "join",
    "find",
    "count",
    "title",
    "capitalize",
    "isdigit",
    "zfill",
    "format",
];

fn module_name(m: Module) -> &'static str {
    match m {
        Module::Math => "math",
        Module::Python => "python",
        Module::Xacro => "xacro",
    }
}

const MATH_FUNCS: [&str; 32] = [
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sinh",
    "cosh",
    "tanh",
    "asinh",
    "acosh",
    "atanh",
    "sqrt",
    "exp",
    "log",
    "log10",
    "log2",
    "pow",
    "fabs",
    "floor",
    "ceil",
    "trunc",
    "radians",
    "degrees",
    "hypot",
    "fmod",
    "copysign",
    "isnan",
    "isinf",
    "isclose",
    "factorial",
];
const PY_FUNCS: [&str; 22] = [
    "list",
    "dict",
    "len",
    "str",
    "float",
    "int",
    "bool",
    "min",
    "max",
    "round",
    "abs",
    "all",
    "any",
    "sum",
    "sorted",
    "range",
    "tuple",
    "reversed",
    "repr",
    "enumerate",
    "zip",
    "divmod",
];
const XACRO_FUNCS: [&str; 10] = [
    "load_yaml",
    "abs_filename",
    "dotify",
    "arg",
    "message",
    "warning",
    "error",
    "print_location",
    "fatal",
    "tokenize",
];

fn math_const(name: &str) -> Option<Value> {
    Some(Value::Float(match name {
        "pi" => std::f64::consts::PI,
        "e" => std::f64::consts::E,
        "tau" => std::f64::consts::TAU,
        "inf" => f64::INFINITY,
        "nan" => f64::NAN,
        _ => return None,
    }))
}

fn module_attr(m: Module, name: &str) -> Option<Value> {
    match m {
        Module::Math => math_const(name).or_else(|| {
            MATH_FUNCS
                .iter()
                .find(|f| **f == name)
                .map(|f| Value::Func(f))
        }),
        Module::Python => PY_FUNCS
            .iter()
            .find(|f| **f == name)
            .map(|f| Value::Func(f))
            .or(match name {
                "True" => Some(Value::Bool(true)),
                "False" => Some(Value::Bool(false)),
                _ => None,
            }),
        Module::Xacro => XACRO_FUNCS
            .iter()
            .position(|f| *f == name)
            .map(|i| Value::Func(XACRO_QUALIFIED[i])),
    }
}

const XACRO_QUALIFIED: [&str; 10] = [
    "xacro.load_yaml",
    "xacro.abs_filename",
    "xacro.dotify",
    "xacro.arg",
    "xacro.message",
    "xacro.warning",
    "xacro.error",
    "xacro.print_location",
    "xacro.fatal",
    "xacro.tokenize",
];

/// The global names of xacro's evaluation context.
fn global(name: &str) -> Option<Value> {
    match name {
        "math" => return Some(Value::Module(Module::Math)),
        "python" => return Some(Value::Module(Module::Python)),
        "xacro" => return Some(Value::Module(Module::Xacro)),
        "load_yaml" => return Some(Value::Func("xacro.load_yaml")),
        "abs_filename" => return Some(Value::Func("xacro.abs_filename")),
        "dotify" => return Some(Value::Func("xacro.dotify")),
        _ => {}
    }
    const DIRECT: [&str; 14] = [
        "list", "dict", "map", "len", "str", "float", "int", "bool", "min", "max", "round",
        "sorted", "range", "map",
    ];
    if let Some(f) = DIRECT.iter().find(|f| **f == name) {
        return Some(Value::Func(f));
    }
    module_attr(Module::Math, name)
}

fn num_pair(a: &Value, b: &Value) -> Option<(f64, f64)> {
    Some((a.as_f64()?, b.as_f64()?))
}

fn int_pair(a: &Value, b: &Value) -> Option<(i64, i64)> {
    Some((a.as_int()?, b.as_int()?))
}

fn repeat(v: &Value, n: i64) -> Result<Value, String> {
    let n = usize::try_from(n.max(0)).unwrap_or(0);
    match v {
        Value::Str(s) => {
            check_len(s.len().saturating_mul(n))?;
            Ok(Value::str(&s.repeat(n)))
        }
        Value::List(l) | Value::Tuple(l) => {
            check_len(l.len().saturating_mul(n))?;
            let out: Vec<Value> = (0..n).flat_map(|_| l.iter().cloned()).collect();
            Ok(if matches!(v, Value::List(_)) {
                Value::List(Rc::new(out))
            } else {
                Value::Tuple(Rc::new(out))
            })
        }
        _ => Err("can't multiply sequence".into()),
    }
}

/// Python's `format % args` (printf-style): the conversions `d i u o x
/// X e E f F g G c s r a %`, the flags `# 0 - + space`, a width and a
/// precision; `args` a tuple, or one value. A mapping key (`%(name)s`) or
/// a `*` width is not supported.
fn percent_format(format: &str, args: &Value) -> Result<String, String> {
    let items: Vec<Value> = match args {
        Value::Tuple(t) => t.to_vec(),
        v => vec![v.clone()],
    };
    let mut next = items.iter();
    let mut out = String::new();
    let mut chars = format.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut flags = String::new();
        while let Some(&f) = chars.peek() {
            match f {
                '#' | '0' | '-' | '+' | ' ' => {
                    flags.push(f);
                    chars.next();
                }
                '(' => return Err("%-formatting with a mapping key is not supported".into()),
                _ => break,
            }
        }
        // Python's, up to the length of any result (no silent cut).
        let bounded = |n: usize, what: &str| {
            if n > MAX_LEN {
                Err(format!(
                    "%-format {what} {n} is beyond the {MAX_LEN} characters a result may have"
                ))
            } else {
                Ok(n)
            }
        };
        let width = bounded(format_digits(&mut chars)?.unwrap_or(0), "width")?;
        let precision = if chars.peek() == Some(&'.') {
            chars.next();
            Some(bounded(
                format_digits(&mut chars)?.unwrap_or(0),
                "precision",
            )?)
        } else {
            None
        };
        while matches!(chars.peek(), Some('h' | 'l' | 'L')) {
            chars.next();
        }
        let Some(conv) = chars.next() else {
            return Err("incomplete format".into());
        };
        if conv == '%' {
            out.push('%');
            continue;
        }
        let v = next
            .next()
            .ok_or("not enough arguments for format string")?;
        let number = |what: &str| {
            v.as_f64()
                .ok_or_else(|| format!("%{conv} format: {what} is required, not {}", v.type_name()))
        };
        let (sign_of, body): (bool, String) = match conv {
            'd' | 'i' | 'u' | 'o' | 'x' | 'X' => {
                let x = match v.as_int() {
                    Some(i) => i,
                    None => {
                        let f = number("a real number")?;
                        if !f.is_finite() {
                            return Err("cannot convert float infinity or NaN to integer".into());
                        }
                        f.trunc() as i64
                    }
                };
                let m = x.unsigned_abs();
                let alt = flags.contains('#');
                let digits = match conv {
                    'o' => format!("{}{m:o}", if alt { "0o" } else { "" }),
                    'x' => format!("{}{m:x}", if alt { "0x" } else { "" }),
                    'X' => format!("{}{m:X}", if alt { "0X" } else { "" }),
                    _ => m.to_string(),
                };
                (x < 0, digits)
            }
            'e' | 'E' | 'f' | 'F' | 'g' | 'G' => {
                let x = number("a real number")?;
                let p = precision.unwrap_or(6);
                let body = match conv {
                    'f' | 'F' => format!("{:.p$}", x.abs()),
                    'e' | 'E' => exp_form(x.abs(), p),
                    _ => general_form(x.abs(), p, flags.contains('#')),
                };
                let body = if conv.is_ascii_uppercase() {
                    body.to_uppercase()
                } else {
                    body
                };
                (x.is_sign_negative() && !x.is_nan(), body)
            }
            'c' => match v {
                Value::Str(t) if t.chars().count() == 1 => (false, t.to_string()),
                _ => {
                    let code = v
                        .as_int()
                        .ok_or("%c requires an int or a single character")?;
                    let ch = u32::try_from(code)
                        .ok()
                        .and_then(char::from_u32)
                        .ok_or("%c arg not in range")?;
                    (false, ch.to_string())
                }
            },
            's' | 'r' | 'a' => {
                let mut t = if conv == 's' {
                    v.to_py_str()
                } else {
                    let mut r = String::new();
                    v.write_repr(&mut r);
                    r
                };
                if let Some(p) = precision {
                    t = t.chars().take(p).collect();
                }
                let n = t.chars().count();
                if n < width {
                    let pad = " ".repeat(width - n);
                    t = if flags.contains('-') {
                        t + &pad
                    } else {
                        pad + &t
                    };
                }
                out.push_str(&t);
                continue;
            }
            other => return Err(format!("unsupported format character '{other}'")),
        };
        let sign = if sign_of {
            "-"
        } else if flags.contains('+') {
            "+"
        } else if flags.contains(' ') {
            " "
        } else {
            ""
        };
        let n = sign.len() + body.chars().count();
        if n >= width {
            out.push_str(sign);
            out.push_str(&body);
        } else if flags.contains('-') {
            out.push_str(sign);
            out.push_str(&body);
            out.push_str(&" ".repeat(width - n));
        } else if flags.contains('0') && conv != 'c' {
            out.push_str(sign);
            out.push_str(&"0".repeat(width - n));
            out.push_str(&body);
        } else {
            out.push_str(&" ".repeat(width - n));
            out.push_str(sign);
            out.push_str(&body);
        }
    }
    if next.next().is_some() {
        return Err("not all arguments converted during string formatting".into());
    }
    Ok(out)
}

/// The digits of a %-format's width or precision, if any.
fn format_digits(
    chars: &mut std::iter::Peekable<std::str::Chars>,
) -> Result<Option<usize>, String> {
    let mut n: Option<usize> = None;
    while let Some(&d) = chars.peek() {
        if d == '*' {
            return Err("a '*' width or precision in %-formatting is not supported".into());
        }
        let Some(v) = d.to_digit(10) else { break };
        n = Some(n.unwrap_or(0).saturating_mul(10).saturating_add(v as usize));
        chars.next();
    }
    Ok(n)
}

/// `x ≥ 0` as Python's `%.pe`: `1.500000e+00`.
fn exp_form(x: f64, p: usize) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else {
            "inf".into()
        };
    }
    let s = format!("{x:.p$e}");
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = exp.parse().unwrap_or(0);
    format!("{mantissa}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

/// `x ≥ 0` as Python's `%.pg` (`alt`: `#`, trailing zeros kept).
fn general_form(x: f64, p: usize, alt: bool) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else {
            "inf".into()
        };
    }
    let p = p.max(1);
    // The exponent after rounding to p significant digits.
    let e: i32 = format!("{x:.*e}", p - 1)
        .split_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let mut s = if (-4..p as i32).contains(&e) {
        format!("{x:.*}", (p as i32 - 1 - e).max(0) as usize)
    } else {
        exp_form(x, p - 1)
    };
    if !alt {
        let (m, tail) = match s.find('e') {
            Some(i) => (s[..i].to_string(), s[i..].to_string()),
            None => (s.clone(), String::new()),
        };
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            m
        };
        s = m + &tail;
    }
    s
}

fn binary(op: &str, a: &Value, b: &Value) -> Result<Value, String> {
    if let Some((x, y)) = int_pair(a, b) {
        let r = match op {
            "+" => x.checked_add(y),
            "-" => x.checked_sub(y),
            "*" => x.checked_mul(y),
            "/" => {
                if y == 0 {
                    return Err("division by zero".into());
                }
                return Ok(Value::Float(x as f64 / y as f64));
            }
            "//" | "%" => {
                if y == 0 {
                    return Err("integer division or modulo by zero".into());
                }
                // Python floors toward negative infinity.
                let mut q = x.checked_div(y).ok_or_else(overflow)?;
                if x % y != 0 && ((x < 0) != (y < 0)) {
                    q -= 1;
                }
                let r = x - q * y;
                Some(if op == "//" { q } else { r })
            }
            "**" => {
                if y < 0 {
                    if x == 0 {
                        return Err("0.0 cannot be raised to a negative power".into());
                    }
                    return Ok(Value::Float((x as f64).powf(y as f64)));
                }
                u32::try_from(y).ok().and_then(|y| x.checked_pow(y))
            }
            "&" => Some(x & y),
            "|" => Some(x | y),
            "^" => Some(x ^ y),
            "<<" => {
                if y < 0 {
                    return Err("negative shift count".into());
                }
                u32::try_from(y)
                    .ok()
                    .and_then(|y| x.checked_shl(y))
                    .filter(|r| (r >> y.min(63)) == x)
            }
            ">>" => {
                if y < 0 {
                    return Err("negative shift count".into());
                }
                Some(x >> y.min(63))
            }
            _ => return Err(format!("unsupported operator '{op}'")),
        };
        return r.map(Value::Int).ok_or_else(overflow);
    }
    if let Some((x, y)) = num_pair(a, b) {
        return match op {
            "+" => finite(x + y, &[x, y], "+"),
            "-" => finite(x - y, &[x, y], "-"),
            "*" => finite(x * y, &[x, y], "*"),
            "/" => {
                if y == 0.0 {
                    Err("float division by zero".into())
                } else {
                    finite(x / y, &[x, y], "/")
                }
            }
            "//" => {
                if y == 0.0 {
                    Err("float floor division by zero".into())
                } else {
                    Ok(Value::Float((x / y).floor()))
                }
            }
            "%" => {
                if y == 0.0 {
                    Err("float modulo".into())
                } else {
                    let r = x % y;
                    Ok(Value::Float(if r != 0.0 && (r < 0.0) != (y < 0.0) {
                        r + y
                    } else {
                        r
                    }))
                }
            }
            "**" => {
                if x == 0.0 && y < 0.0 {
                    return Err("0.0 cannot be raised to a negative power".into());
                }
                if x < 0.0 && y.fract() != 0.0 {
                    return Err("complex results are not supported".into());
                }
                finite(x.powf(y), &[x, y], "**")
            }
            _ => Err(type_err(op, a, b)),
        };
    }
    match (op, a, b) {
        ("%", Value::Str(f), args) => {
            let out = percent_format(f, args)?;
            check_len(out.len())?;
            Ok(Value::str(&out))
        }
        ("+", Value::Str(x), Value::Str(y)) => {
            check_len(x.len() + y.len())?;
            Ok(Value::str(&format!("{x}{y}")))
        }
        ("+", Value::List(x), Value::List(y)) => {
            check_len(x.len() + y.len())?;
            Ok(Value::List(Rc::new(
                x.iter().chain(y.iter()).cloned().collect(),
            )))
        }
        ("+", Value::Tuple(x), Value::Tuple(y)) => {
            check_len(x.len() + y.len())?;
            Ok(Value::Tuple(Rc::new(
                x.iter().chain(y.iter()).cloned().collect(),
            )))
        }
        ("*", Value::Str(_) | Value::List(_) | Value::Tuple(_), n) if n.as_int().is_some() => {
            repeat(a, n.as_int().unwrap_or(0))
        }
        ("*", n, Value::Str(_) | Value::List(_) | Value::Tuple(_)) if n.as_int().is_some() => {
            repeat(b, n.as_int().unwrap_or(0))
        }
        _ => Err(type_err(op, a, b)),
    }
}

fn order(a: &Value, b: &Value) -> Result<std::cmp::Ordering, String> {
    use std::cmp::Ordering;
    if let Some((x, y)) = int_pair(a, b) {
        return Ok(x.cmp(&y));
    }
    if let Some((x, y)) = num_pair(a, b) {
        return x.partial_cmp(&y).ok_or_else(|| "nan".to_string());
    }
    match (a, b) {
        (Value::Str(x), Value::Str(y)) => Ok(x.cmp(y)),
        (Value::List(x), Value::List(y)) | (Value::Tuple(x), Value::Tuple(y)) => {
            for (p, q) in x.iter().zip(y.iter()) {
                if !p.py_eq(q) {
                    return order(p, q);
                }
            }
            Ok(x.len().cmp(&y.len()))
        }
        _ => Err(format!(
            "'<' not supported between instances of '{}' and '{}'",
            a.type_name(),
            b.type_name()
        )),
    }
    .map(|o: Ordering| o)
}

fn contains(container: &Value, item: &Value) -> Result<bool, String> {
    match container {
        Value::Str(s) => match item {
            Value::Str(t) => Ok(s.contains(&**t)),
            _ => Err(format!(
                "'in <string>' requires string as left operand, not {}",
                item.type_name()
            )),
        },
        Value::List(l) | Value::Tuple(l) => Ok(l.iter().any(|x| x.py_eq(item))),
        Value::Dict(d) => Ok(d.iter().any(|(k, _)| k.py_eq(item))),
        _ => Err(format!(
            "argument of type '{}' is not iterable",
            container.type_name()
        )),
    }
}

fn compare(op: &str, a: &Value, b: &Value) -> Result<bool, String> {
    use std::cmp::Ordering::*;
    Ok(match op {
        "==" => a.py_eq(b),
        "!=" => !a.py_eq(b),
        "is" => identical(a, b),
        "is not" => !identical(a, b),
        "in" => contains(b, a)?,
        "not in" => !contains(b, a)?,
        _ => {
            if let Some((x, y)) = num_pair(a, b) {
                if x.is_nan() || y.is_nan() {
                    return Ok(false);
                }
            }
            let o = order(a, b)?;
            match op {
                "<" => o == Less,
                ">" => o == Greater,
                "<=" => o != Greater,
                _ => o != Less,
            }
        }
    })
}

fn identical(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::None, Value::None) => true,
        (Value::Bool(x), Value::Bool(y)) => x == y,
        (Value::Int(x), Value::Int(y)) => x == y,
        (Value::Str(x), Value::Str(y)) => x == y,
        (Value::List(x), Value::List(y)) => Rc::ptr_eq(x, y),
        (Value::Dict(x), Value::Dict(y)) => Rc::ptr_eq(x, y),
        _ => false,
    }
}

fn norm_index(i: i64, len: usize) -> Option<usize> {
    let len = i64::try_from(len).ok()?;
    let k = if i < 0 { i + len } else { i };
    (0..len).contains(&k).then_some(k as usize)
}

fn index(v: &Value, i: &Value) -> Result<Value, String> {
    match v {
        Value::List(l) | Value::Tuple(l) => {
            let k = i.as_int().ok_or(format!(
                "list indices must be integers or slices, not {}",
                i.type_name()
            ))?;
            norm_index(k, l.len())
                .map(|k| l[k].clone())
                .ok_or_else(|| "list index out of range".into())
        }
        Value::Str(s) => {
            let k = i.as_int().ok_or("string indices must be integers")?;
            let chars: Vec<char> = s.chars().collect();
            norm_index(k, chars.len())
                .map(|k| Value::str(&chars[k].to_string()))
                .ok_or_else(|| "string index out of range".into())
        }
        Value::Dict(d) => d
            .iter()
            .find(|(k, _)| k.py_eq(i))
            .map(|(_, x)| x.clone())
            .ok_or_else(|| format!("KeyError: {}", i.to_py_str())),
        _ => Err(format!("'{}' object is not subscriptable", v.type_name())),
    }
}

fn slice_range(p: [Option<i64>; 3], len: usize) -> Result<Vec<usize>, String> {
    let n = len as i64;
    let step = p[2].unwrap_or(1);
    if step == 0 {
        return Err("slice step cannot be zero".into());
    }
    let clamp = |x: i64, lo: i64, hi: i64| x.clamp(lo, hi);
    let fix = |x: i64| if x < 0 { x + n } else { x };
    let mut out = Vec::new();
    if step > 0 {
        let start = clamp(p[0].map_or(0, fix), 0, n);
        let stop = clamp(p[1].map_or(n, fix), 0, n);
        let mut k = start;
        while k < stop {
            out.push(k as usize);
            k += step;
        }
    } else {
        let start = clamp(p[0].map_or(n - 1, fix), -1, n - 1);
        let stop = clamp(
            p[1].map_or(-1, |x| if x < 0 { (x + n).max(-1) } else { x }),
            -1,
            n - 1,
        );
        let mut k = start;
        while k > stop {
            out.push(k as usize);
            k += step;
        }
    }
    Ok(out)
}

fn slice(v: &Value, p: [Option<i64>; 3]) -> Result<Value, String> {
    match v {
        Value::List(l) => Ok(Value::List(Rc::new(
            slice_range(p, l.len())?
                .into_iter()
                .map(|k| l[k].clone())
                .collect(),
        ))),
        Value::Tuple(l) => Ok(Value::Tuple(Rc::new(
            slice_range(p, l.len())?
                .into_iter()
                .map(|k| l[k].clone())
                .collect(),
        ))),
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            Ok(Value::str(
                &slice_range(p, chars.len())?
                    .into_iter()
                    .map(|k| chars[k])
                    .collect::<String>(),
            ))
        }
        _ => Err(format!("'{}' object is not subscriptable", v.type_name())),
    }
}

fn items(v: &Value) -> Result<Vec<Value>, String> {
    match v {
        Value::List(l) | Value::Tuple(l) => Ok(l.to_vec()),
        Value::Str(s) => Ok(s.chars().map(|c| Value::str(&c.to_string())).collect()),
        Value::Dict(d) => Ok(d.iter().map(|(k, _)| k.clone()).collect()),
        _ => Err(format!("'{}' object is not iterable", v.type_name())),
    }
}

fn float_arg(name: &str, v: &Value) -> Result<f64, String> {
    v.as_f64()
        .ok_or_else(|| format!("{name}(): must be a real number, not {}", v.type_name()))
}

fn nargs(name: &str, args: &[Value], lo: usize, hi: usize) -> Result<(), String> {
    if args.len() < lo || args.len() > hi {
        Err(format!(
            "{name}() takes {} argument{} ({} given)",
            if lo == hi {
                lo.to_string()
            } else {
                format!("{lo} to {hi}")
            },
            if hi == 1 { "" } else { "s" },
            args.len()
        ))
    } else {
        Ok(())
    }
}

fn round_half_even(x: f64) -> f64 {
    let r = x.round();
    if (x - x.trunc()).abs() == 0.5 {
        2.0 * (x / 2.0).round()
    } else {
        r
    }
}

fn to_int(v: &Value) -> Result<Value, String> {
    match v {
        Value::Float(f) => {
            if !f.is_finite() {
                return Err("cannot convert float infinity or NaN to integer".into());
            }
            let t = f.trunc();
            if t.abs() >= 9.2e18 {
                return Err(overflow());
            }
            Ok(Value::Int(t as i64))
        }
        Value::Str(s) if !s.contains('_') => parse_py_int(s)
            .map(Value::Int)
            .ok_or_else(|| format!("invalid literal for int() with base 10: '{s}'")),
        _ => v.as_int().map(Value::Int).ok_or_else(|| {
            format!(
                "int() argument must be a string or a number, not '{}'",
                v.type_name()
            )
        }),
    }
}

fn builtin(name: &str, args: &[Value]) -> Result<Value, String> {
    let f1 = |args: &[Value]| -> Result<f64, String> {
        nargs(name, args, 1, 1)?;
        float_arg(name, &args[0])
    };
    let short = name.rsplit('.').next().unwrap_or(name);
    let unary = |g: fn(f64) -> f64| -> Result<Value, String> {
        let x = f1(args)?;
        let r = g(x);
        if r.is_nan() && !x.is_nan() {
            Err("math domain error".into())
        } else {
            finite(r, &[x], short)
        }
    };
    match short {
        "sin" => unary(f64::sin),
        "cos" => unary(f64::cos),
        "tan" => unary(f64::tan),
        "asin" => unary(f64::asin),
        "acos" => unary(f64::acos),
        "atan" => unary(f64::atan),
        "sinh" => unary(f64::sinh),
        "cosh" => unary(f64::cosh),
        "tanh" => unary(f64::tanh),
        "asinh" => unary(f64::asinh),
        "acosh" => unary(f64::acosh),
        "atanh" => unary(f64::atanh),
        "exp" => unary(f64::exp),
        "fabs" => unary(f64::abs),
        "radians" => unary(f64::to_radians),
        "degrees" => unary(f64::to_degrees),
        "log10" => unary(f64::log10),
        "log2" => unary(f64::log2),
        "sqrt" => {
            let x = f1(args)?;
            if x < 0.0 {
                return Err("math domain error".into());
            }
            Ok(Value::Float(x.sqrt()))
        }
        "log" => {
            nargs(name, args, 1, 2)?;
            let x = float_arg(name, &args[0])?;
            if x <= 0.0 {
                return Err("math domain error".into());
            }
            let r = match args.get(1) {
                Some(b) => x.ln() / float_arg(name, b)?.ln(),
                None => x.ln(),
            };
            Ok(Value::Float(r))
        }
        "floor" | "ceil" | "trunc" => {
            if let [v @ (Value::Int(_) | Value::Bool(_))] = args {
                return Ok(Value::Int(v.as_int().unwrap_or(0)));
            }
            let x = f1(args)?;
            let r = match short {
                "floor" => x.floor(),
                "ceil" => x.ceil(),
                _ => x.trunc(),
            };
            to_int(&Value::Float(r))
        }
        "pow" | "atan2" | "hypot" | "fmod" | "copysign" => {
            nargs(name, args, 2, 2)?;
            let x = float_arg(name, &args[0])?;
            let y = float_arg(name, &args[1])?;
            let r = match short {
                "pow" => x.powf(y),
                "atan2" => x.atan2(y),
                "hypot" => x.hypot(y),
                "fmod" => {
                    if y == 0.0 {
                        return Err("math domain error".into());
                    }
                    x % y
                }
                _ => x.copysign(y),
            };
            if r.is_nan() {
                return Err("math domain error".into());
            }
            finite(r, &[x, y], short)
        }
        "isnan" => Ok(Value::Bool(f1(args)?.is_nan())),
        "isinf" => Ok(Value::Bool(f1(args)?.is_infinite())),
        "isclose" => {
            nargs(name, args, 2, 2)?;
            let x = float_arg(name, &args[0])?;
            let y = float_arg(name, &args[1])?;
            Ok(Value::Bool(
                x == y || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            ))
        }
        "factorial" => {
            nargs(name, args, 1, 1)?;
            let n = args[0]
                .as_int()
                .ok_or("factorial() only accepts integral values")?;
            if n < 0 {
                return Err("factorial() not defined for negative values".into());
            }
            (1..=n)
                .try_fold(1i64, |a, k| a.checked_mul(k))
                .map(Value::Int)
                .ok_or_else(overflow)
        }
        "len" => {
            nargs(name, args, 1, 1)?;
            let n = match &args[0] {
                Value::Str(s) => s.chars().count(),
                Value::List(l) | Value::Tuple(l) => l.len(),
                Value::Dict(d) => d.len(),
                v => return Err(format!("object of type '{}' has no len()", v.type_name())),
            };
            Ok(Value::Int(n as i64))
        }
        "str" => {
            nargs(name, args, 0, 1)?;
            Ok(Value::str(
                &args.first().map(Value::to_py_str).unwrap_or_default(),
            ))
        }
        "repr" => {
            nargs(name, args, 1, 1)?;
            let mut s = String::new();
            args[0].write_repr(&mut s);
            Ok(Value::str(&s))
        }
        "float" => {
            nargs(name, args, 0, 1)?;
            match args.first() {
                None => Ok(Value::Float(0.0)),
                Some(Value::Str(s)) => parse_py_float(s)
                    .map(Value::Float)
                    .ok_or_else(|| format!("could not convert string to float: '{s}'")),
                Some(v) => Ok(Value::Float(float_arg("float", v)?)),
            }
        }
        "int" => {
            nargs(name, args, 0, 1)?;
            match args.first() {
                None => Ok(Value::Int(0)),
                Some(v) => to_int(v),
            }
        }
        "bool" => {
            nargs(name, args, 0, 1)?;
            Ok(Value::Bool(args.first().is_some_and(Value::truthy)))
        }
        "abs" => {
            nargs(name, args, 1, 1)?;
            match &args[0] {
                Value::Float(f) => Ok(Value::Float(f.abs())),
                v => v
                    .as_int()
                    .and_then(i64::checked_abs)
                    .map(Value::Int)
                    .ok_or_else(|| format!("bad operand type for abs(): '{}'", v.type_name())),
            }
        }
        "round" => {
            nargs(name, args, 1, 2)?;
            let x = &args[0];
            match args.get(1) {
                None | Some(Value::None) => match x {
                    Value::Float(f) => to_int(&Value::Float(round_half_even(*f))),
                    v => v
                        .as_int()
                        .map(Value::Int)
                        .ok_or_else(|| format!("type {} doesn't define __round__", v.type_name())),
                },
                Some(n) => {
                    let n = n.as_int().ok_or("round(): ndigits must be an integer")?;
                    match x {
                        Value::Float(f) if n >= 0 => {
                            // Correctly rounded from the binary value, ties to even, as Python.
                            let digits = usize::try_from(n.min(340)).unwrap_or(0);
                            Ok(Value::Float(format!("{f:.digits$}").parse().unwrap_or(*f)))
                        }
                        Value::Float(f) => {
                            let m = 10f64.powi(i32::try_from(-n).unwrap_or(400).min(400));
                            Ok(Value::Float(round_half_even(f / m) * m))
                        }
                        v => v
                            .as_int()
                            .map(Value::Int)
                            .ok_or_else(|| "round() of a non-number".into()),
                    }
                }
            }
        }
        "min" | "max" => {
            let list = if args.len() == 1 {
                items(&args[0])?
            } else {
                args.to_vec()
            };
            let mut best: Option<Value> = None;
            for v in list {
                best = Some(match best {
                    None => v,
                    Some(b) => {
                        let o = order(&v, &b)?;
                        let better = if short == "min" {
                            o == std::cmp::Ordering::Less
                        } else {
                            o == std::cmp::Ordering::Greater
                        };
                        if better {
                            v
                        } else {
                            b
                        }
                    }
                });
            }
            best.ok_or_else(|| format!("{short}() arg is an empty sequence"))
        }
        "sum" => {
            nargs(name, args, 1, 2)?;
            let mut acc = args.get(1).cloned().unwrap_or(Value::Int(0));
            for v in items(&args[0])? {
                acc = binary("+", &acc, &v)?;
            }
            Ok(acc)
        }
        "all" | "any" => {
            nargs(name, args, 1, 1)?;
            let it = items(&args[0])?;
            Ok(Value::Bool(if short == "all" {
                it.iter().all(Value::truthy)
            } else {
                it.iter().any(Value::truthy)
            }))
        }
        "list" | "tuple" | "sorted" | "reversed" => {
            nargs(name, args, 0, 1)?;
            let mut it = match args.first() {
                Some(v) => items(v)?,
                None => Vec::new(),
            };
            if short == "sorted" {
                let mut err = None;
                it.sort_by(|a, b| {
                    order(a, b).unwrap_or_else(|e| {
                        err = Some(e);
                        std::cmp::Ordering::Equal
                    })
                });
                if let Some(e) = err {
                    return Err(e);
                }
            }
            if short == "reversed" {
                it.reverse();
            }
            Ok(if short == "tuple" {
                Value::Tuple(Rc::new(it))
            } else {
                Value::List(Rc::new(it))
            })
        }
        "dict" => {
            nargs(name, args, 0, 1)?;
            match args.first() {
                None => Ok(Value::Dict(Rc::new(Vec::new()))),
                Some(d @ Value::Dict(_)) => Ok(d.clone()),
                Some(v) => {
                    let mut d = Vec::new();
                    for p in items(v)? {
                        match items(&p)?.as_slice() {
                            [k, x] => d.push((k.clone(), x.clone())),
                            _ => {
                                return Err(
                                    "dictionary update sequence element has wrong length".into()
                                )
                            }
                        }
                    }
                    Ok(Value::Dict(Rc::new(d)))
                }
            }
        }
        "range" => {
            nargs(name, args, 1, 3)?;
            let ints: Vec<i64> = args
                .iter()
                .map(|a| a.as_int().ok_or("range() takes integers"))
                .collect::<Result<_, _>>()?;
            let (start, stop, step) = match ints.as_slice() {
                [n] => (0, *n, 1),
                [a, b] => (*a, *b, 1),
                [a, b, c] => (*a, *b, *c),
                _ => (0, 0, 1),
            };
            if step == 0 {
                return Err("range() arg 3 must not be zero".into());
            }
            let count = if step > 0 {
                (stop.saturating_sub(start)).max(0) / step
                    + i64::from((stop - start).max(0) % step != 0)
            } else {
                (start.saturating_sub(stop)).max(0) / -step
                    + i64::from((start - stop).max(0) % -step != 0)
            };
            check_len(usize::try_from(count).unwrap_or(usize::MAX))?;
            Ok(Value::List(Rc::new(
                (0..count).map(|k| Value::Int(start + k * step)).collect(),
            )))
        }
        "enumerate" => {
            nargs(name, args, 1, 1)?;
            Ok(Value::List(Rc::new(
                items(&args[0])?
                    .into_iter()
                    .enumerate()
                    .map(|(i, v)| Value::Tuple(Rc::new(vec![Value::Int(i as i64), v])))
                    .collect(),
            )))
        }
        "zip" => {
            let lists: Vec<Vec<Value>> = args.iter().map(items).collect::<Result<_, _>>()?;
            let n = lists.iter().map(Vec::len).min().unwrap_or(0);
            Ok(Value::List(Rc::new(
                (0..n)
                    .map(|k| Value::Tuple(Rc::new(lists.iter().map(|l| l[k].clone()).collect())))
                    .collect(),
            )))
        }
        "divmod" => {
            nargs(name, args, 2, 2)?;
            Ok(Value::Tuple(Rc::new(vec![
                binary("//", &args[0], &args[1])?,
                binary("%", &args[0], &args[1])?,
            ])))
        }
        "map" => Err("map() is not supported (it takes a function)".into()),
        "tokenize" => {
            nargs(name, args, 1, 3)?;
            let Value::Str(s) = &args[0] else {
                return Err("tokenize() takes a string".into());
            };
            let sep = match args.get(1) {
                Some(Value::Str(t)) => t.to_string(),
                _ => ",; ".to_string(),
            };
            let skip = args.get(2).is_none_or(Value::truthy);
            Ok(Value::List(Rc::new(
                s.split(|c| sep.contains(c))
                    .filter(|t| !skip || !t.is_empty())
                    .map(Value::str)
                    .collect(),
            )))
        }
        _ => Err(format!("{name}() is not supported")),
    }
}

fn method(obj: &Value, name: &str, args: &[Value]) -> Result<Value, String> {
    let str_arg = |i: usize| -> Result<String, String> {
        match args.get(i) {
            Some(Value::Str(s)) => Ok(s.to_string()),
            Some(v) => Err(format!("must be str, not {}", v.type_name())),
            None => Err(format!("{name}() missing an argument")),
        }
    };
    match obj {
        Value::Str(s) => {
            let s: &str = s;
            Ok(match name {
                "upper" => Value::str(&s.to_uppercase()),
                "lower" => Value::str(&s.to_lowercase()),
                "strip" => Value::str(s.trim()),
                "lstrip" => Value::str(s.trim_start()),
                "rstrip" => Value::str(s.trim_end()),
                "title" | "capitalize" => {
                    let mut c = s.chars();
                    Value::str(&match c.next() {
                        Some(f) => {
                            f.to_uppercase().collect::<String>() + &c.as_str().to_lowercase()
                        }
                        None => String::new(),
                    })
                }
                "isdigit" => Value::Bool(!s.is_empty() && s.chars().all(|c| c.is_ascii_digit())),
                "split" => Value::List(Rc::new(match args.first() {
                    None | Some(Value::None) => s.split_whitespace().map(Value::str).collect(),
                    Some(_) => {
                        let sep = str_arg(0)?;
                        if sep.is_empty() {
                            return Err("empty separator".into());
                        }
                        s.split(sep.as_str()).map(Value::str).collect()
                    }
                })),
                "replace" => {
                    let out = s.replace(&str_arg(0)?, &str_arg(1)?);
                    check_len(out.len())?;
                    Value::str(&out)
                }
                "startswith" => Value::Bool(s.starts_with(&str_arg(0)?)),
                "endswith" => Value::Bool(s.ends_with(&str_arg(0)?)),
                "find" => Value::Int(
                    s.find(&str_arg(0)?)
                        .map_or(-1, |k| s[..k].chars().count() as i64),
                ),
                "count" => Value::Int(s.matches(&str_arg(0)?).count() as i64),
                "zfill" => {
                    let w = args
                        .first()
                        .and_then(Value::as_int)
                        .unwrap_or(0)
                        .clamp(0, 4096) as usize;
                    let n = s.chars().count();
                    Value::str(&format!("{}{s}", "0".repeat(w.saturating_sub(n))))
                }
                "join" => {
                    let parts = items(args.first().ok_or("join() takes one argument")?)?;
                    let strs: Vec<String> = parts
                        .iter()
                        .map(|p| match p {
                            Value::Str(t) => Ok(t.to_string()),
                            v => Err(format!(
                                "sequence item: expected str instance, {} found",
                                v.type_name()
                            )),
                        })
                        .collect::<Result<_, _>>()?;
                    let out = strs.join(s);
                    check_len(out.len())?;
                    Value::str(&out)
                }
                "format" => {
                    // Positional `{}` / `{0}` fields only.
                    let mut out = String::new();
                    let mut auto = 0;
                    let mut rest = s;
                    while let Some(k) = rest.find(['{', '}']) {
                        out.push_str(&rest[..k]);
                        let r = &rest[k..];
                        if r.starts_with("{{") || r.starts_with("}}") {
                            out.push_str(&r[..1]);
                            rest = &r[2..];
                            continue;
                        }
                        let end = r
                            .find('}')
                            .ok_or("Single '{' encountered in format string")?;
                        let field = &r[1..end];
                        let i = if field.is_empty() {
                            auto += 1;
                            auto - 1
                        } else {
                            field.parse::<usize>().map_err(|_| {
                                format!("format field '{{{field}}}' is not supported")
                            })?
                        };
                        out.push_str(
                            &args
                                .get(i)
                                .ok_or("Replacement index out of range")?
                                .to_py_str(),
                        );
                        rest = &r[end + 1..];
                    }
                    out.push_str(rest);
                    Value::str(&out)
                }
                _ => return Err(format!("'str' object has no attribute '{name}'")),
            })
        }
        Value::Dict(d) => match name {
            "get" => {
                nargs(name, args, 1, 2)?;
                Ok(d.iter()
                    .find(|(k, _)| k.py_eq(&args[0]))
                    .map(|(_, v)| v.clone())
                    .unwrap_or_else(|| args.get(1).cloned().unwrap_or(Value::None)))
            }
            "keys" => Ok(Value::List(Rc::new(
                d.iter().map(|(k, _)| k.clone()).collect(),
            ))),
            "values" => Ok(Value::List(Rc::new(
                d.iter().map(|(_, v)| v.clone()).collect(),
            ))),
            _ => Ok(Value::List(Rc::new(
                d.iter()
                    .map(|(k, v)| Value::Tuple(Rc::new(vec![k.clone(), v.clone()])))
                    .collect(),
            ))),
        },
        Value::List(l) => {
            nargs(name, args, 1, 1)?;
            if name == "count" {
                Ok(Value::Int(
                    l.iter().filter(|x| x.py_eq(&args[0])).count() as i64
                ))
            } else {
                l.iter()
                    .position(|x| x.py_eq(&args[0]))
                    .map(|k| Value::Int(k as i64))
                    .ok_or_else(|| format!("{} is not in list", args[0].to_py_str()))
            }
        }
        _ => Err(format!(
            "'{}' object has no attribute '{name}'",
            obj.type_name()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct NoHost;
    impl Host for NoHost {
        fn lookup(&mut self, name: &str) -> Result<Option<Value>, String> {
            Ok(match name {
                "x" => Some(Value::Int(3)),
                "l" => Some(Value::List(Rc::new(vec![Value::Int(1), Value::Float(2.5)]))),
                _ => None,
            })
        }
        fn lookup_in(
            &mut self,
            _: &crate::xacro::scope::ScopeRef,
            _: &str,
        ) -> Result<Option<Value>, String> {
            Ok(None)
        }
        fn xacro_call(&mut self, name: &str, _: &[Value]) -> Result<Value, String> {
            Err(format!("no {name}"))
        }
    }

    fn ev(s: &str) -> String {
        match eval(s, &mut NoHost) {
            Ok(v) => v.to_py_str(),
            Err(e) => format!("error: {e}"),
        }
    }

    #[test]
    fn python_semantics() {
        for (src, want) in [
            ("1 + 2 * 3", "7"),
            ("7 / 2", "3.5"),
            ("7 // 2", "3"),
            ("-7 // 2", "-4"),
            ("-7 % 3", "2"),
            ("7 % -3", "-2"),
            ("-7.5 % 2", "0.5"),
            ("2 ** 10", "1024"),
            ("2 ** -1", "0.5"),
            ("-2 ** 2", "-4"),
            ("x * 2 if x > 2 else 0", "6"),
            ("1 < x < 5", "True"),
            ("not x == 3 or 'a'", "a"),
            ("'ab' * 2 + 'c'", "ababc"),
            ("l[-1]", "2.5"),
            ("l[::-1]", "[2.5, 1]"),
            ("[1, 'a', (2,)]", "[1, 'a', (2,)]"),
            ("{'a': 1}['a']", "1"),
            ("pi / 2", "1.5707963267948966"),
            ("math.cos(0)", "1.0"),
            ("radians(180)", "3.141592653589793"),
            ("degrees(pi)", "180.0"),
            ("round(2.5)", "2"),
            ("round(0.125, 2)", "0.12"),
            ("int('12') + float('1.5')", "13.5"),
            ("len('abc') + len(l)", "5"),
            ("'b' in 'abc'", "True"),
            ("2 not in l", "True"),
            ("True + 1", "2"),
            ("str(1.0) + str(None)", "1.0None"),
            ("min(3, 1, 2), max([1, 4])", "(1, 4)"),
            ("'a-b'.split('-')", "['a', 'b']"),
            ("0.1 + 0.2", "0.30000000000000004"),
            ("1e-5 * 1", "1e-05"),
            ("python.abs(-2)", "2"),
        ] {
            assert_eq!(ev(src), want, "{src}");
        }
    }

    #[test]
    fn percent_formatting_gives_what_python_gives() {
        // Each expected string is what CPython 3.11 prints.
        for (src, want) in [
            ("'%.2f' % 0.3", "0.30"),
            ("'%d' % 3", "3"),
            ("'%s_x' % 'a'", "a_x"),
            ("'%s_%d_%.3f' % ('arm', 2, 0.12345)", "arm_2_0.123"),
            ("'%5.1f|%-6d|%+d|% d' % (3.14159, 42, 7, 7)", "  3.1|42    |+7| 7"),
            ("'%05d|%x|%X|%#o|%o' % (-42, 255, 255, 8, 8)", "-0042|ff|FF|0o10|10"),
            (
                "'%e|%.2E|%g|%g|%g|%.3g|%#g' % (12345.678, 0.000123, 0.0001, 1e-5, 123456789.0, 2.0/3, 1.5)",
                "1.234568e+04|1.23E-04|0.0001|1e-05|1.23457e+08|0.667|1.50000",
            ),
            ("'%s|%r|%s|%s' % (1.5, 'q', True, [1, 2])", "1.5|'q'|True|[1, 2]"),
            ("'%d%%' % 50", "50%"),
            ("'%d' % 3.9", "3"),
            ("'%.0f' % 2.5", "2"),
            ("'%f' % -0.0", "-0.000000"),
            ("'%c%c' % (65, 'b')", "Ab"),
            ("'%.1s' % 'abc'", "a"),
            ("'%8.3e' % 1e100", "1.000e+100"),
            ("len('%.2000f' % 1)", "2002"),
            ("len('%2000000d' % 7)", "2000000"),
            ("len('%.1100e' % 1)", "1106"),
            ("('%.30f' % 0.1)[-10:]", "1115123126"),
        ] {
            assert_eq!(ev(src), want, "{src}");
        }
        for (src, want) in [
            ("'%d %d' % 1", "not enough arguments"),
            ("'%d' % (1, 2)", "not all arguments converted"),
            ("'%(a)s' % 1", "mapping key is not supported"),
            ("'%*d' % (3, 1)", "'*' width"),
            ("'%d' % 'a'", "a real number is required, not str"),
            ("'%y' % 1", "unsupported format character 'y'"),
        ] {
            let got = ev(src);
            assert!(
                got.starts_with("error:") && got.contains(want),
                "{src}: {got}"
            );
        }
    }

    #[test]
    fn rejects_what_python_cannot_or_xacro_forbids() {
        for (src, want) in [
            ("y", "name 'y' is not defined"),
            ("__import__('os')", "invalid name"),
            ("x.__class__", "invalid name"),
            ("1 / 0", "division by zero"),
            ("'a' + 1", "unsupported operand"),
            ("2 ** 100", "overflow"),
            ("'a' * 100000000", "longer than"),
            ("(lambda: 1)()", "lambda"),
            ("[a for a in l]", "comprehensions"),
            ("1 +", "syntax"),
            ("math.sqrt(-1)", "domain"),
        ] {
            let got = ev(src);
            assert!(
                got.starts_with("error:") && got.contains(want),
                "{src}: {got}"
            );
        }
        let deep = format!("{}1{}", "(".repeat(200), ")".repeat(200));
        assert!(ev(&deep).contains("nested deeper"));
    }
}
