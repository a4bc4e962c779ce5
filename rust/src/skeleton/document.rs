//! The JSON skeleton document (README "Skeleton file format"): named joints with rest
//! positions (model space, metres, y up), bones as pairs of names, an optional root and
//! optional per-joint limits (radians); and its checks up to joint indices (names, bone
//! pairs, limits), before the skeleton's geometry and tree are validated.

use super::error::SkeletonError;
use super::limit::{JointLimit, LimitError};
use super::order::NONE;
use glam::DVec3;
use serde::Deserialize;
use std::collections::HashMap;

/// The longest joint name accepted, in characters.
pub const MAX_NAME_CHARS: usize = 256;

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
    /// Bones as `[a, b]` pairs of joint names; their order defines bone indices. Read as
    /// lists so that a bone of one or three names is reported as such.
    pub bones: Vec<Vec<String>>,
    /// The initial root joint (default: the first joint).
    #[serde(default)]
    pub root: Option<String>,
}

/// One joint of a [`SkeletonDoc`].
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointDoc {
    /// Unique, non-empty, printable name of at most
    /// [`Skeleton::MAX_NAME_CHARS`](super::Skeleton::MAX_NAME_CHARS) characters.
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
    /// Swing: cone half-angle in radians, in (0, π]: see [`JointLimit`].
    #[serde(default)]
    pub cone: Option<f64>,
    /// Twist about the bone, ± radians, in [0, π].
    #[serde(default)]
    pub twist: Option<f64>,
    /// A one-axis joint instead (knee, elbow): see [`Hinge`](super::Hinge).
    #[serde(default)]
    pub hinge: Option<HingeDoc>,
}

/// A hinge in a [`LimitDoc`]: `{"axis": [x, y, z], "min": radians, "max": radians}`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HingeDoc {
    /// The axis, model space at rest (turns with the bone ending at the joint).
    pub axis: [f64; 3],
    /// The smallest angle about the axis, radians (0 = rest).
    pub min: f64,
    /// The largest angle about the axis, radians.
    pub max: f64,
}

/// A document resolved to joint indices: what the skeleton is built from.
pub struct Resolved {
    pub name: String,
    pub names: Vec<String>,
    pub index: HashMap<String, u32>,
    pub rest: Vec<DVec3>,
    pub bones: Vec<[u32; 2]>,
    pub limits: Vec<Option<JointLimit>>,
    /// Per joint with a hinge: the other end of its reference bone (the bone `[parent, joint]`);
    /// [`NONE`] elsewhere.
    pub hinge_parents: Vec<u32>,
    pub root: u32,
}

/// Checks names, limits and bone pairs and turns names into indices.
///
/// # Errors
/// The first bad name (empty, too long, with a control character, repeated), limit, bone
/// that is not a pair, or name of a joint that does not exist.
pub fn resolve(doc: SkeletonDoc) -> Result<Resolved, SkeletonError> {
    let n = doc.joints.len();
    let mut index = HashMap::with_capacity(n);
    for (i, j) in doc.joints.iter().enumerate() {
        check_name(i, &j.name)?;
        if index.insert(j.name.clone(), i as u32).is_some() {
            return Err(SkeletonError::DuplicateName(j.name.clone()));
        }
    }
    let mut limits = Vec::with_capacity(n);
    for j in &doc.joints {
        limits.push(match j.limit {
            None => None,
            Some(l) => Some(limit(l).map_err(|reason| SkeletonError::InvalidLimit { joint: j.name.clone(), reason })?),
        });
    }
    let lookup = |name: &str, context: &dyn Fn() -> String| {
        index.get(name).copied().ok_or_else(|| SkeletonError::UnknownJoint { name: name.to_string(), context: context() })
    };
    let mut bones = Vec::with_capacity(doc.bones.len());
    for (b, pair) in doc.bones.iter().enumerate() {
        let [a, c] = pair.as_slice() else {
            return Err(SkeletonError::BoneArity { bone: b, count: pair.len() });
        };
        let ctx = || format!("bone {b} ['{a}', '{c}']");
        bones.push([lookup(a, &ctx)?, lookup(c, &ctx)?]);
    }
    let mut hinge_parents = vec![NONE; n];
    for (j, l) in limits.iter().enumerate() {
        if l.is_some_and(|l| l.hinge_limit().is_some()) {
            let mut ending = bones.iter().filter(|b| b[1] == j as u32);
            match (ending.next(), ending.next()) {
                (Some(b), None) => hinge_parents[j] = b[0],
                (first, _) => {
                    let count = if first.is_none() { 0 } else { 2 + ending.count() };
                    return Err(SkeletonError::HingeParent { joint: doc.joints[j].name.clone(), count });
                }
            }
        }
    }
    let root = match &doc.root {
        None => 0,
        Some(r) => lookup(r, &|| "the root".to_string())?,
    };
    Ok(Resolved {
        name: doc.name,
        names: doc.joints.iter().map(|j| j.name.clone()).collect(),
        index,
        rest: doc.joints.iter().map(|j| DVec3::from_array(j.position)).collect(),
        bones,
        limits,
        hinge_parents,
        root,
    })
}

/// The limit a [`LimitDoc`] describes.
fn limit(l: LimitDoc) -> Result<JointLimit, LimitError> {
    match l.hinge {
        None => JointLimit::new(l.cone, l.twist),
        Some(_) if l.cone.is_some() || l.twist.is_some() => Err(LimitError::HingeAndCone),
        Some(h) => JointLimit::hinge(DVec3::from_array(h.axis), h.min, h.max),
    }
}

/// A joint name must be non-empty, printable and at most [`MAX_NAME_CHARS`] long: names
/// reach labels, messages and exported files.
fn check_name(index: usize, name: &str) -> Result<(), SkeletonError> {
    if name.is_empty() {
        return Err(SkeletonError::EmptyName { index });
    }
    let chars = name.chars().count();
    if chars > MAX_NAME_CHARS {
        let start = name.chars().take(16).collect();
        return Err(SkeletonError::NameTooLong { index, start, chars, max: MAX_NAME_CHARS });
    }
    if let Some(c) = name.chars().find(|c| c.is_control()) {
        return Err(SkeletonError::ControlInName { index, name: name.to_string(), code: c as u32 });
    }
    Ok(())
}
