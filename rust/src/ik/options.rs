//! The solver's knobs (validated) and what a step or a solve reports back.

use super::error::IkError;

/// Settings of a rig's solver, validated by [`Rig::set_settings`](super::Rig::set_settings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Largest rotation of any joint in one [`Rig::step`](super::Rig::step), radians (0.1).
    pub step_angle: f64,
    /// Largest distance a goal's target is taken to be away in one iteration, metres: far
    /// targets are clamped to this so the linearisation stays valid (default: 0.4 × the
    /// diagonal of the rest pose's bounding box).
    pub target_step: f64,
    /// Damping λ = max(`damping_min`, `damping_gain` × |error|), metres (0.3).
    pub damping_gain: f64,
    /// Smallest damping λ, metres (1e-3).
    pub damping_min: f64,
    /// Fraction of its deviation from the rest pose (relative to the bone before it) that each
    /// bone recovers per iteration, in the goals' null space; 0 turns the pull off (0.05).
    pub rest_gain: f64,
}

impl SolverSettings {
    /// The defaults for a skeleton whose rest pose spans `size` metres (bounding-box diagonal).
    pub fn for_size(size: f64) -> Self {
        SolverSettings { step_angle: 0.1, target_step: 0.4 * size.max(1e-3), damping_gain: 0.3, damping_min: 1e-3, rest_gain: 0.05 }
    }

    /// Checks every field is a finite number in its range.
    ///
    /// # Errors
    /// [`IkError::Setting`] naming the field.
    pub fn validate(&self) -> Result<(), IkError> {
        check("step_angle", self.step_angle, 1e-6, 1.0)?;
        check("target_step", self.target_step, 1e-6, 1e6)?;
        check("damping_gain", self.damping_gain, 0.0, 1e3)?;
        check("damping_min", self.damping_min, 1e-9, 1e3)?;
        check("rest_gain", self.rest_gain, 0.0, 1.0)
    }
}

/// Options of one [`Rig::solve`](super::Rig::solve): the seed's `move`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// At most this many iterations; `None` = until within `tolerance` or no more progress
    /// (capped at [`SolveOptions::UNLIMITED_CAP`]). Default `Some(10)`.
    pub max_steps: Option<u32>,
    /// Converged when every goal's error is at most this, metres (1e-3), in
    /// [[`SolveOptions::MIN_TOLERANCE`], 1e6]. Inequalities must also be within
    /// [`SolveOptions::INEQUALITY_TOLERANCE`].
    pub tolerance: f64,
    /// Largest rotation of any joint per iteration, radians (0.5: a cold solve may take larger
    /// steps than [`Rig::step`](super::Rig::step); pass 0.1 for smooth interactive motion).
    pub step_angle: f64,
}

impl SolveOptions {
    /// The iteration cap of an "unlimited" solve.
    pub const UNLIMITED_CAP: u32 = 100_000;
    /// Inequalities count as satisfied when violated by at most this, metres.
    pub const INEQUALITY_TOLERANCE: f64 = 1e-4;
    /// The smallest tolerance accepted, metres: below the resolution of f64 positions at
    /// the skeleton's scale, a solve could only run to its cap.
    pub const MIN_TOLERANCE: f64 = 1e-12;

    /// Until within `tolerance`, with no step cap.
    pub fn until(tolerance: f64) -> Self {
        SolveOptions { max_steps: None, tolerance, ..Self::default() }
    }

    /// Checks the numbers are usable.
    ///
    /// # Errors
    /// [`IkError::Setting`] naming the field.
    pub fn validate(&self) -> Result<(), IkError> {
        check("tolerance", self.tolerance, Self::MIN_TOLERANCE, 1e6)?;
        check("step_angle", self.step_angle, 1e-6, 1.0)
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { max_steps: Some(10), tolerance: 1e-3, step_angle: 0.5 }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SolveStatus {
    /// Every goal is within tolerance.
    Converged = 0,
    /// No more progress, and no goal is out of reach: goals conflict, a joint limit blocks,
    /// or a local minimum.
    Stalled = 1,
    /// No more progress because some goal is farther than the bones leading to it can reach;
    /// the skeleton rests as close as it gets.
    Unreachable = 2,
    /// The step budget ran out while still making progress.
    MaxSteps = 3,
}

impl SolveStatus {
    /// Lower-case name, as used in JSON and TypeScript (`"converged"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Converged => "converged",
            SolveStatus::Stalled => "stalled",
            SolveStatus::Unreachable => "unreachable",
            SolveStatus::MaxSteps => "maxSteps",
        }
    }
}

/// What one [`Rig::step`](super::Rig::step) did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The largest goal error after the step, metres (0 with no goals).
    pub error: f64,
    /// The largest rotation applied to a joint by the solver (before joint limits), radians.
    pub max_rotation: f64,
}

/// What one [`Rig::solve`](super::Rig::solve) did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// Why it stopped.
    pub status: SolveStatus,
    /// Iterations taken (rejected trial steps included).
    pub steps: u32,
    /// The largest goal error at the end, metres.
    pub error: f64,
}

/// `value` if it is a finite number in [lo, hi], else [`IkError::Setting`] naming it.
fn check(name: &'static str, value: f64, lo: f64, hi: f64) -> Result<(), IkError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(IkError::Setting { name, value, range: (lo, hi) })
    }
}
