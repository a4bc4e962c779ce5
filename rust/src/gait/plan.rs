//! The plan of one step: where the moving foot, the head and the front go, and the goals
//! that lead them there at each moment of the swing and the shift.

use super::heading::{direction, lateral};
use super::state::Phase;
use crate::ik::{Axes, Goal, IkError, Rig};
use crate::skeleton::Skeleton;
use glam::DVec3;
use std::f64::consts::PI;

/// Weight of the soft goal that turns the body towards the heading.
const FRONT_WEIGHT: f64 = 0.15;
/// Weight of the head's no-dip inequality (it must hold at every frame, not only at the end).
const DIP_WEIGHT: f64 = 4.0;

/// The joints a step moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Movers {
    /// The foot that swings (joint index).
    pub foot: usize,
    /// The head joint.
    pub head: usize,
    /// The joint ahead of the head, if any.
    pub front: Option<usize>,
}

/// The joints below the moving foot and where they sit from it in its rest shape: (joint, offset
/// along d, up, along l), turned to `heading` (radians from +z towards +x).
#[derive(Debug, Clone, Copy)]
pub struct Toes<'a> {
    pub joints: &'a [(usize, DVec3)],
    pub heading: f64,
}

impl Toes<'_> {
    /// Goals that hold each toe where the foot's rest shape puts it when the foot is at `foot`.
    fn aim(&self, rig: &mut Rig, foot: DVec3) -> Result<(), IkError> {
        let (d, l) = (direction(self.heading), lateral(self.heading));
        for &(j, o) in self.joints {
            rig.set_goal(Goal::reach(j, foot + o.x * d + DVec3::Y * o.y + o.z * l))?;
        }
        Ok(())
    }
}

/// The joints below each of `feet` when the skeleton hangs from `head`, with their offsets from
/// their foot in `p` (the rest pose) along the direction and lateral of heading `facing` and up;
/// none for a foot with more than `max` below it.
///
/// # Errors
/// The skeleton's error when `head` cannot be its root (it always can: a joint of it).
pub fn toes_below(skeleton: &Skeleton, head: usize, feet: [usize; 2], p: &[DVec3], facing: f64, max: usize) -> Result<[Vec<(usize, DVec3)>; 2], IkError> {
    let mut from_head = skeleton.clone();
    from_head.set_root(head)?;
    let (d, l) = (direction(facing), lateral(facing));
    Ok(feet.map(|foot| {
        let below = &from_head.subtree(foot)[1..];
        if below.len() > max {
            return Vec::new();
        }
        below.iter().map(|&j| {
            let r = p[j as usize] - p[foot];
            (j as usize, DVec3::new(r.dot(d), r.y, r.dot(l)))
        }).collect()
    }))
}

/// Start and end of each moving part in one step (model space, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    pub foot_start: DVec3,
    pub foot_end: DVec3,
    pub head_start: DVec3,
    pub head_end: DVec3,
    /// The head may not go below this height during the step.
    pub head_floor: f64,
    pub front_start: DVec3,
    pub front_end: DVec3,
}

impl StepPlan {
    /// A plan that moves nothing, with the head at `head`.
    pub fn still(foot: DVec3, head: DVec3) -> Self {
        StepPlan { foot_start: foot, foot_end: foot, head_start: head, head_end: head, head_floor: head.y, front_start: head, front_end: head }
    }

    /// Sets the goals for progress `s` (0 to 1, eased) through `phase`. In the swing only the
    /// foot (on an arc of height `lift`) and the no-dip inequality hold (the body follows
    /// freely, as in the seed); in the shift the head's horizontal position and the front are
    /// driven too.
    ///
    /// # Errors
    /// The rig's [`IkError`] (it cannot refuse goals on its own joints within range).
    /// The moving foot's `toes` keep the foot's rest shape all the while.
    pub fn aim(&mut self, rig: &mut Rig, phase: Phase, s: f64, movers: Movers, toes: Toes<'_>, lift: f64) -> Result<(), IkError> {
        let horizontal = Axes::X.union(Axes::Z);
        match phase {
            Phase::Swing => {
                let arc = self.foot_start.lerp(self.foot_end, s) + DVec3::Y * (lift * (PI * s).sin());
                rig.set_goal(Goal::reach(movers.foot, arc))?;
                toes.aim(rig, arc)?;
            }
            Phase::Shift => {
                if s == 0.0 {
                    // The body moved during the swing: the shift starts from where it is.
                    let p = rig.joint_positions();
                    self.head_start = p[movers.head];
                    self.front_start = movers.front.map_or(self.head_start, |f| p[f]);
                }
                rig.set_goal(Goal::reach(movers.foot, self.foot_end))?;
                toes.aim(rig, self.foot_end)?;
                rig.set_goal(Goal::reach(movers.head, self.head_start.lerp(self.head_end, s)).with_axes(horizontal))?;
                if let Some(f) = movers.front {
                    let front = self.front_start.lerp(self.front_end, s);
                    rig.set_goal(Goal::reach(f, front).with_axes(horizontal).with_weight(FRONT_WEIGHT))?;
                }
            }
            Phase::Standing => return Ok(()),
        }
        rig.set_goal(Goal::at_least(movers.head, 1, self.head_floor).with_weight(DIP_WEIGHT))?;
        Ok(())
    }
}
