//! Text and JSON rendering of poses.

use fkin::Transform;
use serde_json::{json, Value};

/// A number for people: fixed 6 decimals, no negative zero.
pub fn num(v: f64) -> String {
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
        "  rpy         r p y    = {} {} {} rad  ({:.3}° {:.3}° {:.3}°)\n",
        num(r[0]),
        num(r[1]),
        num(r[2]),
        r[0].to_degrees() + 0.0,
        r[1].to_degrees() + 0.0,
        r[2].to_degrees() + 0.0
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
