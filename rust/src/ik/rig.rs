//! `Rig`: a skeleton with its current pose, its goals and the solver's workspace: the unit
//! the application drives (`set_goal`, then `step` per frame or `solve` for a whole move).

use super::goal::{Goal, GoalId, GoalKind};
use super::error::IkError;
use super::options::{SolveOptions, SolveReport, SolveStatus, SolverSettings, StepReport};
use super::pose;
use super::solver::Workspace;
use crate::skeleton::{Skeleton, SkeletonError};
use glam::{DQuat, DVec3};

/// How far from 1 a quaternion's squared length may be for `set_pose` to keep it as given:
/// above f32 rounding (≈ 2.4e-7), far below any real error.
const UNIT_AS_GIVEN: f64 = 1e-6;

/// A posable skeleton solved by damped least squares.
///
/// The pose is one unit quaternion per bone, *rest-relative*: bone `b = [a, c]` currently
/// points along `R_b · (rest_c − rest_a)`, and `R_b` includes any twist applied to it. A point
/// `s` attached to the bone at rest follows as `p_a + R_b · (s − rest_a)`, whatever the root.
/// Positions are rebuilt from the root after every change, so bone lengths never drift; the
/// root joint never moves except by [`Rig::translate`].
#[derive(Debug, Clone)]
pub struct Rig {
    skeleton: Skeleton,
    rotations: Vec<DQuat>,
    positions: Vec<DVec3>,
    positions_f32: Vec<f32>,
    rotations_f32: Vec<f32>,
    goals: Vec<Goal>,
    goal_ids: Vec<GoalId>,
    next_id: u32,
    settings: SolverSettings,
    work: Workspace,
    /// Current damping gain: the settings' after good steps, raised after rejected ones.
    gain: f64,
    backup_rotations: Vec<DQuat>,
    backup_positions: Vec<DVec3>,
    /// Per bone: how readily the solver turns it (1 by default; stiffness is its inverse).
    mobility: Vec<f64>,
}

impl Rig {
    /// The most goals a rig accepts.
    pub const MAX_GOALS: usize = 1024;

