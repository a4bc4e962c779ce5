//! What the walker is doing, and the snapshot of the walk that the UI and tests read.

use glam::DVec3;

/// What the walker is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Both feet down, no step under way.
    Standing,
    /// The moving foot travels to its landing point.
    Swing,
    /// The head moves forward over the feet.
    Shift,
}

impl Phase {
    /// Lower-case name, as used in TypeScript (`"standing"`, `"swing"`, `"shift"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Standing => "standing",
            Phase::Swing => "swing",
            Phase::Shift => "shift",
        }
    }
}

/// A snapshot of the walk, for the UI and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitState {
    pub phase: Phase,
    /// Progress through the phase, 0 to 1.
    pub phase_progress: f64,
    /// Heading, radians from +z towards +x.
    pub heading: f64,
    /// Steps completed.
    pub steps: u64,
    /// Steps queued behind the current one (0 or 1).
    pub pending: u32,
    /// Presses dropped because one step was already queued.
    pub dropped: u64,
    /// True while continuous walking is on.
    pub walking: bool,
    /// 0 when the left foot supports, 1 when the right foot does.
    pub support: u32,
    /// The head's position (model space, metres).
    pub head: DVec3,
    /// Largest dip of the head below its height at the start of a step, over all steps (m).
    pub max_dip: f64,
    /// Largest distance of a foot from its rail at a step boundary, over all steps (m).
    pub max_rail_error: f64,
}
