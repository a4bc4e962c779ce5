//! A limit on how far the bones pivoting at a joint may turn (swing cone and twist), checked
//! once and stored with the cosines and sines the solver needs.

use crate::message::number;
use std::f64::consts::PI;

/// Why a joint limit was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum LimitError {
    /// Neither part given.
    #[error("a limit needs \"cone\" and/or \"twist\" (radians)")]
    Empty,
    /// The cone half-angle is not in (0, π].
    #[error("cone must be an angle in (0, π] radians, got {}", number(*.0))]
    Cone(f64),
    /// The twist limit is not in [0, π].
    #[error("twist must be an angle in [0, π] radians, got {}", number(*.0))]
    Twist(f64),
}


/// A limit on how far the bones pivoting at a joint may turn.
///
/// Both parts are measured against the bone's *reference*: its rest pose carried by the
/// rotation of the bone before it on the path from the root (for a bone leaving the root: its
/// rest pose in model space). The limit belongs to the pivot joint, i.e. the end of the bone
/// nearer the root, so it follows re-rooting.
/// - `cone`: the angle between the bone's direction and its reference direction stays at most
///   `cone` radians (swing);
/// - `twist`: the rotation of the bone about its own axis, relative to the reference, stays
///   within ±`twist` radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    cone: f64,
    cos_cone: f64,
    sin_cone: f64,
    twist: Option<f64>,
    /// cos and sin of twist / 2 (the solver uses no trigonometry per step).
    half_twist: (f64, f64),
}

impl JointLimit {
    /// A cone limit of half-angle `cone` radians (twist free).
    ///
    /// # Errors
    /// [`LimitError::Cone`] when `cone` is not a finite number in (0, π].
    pub fn cone(cone: f64) -> Result<Self, LimitError> {
        Self::new(Some(cone), None)
    }

    /// A limit on swing (`cone`, radians in (0, π]) and/or twist (radians in [0, π]); `None`
    /// leaves that part free.
    ///
    /// # Errors
    /// A [`LimitError`] when a value is out of range or both are `None`.
    pub fn new(cone: Option<f64>, twist: Option<f64>) -> Result<Self, LimitError> {
        if cone.is_none() && twist.is_none() {
            return Err(LimitError::Empty);
        }
        let cone = cone.unwrap_or(PI);
        if !(cone.is_finite() && cone > 0.0 && cone <= PI) {
            return Err(LimitError::Cone(cone));
        }
        if let Some(t) = twist {
            if !(t.is_finite() && (0.0..=PI).contains(&t)) {
                return Err(LimitError::Twist(t));
            }
        }
        let (sin_cone, cos_cone) = cone.sin_cos();
        let (s, c) = (twist.unwrap_or(PI) * 0.5).sin_cos();
        Ok(JointLimit { cone, cos_cone, sin_cone, twist, half_twist: (c, s) })
    }

    /// The swing half-angle, radians (π when swing is free).
    pub fn cone_angle(&self) -> f64 {
        self.cone
    }

    /// The twist limit, radians, if any.
    pub fn twist_angle(&self) -> Option<f64> {
        self.twist
    }

    /// cos and sin of the cone half-angle.
    pub fn cos_sin(&self) -> (f64, f64) {
        (self.cos_cone, self.sin_cone)
    }

    /// cos and sin of half the twist limit (`None` when twist is free).
    pub fn half_twist_cos_sin(&self) -> Option<(f64, f64)> {
        self.twist.map(|_| self.half_twist)
    }
}
