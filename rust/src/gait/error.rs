//! Why a gait could not be built or configured; every message starts with "gait: ".

use crate::ik::IkError;
use crate::json::JsonError;
use crate::message::number;

/// Why a gait could not be built or configured (nothing changed).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// The gait document is not valid JSON or does not fit the format.
    #[error("gait: {0}")]
    Json(JsonError),
    /// A joint name of the gait is not in the skeleton.
    #[error("gait: the {role} joint '{name}' is not in the skeleton")]
    UnknownJoint { role: &'static str, name: String },
    /// Two roles name the same joint.
    #[error("gait: joint '{0}' is named for two roles (feet, head and front must differ)")]
    SameJoint(String),
    /// A number out of its range (inclusive bounds).
    #[error("gait: {name} must be a finite number in [{}, {}], got {}", number(.range.0), number(.range.1), number(*.value))]
    Setting { name: &'static str, value: f64, range: (f64, f64) },
    /// The rig refused an operation.
    #[error("gait: {0}")]
    Ik(#[from] IkError),
}

/// `value` if it is a finite number in [lo, hi], else [`GaitError::Setting`] naming it.
pub(super) fn check(name: &'static str, value: f64, lo: f64, hi: f64) -> Result<f64, GaitError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(GaitError::Setting { name, value, range: (lo, hi) })
    }
}
