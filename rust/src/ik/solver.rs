//! One damped least-squares iteration over all goals at once.
//!
//! Unknowns: a world-frame rotation vector per bone (3 DoF, about the bone's pivot, turning
//! the bone's subtree; 1 DoF along its axis for a bone a hinge turns). Rows: one per selected axis of each goal, an inequality row only while
//! violated. The step is Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e with λ = max(λ_min, gain·|e|), plus a
//! pull towards the rest pose projected on the goals' null space, scaled so no joint turns
//! more than the step angle. J is never built: J Jᵀ is formed in 3 × 3 blocks per pair of goals
//! over only the bones they share (the path from their lowest common ancestor to the root),
//! and Jᵀ y is accumulated along each goal's path. The small m × m system is solved by
//! nalgebra's Cholesky factorisation; every buffer is reused.

use super::goal::{Goal, GoalKind};
use super::pose::rotation_vector_approx;
use crate::skeleton::Skeleton;
use glam::{DMat3, DQuat, DVec3};
use nalgebra::{Cholesky, DMatrix, DVector};

/// Inequality rows aim this far inside the allowed side (metres), so that a satisfied
/// inequality is satisfied with room to spare rather than hovering on the boundary.
pub(crate) const INEQUALITY_MARGIN: f64 = 2e-5;

/// Reused buffers of the solver (sized on first use, then only when the goal set grows).
#[derive(Debug, Default, Clone)]
pub(crate) struct Workspace {
    /// First row of each goal in the system.
    row_start: Vec<usize>,
    /// Weighted, clamped error per goal (zero on inactive axes).
    err: Vec<DVec3>,
    /// Active axes per goal (bits x = 1, y = 2, z = 4).
    active: Vec<u8>,
    /// sqrt(weight) per goal.
    scale: Vec<f64>,
    matrix: Option<DMatrix<f64>>,
    rhs: DVector<f64>,
    rhs_null: DVector<f64>,
    /// Rotation vector per bone: the step.
    pub dtheta: Vec<DVec3>,
    /// Rest-pose pull per bone.
    pull: Vec<DVec3>,
    /// Per bone, the world axis its hinge lets it turn about relative to the bone before it
    /// (unit), or zero for a bone free in 3 DoF.
    hinge_axis: Vec<DVec3>,
    /// Per-joint scratch for the pose update.
    pub acc: Vec<DQuat>,
}

/// Lowest common ancestor of joints a and b under the current root.
fn common_ancestor(s: &Skeleton, mut a: usize, mut b: usize) -> usize {
    let parents = s.parents();
    while s.depth(a) > s.depth(b) {
        a = parents[a] as usize;
    }
    while s.depth(b) > s.depth(a) {
        b = parents[b] as usize;
    }
    while a != b {
        a = parents[a] as usize;
        b = parents[b] as usize;
    }
    a
}

/// How many bones up from a joint at `depth` a goal with chain length `chain` reaches (all of
/// them when 0).
fn chain_reach(chain: usize, depth: usize) -> usize {
    if chain == 0 { depth } else { chain.min(depth) }
}

/// The depth of the highest pivot a goal may turn: bones are walked up while the joint below
/// them is deeper than this.
fn chain_limit(chain: usize, depth: usize) -> usize {
    depth - chain_reach(chain, depth)
}

impl Workspace {
    /// Sizes the buffers for this skeleton and goal set (allocates only when they grow).
    fn prepare(&mut self, skeleton: &Skeleton, goals: &[Goal]) -> usize {
        self.row_start.clear();
        let mut rows = 0;
        for g in goals {
            self.row_start.push(rows);
            rows += g.axes.count();
        }
        self.err.resize(goals.len(), DVec3::ZERO);
        self.active.resize(goals.len(), 0);
        self.scale.resize(goals.len(), 1.0);
        self.dtheta.resize(skeleton.bone_count(), DVec3::ZERO);
        self.pull.resize(skeleton.bone_count(), DVec3::ZERO);
        self.hinge_axis.resize(skeleton.bone_count(), DVec3::ZERO);
        self.acc.resize(skeleton.joint_count(), DQuat::IDENTITY);
        if self.matrix.as_ref().map(|m| m.nrows()) != Some(rows) {
            self.matrix = Some(DMatrix::zeros(rows, rows));
            self.rhs = DVector::zeros(rows);
            self.rhs_null = DVector::zeros(rows);
        }
        rows
    }

