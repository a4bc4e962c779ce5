//! Goals: what the user asks of a joint. A target position over a subset of the axes
//! (the seed's `precise_` constraints), a weight, and a kind: reach it (equality) or stay on
//! one side of it (inequality, e.g. "head.y ≥ h", "foot.y ≥ 0").

use glam::DVec3;

/// A subset of the model-space axes x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Axes(u8);

impl Axes {
    /// Only x.
    pub const X: Axes = Axes(1);
    /// Only y.
    pub const Y: Axes = Axes(2);
    /// Only z.
    pub const Z: Axes = Axes(4);
    /// All three axes (a full position goal).
    pub const XYZ: Axes = Axes(7);

    /// From bits (x = 1, y = 2, z = 4); `None` when empty or with other bits set.
    pub fn from_bits(bits: u8) -> Option<Axes> {
        (bits != 0 && bits & !7 == 0).then_some(Axes(bits))
    }

    /// From a string of axis letters such as `"xz"` (any order, no repeats needed).
    pub fn parse(s: &str) -> Option<Axes> {
        let mut bits = 0u8;
        for c in s.chars() {
            bits |= match c.to_ascii_lowercase() {
                'x' => 1,
                'y' => 2,
                'z' => 4,
                _ => return None,
            };
        }
        Axes::from_bits(bits)
    }

    /// The bits (x = 1, y = 2, z = 4).
    pub fn bits(self) -> u8 {
        self.0
    }

    /// True when axis `i` (0 = x, 1 = y, 2 = z) is in the set.
    pub fn has(self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }

    /// Number of axes in the set (1 to 3).
    pub fn count(self) -> usize {
        self.0.count_ones() as usize
    }

    /// The union of two sets.
    pub fn union(self, other: Axes) -> Axes {
        Axes(self.0 | other.0)
    }
}

/// Equality or one-sided inequality, per selected axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GoalKind {
    /// The joint's coordinate equals the target's, on each selected axis.
    Equality,
    /// The joint's coordinate is at least the target's (`foot.y ≥ 0`); active only when violated.
    AtLeast,
    /// The joint's coordinate is at most the target's; active only when violated.
    AtMost,
}

/// A request on one joint, solved together with every other goal of the rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Joint index.
    pub joint: usize,
    /// Target position, model space, metres (only the selected axes are read).
    pub target: DVec3,
    /// Which coordinates the goal constrains.
    pub axes: Axes,
    /// Relative importance when goals conflict (> 0; 1 by default).
    pub weight: f64,
    /// Equality or inequality.
    pub kind: GoalKind,
    /// How many bones up from the joint (towards the root) the goal may turn, like Blender's
    /// IK chain length; 0 = every bone to the root.
    pub chain: usize,
}

impl Goal {
    /// The largest weight accepted.
    pub const MAX_WEIGHT: f64 = 1e6;

    /// "Joint `joint` goes to `target`": all axes, weight 1, equality.
    pub fn reach(joint: usize, target: impl Into<DVec3>) -> Goal {
        Goal { joint, target: target.into(), axes: Axes::XYZ, weight: 1.0, kind: GoalKind::Equality, chain: 0 }
    }

    /// "Coordinate `axis` of joint `joint` stays ≥ `value`" (axis: 0 = x, 1 = y, 2 = z).
    ///
    /// # Panics
    /// If `axis > 2`.
    pub fn at_least(joint: usize, axis: usize, value: f64) -> Goal {
        Goal::one_sided(joint, axis, value, GoalKind::AtLeast)
    }

    /// "Coordinate `axis` of joint `joint` stays ≤ `value`" (axis: 0 = x, 1 = y, 2 = z).
    ///
    /// # Panics
    /// If `axis > 2`.
    pub fn at_most(joint: usize, axis: usize, value: f64) -> Goal {
        Goal::one_sided(joint, axis, value, GoalKind::AtMost)
    }

    fn one_sided(joint: usize, axis: usize, value: f64, kind: GoalKind) -> Goal {
        assert!(axis < 3, "axis must be 0, 1 or 2");
        let mut target = DVec3::ZERO;
        target[axis] = value;
        Goal { joint, target, axes: Axes(1 << axis), weight: 1.0, kind, chain: 0 }
    }

    /// The same goal on only these axes.
    pub fn with_axes(self, axes: Axes) -> Goal {
        Goal { axes, ..self }
    }

    /// The same goal turning at most `chain` bones up from its joint (0: all).
    pub fn with_chain(self, chain: usize) -> Goal {
        Goal { chain, ..self }
    }

    /// The same goal with another weight.
    pub fn with_weight(self, weight: f64) -> Goal {
        Goal { weight, ..self }
    }

    /// The same goal with another kind.
    pub fn with_kind(self, kind: GoalKind) -> Goal {
        Goal { kind, ..self }
    }

    /// How far `p` is from satisfying the goal, metres: the distance over the selected axes
    /// for an equality, the largest violation for an inequality (0 when satisfied).
    pub fn error_at(&self, p: DVec3) -> f64 {
        let mut sq = 0.0f64;
        let mut worst = 0.0f64;
        for i in 0..3 {
            if !self.axes.has(i) {
                continue;
            }
            let d = self.target[i] - p[i];
            match self.kind {
                GoalKind::Equality => sq += d * d,
                GoalKind::AtLeast => worst = worst.max(d),
                GoalKind::AtMost => worst = worst.max(-d),
            }
        }
        if self.kind == GoalKind::Equality {
            sq.sqrt()
        } else {
            worst
        }
    }
}

/// A goal's handle, stable until the goal is removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GoalId(pub u32);
