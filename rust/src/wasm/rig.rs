//! `RawRig`: the IK rig for JavaScript (web/src/rig.ts wraps it). Joint positions, bone
//! rotations and bones are read through views over WASM memory (pointer + length, no copy).
//! Every input is checked here or in the core; errors become `JsError`s with the core
//! message and leave the rig unchanged.

use super::error::{to_js, whole, InputError};
use super::layout::{goal_kind, solve_status, solver_settings};
use crate::ik::{Axes, Goal, GoalId, GoalKind, IkError, Rig, SolveOptions, SolveStatus, SolverSettings};
use crate::skeleton::Skeleton;
use glam::DVec3;
use wasm_bindgen::prelude::*;

/// A skeleton with its pose, goals and solver, owned by WASM.
#[wasm_bindgen]
pub struct RawRig {
    pub(crate) inner: Rig,
    last_steps: u32,
    last_error: f64,
    last_max_rotation: f64,
}

impl RawRig {
    fn wrap(inner: Rig) -> RawRig {
        RawRig { inner, last_steps: 0, last_error: 0.0, last_max_rotation: 0.0 }
    }

    fn joint(&self, name: &str) -> Result<usize, JsError> {
        self.inner.skeleton().joint_index(name).ok_or_else(|| to_js(IkError::UnknownJoint(name.to_string())))
    }
}

#[wasm_bindgen]
impl RawRig {
    /// A rig from a JSON skeleton document (README, "Skeleton file format").
    ///
    /// # Errors
    /// The parse or validation message.
    #[wasm_bindgen(js_name = fromJSON)]
    pub fn from_json(json: &str) -> Result<RawRig, JsError> {
        Rig::from_json(json).map(RawRig::wrap).map_err(to_js)
    }

    /// A rig from an n × n adjacency matrix (row-major, non-zero = bone) and 3n positions.
    ///
    /// # Errors
    /// The validation message.
    #[wasm_bindgen(js_name = fromAdjacency)]
    pub fn from_adjacency(adjacency: &[u8], positions: &[f32]) -> Result<RawRig, JsError> {
        Skeleton::from_adjacency(adjacency, positions).map(|s| RawRig::wrap(Rig::new(s))).map_err(to_js)
    }

    #[wasm_bindgen(getter, js_name = jointCount)]
    pub fn joint_count(&self) -> usize {
        self.inner.skeleton().joint_count()
    }

    #[wasm_bindgen(getter, js_name = boneCount)]
    pub fn bone_count(&self) -> usize {
        self.inner.skeleton().bone_count()
    }

