//! Why a skeleton could not be built or changed: one variant per user mistake, each with a
//! message that names the joint or bone at fault.

use super::limit::LimitError;
use crate::json::JsonError;

/// Why a [`Skeleton`](super::Skeleton) could not be built, or a change to it was refused.
///
/// Every constructor validates fully before building anything, so on error nothing exists
/// or nothing changed. Variants carry the limit they enforce, so messages need no lookup.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkeletonError {
    /// The JSON document could not be parsed (serde's message, with line and column).
    #[error("invalid skeleton document: {0}")]
    Json(JsonError),
    /// Fewer than 2 joints or no bone at all.
    #[error("a skeleton needs at least 2 joints and 1 bone")]
    Empty,
    /// More joints than [`Skeleton::MAX_JOINTS`](super::Skeleton::MAX_JOINTS).
    #[error("a skeleton may have at most {max} joints, this one has {count}")]
    TooManyJoints { count: usize, max: usize },
    /// A joint has an empty name.
    #[error("joint {index} has an empty name")]
    EmptyName { index: usize },
    /// A joint name longer than [`Skeleton::MAX_NAME_CHARS`](super::Skeleton::MAX_NAME_CHARS).
    #[error("joint {index}'s name ('{}…') has {chars} characters; a joint name may have at most {max}", .start.escape_debug())]
    NameTooLong { index: usize, start: String, chars: usize, max: usize },
    /// A joint name holds a control character (a line break, a tab, U+0000 …).
    #[error("joint {index}'s name '{}' holds a control character (U+{code:04X}); names must be printable", .name.escape_debug())]
    ControlInName { index: usize, name: String, code: u32 },
    /// Two joints share a name.
    #[error("two joints are named '{0}': joint names must be unique")]
    DuplicateName(String),
    /// A bone lists other than two joints.
    #[error("bone {bone} lists {}; a bone is a pair [parent, child]", joints(.count))]
    BoneArity { bone: usize, count: usize },
    /// A bone or the root names a joint that does not exist.
    #[error("{context} names joint '{name}', which does not exist")]
    UnknownJoint { name: String, context: String },
    /// A joint index (adjacency constructor, `set_root`) is out of range.
    #[error("joint index {index} is out of range (the skeleton has {count} joints)")]
    JointIndex { index: usize, count: usize },
    /// A joint position has a NaN or infinite coordinate.
    #[error("joint '{joint}' has a NaN or infinite coordinate")]
    NonFinitePosition { joint: String },
    /// A joint position is farther than `max` metres from the origin.
    #[error("joint '{joint}' is {distance:.3e} m from the origin (at most {max:.0e} m allowed)")]
    PositionOutOfRange { joint: String, distance: f64, max: f64 },
    /// A bone joins a joint to itself.
    #[error("a bone joins joint '{joint}' to itself")]
    SelfBone { joint: String },
    /// The same two joints are linked by two bones.
    #[error("joints '{a}' and '{b}' are linked by more than one bone")]
    DuplicateBone { a: String, b: String },
    /// A bone is shorter than `min` metres.
    #[error("bone '{a}'–'{b}' has zero length ({length:.3e} m; at least {min:.0e} m needed): move one of its joints")]
    ZeroLengthBone { a: String, b: String, length: f64, min: f64 },
    /// The bones form a closed loop through these joints (in loop order).
    #[error("the bones form a cycle through {}: a skeleton must be a tree, remove one of these bones", arrow_list(.joints))]
    Cycle { joints: Vec<String> },
    /// Some joints cannot be reached from the root through bones.
    #[error("joint '{joint}' is not connected to the root '{root}' (the bones form {parts} separate parts)")]
    Disconnected { joint: String, root: String, parts: usize },
    /// A joint limit is not a usable number.
    #[error("joint '{joint}' has an invalid limit: {reason}")]
    InvalidLimit {
        joint: String,
        #[source]
        reason: LimitError,
    },
    /// A joint with a hinge has no single bone ending at it to turn relative to.
    #[error("joint '{joint}' has a hinge, so exactly one bone must end at it ([parent, '{joint}']: the bone its axis turns with); {count} do")]
    HingeParent { joint: String, count: usize },
    /// The adjacency matrix does not have n × n entries for n joints.
    #[error("the adjacency matrix must have {joints} × {joints} = {} entries for {joints} joints, got {entries}", .joints * .joints)]
    AdjacencySize { joints: usize, entries: usize },
    /// The flat positions buffer is not 3 numbers per joint.
    #[error("positions must hold 3 numbers (x, y, z) per joint, got {len} numbers")]
    PositionsLength { len: usize },
}

impl From<serde_json::Error> for SkeletonError {
    fn from(e: serde_json::Error) -> Self {
        SkeletonError::Json(e.into())
    }
}

fn joints(count: &usize) -> String {
    match *count {
        0 => "no joints".to_string(),
        1 => "1 joint".to_string(),
        n => format!("{n} joints"),
    }
}

fn arrow_list(joints: &[String]) -> String {
    joints.iter().map(|j| format!("'{j}'")).collect::<Vec<_>>().join(" → ")
}
