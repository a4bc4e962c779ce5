//! Skeleton model: named joints joined by rigid bones, validated, with a root that can change at
//! run time.
//!
//! Flat arrays throughout. Joints and bones keep the indices of their source (document order)
//! whatever the root; the root only decides the traversal: [`Skeleton::order`] lists joints with
//! parents before children (depth-first, so every subtree is a contiguous run of it), and each
//! joint's parent and the bone leading to it are recomputed by [`Skeleton::set_root`].
//! Model space, metres, radians, y up.

mod document;
mod error;
mod spherical;

pub use document::{JointDoc, LimitDoc, SkeletonDoc};
pub use error::SkeletonError;
pub use spherical::Spherical;

use glam::{DVec3, Vec3};
use std::collections::{HashMap, HashSet};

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
    /// A reason string when `cone` is not a finite number in (0, π].
    pub fn cone(cone: f64) -> Result<Self, String> {
        Self::new(Some(cone), None)
    }

    /// A limit on swing (`cone`, radians in (0, π]) and/or twist (radians in [0, π]); `None`
    /// leaves that part free.
    ///
    /// # Errors
    /// A reason string when a value is out of range or both are `None`.
    pub fn new(cone: Option<f64>, twist: Option<f64>) -> Result<Self, String> {
        if cone.is_none() && twist.is_none() {
            return Err("a limit needs \"cone\" and/or \"twist\" (radians)".to_string());
        }
        let cone = cone.unwrap_or(std::f64::consts::PI);
        if !(cone.is_finite() && cone > 0.0 && cone <= std::f64::consts::PI) {
            return Err(format!("cone must be an angle in (0, π] radians, got {cone}"));
        }
        if let Some(t) = twist {
            if !(t.is_finite() && (0.0..=std::f64::consts::PI).contains(&t)) {
                return Err(format!("twist must be an angle in [0, π] radians, got {t}"));
            }
        }
        let (sin_cone, cos_cone) = cone.sin_cos();
        let (s, c) = (twist.unwrap_or(std::f64::consts::PI) * 0.5).sin_cos();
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
    adj_start: Vec<u32>,
    adj: Vec<[u32; 2]>,
    root: u32,
    order: Vec<u32>,
    order_pos: Vec<u32>,
    parent: Vec<u32>,
    parent_bone: Vec<u32>,
    depth: Vec<u32>,
    subtree_len: Vec<u32>,
    stack: Vec<u32>,
}

impl Skeleton {
    /// The largest skeleton accepted.
    pub const MAX_JOINTS: usize = 10_000;
    /// The shortest bone accepted, metres.
    pub const MIN_BONE_LENGTH: f64 = 1e-6;
    /// The farthest a joint may be from the origin, metres.
    pub const MAX_COORDINATE: f64 = 1e5;
    /// Marks "no joint / no bone" in [`Skeleton::parents`] and [`Skeleton::parent_bones`].
    pub const NONE: u32 = u32::MAX;

    /// Parses and validates a JSON skeleton document (format in README, "Skeleton file format").
    ///
    /// # Errors
    /// [`SkeletonError::Json`] for malformed JSON or missing/unknown fields, otherwise the
    /// validation errors of [`Skeleton::from_document`].
    pub fn from_json(json: &str) -> Result<Self, SkeletonError> {
        let doc: SkeletonDoc = serde_json::from_str(json).map_err(|e| SkeletonError::Json(e.to_string()))?;
        Self::from_document(doc)
    }

