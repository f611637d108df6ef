//! Structural checks of a [`Document`]: unique names, known links, one tree
//! (no second parent, no cycle, one root), mimic relations, limits.

use std::collections::HashMap;

use super::document::{Document, JointKind};
use super::{ErrorKind, Location, RawError, RawWarning, WarningKind};

/// The kinematic tree of a checked document (indices into its links and joints).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tree {
    /// The root link.
    pub root: usize,
    /// For each link, the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// For each link, the joints whose parent it is, in file order.
    pub child_joints: Vec<Vec<usize>>,
    /// For each joint, its parent and child link.
    pub joint_links: Vec<(usize, usize)>,
    /// Every link, depth-first from the root (children in file order).
    pub depth_first: Vec<usize>,
}

/// A place known by its byte offset only, until [`RawError::locate`].
fn at(offset: usize) -> Box<Location> {
    Box::new(Location {
        offset,
        ..Location::default()
    })
}

/// Checks the structure of `doc` and returns its tree; appends warnings.
///
/// # Errors
/// A [`RawError`] (byte offset) for duplicate names, unknown links, a link
/// with two parents, cycles, several roots, bad mimic relations and
/// `lower > upper`.
pub fn validate(doc: &Document, warnings: &mut Vec<RawWarning>) -> Result<Tree, RawError> {
    let mut link_of: HashMap<&str, usize> = HashMap::with_capacity(doc.links.len());
    for (i, l) in doc.links.iter().enumerate() {
        if let Some(&first) = link_of.get(l.name.as_str()) {
            return Err(RawError::new(
                l.offset,
                ErrorKind::DuplicateLink {
                    name: l.name.clone(),
                    first: at(doc.links[first].offset),
                },
            ));
        }
        link_of.insert(&l.name, i);
    }
    let mut joint_of: HashMap<&str, usize> = HashMap::with_capacity(doc.joints.len());
    for (i, j) in doc.joints.iter().enumerate() {
        if let Some(&first) = joint_of.get(j.name.as_str()) {
            return Err(RawError::new(
                j.offset,
                ErrorKind::DuplicateJoint {
                    name: j.name.clone(),
                    first: at(doc.joints[first].offset),
                },
            ));
        }
        joint_of.insert(&j.name, i);
    }

    let n = doc.links.len();
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut joint_links = Vec::with_capacity(doc.joints.len());
    for (ji, j) in doc.joints.iter().enumerate() {
        let find = |name: &str, role: &'static str, at: usize| {
            link_of.get(name).copied().ok_or_else(|| {
                RawError::new(
                    at,
                    ErrorKind::UnknownLink {
                        joint: j.name.clone(),
                        role,
                        link: name.to_string(),
                        suggestion: super::suggest(
                            name,
                            &j.name,
                            doc.links.iter().map(|l| l.name.as_str()),
                        ),
                    },
                )
            })
        };
        let p = find(&j.parent, "parent", j.parent_at)?;
        let c = find(&j.child, "child", j.child_at)?;
        if p == c {
            return Err(RawError::new(
                j.child_at,
                ErrorKind::SelfJoint {
                    joint: j.name.clone(),
                    link: j.child.clone(),
                },
            ));
        }
        if let Some(first) = parent_joint[c] {
            return Err(RawError::new(
                j.child_at,
                ErrorKind::TwoParents {
                    link: j.child.clone(),
                    first: doc.joints[first].name.clone(),
                    first_at: at(doc.joints[first].offset),
                    second: j.name.clone(),
                },
            ));
        }
        parent_joint[c] = Some(ji);
        child_joints[p].push(ji);
        joint_links.push((p, c));
    }

    // Depth-first from every root, without recursion (chains can be deep).
    let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
    let mut reached = vec![false; n];
    let mut depth_first = Vec::with_capacity(n);
    let mut stack = Vec::new();
    for &r in &roots {
        stack.push(r);
        while let Some(l) = stack.pop() {
            reached[l] = true;
            depth_first.push(l);
            stack.extend(child_joints[l].iter().rev().map(|&j| joint_links[j].1));
        }
    }
    if let Some(start) = (0..n).find(|&l| !reached[l]) {
        // Every unreached link has a parent; walking up must close a loop.
        let mut seen = vec![usize::MAX; n];
        let mut path = Vec::new();
        let mut cur = start;
        while seen[cur] == usize::MAX {
            seen[cur] = path.len();
            path.push(cur);
            let Some(j) = parent_joint[cur] else { break };
            cur = joint_links[j].0;
        }
        let mut cycle: Vec<usize> = path[seen[cur].min(path.len())..].to_vec();
        cycle.reverse();
        let closing = parent_joint[cycle[0]].unwrap_or(0);
        let mut names: Vec<String> = cycle.iter().map(|&l| doc.links[l].name.clone()).collect();
        names.push(doc.links[cycle[0]].name.clone());
        return Err(RawError::new(
            doc.joints.get(closing).map_or(doc.offset, |j| j.offset),
            ErrorKind::Cycle(names),
        ));
    }
    if roots.len() > 1 {
        return Err(RawError::new(
            doc.links[roots[1]].offset,
            ErrorKind::SeveralRoots(roots.iter().map(|&l| doc.links[l].name.clone()).collect()),
        ));
    }
    let root = roots[0];

    // Mimic: known, one-valued masters, no cycles.
    let scalar = |k: JointKind| {
        matches!(
            k,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        )
    };
    let mut master: Vec<Option<usize>> = vec![None; doc.joints.len()];
    let mut mimic_on_fixed: Option<usize> = None;
    for (ji, j) in doc.joints.iter().enumerate() {
        let Some(m) = &j.mimic else { continue };
        if j.kind == JointKind::Fixed {
            // Reduced models fix joints but keep their <mimic>; nothing to follow.
            match mimic_on_fixed {
                Some(i) => {
                    if let WarningKind::MimicOnFixed(list) = &mut warnings[i].kind {
                        list.push(j.name.clone());
                    }
                }
                None => {
                    mimic_on_fixed = Some(warnings.len());
                    warnings.push(RawWarning {
                        offset: m.at,
                        kind: WarningKind::MimicOnFixed(vec![j.name.clone()]),
                    });
                }
            }
            continue;
        }
        let Some(&mi) = joint_of.get(m.joint.as_str()) else {
            return Err(RawError::new(
                m.at,
                ErrorKind::UnknownMimic {
                    joint: j.name.clone(),
                    master: m.joint.clone(),
                    // Not the joint itself: following it is a cycle.
                    suggestion: super::suggest(
                        &m.joint,
                        &j.name,
                        doc.joints
                            .iter()
                            .map(|k| k.name.as_str())
                            .filter(|k| *k != j.name),
                    ),
                },
            ));
        };
        let mk = doc.joints[mi].kind;
        if !scalar(j.kind) || !scalar(mk) {
            return Err(RawError::new(
                m.at,
                ErrorKind::BadMimic {
                    joint: j.name.clone(),
                    joint_kind: j.kind.as_str(),
                    master: m.joint.clone(),
                    master_kind: mk.as_str(),
                },
            ));
        }
        master[ji] = Some(mi);
    }
    // 0 = unvisited, 1 = on the current walk, 2 = done.
    let mut state = vec![0u8; doc.joints.len()];
    for start in 0..doc.joints.len() {
        let mut walk = Vec::new();
        let mut cur = start;
        while state[cur] == 0 {
            state[cur] = 1;
            walk.push(cur);
            match master[cur] {
                Some(m) => cur = m,
                None => break,
            }
        }
        if state[cur] == 1 && master[cur].is_some() {
            let from = walk.iter().position(|&k| k == cur).unwrap_or(0);
            let mut names: Vec<String> = walk[from..]
                .iter()
                .map(|&k| doc.joints[k].name.clone())
                .collect();
            names.push(doc.joints[cur].name.clone());
            let at = doc.joints[cur].mimic.as_ref().map_or(0, |m| m.at);
            return Err(RawError::new(at, ErrorKind::MimicCycle(names)));
        }
        for k in walk {
            state[k] = 2;
        }
    }

    for j in &doc.joints {
        if let (Some(l), true) = (
            j.limit,
            matches!(j.kind, JointKind::Revolute | JointKind::Prismatic),
        ) {
            // 170 where 2.97 was meant. Beyond two turns, not one: real arms
            // have wrists of ±400° (6.98 rad) and more; and not beyond ten
            // turns in degrees, where ±1e16 means "no limit".
            let (m, turns2) = (
                l.lower.abs().max(l.upper.abs()),
                2.0 * std::f64::consts::TAU,
            );
            if j.kind == JointKind::Revolute && m > turns2 + 1e-6 && m <= 3600.0 {
                warnings.push(RawWarning {
                    offset: l.offset,
                    kind: WarningKind::LimitInDegrees {
                        joint: j.name.clone(),
                        lower: l.lower,
                        upper: l.upper,
                    },
                });
            }
            if l.lower > l.upper {
                // PyBullet's files write lower > upper for "no limit";
                // the model builder reads it the same way.
                warnings.push(RawWarning {
                    offset: l.offset,
                    kind: WarningKind::LimitOrder {
                        joint: j.name.clone(),
                        lower: l.lower,
                        upper: l.upper,
                    },
                });
            }
        }
    }

    // A joint whose child is the link of its name has that link's frame:
    // one place, one name. Any other joint named like a link is a second
    // frame of that name, which lookups by name do not reach.
    for (ji, j) in doc.joints.iter().enumerate() {
        if link_of.contains_key(j.name.as_str()) && doc.links[joint_links[ji].1].name != j.name {
            warnings.push(RawWarning {
                offset: j.offset,
                kind: WarningKind::SharedName {
                    name: j.name.clone(),
                    child: j.child.clone(),
                },
            });
        }
    }
    if let Some(i) = &doc.links[root].inertial {
        warnings.push(RawWarning {
            offset: i.offset,
            kind: WarningKind::RootInertia(doc.links[root].name.clone()),
        });
    }
    for l in &doc.links {
        for v in &l.visuals {
            let Some(m) = &v.material else { continue };
            let defines = m.color.is_some() || m.texture.is_some();
            if !defines && !m.name.is_empty() && !doc.materials.iter().any(|g| g.name == m.name) {
                warnings.push(RawWarning {
                    offset: m.offset,
                    kind: WarningKind::UndefinedMaterial(m.name.clone()),
                });
            }
        }
    }
    warnings.sort_by_key(|w| w.offset);

    Ok(Tree {
        root,
        parent_joint,
        child_joints,
        joint_links,
        depth_first,
    })
}
