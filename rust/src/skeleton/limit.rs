//! A limit on how far the bones pivoting at a joint may turn (swing cone and twist, or a
//! one-sided hinge), checked once and stored with the cosines and sines the solver needs.

use crate::message::number;
use glam::DVec3;
use std::f64::consts::PI;

/// Why a joint limit was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum LimitError {
    /// Neither part given.
    #[error("a limit needs \"cone\" and/or \"twist\" (radians), or a \"hinge\"")]
    Empty,
    /// The cone half-angle is not in (0, π].
    #[error("cone must be an angle in (0, π] radians, got {}", number(*.0))]
    Cone(f64),
    /// The twist limit is not in [0, π].
    #[error("twist must be an angle in [0, π] radians, got {}", number(*.0))]
    Twist(f64),
    /// A hinge given with a cone or a twist (a hinge already fixes both).
    #[error("a limit is either a \"hinge\" or \"cone\"/\"twist\", not both (a hinge turns about one axis only)")]
    HingeAndCone,
    /// The hinge axis is zero or not finite.
    #[error("hinge axis must be a non-zero direction [x, y, z]")]
    HingeAxis,
    /// The hinge range is not min ≤ max within [−π, π].
    #[error("hinge needs -π ≤ min ≤ max ≤ π radians, got min {} and max {}", number(*.0), number(*.1))]
    HingeRange(f64, f64),
}

/// A one-axis joint (knee, elbow): the bones pivoting at the joint turn, relative to the
/// joint's reference bone, only about `axis` and by an angle in [min, max] (right-handed about
/// the axis; 0 is the rest pose).
///
/// The axis is a model-space direction at rest; it turns with the reference bone. The
/// reference bone is the one listed as ending at the joint (`[parent, joint]`), so the limit
/// means the same whatever the current root: when the root is on the far side, the reference
/// bone is the one that moves and the range is read the other way round.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hinge {
    axis: DVec3,
    min: f64,
    max: f64,
    /// cos and sin of min / 2 and of max / 2 (the solver uses no trigonometry per step).
    half_min: (f64, f64),
    half_max: (f64, f64),
}

impl Hinge {
    /// The unit axis (model space at rest).
    pub fn axis(&self) -> DVec3 {
        self.axis
    }

    /// The smallest and largest angle, radians.
    pub fn range(&self) -> (f64, f64) {
        (self.min, self.max)
    }

    /// cos and sin of min / 2 and of max / 2.
    pub fn half_cos_sin(&self) -> ((f64, f64), (f64, f64)) {
        (self.half_min, self.half_max)
    }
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
    /// A one-axis joint instead of cone and twist.
    hinge: Option<Hinge>,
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
        Ok(JointLimit { cone, cos_cone, sin_cone, twist, half_twist: (c, s), hinge: None })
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

    /// A hinge about `axis` (model space at rest, any length but zero) from `min` to `max`
    /// radians (see [`Hinge`]); swing and twist are then fixed by the hinge.
    ///
    /// # Errors
    /// [`LimitError::HingeAxis`] for a zero or non-finite axis, [`LimitError::HingeRange`]
    /// unless −π ≤ min ≤ max ≤ π.
    pub fn hinge(axis: DVec3, min: f64, max: f64) -> Result<Self, LimitError> {
        let len = axis.length();
        if !(len.is_finite() && len > 1e-9) {
            return Err(LimitError::HingeAxis);
        }
        if !(min.is_finite() && max.is_finite() && -PI <= min && min <= max && max <= PI) {
            return Err(LimitError::HingeRange(min, max));
        }
        let (smin, cmin) = (min * 0.5).sin_cos();
        let (smax, cmax) = (max * 0.5).sin_cos();
        // A unit axis is kept as it is, so that a limit written back and read again is equal.
        let axis = if (len - 1.0).abs() <= 4.0 * f64::EPSILON { axis } else { axis / len };
        let free = Self::new(Some(PI), None)?;
        Ok(JointLimit { hinge: Some(Hinge { axis, min, max, half_min: (cmin, smin), half_max: (cmax, smax) }), ..free })
    }

    /// The hinge, if this limit is one.
    pub fn hinge_limit(&self) -> Option<Hinge> {
        self.hinge
    }
}