    /// Validates a parsed document and builds the skeleton.
    ///
    /// # Errors
    /// A [`SkeletonError`] naming the first problem found: empty or too large, empty or duplicate
    /// names, non-finite or far positions, bad limits, unknown joints in bones or root, bones
    /// joining a joint to itself or repeated, zero-length bones, cycles, disconnected parts.
    pub fn from_document(doc: SkeletonDoc) -> Result<Self, SkeletonError> {
        let n = doc.joints.len();
        check_count(n)?;
        let mut index = HashMap::with_capacity(n);
        for (i, j) in doc.joints.iter().enumerate() {
            if j.name.is_empty() {
                return Err(SkeletonError::EmptyName { index: i });
            }
            if index.insert(j.name.clone(), i as u32).is_some() {
                return Err(SkeletonError::DuplicateName(j.name.clone()));
            }
        }
        let names: Vec<String> = doc.joints.iter().map(|j| j.name.clone()).collect();
        let rest: Vec<DVec3> = doc.joints.iter().map(|j| DVec3::from_array(j.position)).collect();
        let mut limits = Vec::with_capacity(n);
        for j in &doc.joints {
            limits.push(match j.limit {
                None => None,
                Some(l) => Some(JointLimit::new(l.cone, l.twist).map_err(|reason| SkeletonError::InvalidLimit {
                    joint: j.name.clone(),
                    reason,
                })?),
            });
        }
        let lookup = |name: &str, context: &dyn Fn() -> String| {
            index.get(name).copied().ok_or_else(|| SkeletonError::UnknownJoint { name: name.to_string(), context: context() })
        };
        let mut bones = Vec::with_capacity(doc.bones.len());
        for (b, [a, c]) in doc.bones.iter().enumerate() {
            let ctx = || format!("bone {b} ['{a}', '{c}']");
            bones.push([lookup(a, &ctx)?, lookup(c, &ctx)?]);
        }
        let root = match &doc.root {
            None => 0,
            Some(r) => lookup(r, &|| "the root".to_string())?,
        };
        Self::build(doc.name, names, index, rest, bones, limits, root)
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
        Self::build(String::new(), names, index, rest, bones, vec![None; n], 0)
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        name: String,
        names: Vec<String>,
        index: HashMap<String, u32>,
        rest: Vec<DVec3>,
        bones: Vec<[u32; 2]>,
        limits: Vec<Option<JointLimit>>,
        root: u32,
    ) -> Result<Self, SkeletonError> {
        let n = names.len();
        for (i, p) in rest.iter().enumerate() {
            if !p.is_finite() {
                return Err(SkeletonError::NonFinitePosition { joint: names[i].clone() });
            }
            if p.length() > Self::MAX_COORDINATE {
                return Err(SkeletonError::PositionOutOfRange { joint: names[i].clone(), distance: p.length() });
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
                return Err(SkeletonError::ZeroLengthBone { a: an.clone(), b: cn.clone(), length });
            }
            bone_lengths.push(length);
        }
        check_tree(&names, &bones, root)?;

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
        let rest_f32 = rest.iter().map(|p| p.as_vec3()).collect();
        let mut s = Skeleton {
            name,
            names,
            index,
            rest,
            rest_f32,
            bones: bones.iter().flatten().copied().collect(),
            bone_lengths,
            limits,
            adj_start,
            adj,
            root,
            order: Vec::with_capacity(n),
            order_pos: vec![0; n],
            parent: vec![Self::NONE; n],
            parent_bone: vec![Self::NONE; n],
            depth: vec![0; n],
            subtree_len: vec![0; n],
            stack: Vec::with_capacity(n),
        };
        s.traverse();
        Ok(s)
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
            self.traverse();
        }
        Ok(())
    }

    fn traverse(&mut self) {
        let root = self.root;
        self.order.clear();
        self.stack.clear();
        self.parent[root as usize] = Self::NONE;
        self.parent_bone[root as usize] = Self::NONE;
        self.depth[root as usize] = 0;
        self.stack.push(root);
        while let Some(j) = self.stack.pop() {
            self.order_pos[j as usize] = self.order.len() as u32;
            self.order.push(j);
            let (s, e) = (self.adj_start[j as usize] as usize, self.adj_start[j as usize + 1] as usize);
            // Reversed so that children come out in document order.
            for k in (s..e).rev() {
                let [c, b] = self.adj[k];
                if b != self.parent_bone[j as usize] {
                    self.parent[c as usize] = j;
                    self.parent_bone[c as usize] = b;
                    self.depth[c as usize] = self.depth[j as usize] + 1;
                    self.stack.push(c);
                }
            }
        }
        for &j in &self.order {
            self.subtree_len[j as usize] = 1;
        }
        for &j in self.order.iter().rev() {
            let p = self.parent[j as usize];
            if p != Self::NONE {
                self.subtree_len[p as usize] += self.subtree_len[j as usize];
            }
        }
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
    pub fn limit(&self, j: usize) -> Option<JointLimit> {
        self.limits[j]
    }

    /// The current root joint.
    pub fn root(&self) -> usize {
        self.root as usize
    }

    /// All joints, parents before children, depth-first from the root (the root first).
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Parent of each joint under the current root ([`Skeleton::NONE`] for the root).
    pub fn parents(&self) -> &[u32] {
        &self.parent
    }

    /// The bone joining each joint to its parent ([`Skeleton::NONE`] for the root).
    pub fn parent_bones(&self) -> &[u32] {
        &self.parent_bone
    }

    /// The parent of joint `j`, or `None` for the root.
    pub fn parent(&self, j: usize) -> Option<usize> {
        let p = self.parent[j];
        (p != Self::NONE).then_some(p as usize)
    }

    /// Number of bones between joint `j` and the root.
    pub fn depth(&self, j: usize) -> usize {
        self.depth[j] as usize
    }

    /// Joint `j` and everything below it, a contiguous slice of [`Skeleton::order`].
    pub fn subtree(&self, j: usize) -> &[u32] {
        let s = self.order_pos[j] as usize;
        &self.order[s..s + self.subtree_len[j] as usize]
    }

    /// True when `a` is `d` or lies on the path from `d` to the root.
    pub fn is_ancestor_or_self(&self, a: usize, d: usize) -> bool {
        let (pa, pd) = (self.order_pos[a], self.order_pos[d]);
        pa <= pd && pd < pa + self.subtree_len[a]
    }

    /// Sum of the bone lengths on the path from the root to joint `j`, metres.
    pub fn reach(&self, j: usize) -> f64 {
        let mut r = 0.0;
        let mut k = j;
        while self.parent[k] != Self::NONE {
            r += self.bone_lengths[self.parent_bone[k] as usize];
            k = self.parent[k] as usize;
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

fn find(uf: &mut [u32], mut i: u32) -> u32 {
    while uf[i as usize] != i {
        uf[i as usize] = uf[uf[i as usize] as usize];
        i = uf[i as usize];
    }
    i
}

/// Checks the bones form one tree: reports the first cycle (its joints in order) or a joint
/// not connected to the root.
fn check_tree(names: &[String], bones: &[[u32; 2]], root: u32) -> Result<(), SkeletonError> {
    let n = names.len();
    let mut uf: Vec<u32> = (0..n as u32).collect();
    for (i, &[a, c]) in bones.iter().enumerate() {
        let (ra, rc) = (find(&mut uf, a), find(&mut uf, c));
        if ra == rc {
            let path = forest_path(n, &bones[..i], a, c);
            return Err(SkeletonError::Cycle { joints: path.iter().chain([&a]).map(|&j| names[j as usize].clone()).collect() });
        }
        uf[ra as usize] = rc;
    }
    let root_set = find(&mut uf, root);
    let mut roots = HashSet::new();
    let mut stray = None;
    for j in 0..n as u32 {
        let r = find(&mut uf, j);
        roots.insert(r);
        if r != root_set && stray.is_none() {
            stray = Some(j);
        }
    }
    match stray {
        None => Ok(()),
        Some(j) => Err(SkeletonError::Disconnected {
            joint: names[j as usize].clone(),
            root: names[root as usize].clone(),
            parts: roots.len(),
        }),
    }
}

/// The joints on the path from `a` to `c` in the forest of `bones` (both ends included).
fn forest_path(n: usize, bones: &[[u32; 2]], a: u32, c: u32) -> Vec<u32> {
    let mut nbrs = vec![Vec::new(); n];
    for &[x, y] in bones {
        nbrs[x as usize].push(y);
        nbrs[y as usize].push(x);
    }
    let mut from = vec![u32::MAX; n];
    from[a as usize] = a;
    let mut queue = std::collections::VecDeque::from([a]);
    while let Some(j) = queue.pop_front() {
        if j == c {
            break;
        }
        for &k in &nbrs[j as usize] {
            if from[k as usize] == u32::MAX {
                from[k as usize] = j;
                queue.push_back(k);
            }
        }
    }
    let mut path = vec![c];
    let mut j = c;
    while j != a {
        j = from[j as usize];
        path.push(j);
    }
    path.reverse();
    path
}

#[cfg(test)]
mod tests;
