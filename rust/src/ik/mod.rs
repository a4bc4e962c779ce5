//! Inverse kinematics: goals on named joints, solved together by damped least squares.
//!
//! - [`goal`]: what a goal is (target, axis subset, weight, equality or inequality);
//! - `solver` (private): one iteration, J Jᵀ in 3 × 3 blocks, nalgebra Cholesky;
//! - `pose` (private): applying rotations from the root, joint limits, forward pass;
//! - [`Rig`]: skeleton + pose + goals + reused workspace, with `step` and `solve`;
//! - `options` (solver settings, solve options, reports) and `error` ([`IkError`]).
//!
//! Model space, metres, radians.

mod error;
pub mod goal;
mod options;
mod pose;
mod rig;
mod solver;

pub use goal::{Axes, Goal, GoalId, GoalKind};
pub use error::IkError;
pub use options::{SolveOptions, SolveReport, SolveStatus, SolverSettings, StepReport};
pub use rig::Rig;
