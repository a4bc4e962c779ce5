//! Why a rig operation was refused: one variant per mistake, each message naming the value
//! and the range it must be in.

use crate::message::number;
use crate::skeleton::{Skeleton, SkeletonError};

/// Why a rig operation was refused (nothing changed).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// From building or re-rooting the skeleton.
    #[error(transparent)]
    Skeleton(#[from] SkeletonError),
    /// A joint name that is not in the skeleton.
    #[error("there is no joint named '{0}'")]
    UnknownJoint(String),
    /// A joint index out of range.
    #[error("joint index {index} is out of range (the skeleton has {count} joints)")]
    JointIndex { index: usize, count: usize },
    /// A goal target or a translation with NaN, infinite or absurd coordinates.
    #[error("target coordinates must be finite numbers within {:.0e} m of the origin", Skeleton::MAX_COORDINATE)]
    BadTarget,
    /// A weight that is not a finite number in (0, [`Goal::MAX_WEIGHT`](super::Goal::MAX_WEIGHT)].
    #[error("goal weight must be a finite number in (0, {:.0e}], got {}", super::Goal::MAX_WEIGHT, number(*.0))]
    BadWeight(f64),
    /// A goal handle that does not (or no longer) exist.
    #[error("there is no goal with id {0}")]
    UnknownGoal(u32),
    /// More goals than `max` ([`Rig::MAX_GOALS`](super::Rig::MAX_GOALS)).
    #[error("a rig may have at most {max} goals")]
    TooManyGoals { max: usize },
    /// A setting or option out of its range (inclusive bounds).
    #[error("{name} must be a finite number in [{}, {}], got {}", number(.range.0), number(.range.1), number(*.value))]
    Setting { name: &'static str, value: f64, range: (f64, f64) },
    /// A mobility list of the wrong length (one value per bone).
    #[error("mobility needs one value per bone ({expected}), got {got}")]
    MobilityCount { expected: usize, got: usize },
    /// A pose buffer of the wrong length or with unusable numbers.
    #[error("invalid pose: {0}")]
    BadPose(String),
}
