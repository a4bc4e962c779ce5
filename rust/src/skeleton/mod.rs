//! Skeleton model: named joints joined by rigid bones, validated, with a root that can change at
//! run time.
//!
//! Flat arrays throughout. Joints and bones keep the indices of their source (document order)
//! whatever the root; the root only decides the traversal: [`Skeleton::order`] lists joints with
//! parents before children (depth-first, so every subtree is a contiguous run of it), and each
//! joint's parent and the bone leading to it are recomputed by [`Skeleton::set_root`].
//! Model space, metres, radians, y up.
//!
//! - `document`: the JSON document, its names, bone pairs and limits resolved to indices;
//! - `limit`: [`JointLimit`], a joint's swing cone and twist, or a one-axis [`Hinge`];
//! - `tree`: the check that bones form one tree (cycles, disconnected parts);
//! - `order`: the traversal from the current root (re-rooting);
//! - `error`: [`SkeletonError`]; `spherical`: [`Spherical`] directions.

mod document;
mod error;
mod limit;
mod order;
mod spherical;
mod tree;

pub use document::{HingeDoc, JointDoc, LimitDoc, SkeletonDoc};
pub use error::SkeletonError;
pub use limit::{Hinge, JointLimit, LimitError};
pub use spherical::Spherical;

use document::Resolved;
use glam::{DVec3, Vec3};
use order::Order;
use std::collections::{HashMap, HashSet};

/// A validated tree of named joints and rigid bones, with its current root's traversal order.
#[derive(Debug, Clone)]
pub struct Skeleton {
    name: String,
    names: Vec<String>,
    index: HashMap<String, u32>,
    rest: Vec<DVec3>,
    rest_f32: Vec<Vec3>,
    bones: Vec<u32>,
    bone_lengths: Vec<f64>,
    limits: Vec<Option<JointLimit>>,
    hinge_parents: Vec<u32>,
    /// Whether any joint has a hinge (the solver's step skips its hinge pass when none does).
    has_hinges: bool,
    adj_start: Vec<u32>,
    adj: Vec<[u32; 2]>,
    root: u32,
    order: Order,
}

impl Skeleton {
    /// The largest skeleton accepted.
    pub const MAX_JOINTS: usize = 10_000;
    /// The longest joint name accepted, in characters.
    pub const MAX_NAME_CHARS: usize = document::MAX_NAME_CHARS;
    /// The shortest bone accepted, metres.
    pub const MIN_BONE_LENGTH: f64 = 1e-6;
    /// The farthest a joint may be from the origin, metres.
    pub const MAX_COORDINATE: f64 = 1e5;
    /// Marks "no joint / no bone" in [`Skeleton::parents`] and [`Skeleton::parent_bones`].
    pub const NONE: u32 = order::NONE;

    /// Parses and validates a JSON skeleton document (format in README, "Skeleton file
    /// format"); a leading byte-order mark is ignored.
    ///
    /// # Errors
    /// [`SkeletonError::Json`] for malformed JSON or missing/unknown fields, otherwise the
    /// validation errors of [`Skeleton::from_document`].
    pub fn from_json(json: &str) -> Result<Self, SkeletonError> {
        Self::from_document(crate::json::parse(json)?)
    }

    /// Validates a parsed document and builds the skeleton.
    ///
    /// # Errors
    /// A [`SkeletonError`] naming the first problem found: empty or too large; empty, overlong,
    /// unprintable or duplicate names; bad limits; bones that are not pairs; unknown joints in
    /// bones or root; non-finite or far positions; bones joining a joint to itself or
    /// repeated; zero-length bones; cycles; disconnected parts.
    pub fn from_document(doc: SkeletonDoc) -> Result<Self, SkeletonError> {
        check_count(doc.joints.len())?;
        Self::build(document::resolve(doc)?)
    }

