//! Symbol and macro tables: one per file level, macro call and include
//! namespace, each with a parent (xacro scopes dynamically: a macro body
//! sees the caller's symbols).

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use super::dom::Element;
use super::value::Value;

/// A shared symbol table.
pub type ScopeRef = Rc<RefCell<Scope>>;

/// One symbol.
#[derive(Clone, Debug)]
pub enum Entry {
    /// Text evaluated at first use (lazy properties).
    Lazy(String, super::dom::Pos),
    /// An evaluated value.
    Value(Value),
    /// A block (`*param`, `**param`, block property): the element.
    Block(Rc<Element>),
}

/// A symbol table.
#[derive(Debug, Default)]
pub struct Scope {
    /// The symbols defined here.
    pub vars: HashMap<String, Entry>,
    /// The enclosing table; `None` at file level.
    pub parent: Option<ScopeRef>,
    /// Whether this is an include namespace (`ns="..."`).
    pub namespace: bool,
    /// Lazy symbols being evaluated now, to report circular definitions.
    pub resolving: Vec<String>,
}

impl Scope {
    /// A new table under `parent`.
    pub fn child(parent: Option<ScopeRef>, namespace: bool) -> ScopeRef {
        Rc::new(RefCell::new(Scope {
            parent,
            namespace,
            ..Scope::default()
        }))
    }
}

/// The table that holds `name`, searching `scope` and its parents.
pub fn holder(scope: &ScopeRef, name: &str) -> Option<ScopeRef> {
    let mut s = Some(scope.clone());
    while let Some(cur) = s {
        if cur.borrow().vars.contains_key(name) {
            return Some(cur);
        }
        s = cur.borrow().parent.clone();
    }
    None
}

/// The file-level table above `scope`.
pub fn top(scope: &ScopeRef) -> ScopeRef {
    let mut cur = scope.clone();
    loop {
        let parent = cur.borrow().parent.clone();
        match parent {
            Some(p) => cur = p,
            None => return cur,
        }
    }
}

/// A macro definition.
#[derive(Debug)]
pub struct Macro {
    /// Its name (without `xacro:`).
    pub name: String,
    /// Parameter names in order, blocks with their `*` / `**`.
    pub params: Vec<String>,
    /// Defaults: (forward with `^`, default text).
    pub defaults: HashMap<String, (bool, Option<String>)>,
    /// The `xacro:macro` element.
    pub body: Rc<Element>,
}

/// A shared macro table.
pub type MacrosRef = Rc<RefCell<Macros>>;

/// A macro or a namespace of macros.
#[derive(Clone, Debug)]
pub enum MacroEntry {
    /// A macro.
    Macro(Rc<Macro>),
    /// The macros of an `xacro:include ns="..."`.
    Namespace(MacrosRef),
}

/// A macro table.
#[derive(Debug, Default)]
pub struct Macros {
    /// The macros defined here.
    pub map: HashMap<String, MacroEntry>,
    /// The enclosing table.
    pub parent: Option<MacrosRef>,
}

impl Macros {
    /// A new table under `parent`.
    pub fn child(parent: Option<MacrosRef>) -> MacrosRef {
        Rc::new(RefCell::new(Macros {
            map: HashMap::new(),
            parent,
        }))
    }
}

/// `name` in `macros` or its parents.
pub fn lookup_macro(macros: &MacrosRef, name: &str) -> Option<MacroEntry> {
    let mut s = Some(macros.clone());
    while let Some(cur) = s {
        if let Some(e) = cur.borrow().map.get(name) {
            return Some(e.clone());
        }
        s = cur.borrow().parent.clone();
    }
    None
}
