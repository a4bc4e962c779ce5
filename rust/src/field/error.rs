//! Why a source, group, colour or body document was refused: one enum per concern, each
//! message naming what to change.

use super::{MAX_BLEND_SETS, MAX_GROUPS, MAX_SOURCES};
use thiserror::Error;

/// Why a source or group was refused by a [`super::Field`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FieldError {
    #[error("source position must be finite numbers (metres)")]
    NonFinitePosition,
    #[error("strength must be a finite non-zero number, got {0}")]
    Strength(f32),
    #[error("the three kernel needs a positive finite subtract, got {0}")]
    Subtract(f32),
    #[error("radius must be a positive finite number of metres, got {0}")]
    Radius(f32),
    /// A group index past the field's groups.
    #[error("group {group} does not exist (the field has {groups})")]
    NoGroup { group: u8, groups: usize },
    /// A group index past the field's groups, when its colour is set.
    #[error("group {0} does not exist")]
    UnknownGroup(u8),
    #[error("colour components must be finite")]
    NonFiniteColor,
    #[error("a field needs at least one group")]
    NoGroups,
    #[error("at most {MAX_GROUPS} groups")]
    TooManyGroups,
    #[error("group '{0}' is declared twice")]
    DuplicateGroup(String),
    #[error("the blend graph has more than {MAX_BLEND_SETS} blend sets; declare fewer blends")]
    TooManyBlendSets,
    #[error("at most {MAX_SOURCES} sources")]
    TooManySources,
}

/// Why a colour of a body document was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ColorError {
    #[error("colour components must be finite")]
    NonFinite,
    #[error("colour '{0}' must start with #")]
    NoHash(String),
    #[error("colour '{0}' is not hexadecimal")]
    NotHex(String),
    #[error("colour '{0}' must be #rgb or #rrggbb")]
    Length(String),
}

/// Why one source of a body document was refused (reported with its index, see
/// [`BodyError::Source`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SourceError {
    /// The bone is not in the rig; `missing`: the names that are no joint of it.
    #[error("bone {from}–{to} does not exist{}", missing_joints(.missing))]
    NoBone { from: String, to: String, missing: Vec<String> },
    #[error("unknown kernel '{0}' (polynomial, inverseSquare, three)")]
    UnknownKernel(String),
    #[error("group '{0}' is not declared in groups")]
    UndeclaredGroup(String),
    #[error(transparent)]
    Color(#[from] ColorError),
    /// A required field of its kind is absent (the message says which, e.g. "a ball needs
    /// center: [x, y, z]").
    #[error("{0}")]
    Missing(&'static str),
    #[error("unknown kind '{0}' (ball, capsule)")]
    UnknownKind(String),
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// " (no joint named 'a', 'b')", or nothing when every name is a joint.
fn missing_joints(missing: &[String]) -> String {
    if missing.is_empty() {
        return String::new();
    }
    format!(" (no joint named {})", missing.iter().map(|m| format!("'{m}'")).collect::<Vec<_>>().join(", "))
}

/// Why a body document could not be parsed or bound, or a pose not applied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BodyError {
    /// Not valid JSON for a body document (serde's message).
    #[error("body document: {0}")]
    Json(String),
    #[error("rest positions hold {got} numbers, expected 3 per joint ({expected})")]
    RestLength { got: usize, expected: usize },
    #[error("the bone list holds {0} indices, expected pairs")]
    OddBoneList(usize),
    #[error("bone list refers to joint {joint}, but the rig has {joints} joints")]
    BoneJoint { joint: u32, joints: usize },
    #[error("rest positions must be finite")]
    NonFiniteRest,
    /// The document's default kernel is unknown.
    #[error("unknown kernel '{0}' (polynomial, inverseSquare, three)")]
    UnknownKernel(String),
    #[error("source {index}: {error}")]
    Source { index: usize, error: SourceError },
    /// The document's group list was refused.
    #[error("groups: {0}")]
    Groups(FieldError),
    #[error("group '{group}': {error}")]
    GroupColor { group: String, error: ColorError },
    #[error("group '{group}' blends with '{other}', which is not declared")]
    UndeclaredBlend { group: String, other: String },
    /// A group's colour or blend was refused by the field.
    #[error(transparent)]
    Field(#[from] FieldError),
    #[error("pose has {got} position numbers, expected 3 per joint ({expected})")]
    PosePositions { got: usize, expected: usize },
    #[error("pose has {got} rotation numbers, expected 4 per bone ({expected})")]
    PoseRotations { got: usize, expected: usize },
    #[error("pose contains NaN or infinite numbers")]
    NonFinitePose,
    #[error("the body has {sources} sources but {bound} are bound (cleared?)")]
    Cleared { sources: usize, bound: usize },
}