    /// Builds a skeleton the original's way: an n × n adjacency matrix (row-major, non-zero at
    /// (i, j) means a bone from joint i to joint j; (i, j) and (j, i) together are one bone) and
    /// the rest positions, 3 numbers per joint. Joints are named `j0`, `j1`, …; bones are
    /// listed by increasing (min, max) index pair, oriented as in the matrix (i → j for the
    /// first non-zero of (i, j), (j, i) with i < j); the root is joint 0.
    ///
    /// # Errors
    /// [`SkeletonError::PositionsLength`] / [`SkeletonError::AdjacencySize`] for mismatched
    /// buffers, otherwise the validation errors of [`Skeleton::from_document`].
    pub fn from_adjacency(adjacency: &[u8], positions: &[f32]) -> Result<Self, SkeletonError> {
        if !positions.len().is_multiple_of(3) {
            return Err(SkeletonError::PositionsLength { len: positions.len() });
        }
        let n = positions.len() / 3;
        check_count(n)?;
        if adjacency.len() != n * n {
            return Err(SkeletonError::AdjacencySize { joints: n, entries: adjacency.len() });
        }
        let names: Vec<String> = (0..n).map(|i| format!("j{i}")).collect();
        let index = names.iter().enumerate().map(|(i, s)| (s.clone(), i as u32)).collect();
        let rest = positions.chunks_exact(3).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        let mut bones = Vec::new();
        for i in 0..n {
            if adjacency[i * n + i] != 0 {
                return Err(SkeletonError::SelfBone { joint: names[i].clone() });
            }
            for j in i + 1..n {
                if adjacency[i * n + j] != 0 {
                    bones.push([i as u32, j as u32]);
                } else if adjacency[j * n + i] != 0 {
                    bones.push([j as u32, i as u32]);
                }
            }
        }
        Self::build(Resolved { name: String::new(), names, index, rest, bones, limits: vec![None; n], hinge_parents: vec![Self::NONE; n], root: 0 })
    }

    /// Checks the geometry (finite, near positions; distinct, non-zero bones) and the tree,
    /// then lays out the adjacency lists and the traversal from the root.
    fn build(doc: Resolved) -> Result<Self, SkeletonError> {
        let Resolved { name, names, index, rest, bones, limits, hinge_parents, root } = doc;
        let n = names.len();
        for (i, p) in rest.iter().enumerate() {
            if !p.is_finite() {
                return Err(SkeletonError::NonFinitePosition { joint: names[i].clone() });
            }
            if p.length() > Self::MAX_COORDINATE {
                return Err(SkeletonError::PositionOutOfRange { joint: names[i].clone(), distance: p.length(), max: Self::MAX_COORDINATE });
            }
        }
        if bones.is_empty() {
            return Err(SkeletonError::Empty);
        }
        let mut seen = HashSet::with_capacity(bones.len());
        let mut bone_lengths = Vec::with_capacity(bones.len());
        for &[a, c] in &bones {
            let (an, cn) = (&names[a as usize], &names[c as usize]);
            if a == c {
                return Err(SkeletonError::SelfBone { joint: an.clone() });
            }
            if !seen.insert((a.min(c), a.max(c))) {
                return Err(SkeletonError::DuplicateBone { a: an.clone(), b: cn.clone() });
            }
            let length = rest[a as usize].distance(rest[c as usize]);
            if length < Self::MIN_BONE_LENGTH {
                return Err(SkeletonError::ZeroLengthBone { a: an.clone(), b: cn.clone(), length, min: Self::MIN_BONE_LENGTH });
            }
            bone_lengths.push(length);
        }
        tree::check_tree(&names, &bones, root)?;

        let mut adj_start = vec![0u32; n + 1];
        for &[a, c] in &bones {
            adj_start[a as usize + 1] += 1;
            adj_start[c as usize + 1] += 1;
        }
        for i in 0..n {
            adj_start[i + 1] += adj_start[i];
        }
        let mut fill = adj_start.clone();
        let mut adj = vec![[0u32; 2]; 2 * bones.len()];
        for (b, &[a, c]) in bones.iter().enumerate() {
            adj[fill[a as usize] as usize] = [c, b as u32];
            fill[a as usize] += 1;
            adj[fill[c as usize] as usize] = [a, b as u32];
            fill[c as usize] += 1;
        }
        let mut order = Order::new(n);
        order.compute(&adj_start, &adj, root);
        Ok(Skeleton {
            name,
            names,
            index,
            rest_f32: rest.iter().map(|p| p.as_vec3()).collect(),
            rest,
            bones: bones.iter().flatten().copied().collect(),
            bone_lengths,
            limits,
            has_hinges: hinge_parents.iter().any(|&p| p != Self::NONE),
            hinge_parents,
            adj_start,
            adj,
            root,
            order,
        })
    }

    /// Makes `root` the root: recomputes the order (parents before children), parents, bones
    /// to parents and depths. Joint and bone indices do not change. Allocates nothing.
    ///
    /// # Errors
    /// [`SkeletonError::JointIndex`] when `root` is out of range (nothing changes).
    pub fn set_root(&mut self, root: usize) -> Result<(), SkeletonError> {
        if root >= self.joint_count() {
            return Err(SkeletonError::JointIndex { index: root, count: self.joint_count() });
        }
        if root as u32 != self.root {
            self.root = root as u32;
            self.order.compute(&self.adj_start, &self.adj, self.root);
        }
        Ok(())
    }