    /// The skeleton's display name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.inner.skeleton().name().to_string()
    }

    /// Joint names by index.
    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Vec<String> {
        self.inner.skeleton().joint_names().to_vec()
    }

    /// The current root's index.
    #[wasm_bindgen(getter)]
    pub fn root(&self) -> usize {
        self.inner.skeleton().root()
    }

    /// Makes the named joint the root.
    ///
    /// # Errors
    /// Unknown joint.
    #[wasm_bindgen(js_name = setRoot)]
    pub fn set_root(&mut self, name: &str) -> Result<(), JsError> {
        let j = self.joint(name)?;
        self.inner.set_root(j).map_err(to_js)
    }

    /// Sets the goal of (joint, kind): axes bits x = 1, y = 2, z = 4; kind a [`goal_kind`]
    /// code. Returns the goal's id.
    ///
    /// # Errors
    /// Unknown joint, bad axes or kind, non-finite target, bad weight, too many goals.
    #[wasm_bindgen(js_name = setGoal)]
    #[allow(clippy::too_many_arguments)]
    pub fn set_goal(&mut self, name: &str, x: f64, y: f64, z: f64, axes: f64, weight: f64, kind: f64, chain: f64) -> Result<u32, JsError> {
        let joint = self.joint(name)?;
        let (axes, kind) = (whole("axes", axes, u32::MAX)?, whole("goal kind", kind, u32::MAX)?);
        let chain = whole("chain", chain, 10_000)? as usize;
        let axes = u8::try_from(axes)
            .ok()
            .and_then(Axes::from_bits)
            .ok_or_else(|| to_js(InputError::Axes(axes)))?;
        let kind = match kind {
            goal_kind::EQUALITY => GoalKind::Equality,
            goal_kind::AT_LEAST => GoalKind::AtLeast,
            goal_kind::AT_MOST => GoalKind::AtMost,
            k => return Err(to_js(InputError::GoalKind(k))),
        };
        let goal = Goal { joint, target: DVec3::new(x, y, z), axes, weight, kind, chain };
        self.inner.set_goal(goal).map(|id| id.0).map_err(to_js)
    }

    /// Sets every bone's mobility (document bone order; see `skeg::ik::Rig::mobility`).
    ///
    /// # Errors
    /// A wrong count, or a value outside [1e-6, 1e6]; nothing changes.
    #[wasm_bindgen(js_name = setMobility)]
    pub fn set_mobility(&mut self, mobility: &[f64]) -> Result<(), JsError> {
        self.inner.set_mobility(mobility).map_err(to_js)
    }

    /// Every bone's mobility (a copy).
    pub fn mobility(&self) -> Vec<f64> {
        self.inner.mobility().to_vec()
    }

    /// Mobilities that move the nearest joints first: each bone's the inverse of the joints it
    /// carries from the current root.
    #[wasm_bindgen(js_name = naturalMobility)]
    pub fn natural_mobility(&self) -> Vec<f64> {
        self.inner.natural_mobility()
    }

    /// Moves an existing goal's target.
    ///
    /// # Errors
    /// Unknown goal or non-finite target.
    #[wasm_bindgen(js_name = setGoalTarget)]
    pub fn set_goal_target(&mut self, id: f64, x: f64, y: f64, z: f64) -> Result<(), JsError> {
        self.inner.set_goal_target(GoalId(whole("goal id", id, u32::MAX)?), DVec3::new(x, y, z)).map_err(to_js)
    }

    /// Removes a goal.
    ///
    /// # Errors
    /// Unknown goal.
    #[wasm_bindgen(js_name = removeGoal)]
    pub fn remove_goal(&mut self, id: f64) -> Result<(), JsError> {
        self.inner.remove_goal(GoalId(whole("goal id", id, u32::MAX)?)).map_err(to_js)
    }

    #[wasm_bindgen(js_name = clearGoals)]
    pub fn clear_goals(&mut self) {
        self.inner.clear_goals();
    }

    #[wasm_bindgen(getter, js_name = goalCount)]
    pub fn goal_count(&self) -> usize {
        self.inner.goals().count()
    }

    /// One elementary move; returns the largest goal error after it (metres).
    pub fn step(&mut self) -> f64 {
        let r = self.inner.step();
        self.last_steps = 1;
        self.last_error = r.error;
        self.last_max_rotation = r.max_rotation;
        r.error
    }

    /// Solves: `max_steps` a non-negative integer or +Infinity (unlimited), `tolerance` in
    /// metres, `step_angle` in radians. Returns the status, a [`solve_status`]
    /// code; `lastSteps` and `lastError` give the rest.
    ///
    /// # Errors
    /// Out-of-range numbers (nothing moves).
    pub fn solve(&mut self, max_steps: f64, tolerance: f64, step_angle: f64) -> Result<u32, JsError> {
        let max_steps = if max_steps == f64::INFINITY {
            None
        } else if max_steps.is_finite() && max_steps >= 0.0 && max_steps.fract() == 0.0 && max_steps <= u32::MAX as f64 {
            Some(max_steps as u32)
        } else {
            return Err(to_js(InputError::MaxSteps(max_steps)));
        };
        let report = self.inner.solve(SolveOptions { max_steps, tolerance, step_angle }).map_err(to_js)?;
        self.last_steps = report.steps;
        self.last_error = report.error;
        Ok(match report.status {
            SolveStatus::Converged => solve_status::CONVERGED,
            SolveStatus::Stalled => solve_status::STALLED,
            SolveStatus::Unreachable => solve_status::UNREACHABLE,
            SolveStatus::MaxSteps => solve_status::MAX_STEPS,
        })
    }

    #[wasm_bindgen(getter, js_name = lastSteps)]
    pub fn last_steps(&self) -> u32 {
        self.last_steps
    }

    #[wasm_bindgen(getter, js_name = lastError)]
    pub fn last_error(&self) -> f64 {
        self.last_error
    }

    #[wasm_bindgen(getter, js_name = lastMaxRotation)]
    pub fn last_max_rotation(&self) -> f64 {
        self.last_max_rotation
    }

    /// The largest goal error now, metres.
    #[wasm_bindgen(getter)]
    pub fn error(&self) -> f64 {
        self.inner.error()
    }

    /// The solver settings, laid out as [`solver_settings`].
    pub fn settings(&self) -> Vec<f64> {
        let s = self.inner.settings();
        let mut out = vec![0.0; solver_settings::LEN];
        out[solver_settings::STEP_ANGLE] = s.step_angle;
        out[solver_settings::TARGET_STEP] = s.target_step;
        out[solver_settings::DAMPING_GAIN] = s.damping_gain;
        out[solver_settings::DAMPING_MIN] = s.damping_min;
        out[solver_settings::REST_GAIN] = s.rest_gain;
        out
    }

    /// Replaces the solver settings (the arguments in the order of [`solver_settings`]).
    ///
    /// # Errors
    /// A field out of range (nothing changes).
    #[wasm_bindgen(js_name = setSettings)]
    pub fn set_settings(&mut self, step_angle: f64, target_step: f64, damping_gain: f64, damping_min: f64, rest_gain: f64) -> Result<(), JsError> {
        self.inner.set_settings(SolverSettings { step_angle, target_step, damping_gain, damping_min, rest_gain }).map_err(to_js)
    }

    /// Moves the whole skeleton by (x, y, z) metres.
    ///
    /// # Errors
    /// Non-finite or out-of-range values.
    pub fn translate(&mut self, x: f64, y: f64, z: f64) -> Result<(), JsError> {
        self.inner.translate(DVec3::new(x, y, z)).map_err(to_js)
    }

    /// Back to the rest pose, the root staying where it is.
    #[wasm_bindgen(js_name = resetPose)]
    pub fn reset_pose(&mut self) {
        self.inner.reset_pose();
    }

    /// Sets the pose from bone rotations (x, y, z, w per bone) and the root's position.
    ///
    /// # Errors
    /// Wrong length or unusable numbers (nothing changes).
    #[wasm_bindgen(js_name = setPose)]
    pub fn set_pose(&mut self, rotations: &[f32], x: f64, y: f64, z: f64) -> Result<(), JsError> {
        self.inner.set_pose(rotations, DVec3::new(x, y, z)).map_err(to_js)
    }

    /// Rest positions, x, y, z per joint (a copy: read once).
    #[wasm_bindgen(js_name = restPositions)]
    pub fn rest_positions(&self) -> Vec<f32> {
        self.inner.skeleton().rest_positions().iter().flat_map(|p| p.to_array()).collect()
    }
}

buffer_views!(RawRig {
    "Address of the joint positions (f32, x, y, z per joint)."
        => positionsPtr / positionsLen: f32 = |s| s.inner.positions();
    "Address of the bone rotations (f32, x, y, z, w per bone, rest-relative)."
        => boneRotationsPtr / boneRotationsLen: f32 = |s| s.inner.bone_rotations();
    "Address of the bones (u32 joint index pairs, document order)."
        => bonesPtr / bonesLen: u32 = |s| s.inner.bones();
});
