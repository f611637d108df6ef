//! The default end effector of a robot, by a stated rule, with the reason
//! and the other candidates (one per limb).
//!
//! The rule:
//! 1. *Arm joints* are the moving joints that are not mimic joints and do
//!    not only drive a gripper: a joint with no arm joint below it that other
//!    joints mimic, or — the last moving joint after at least four
//!    independent ones — whose name holds `gripper`, `finger`, `jaw` or
//!    `thumb` (Panda's `panda_finger_joint1`, a Robotiq `finger_joint`, a
//!    single-jaw `gripper` joint), is a gripper joint.
//! 2. A *limb* ends at an arm joint with no arm joint below it; its *length*
//!    is the number of arm joints from the root to it. The longest limb is
//!    the arm; ties go to the first in depth-first order (file order for
//!    URDF), and are reported. Limbs that differ only in their last joint
//!    (two independent fingers) end at the joint before; a *hand* — an arm
//!    joint with several limbs of at most four joints below it, or three
//!    limbs or more of any length, and more joints above than below — ends
//!    its limbs there (G1's fingers, and TIAGo's of seven joints each).
//! 3. The end effector is the frame rigidly attached after the limb's last
//!    joint: a tool frame if there is one, else the link frame farthest from
//!    that joint (the tool point sticks out: `panda_hand_tcp`, UR's
//!    `tool0`), the later one when several are as far.
//!
//! A robot without moving joints gets its last link frame. A DH table or a
//! product of exponentials marks no gripper joint (its rows are the arm to
//! the frame it was written for: [`crate::model::ModelBuilder::set_ends_at_last_frame`]).
//!
//! ```
//! let model = fkin::robots::by_name("puma560").unwrap();
//! let choice = fkin::end_effector::choose(&model);
//! assert_eq!(choice.frame, model.end_effector());
//! assert_eq!(choice.arm_joints, 6);
//! ```

use crate::model::{FrameId, FrameKind, JointId, Model};

/// Words that mark a joint at the end of a limb as driving a gripper.
const GRIPPER_WORDS: [&str; 4] = ["gripper", "finger", "jaw", "thumb"];

/// Independent joints above a last joint for its name to mark a gripper.
const NAMED_GRIPPER_AFTER: usize = 4;

/// The most joints a finger of a hand has below the palm.
const HAND_FINGER: usize = 4;

/// Limbs below one joint that make it a hand whatever their length (still
/// shorter than the arm above).
const HAND_FINGERS: usize = 3;

/// A candidate end effector: the frame after one limb's last arm joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// The frame.
    pub frame: FrameId,
    /// The limb's last arm joint (`None` for a robot that does not move).
    pub last_joint: Option<JointId>,
    /// Arm joints from the root to it.
    pub arm_joints: usize,
}

/// The chosen end effector and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// The frame chosen.
    pub frame: FrameId,
    /// The last arm joint above it (`None` when nothing moves).
    pub last_joint: Option<JointId>,
    /// Arm joints from the root to it.
    pub arm_joints: usize,
    /// Every limb's end, longest first (the chosen one first).
    pub candidates: Vec<Candidate>,
    /// The reason, in words.
    pub reason: String,
}

impl Choice {
    /// Whether the choice needs saying: there were other limbs' ends, or
    /// the frame is not simply the model's last link or tool frame (the
    /// front ends then print or keep [`Choice::reason`]).
    pub fn needs_note(&self, model: &Model) -> bool {
        let last = model
            .frames()
            .iter()
            .rposition(|f| matches!(f.kind, FrameKind::Link | FrameKind::Tool));
        self.candidates.len() > 1 || last != Some(self.frame.0)
    }

    /// Whether the chosen limb's end was one of several equally long ones.
    pub fn tied(&self) -> bool {
        self.candidates
            .get(1)
            .is_some_and(|c| c.arm_joints == self.arm_joints)
    }
}