    /// The document's display name (may be empty).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.names.len()
    }

    /// Number of bones (joints − 1: a skeleton is a tree).
    pub fn bone_count(&self) -> usize {
        self.bone_lengths.len()
    }

    /// Joint names, by joint index.
    pub fn joint_names(&self) -> &[String] {
        &self.names
    }

    /// The name of joint `i`. # Panics if out of range.
    pub fn joint_name(&self, i: usize) -> &str {
        &self.names[i]
    }

    /// The index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.index.get(name).map(|&i| i as usize)
    }

    /// Rest positions (model space, metres), by joint index.
    pub fn rest_positions(&self) -> &[Vec3] {
        &self.rest_f32
    }

    /// Rest positions in double precision (what the solver uses).
    pub fn rest_positions_f64(&self) -> &[DVec3] {
        &self.rest
    }

    /// Bones as pairs of joint indices `[a, b, a, b, …]`, in document order, whatever the root.
    pub fn bones(&self) -> &[u32] {
        &self.bones
    }

    /// The two joints of bone `b`, as in the document.
    pub fn bone(&self, b: usize) -> [usize; 2] {
        [self.bones[2 * b] as usize, self.bones[2 * b + 1] as usize]
    }

    /// Length of bone `b`, metres (fixed for ever).
    pub fn bone_length(&self, b: usize) -> f64 {
        self.bone_lengths[b]
    }

    /// Rest direction of bone `[a, c]` from a to c, in spherical coordinates.
    pub fn bone_spherical(&self, b: usize) -> Spherical {
        let [a, c] = self.bone(b);
        Spherical::from_vector(self.rest[c] - self.rest[a])
    }

    /// The limit of joint `j`, if any.
    pub fn limit(&self, j: usize) -> Option<&JointLimit> {
        self.limits[j].as_ref()
    }

    /// For a joint with a hinge, the other end of its reference bone (the bone listed as
    /// `[parent, j]`, see [`Hinge`]); [`Skeleton::NONE`] otherwise.
    pub fn hinge_parent(&self, j: usize) -> u32 {
        self.hinge_parents[j]
    }

    /// Whether any joint has a hinge limit.
    pub fn has_hinges(&self) -> bool {
        self.has_hinges
    }

    /// The current root joint.
    pub fn root(&self) -> usize {
        self.root as usize
    }

    /// All joints, parents before children, depth-first from the root (the root first).
    pub fn order(&self) -> &[u32] {
        &self.order.order
    }

    /// Parent of each joint under the current root ([`Skeleton::NONE`] for the root).
    pub fn parents(&self) -> &[u32] {
        &self.order.parent
    }

    /// The bone joining each joint to its parent ([`Skeleton::NONE`] for the root).
    pub fn parent_bones(&self) -> &[u32] {
        &self.order.parent_bone
    }

    /// The parent of joint `j`, or `None` for the root.
    pub fn parent(&self, j: usize) -> Option<usize> {
        let p = self.order.parent[j];
        (p != Self::NONE).then_some(p as usize)
    }

    /// Number of bones between joint `j` and the root.
    pub fn depth(&self, j: usize) -> usize {
        self.order.depth[j] as usize
    }

    /// Joint `j` and everything below it, a contiguous slice of [`Skeleton::order`].
    pub fn subtree(&self, j: usize) -> &[u32] {
        let s = self.order.position[j] as usize;
        &self.order.order[s..s + self.order.subtree_len[j] as usize]
    }

    /// True when `a` is `d` or lies on the path from `d` to the root.
    pub fn is_ancestor_or_self(&self, a: usize, d: usize) -> bool {
        let (pa, pd) = (self.order.position[a], self.order.position[d]);
        pa <= pd && pd < pa + self.order.subtree_len[a]
    }

    /// Sum of the bone lengths on the path from the root to joint `j`, metres.
    pub fn reach(&self, j: usize) -> f64 {
        let mut r = 0.0;
        let mut k = j;
        while self.order.parent[k] != Self::NONE {
            r += self.bone_lengths[self.order.parent_bone[k] as usize];
            k = self.order.parent[k] as usize;
        }
        r
    }
}


fn check_count(n: usize) -> Result<(), SkeletonError> {
    if n < 2 {
        return Err(SkeletonError::Empty);
    }
    if n > Skeleton::MAX_JOINTS {
        return Err(SkeletonError::TooManyJoints { count: n, max: Skeleton::MAX_JOINTS });
    }
    Ok(())
}

#[cfg(test)]
mod tests;