    /// Fills `hinge_axis` for this pose: a bone pivoting at a hinged joint (as `pose::apply`
    /// clamps it: every bone leaving the joint when its reference bone is towards the root, the
    /// reference bone itself when the root is beyond the joint) may turn, relative to the bone
    /// before it, only about the hinge's axis carried by that bone. Returns whether any bone is
    /// hinged (most skeletons have none, and skip the test per bone).
    fn hinge_axes(&mut self, skeleton: &Skeleton, rotations: &[DQuat]) -> bool {
        if !skeleton.has_hinges() {
            return false;
        }
        let parents = skeleton.parents();
        let parent_bones = skeleton.parent_bones();
        let order = skeleton.order();
        let root = order[0] as usize;
        let mut any = false;
        for &j in &order[1..] {
            let j = j as usize;
            let p = parents[j] as usize;
            let b = parent_bones[j] as usize;
            self.hinge_axis[b] = DVec3::ZERO;
            let Some(hinge) = skeleton.limit(p).and_then(|l| l.hinge_limit()) else { continue };
            let reference = skeleton.hinge_parent(p);
            if p == root || !(parents[p] == reference || j as u32 == reference) {
                continue;
            }
            self.hinge_axis[b] = (rotations[parent_bones[p] as usize] * hinge.axis()).normalize();
            any = true;
        }
        any
    }

