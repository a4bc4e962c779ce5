//! Why a skeleton could not be built or changed: one variant per user mistake, each with a
//! message that names the joint or bone at fault.

use std::fmt;

/// Why a [`Skeleton`](super::Skeleton) could not be built, or a change to it was refused.
///
/// Every constructor validates fully before building anything, so on error nothing exists
/// or nothing changed.
#[derive(Debug, Clone, PartialEq)]
pub enum SkeletonError {
    /// The JSON document could not be parsed (serde's message, with line and column).
    Json(String),
    /// Fewer than 2 joints or no bone at all.
    Empty,
    /// More joints than [`Skeleton::MAX_JOINTS`](super::Skeleton::MAX_JOINTS).
    TooManyJoints { count: usize, max: usize },
    /// A joint has an empty name.
    EmptyName { index: usize },
    /// Two joints share a name.
    DuplicateName(String),
    /// A bone or the root names a joint that does not exist.
    UnknownJoint { name: String, context: String },
    /// A joint index (adjacency constructor, `set_root`) is out of range.
    JointIndex { index: usize, count: usize },
    /// A joint position has a NaN or infinite coordinate.
    NonFinitePosition { joint: String },
    /// A joint position is farther than [`Skeleton::MAX_COORDINATE`](super::Skeleton::MAX_COORDINATE) from the origin.
    PositionOutOfRange { joint: String, distance: f64 },
    /// A bone joins a joint to itself.
    SelfBone { joint: String },
    /// The same two joints are linked by two bones.
    DuplicateBone { a: String, b: String },
    /// A bone is shorter than [`Skeleton::MIN_BONE_LENGTH`](super::Skeleton::MIN_BONE_LENGTH).
    ZeroLengthBone { a: String, b: String, length: f64 },
    /// The bones form a closed loop through these joints (in loop order).
    Cycle { joints: Vec<String> },
    /// Some joints cannot be reached from the root through bones.
    Disconnected { joint: String, root: String, parts: usize },
    /// A joint limit is not a usable number.
    InvalidLimit { joint: String, reason: String },
    /// The adjacency matrix does not have n × n entries for n joints.
    AdjacencySize { joints: usize, entries: usize },
    /// The flat positions buffer is not 3 numbers per joint.
    PositionsLength { len: usize },
}

impl fmt::Display for SkeletonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use SkeletonError::*;
        match self {
            Json(m) => write!(f, "invalid skeleton document: {m}"),
            Empty => write!(f, "a skeleton needs at least 2 joints and 1 bone"),
            TooManyJoints { count, max } => {
                write!(f, "a skeleton may have at most {max} joints, this one has {count}")
            }
            EmptyName { index } => write!(f, "joint {index} has an empty name"),
            DuplicateName(n) => write!(f, "two joints are named '{n}': joint names must be unique"),
            UnknownJoint { name, context } => write!(f, "{context} names joint '{name}', which does not exist"),
            JointIndex { index, count } => {
                write!(f, "joint index {index} is out of range (the skeleton has {count} joints)")
            }
            NonFinitePosition { joint } => write!(f, "joint '{joint}' has a NaN or infinite coordinate"),
            PositionOutOfRange { joint, distance } => write!(
                f,
                "joint '{joint}' is {distance:.3e} m from the origin (at most {:.0e} m allowed)",
                super::Skeleton::MAX_COORDINATE
            ),
            SelfBone { joint } => write!(f, "a bone joins joint '{joint}' to itself"),
            DuplicateBone { a, b } => write!(f, "joints '{a}' and '{b}' are linked by more than one bone"),
            ZeroLengthBone { a, b, length } => write!(
                f,
                "bone '{a}'–'{b}' has zero length ({length:.3e} m; at least {:.0e} m needed): move one of its joints",
                super::Skeleton::MIN_BONE_LENGTH
            ),
            Cycle { joints } => write!(
                f,
                "the bones form a cycle through {}: a skeleton must be a tree, remove one of these bones",
                joints.iter().map(|j| format!("'{j}'")).collect::<Vec<_>>().join(" → ")
            ),
            Disconnected { joint, root, parts } => write!(
                f,
                "joint '{joint}' is not connected to the root '{root}' (the bones form {parts} separate parts)"
            ),
            InvalidLimit { joint, reason } => write!(f, "joint '{joint}' has an invalid limit: {reason}"),
            AdjacencySize { joints, entries } => write!(
                f,
                "the adjacency matrix must have {joints} × {joints} = {} entries for {joints} joints, got {entries}",
                joints * joints
            ),
            PositionsLength { len } => {
                write!(f, "positions must hold 3 numbers (x, y, z) per joint, got {len} numbers")
            }
        }
    }
}

impl std::error::Error for SkeletonError {}
