//! The JSON skeleton document (README "Skeleton file format"): named joints with rest
//! positions (model space, metres, y up), bones as pairs of names, an optional root and
//! optional per-joint limits (radians).

use serde::Deserialize;

/// A skeleton file as parsed from JSON, before validation.
///
/// Public so that larger documents (a character file) can embed it as a field and hand it to
/// [`Skeleton::from_document`](super::Skeleton::from_document).
#[derive(Debug, Clone, Deserialize, PartialEq)]
pub struct SkeletonDoc {
    /// A display name (optional).
    #[serde(default)]
    pub name: String,
    /// The joints, in the order that defines their indices.
    pub joints: Vec<JointDoc>,
    /// Bones as `[a, b]` pairs of joint names; their order defines bone indices.
    pub bones: Vec<[String; 2]>,
    /// The initial root joint (default: the first joint).
    #[serde(default)]
    pub root: Option<String>,
}

/// One joint of a [`SkeletonDoc`].
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointDoc {
    /// Unique, non-empty name.
    pub name: String,
    /// Rest position `[x, y, z]`, metres, model space.
    pub position: [f64; 3],
    /// Optional limit on the bones pivoting at this joint.
    #[serde(default)]
    pub limit: Option<LimitDoc>,
}

/// A joint limit in a [`JointDoc`].
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LimitDoc {
    /// Swing: cone half-angle in radians, in (0, π]: see [`JointLimit`](super::JointLimit).
    #[serde(default)]
    pub cone: Option<f64>,
    /// Twist about the bone, ± radians, in [0, π].
    #[serde(default)]
    pub twist: Option<f64>,
}
