//! Text and JSON rendering of poses.

use fkin::Transform;
use serde_json::{json, Value};

/// `s` with control characters (newlines, NUL, escape) written as escapes,
/// so that a name from a file cannot break a line of text output.
pub fn printable(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_string();
    }
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The configuration for a header line: with `deg`, angles in degrees
/// marked `°` (as they were given); otherwise every value as it is used
/// (radians and metres).
pub fn q_list(model: &fkin::Model, q: &[f64], deg: bool) -> String {
    let vars = model.variables();
    q.iter()
        .enumerate()
        .map(|(k, v)| {
            let angle = vars.get(k).map(|x| x.kind) == Some(fkin::model::VariableKind::Angle);
            if deg && angle {
                format!("{}°", num(v.to_degrees()))
            } else {
                num(*v)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A number for people: fixed 6 decimals (scientific from 10⁶ m on), no negative zero.
pub fn num(v: f64) -> String {
    if v.abs() >= 1e6 {
        return format!("{v:.6e}");
    }
    let s = format!("{:.6}", v);
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// `v` with `decimals` decimals and no negative zero (`-0.000` is `0.000`).
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A pose as a readable block: matrix, position, RPY, quaternion.
pub fn pose_text(name: &str, t: &Transform) -> String {
    let m = t.to_matrix();
    let mut s = format!("frame {name}\n");
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|&v| num(v)).collect())
        .collect();
    let w = cells.iter().flatten().map(|c| c.len()).max().unwrap_or(1);
    for row in &cells {
        let line: Vec<String> = row.iter().map(|c| format!("{c:>w$}")).collect();
        s.push_str(&format!("  [ {} ]\n", line.join("  ")));
    }
    let p = t.translation;
    s.push_str(&format!(
        "  position    x y z    = {} {} {} m\n",
        num(p[0]),
        num(p[1]),
        num(p[2])
    ));
    let r = t.rotation.to_rpy();
    s.push_str(&format!(
        "  rpy         r p y    = {} {} {} rad  ({}° {}° {}°)\n",
        num(r[0]),
        num(r[1]),
        num(r[2]),
        fixed(r[0].to_degrees(), 3),
        fixed(r[1].to_degrees(), 3),
        fixed(r[2].to_degrees(), 3)
    ));
    let q = t.rotation.to_quaternion();
    s.push_str(&format!(
        "  quaternion x y z w  = {} {} {} {}\n",
        num(q.x),
        num(q.y),
        num(q.z),
        num(q.w)
    ));
    s
}

/// A 4×4 matrix as JSON rows.
pub fn matrix_json(t: &Transform) -> Value {
    json!(t.to_matrix())
}

/// JSON with two-space indentation, but arrays of numbers on one line, so
/// that a 4×4 matrix reads as four rows.
pub fn json_pretty(v: &Value) -> String {
    let mut out = String::new();
    write_json(v, 0, &mut out);
    out
}

fn write_json(v: &Value, depth: usize, out: &mut String) {
    let pad = |d: usize| "  ".repeat(d);
    match v {
        Value::Array(items) if items.iter().all(|x| !x.is_array() && !x.is_object()) => {
            let parts: Vec<String> = items.iter().map(|x| x.to_string()).collect();
            out.push('[');
            out.push_str(&parts.join(", "));
            out.push(']');
        }
        Value::Array(items) if items.is_empty() => out.push_str("[]"),
        Value::Array(items) => {
            out.push_str("[\n");
            for (i, x) in items.iter().enumerate() {
                out.push_str(&pad(depth + 1));
                write_json(x, depth + 1, out);
                out.push_str(if i + 1 < items.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(depth));
            out.push(']');
        }
        Value::Object(map) if map.is_empty() => out.push_str("{}"),
        Value::Object(map) => {
            out.push_str("{\n");
            for (i, (k, x)) in map.iter().enumerate() {
                out.push_str(&pad(depth + 1));
                out.push_str(&Value::String(k.clone()).to_string());
                out.push_str(": ");
                write_json(x, depth + 1, out);
                out.push_str(if i + 1 < map.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(depth));
            out.push('}');
        }
        other => out.push_str(&other.to_string()),
    }
}

/// `n` and the noun, singular for one: `1 joint`, `2 joints`, `0 joints`.
pub fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// `q has N values: a, b` (`1 value`; `no values` when nothing moves).
pub fn q_values(what: &str, names: &[&str]) -> String {
    match names.len() {
        0 => format!("{what} has no values (no joint moves)"),
        n => format!(
            "{what} has {}: {}",
            counted(n, "value", "values"),
            names.join(", ")
        ),
    }
}