/// Chooses the end effector of `model` by the rule of the module docs.
pub fn choose(model: &Model) -> Choice {
    // A table's rows are all arm joints: none is a gripper's by its name.
    if model.ends_at_last_frame() {
        return choose_marking(model, false);
    }
    let choice = choose_marking(model, true);
    if choice.last_joint.is_some() {
        return choice;
    }
    // Every independent joint drives a gripper (a robot whose only joint
    // moves mimic joints): those joints are then its arm.
    let mut arm = choose_marking(model, false);
    if let Some(j) = arm.last_joint {
        arm.reason = format!(
            "the frame after '{}', the end of the longest chain of moving joints ({}): every \
             independent joint drives mimic joints, so those are taken as the arm",
            model.joints()[j.0].name,
            arm.arm_joints
        );
        return arm;
    }
    choice
}

/// [`choose`], with (`grippers`) or without the joints that drive a gripper
/// left out of the arm.
fn choose_marking(model: &Model, grippers: bool) -> Choice {
    let joints = model.joints();
    let frames = model.frames();
    let n = joints.len();
    let moving = |j: usize| j > 0;
    let mut mimicked = vec![false; n];
    for j in joints {
        if let Some((m, _, _)) = j.mimic {
            mimicked[m.0] = true;
        }
    }
    // Independent moving joints strictly above each joint, and whether any
    // moving joint lies below it.
    // (Without gripper marking, mimic joints count as arm joints too.)
    let independent = |j: usize| moving(j) && (joints[j].mimic.is_none() || !grippers);
    let mut above = vec![0usize; n];
    let mut moving_below = vec![false; n];
    for j in 1..n {
        let p = joints[j].parent.0;
        above[j] = above[p] + usize::from(p > 0 && independent(p));
        moving_below[p] = true;
    }
    // Bottom-up (parents come first): arm joints and whether one lies below.
    let mut arm_below = vec![false; n];
    let mut arm = vec![false; n];
    for j in (1..n).rev() {
        // A name marks a gripper only on a last joint after a whole arm
        // (a finger robot's own joints are its arm).
        let name = joints[j].name.to_ascii_lowercase();
        let named = !moving_below[j]
            && above[j] >= NAMED_GRIPPER_AFTER
            && GRIPPER_WORDS.iter().any(|w| name.contains(w));
        let drives_gripper = grippers && (mimicked[j] || named) && !arm_below[j];
        arm[j] = independent(j) && !drives_gripper;
        let p = joints[j].parent.0;
        if p != j {
            arm_below[p] |= arm[j] || arm_below[j];
        }
    }
    // Top-down: arm joints from the root to each joint (inclusive).
    let mut count = vec![0usize; n];
    for j in 1..n {
        count[j] = count[joints[j].parent.0] + usize::from(arm[j]);
    }
    // The nearest arm joint at or above each joint.
    let mut arm_at = vec![None; n];
    for j in 1..n {
        arm_at[j] = if arm[j] {
            Some(j)
        } else {
            arm_at[joints[j].parent.0]
        };
    }
    let is_end: Vec<bool> = (0..n).map(|j| j > 0 && arm[j] && !arm_below[j]).collect();
    // Bottom-up: limb ends below each joint and the longest of them.
    let mut ends_below = vec![0usize; n];
    let mut deepest = vec![0usize; n];
    for j in (1..n).rev() {
        if is_end[j] {
            ends_below[j] += 1;
            deepest[j] = deepest[j].max(count[j]);
        }
        let p = joints[j].parent.0;
        ends_below[p] += ends_below[j];
        deepest[p] = deepest[p].max(deepest[j]);
    }
    // A hand: the deepest arm joint above a limb end with several short
    // limbs (fingers, at most HAND_FINGER joints) below it and a longer arm
    // above; the limb ends there.
    let hand = |e: usize| -> usize {
        let mut a = arm_at[joints[e].parent.0];
        while let Some(k) = a {
            if ends_below[k] >= 2 {
                let below = deepest[k] - count[k];
                // Two or more short fingers, or three or more fingers
                // (TIAGo's hand: seven joints each) below a longer arm.
                let fingers = below <= HAND_FINGER || ends_below[k] >= HAND_FINGERS;
                return if fingers && count[k] > below { k } else { e };
            }
            a = arm_at[joints[k].parent.0];
        }
        e
    };
    let mut ends: Vec<usize> = Vec::new();
    let mut listed = vec![false; n];
    for e in (1..n).filter(|&j| is_end[j]) {
        let h = hand(e);
        if !listed[h] {
            listed[h] = true;
            ends.push(h);
        }
    }
    // Longest first; ties in joint order (depth-first).
    ends.sort_by_key(|&j| (usize::MAX - count[j], j));
    // Fingers: the longest limbs all end one joint below a common arm joint.
    if ends.len() >= 2 {
        let best = count[ends[0]];
        let tied: Vec<usize> = ends.iter().copied().filter(|&j| count[j] == best).collect();
        let above = |j: usize| arm_at[joints[j].parent.0];
        if tied.len() >= 2 && best >= 2 {
            let first = above(tied[0]);
            if first.is_some() && tied.iter().all(|&j| above(j) == first) {
                if let Some(a) = first {
                    let mut is_tied = vec![false; n];
                    for &j in &tied {
                        is_tied[j] = true;
                    }
                    ends.retain(|&j| !is_tied[j]);
                    ends.insert(0, a);
                }
            }
        }
    }
    // The link and tool frames on each joint, in frame order.
    let mut on_joint: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (f, frame) in frames.iter().enumerate() {
        if matches!(frame.kind, FrameKind::Link | FrameKind::Tool) && frame.joint.0 < n {
            on_joint[frame.joint.0].push(f);
        }
    }
    let tool_after = |j: usize| -> FrameId {
        let on = &on_joint[j];
        if let Some(&t) = on
            .iter()
            .rev()
            .find(|&&f| frames[f].kind == FrameKind::Tool)
        {
            return FrameId(t);
        }
        let dist = |f: usize| {
            let t = frames[f].placement.translation;
            (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
        };
        let mut best: Option<(usize, f64)> = None;
        for &f in on {
            let d = dist(f);
            match best {
                Some((_, bd)) if d < bd - 1e-12 => {}
                _ => best = Some((f, d)),
            }
        }
        FrameId(best.map_or(0, |b| b.0))
    };
    let candidates: Vec<Candidate> = ends
        .iter()
        .map(|&j| Candidate {
            frame: tool_after(j),
            last_joint: Some(JointId(j)),
            arm_joints: count[j],
        })
        .collect();
    let Some(first) = candidates.first().cloned() else {
        let last = frames
            .iter()
            .rposition(|f| matches!(f.kind, FrameKind::Link | FrameKind::Tool))
            .unwrap_or(0);
        return Choice {
            frame: FrameId(last),
            last_joint: None,
            arm_joints: 0,
            candidates: Vec::new(),
            reason: "the robot has no independent moving joint; the last link frame".into(),
        };
    };
    let j = first.last_joint.map_or(0, |j| j.0);
    let mut reason = format!(
        "the frame after '{}', the end of the longest chain of independent moving joints ({})",
        joints[j].name, first.arm_joints
    );
    let ties: Vec<&str> = candidates[1..]
        .iter()
        .filter(|c| c.arm_joints == first.arm_joints)
        .map(|c| frames[c.frame.0].name.as_str())
        .collect();
    if !ties.is_empty() {
        // A handful by name: a star of thousands of limbs is not listed.
        const NAMED: usize = 8;
        let mut named = ties[..ties.len().min(NAMED)].join(", ");
        if ties.len() > NAMED {
            named.push_str(&format!(" and {} more", ties.len() - NAMED));
        }
        reason.push_str(&format!(
            "; as long: {named} (the first in file order is taken)"
        ));
    }
    // Each with what marked it: a joint that mimics it, or its name.
    let grippers: Vec<String> = (1..n)
        .filter(|&k| moving(k) && joints[k].mimic.is_none() && !arm[k])
        .map(|k| {
            let why = if mimicked[k] {
                "another joint mimics it"
            } else {
                "by its name"
            };
            format!("{} ({why})", joints[k].name)
        })
        .collect();
    if !grippers.is_empty() && grippers.len() <= 4 {
        reason.push_str(&format!(
            "; {} drive{} a gripper and {} not counted",
            grippers.join(", "),
            if grippers.len() == 1 { "s" } else { "" },
            if grippers.len() == 1 { "is" } else { "are" }
        ));
    }
    Choice {
        frame: first.frame,
        last_joint: first.last_joint,
        arm_joints: first.arm_joints,
        candidates,
        reason,
    }
}