    /// Computes the step into `self.dtheta` and returns the largest joint rotation in it.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &mut self,
        skeleton: &Skeleton,
        rotations: &[DQuat],
        positions: &[DVec3],
        goals: &[Goal],
        damping_gain: f64,
        damping_min: f64,
        target_step: f64,
        rest_gain: f64,
        step_angle: f64,
        mobility: &[f64],
    ) -> f64 {
        let rows = self.prepare(skeleton, goals);
        let parents = skeleton.parents();
        let parent_bones = skeleton.parent_bones();
        let hinged = self.hinge_axes(skeleton, rotations);

        // Errors, active rows, clamping of far targets.
        let mut e2 = 0.0;
        for (g, goal) in goals.iter().enumerate() {
            let p = positions[goal.joint];
            let mut e = DVec3::ZERO;
            let mut active = 0u8;
            for i in 0..3 {
                if !goal.axes.has(i) {
                    continue;
                }
                let d = goal.target[i] - p[i];
                let (on, value) = match goal.kind {
                    GoalKind::Equality => (true, d),
                    GoalKind::AtLeast => (d + INEQUALITY_MARGIN > 0.0, d + INEQUALITY_MARGIN),
                    GoalKind::AtMost => (d - INEQUALITY_MARGIN < 0.0, d - INEQUALITY_MARGIN),
                };
                if on {
                    e[i] = value;
                    active |= 1 << i;
                }
            }
            let len = e.length();
            if len > target_step {
                e *= target_step / len;
            }
            let s = goal.weight.sqrt();
            self.scale[g] = s;
            self.err[g] = e * s;
            self.active[g] = active;
            e2 += self.err[g].length_squared();
        }
        let lambda = damping_min.max(damping_gain * e2.sqrt());

        // J Jᵀ + λ² I in 3 × 3 blocks over shared bones; inactive rows become identity rows.
        let mut matrix = self.matrix.take().expect("prepared");
        matrix.fill(0.0);
        for g in 0..goals.len() {
            let tg = goals[g].joint;
            let pg = positions[tg];
            for h in 0..=g {
                let th = goals[h].joint;
                let ph = positions[th];
                let mut dot = 0.0;
                let mut outer = DMat3::ZERO;
                // A hinged bone turns about one axis a: its columns are (r × a) for each goal.
                let mut hinge = DMat3::ZERO;
                let mut k = common_ancestor(skeleton, tg, th);
                // Each shared bone counts with its mobility, while within both goals' chains.
                let (dg, dh) = (skeleton.depth(tg), skeleton.depth(th));
                let (reach_g, reach_h) = (chain_reach(goals[g].chain, dg), chain_reach(goals[h].chain, dh));
                while parents[k] != Skeleton::NONE {
                    let b = parent_bones[k] as usize;
                    k = parents[k] as usize;
                    let dk = skeleton.depth(k);
                    if dg - dk > reach_g || dh - dk > reach_h {
                        break;
                    }
                    let w = mobility[b];
                    let rg = pg - positions[k];
                    let rh = ph - positions[k];
                    if hinged && self.hinge_axis[b] != DVec3::ZERO {
                        let a = self.hinge_axis[b];
                        let (u, v) = (rg.cross(a), rh.cross(a) * w);
                        hinge += DMat3::from_cols(u * v.x, u * v.y, u * v.z);
                    } else {
                        dot += w * rg.dot(rh);
                        outer += DMat3::from_cols(rh * (w * rg.x), rh * (w * rg.y), rh * (w * rg.z));
                    }
                }
                if hinged {
                    outer -= hinge;
                }
                let s = self.scale[g] * self.scale[h];
                let (mut ri, ag, ah) = (self.row_start[g], goals[g].axes, goals[h].axes);
                for i in 0..3 {
                    if !ag.has(i) {
                        continue;
                    }
                    let mut rj = self.row_start[h];
                    for j in 0..3 {
                        if !ah.has(j) {
                            continue;
                        }
                        if self.active[g] & (1 << i) != 0 && self.active[h] & (1 << j) != 0 {
                            let v = s * (if i == j { dot } else { 0.0 } - outer.col(j)[i]);
                            matrix[(ri, rj)] = v;
                            matrix[(rj, ri)] = v;
                        }
                        rj += 1;
                    }
                    ri += 1;
                }
            }
        }
        for (g, goal) in goals.iter().enumerate() {
            let mut r = self.row_start[g];
            for i in 0..3 {
                if goal.axes.has(i) {
                    let on = self.active[g] & (1 << i) != 0;
                    matrix[(r, r)] = if on { matrix[(r, r)] + lambda * lambda } else { 1.0 };
                    self.rhs[r] = if on { self.err[g][i] } else { 0.0 };
                    r += 1;
                }
            }
        }

        // Rest-pose pull: each bone back towards the rotation of the bone before it.
        let order = skeleton.order();
        let pulling = rest_gain > 0.0;
        if pulling {
            for &j in &order[1..] {
                let j = j as usize;
                let b = parent_bones[j] as usize;
                let pb = parent_bones[parents[j] as usize];
                let reference = if pb == Skeleton::NONE { DQuat::IDENTITY } else { rotations[pb as usize] };
                let pull = rest_gain * rotation_vector_approx(reference * rotations[b].inverse());
                self.pull[b] = if hinged && self.hinge_axis[b] != DVec3::ZERO { self.hinge_axis[b] * self.hinge_axis[b].dot(pull) } else { pull };
            }
            // J·pull, for its projection on the goals' null space.
            for (g, goal) in goals.iter().enumerate() {
                let pg = positions[goal.joint];
                let mut v = DVec3::ZERO;
                let mut k = goal.joint;
                let limit = chain_limit(goal.chain, skeleton.depth(goal.joint));
                while parents[k] != Skeleton::NONE && skeleton.depth(k) > limit {
                    let b = parent_bones[k] as usize;
                    k = parents[k] as usize;
                    v += self.pull[b].cross(pg - positions[k]);
                }
                let mut r = self.row_start[g];
                for i in 0..3 {
                    if goal.axes.has(i) {
                        self.rhs_null[r] = if self.active[g] & (1 << i) != 0 { self.scale[g] * v[i] } else { 0.0 };
                        r += 1;
                    }
                }
            }
        }

        match Cholesky::new(matrix) {
            Some(chol) => {
                chol.solve_mut(&mut self.rhs);
                if pulling {
                    chol.solve_mut(&mut self.rhs_null);
                }
                self.matrix = Some(chol.unpack_dirty());
            }
            None => {
                // Only reachable with non-finite input; take no step rather than a wild one.
                self.matrix = Some(DMatrix::zeros(rows, rows));
                self.rhs.fill(0.0);
                self.rhs_null.fill(0.0);
            }
        }

        // Δθ = pull + Jᵀ (y − y_pull), accumulated along each goal's path.
        for (b, d) in self.dtheta.iter_mut().enumerate() {
            *d = if pulling { self.pull[b] } else { DVec3::ZERO };
        }
        for (g, goal) in goals.iter().enumerate() {
            let mut y = DVec3::ZERO;
            let mut r = self.row_start[g];
            for i in 0..3 {
                if goal.axes.has(i) {
                    y[i] = self.rhs[r] - if pulling { self.rhs_null[r] } else { 0.0 };
                    r += 1;
                }
            }
            y *= self.scale[g];
            if y == DVec3::ZERO {
                continue;
            }
            let pg = positions[goal.joint];
            let mut k = goal.joint;
            let limit = chain_limit(goal.chain, skeleton.depth(goal.joint));
            while parents[k] != Skeleton::NONE && skeleton.depth(k) > limit {
                let b = parent_bones[k] as usize;
                k = parents[k] as usize;
                let turn = (pg - positions[k]).cross(y) * mobility[b];
                self.dtheta[b] += if hinged && self.hinge_axis[b] != DVec3::ZERO { self.hinge_axis[b] * self.hinge_axis[b].dot(turn) } else { turn };
            }
        }

        // Scale the whole step (not per joint) so that no joint turns more than step_angle.
        let mut largest = 0.0f64;
        for d in &self.dtheta {
            largest = largest.max(d.length_squared());
        }
        let mut largest = largest.sqrt();
        if !largest.is_finite() {
            self.dtheta.fill(DVec3::ZERO);
            return 0.0;
        }
        if largest > step_angle {
            let k = step_angle / largest;
            for d in &mut self.dtheta {
                *d *= k;
            }
            largest = step_angle;
        }
        largest
    }
}