    /// A rig in the skeleton's rest pose, with no goals and default settings.
    pub fn new(skeleton: Skeleton) -> Rig {
        let rest = skeleton.rest_positions_f64().to_vec();
        let (lo, hi) = rest.iter().fold((rest[0], rest[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let n = skeleton.joint_count();
        let m = skeleton.bone_count();
        let mut rig = Rig {
            settings: SolverSettings::for_size(lo.distance(hi)),
            rotations: vec![DQuat::IDENTITY; m],
            positions: rest,
            positions_f32: vec![0.0; 3 * n],
            rotations_f32: vec![0.0; 4 * m],
            goals: Vec::new(),
            goal_ids: Vec::new(),
            next_id: 1,
            work: Workspace::default(),
            gain: 0.0,
            backup_rotations: Vec::with_capacity(m),
            backup_positions: Vec::with_capacity(n),
            mobility: vec![1.0; m],
            skeleton,
        };
        rig.gain = rig.settings.damping_gain;
        rig.publish();
        rig
    }

    /// Parses a JSON skeleton document (README, "Skeleton file format") into a rig.
    ///
    /// # Errors
    /// The [`SkeletonError`] of [`Skeleton::from_json`].
    pub fn from_json(json: &str) -> Result<Rig, SkeletonError> {
        Skeleton::from_json(json).map(Rig::new)
    }

    /// The skeleton (names, bones, rest pose, current root order).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The solver settings.
    pub fn settings(&self) -> SolverSettings {
        self.settings
    }

    /// Replaces the solver settings.
    ///
    /// # Errors
    /// [`IkError::Setting`] when a field is out of range (nothing changes).
    pub fn set_settings(&mut self, settings: SolverSettings) -> Result<(), IkError> {
        settings.validate()?;
        self.settings = settings;
        self.gain = settings.damping_gain;
        Ok(())
    }

    /// Makes joint `root` the fixed point of later motions (the walk's support foot). The pose
    /// does not change; only the traversal order and which end of each bone is its pivot.
    ///
    /// # Errors
    /// [`IkError::Skeleton`] with [`SkeletonError::JointIndex`] when out of range.
    pub fn set_root(&mut self, root: usize) -> Result<(), IkError> {
        self.skeleton.set_root(root).map_err(IkError::from)?;
        self.gain = self.settings.damping_gain;
        Ok(())
    }

    fn check_goal(&self, goal: &Goal) -> Result<(), IkError> {
        let count = self.skeleton.joint_count();
        if goal.joint >= count {
            return Err(IkError::JointIndex { index: goal.joint, count });
        }
        if !finite_in_range(goal.target) {
            return Err(IkError::BadTarget);
        }
        if !(goal.weight.is_finite() && goal.weight > 0.0 && goal.weight <= Goal::MAX_WEIGHT) {
            return Err(IkError::BadWeight(goal.weight));
        }
        Ok(())
    }

    /// Sets a goal: replaces the goal of the same joint and kind if there is one (keeping its
    /// id), otherwise adds it. One joint may thus carry an equality and inequalities together
    /// (e.g. "advance along z" and "y ≥ h"). Allocates nothing when replacing.
    ///
    /// # Errors
    /// [`IkError::JointIndex`], [`IkError::BadTarget`], [`IkError::BadWeight`] or
    /// [`IkError::TooManyGoals`]; nothing changes on error.
    pub fn set_goal(&mut self, goal: Goal) -> Result<GoalId, IkError> {
        self.check_goal(&goal)?;
        self.gain = self.settings.damping_gain;
        if let Some(i) = self.goals.iter().position(|g| g.joint == goal.joint && g.kind == goal.kind) {
            self.goals[i] = goal;
            return Ok(self.goal_ids[i]);
        }
        if self.goals.len() >= Self::MAX_GOALS {
            return Err(IkError::TooManyGoals { max: Self::MAX_GOALS });
        }
        let id = GoalId(self.next_id);
        self.next_id = self.next_id.wrapping_add(1).max(1);
        self.goals.push(goal);
        self.goal_ids.push(id);
        Ok(id)
    }

    /// Moves the target of an existing goal (per-frame dragging).
    ///
    /// # Errors
    /// [`IkError::UnknownGoal`] or [`IkError::BadTarget`]; nothing changes on error.
    pub fn set_goal_target(&mut self, id: GoalId, target: DVec3) -> Result<(), IkError> {
        let i = self.goal_ids.iter().position(|&g| g == id).ok_or(IkError::UnknownGoal(id.0))?;
        if !finite_in_range(target) {
            return Err(IkError::BadTarget);
        }
        self.goals[i].target = target;
        self.gain = self.settings.damping_gain;
        Ok(())
    }

    /// Removes one goal.
    ///
    /// # Errors
    /// [`IkError::UnknownGoal`] when there is no such goal.
    pub fn remove_goal(&mut self, id: GoalId) -> Result<(), IkError> {
        let i = self.goal_ids.iter().position(|&g| g == id).ok_or(IkError::UnknownGoal(id.0))?;
        self.goals.remove(i);
        self.goal_ids.remove(i);
        self.gain = self.settings.damping_gain;
        Ok(())
    }

    /// Removes every goal.
    pub fn clear_goals(&mut self) {
        self.goals.clear();
        self.goal_ids.clear();
        self.gain = self.settings.damping_gain;
    }

    /// The current goals, in the order they were added.
    pub fn goals(&self) -> impl Iterator<Item = (GoalId, &Goal)> {
        self.goal_ids.iter().copied().zip(self.goals.iter())
    }

    /// The largest goal error now, metres (0 with no goals).
    pub fn error(&self) -> f64 {
        self.goals.iter().map(|g| g.error_at(self.positions[g.joint])).fold(0.0, f64::max)
    }

    fn cost(&self) -> f64 {
        self.goals
            .iter()
            .map(|g| {
                let e = g.error_at(self.positions[g.joint]);
                g.weight * e * e
            })
            .sum()
    }

    fn converged(&self, tolerance: f64) -> bool {
        self.goals.iter().all(|g| {
            let e = g.error_at(self.positions[g.joint]);
            match g.kind {
                GoalKind::Equality => e <= tolerance,
                _ => e <= tolerance.min(SolveOptions::INEQUALITY_TOLERANCE),
            }
        })
    }

    /// One iteration with damping gain `gain`; the rest pull shrinks as the damping grows so
    /// that a retried step is really smaller. Returns the largest joint rotation.
    fn iterate(&mut self, step_angle: f64, gain: f64) -> f64 {
        let s = self.settings;
        let relax = if gain > s.damping_gain { s.damping_gain / gain } else { 1.0 };
        let largest = self.work.compute(
            &self.skeleton,
            &self.rotations,
            &self.positions,
            &self.goals,
            gain,
            s.damping_min,
            s.target_step,
            s.rest_gain * relax,
            step_angle,
            &self.mobility,
        );
        pose::apply(&self.skeleton, &mut self.rotations, &mut self.positions, &self.work.dtheta, &mut self.work.acc);
        largest
    }

    /// One trial move: keeps it if the total (weighted, squared) goal error did not rise,
    /// otherwise undoes it and raises the damping. Returns (kept, new cost, largest rotation).
    fn trial(&mut self, step_angle: f64, cost: f64) -> (bool, f64, f64) {
        self.backup_rotations.clone_from(&self.rotations);
        self.backup_positions.clone_from(&self.positions);
        let largest = self.iterate(step_angle, self.gain);
        let new_cost = self.cost();
        if new_cost <= cost {
            self.gain = (self.gain * 0.5).max(self.settings.damping_gain);
            (true, new_cost, largest)
        } else {
            self.rotations.clone_from(&self.backup_rotations);
            self.positions.clone_from(&self.backup_positions);
            self.gain = (self.gain * 4.0).min(1e12);
            (false, cost, 0.0)
        }
    }

    /// One elementary move (the seed's `elementary_move`): a damped least-squares iteration
    /// towards all goals together, no joint turning more than `settings().step_angle`
    /// (0.1 rad by default). A move that would raise the total goal error is retried with
    /// more damping (up to 8 times, else no move), so repeated steps never oscillate.
    /// Allocates nothing once the goal set has been solved once.
    pub fn step(&mut self) -> StepReport {
        let cost = self.cost();
        let mut max_rotation = 0.0;
        for _ in 0..8 {
            let (kept, _, largest) = self.trial(self.settings.step_angle, cost);
            if kept {
                max_rotation = largest;
                break;
            }
        }
        self.publish();
        StepReport { error: self.error(), max_rotation }
    }

    /// Repeated iterations (the seed's `move`) until every goal is within tolerance, the step
    /// budget runs out, or no more progress is made.
    ///
    /// A step that raises the total error is undone and retried with 4× the damping (damping
    /// relaxes again after good steps), so the error never increases and an unreachable goal
    /// settles instead of oscillating.
    ///
    /// # Errors
    /// [`IkError::Setting`] for a non-positive tolerance or a bad step angle (nothing moves).
    pub fn solve(&mut self, options: SolveOptions) -> Result<SolveReport, IkError> {
        options.validate()?;
        self.gain = self.settings.damping_gain;
        let budget = options.max_steps.unwrap_or(SolveOptions::UNLIMITED_CAP);
        let mut steps = 0;
        let mut cost = self.cost();
        let mut idle = 0;
        let status = loop {
            if self.converged(options.tolerance) {
                break SolveStatus::Converged;
            }
            if steps >= budget {
                break SolveStatus::MaxSteps;
            }
            if idle >= 12 {
                break if self.out_of_reach() { SolveStatus::Unreachable } else { SolveStatus::Stalled };
            }
            let (kept, new_cost, largest) = self.trial(options.step_angle, cost);
            steps += 1;
            idle = if !kept || new_cost > cost * (1.0 - 1e-6) || largest < 1e-9 { idle + 1 } else { 0 };
            cost = new_cost;
        };
        self.publish();
        Ok(SolveReport { status, steps, error: self.error() })
    }

    /// True when some goal is farther from the root than the bones leading to it can reach.
    fn out_of_reach(&self) -> bool {
        let root = self.positions[self.skeleton.root()];
        self.goals.iter().any(|g| {
            let reach = self.skeleton.reach(g.joint) + 1e-9;
            let mut lo = g.target;
            let mut hi = g.target;
            for i in 0..3 {
                if !g.axes.has(i) {
                    lo[i] = root[i];
                    hi[i] = root[i];
                }
            }
            match g.kind {
                GoalKind::Equality => (lo - root).length() > reach,
                GoalKind::AtLeast => (0..3).any(|i| g.axes.has(i) && g.target[i] > root[i] + reach),
                GoalKind::AtMost => (0..3).any(|i| g.axes.has(i) && g.target[i] < root[i] - reach),
            }
        })
    }

    /// Moves the whole skeleton (root included) by `delta` metres.
    ///
    /// # Errors
    /// [`IkError::BadTarget`] for non-finite or absurd values, or if a joint would leave the
    /// allowed range; nothing moves.
    pub fn translate(&mut self, delta: DVec3) -> Result<(), IkError> {
        if !finite_in_range(delta) || self.positions.iter().any(|p| !finite_in_range(*p + delta)) {
            return Err(IkError::BadTarget);
        }
        for p in &mut self.positions {
            *p += delta;
        }
        self.gain = self.settings.damping_gain;
        self.publish();
        Ok(())
    }

    /// Back to the rest pose: every bone rotation is the identity and the root stays where
    /// it is.
    pub fn reset_pose(&mut self) {
        self.rotations.fill(DQuat::IDENTITY);
        pose::forward(&self.skeleton, &self.rotations, &mut self.positions);
        self.gain = self.settings.damping_gain;
        self.publish();
    }

    /// Sets the pose from bone rotations (x, y, z, w per bone, rest-relative, normalised here
    /// unless unit to f32 rounding already) and the root's position; positions are rebuilt from
    /// the root.
    ///
    /// # Errors
    /// [`IkError::BadPose`] for a wrong length, non-finite or zero quaternions;
    /// [`IkError::BadTarget`] for a bad root position. Nothing changes on error.
    pub fn set_pose(&mut self, rotations: &[f32], root_position: DVec3) -> Result<(), IkError> {
        let m = self.skeleton.bone_count();
        if rotations.len() != 4 * m {
            return Err(IkError::BadPose(format!("expected {} numbers (x, y, z, w per bone), got {}", 4 * m, rotations.len())));
        }
        if !finite_in_range(root_position) {
            return Err(IkError::BadTarget);
        }
        for (b, q) in rotations.chunks_exact(4).enumerate() {
            let q = DQuat::from_xyzw(q[0] as f64, q[1] as f64, q[2] as f64, q[3] as f64);
            if !q.is_finite() || q.length() < 1e-6 {
                return Err(IkError::BadPose(format!("bone {b} has a zero or non-finite quaternion")));
            }
        }
        for (b, q) in rotations.chunks_exact(4).enumerate() {
            let q = DQuat::from_xyzw(q[0] as f64, q[1] as f64, q[2] as f64, q[3] as f64);
            // A pose read back from `bone_rotations` (unit to f32 rounding) is kept as given,
            // so setting it again reads back bit for bit (undo, shared links); normalising it
            // would move one component in five by an ulp.
            self.rotations[b] = if (q.length_squared() - 1.0).abs() <= UNIT_AS_GIVEN { q } else { q.normalize() };
        }
        self.positions[self.skeleton.root()] = root_position;
        pose::forward(&self.skeleton, &self.rotations, &mut self.positions);
        self.gain = self.settings.damping_gain;
        self.publish();
        Ok(())
    }

    /// Copies the double-precision state into the f32 buffers read by JavaScript and the body.
    fn publish(&mut self) {
        for (o, p) in self.positions_f32.chunks_exact_mut(3).zip(&self.positions) {
            o.copy_from_slice(&p.as_vec3().to_array());
        }
        for (o, q) in self.rotations_f32.chunks_exact_mut(4).zip(&self.rotations) {
            o.copy_from_slice(&q.as_quat().to_array());
        }
    }

    /// Joint positions, x, y, z per joint (f32, model space, metres), by joint index.
    pub fn positions(&self) -> &[f32] {
        &self.positions_f32
    }

    /// Joint positions in double precision (the solver's state).
    pub fn joint_positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// Bone rotations, x, y, z, w per bone (f32, rest-relative; see [`Rig`]), by bone index.
    pub fn bone_rotations(&self) -> &[f32] {
        &self.rotations_f32
    }

    /// Bone rotations in double precision.
    pub fn bone_rotations_f64(&self) -> &[DQuat] {
        &self.rotations
    }

    /// Bones as joint index pairs, in document order (see [`Skeleton::bones`]).
    pub fn bones(&self) -> &[u32] {
        self.skeleton.bones()
    }
}

fn finite_in_range(v: DVec3) -> bool {
    v.is_finite() && v.length() <= Skeleton::MAX_COORDINATE
}

mod mobility;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod hinge_tests;
