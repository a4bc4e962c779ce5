//! Applying a motion (seed §2.1.3): per-bone rotation increments are composed from the root
//! down the current order, joint limits (cone, twist, hinge) are projected on the way, and positions are rebuilt
//! from the rest offsets so bone lengths never drift.

use crate::skeleton::Skeleton;
use glam::{DQuat, DVec3};

/// A rotation vector (world axis × angle, radians) as a unit quaternion, to first order:
/// normalise (θ/2, 1). No trigonometry (a software routine in WASM); the angle it turns is
/// 2·atan(|θ|/2), within 2 % of |θ| for |θ| ≤ 0.5 and never larger.
#[inline]
pub(crate) fn small_rotation(theta: DVec3) -> DQuat {
    let h = theta * 0.5;
    DQuat::from_xyzw(h.x, h.y, h.z, 1.0).normalize()
}

/// A unit quaternion's rotation vector to first order (2·v, with w ≥ 0): exact in
/// direction, close in magnitude for small angles.
#[inline]
pub(crate) fn rotation_vector_approx(q: DQuat) -> DVec3 {
    let v = DVec3::new(q.x, q.y, q.z) * 2.0;
    if q.w < 0.0 {
        -v
    } else {
        v
    }
}

/// Rotates each bone's subtree by `dtheta[bone]` (world-frame rotation vector about the
/// bone's pivot, i.e. the joint nearer the root), parents first, projects cone limits and
/// recomputes positions from the root (which does not move). `acc` is per-joint scratch.
pub(crate) fn apply(skeleton: &Skeleton, rotations: &mut [DQuat], positions: &mut [DVec3], dtheta: &[DVec3], acc: &mut [DQuat]) {
    let order = skeleton.order();
    let parents = skeleton.parents();
    let parent_bones = skeleton.parent_bones();
    let rest = skeleton.rest_positions_f64();
    let root = order[0] as usize;
    acc[root] = DQuat::IDENTITY;
    for &j in &order[1..] {
        let j = j as usize;
        let p = parents[j] as usize;
        let b = parent_bones[j] as usize;
        let mut a = acc[p] * small_rotation(dtheta[b]);
        let mut r = (a * rotations[b]).normalize();
        let offset = rest[j] - rest[p];
        if let Some(limit) = skeleton.limit(p) {
            let base = if p == root { DQuat::IDENTITY } else { rotations[parent_bones[p] as usize] };
            if let Some(hinge) = limit.hinge_limit() {
                // The hinge turns the other bones relative to the reference one; when the root
                // is on the far side the reference bone is the one turning, the other way round.
                let reference = skeleton.hinge_parent(p);
                let axis = if parents[p] == reference { hinge.axis() } else { -hinge.axis() };
                if p != root && (parents[p] == reference || j as u32 == reference) {
                    let range = hinge.half_cos_sin();
                    let (clamped, asked) = hinge_clamp_asked(base.inverse() * r, axis, range);
                    let mut target = (base * clamped).normalize();
                    // A limb held straight by its bound (the two bones in line) cannot bend
                    // into its range by any small step: the step asked past the bound folds
                    // back into the range instead, by as much, so a straight knee can bend.
                    if let Some(asked) = asked {
                        let before = positions[p] - positions[parents[p] as usize];
                        let after = target * offset;
                        let cross = before.cross(after).length_squared();
                        if before.dot(after) > 0.0 && cross <= 1e-6 * before.length_squared() * after.length_squared() {
                            let bound = (clamped.w, DVec3::new(clamped.x, clamped.y, clamped.z).dot(axis));
                            let (c, s) = fold_half_angle(asked, bound);
                            target = (base * hinge_clamp(DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c), axis, range)).normalize();
                        }
                    }
                    a = target * r.inverse() * a;
                    r = target;
                }
            } else if let Some(corr) = cone_correction(r * offset, base * offset, limit.cos_sin()) {
                r = (corr * r).normalize();
                a = corr * a;
            }
            if let Some(half) = limit.half_twist_cos_sin() {
                if let Some(clamped) = twist_clamp(base.inverse() * r, offset.normalize(), half) {
                    let target = (base * clamped).normalize();
                    a = target * r.inverse() * a;
                    r = target;
                }
            }
        }
        acc[j] = a;
        rotations[b] = r;
        positions[j] = positions[p] + r * offset;
    }
}

/// Recomputes every position from the root's and the bone rotations (a forward pass).
pub(crate) fn forward(skeleton: &Skeleton, rotations: &[DQuat], positions: &mut [DVec3]) {
    let order = skeleton.order();
    let rest = skeleton.rest_positions_f64();
    for &j in &order[1..] {
        let j = j as usize;
        let p = skeleton.parents()[j] as usize;
        let b = skeleton.parent_bones()[j] as usize;
        positions[j] = positions[p] + rotations[b] * (rest[j] - rest[p]);
    }
}

/// The rotation bringing direction `current` back onto the cone of half-angle (cos, sin)
/// around `reference`, or `None` when it is inside already.
fn cone_correction(current: DVec3, reference: DVec3, (cos, sin): (f64, f64)) -> Option<DQuat> {
    let c = current.normalize();
    let r = reference.normalize();
    let along = c.dot(r);
    if along >= cos - 1e-12 {
        return None;
    }
    let perp = c - r * along;
    let len = perp.length();
    let t = if len > 1e-12 { perp / len } else { r.any_orthonormal_vector() };
    let target = (r * cos + t * sin).normalize();
    Some(DQuat::from_rotation_arc(c, target))
}

/// The relative rotation `q` (rest frame) with its twist about the rest direction `d` clamped
/// to ±twist (given as cos and sin of twist / 2), or `None` when within the limit.
/// Swing-twist decomposition q = swing · twist, twist = normalise(w, (v·d) d).
fn twist_clamp(q: DQuat, d: DVec3, (cos_half, sin_half): (f64, f64)) -> Option<DQuat> {
    let q = if q.w < 0.0 { -q } else { q };
    let along = DVec3::new(q.x, q.y, q.z).dot(d);
    let norm = (q.w * q.w + along * along).sqrt();
    if norm < 1e-12 || q.w / norm >= cos_half - 1e-12 {
        return None;
    }
    let twist = DQuat::from_xyzw(d.x * along / norm, d.y * along / norm, d.z * along / norm, q.w / norm);
    let swing = q * twist.inverse();
    let s = sin_half * along.signum();
    let limited = DQuat::from_xyzw(d.x * s, d.y * s, d.z * s, cos_half);
    Some((swing * limited).normalize())
}

/// The relative rotation `q` (rest frame) made a rotation about unit `axis` only, by an angle
/// clamped to the hinge's range (cos and sin of min / 2 and max / 2): the swing-twist
/// decomposition about the axis, keeping the twist. Half-angles lie in [−π/2, π/2] with
/// w ≥ 0, where the sine is monotonic, so the range is checked on sines.
fn hinge_clamp(q: DQuat, axis: DVec3, range: ((f64, f64), (f64, f64))) -> DQuat {
    hinge_clamp_asked(q, axis, range).0
}

/// `hinge_clamp`, and when the angle was clamped, the half-angle (cos, sin) that was asked for.
fn hinge_clamp_asked(q: DQuat, axis: DVec3, (lo, hi): ((f64, f64), (f64, f64))) -> (DQuat, Option<(f64, f64)>) {
    let q = if q.w < 0.0 { -q } else { q };
    let along = DVec3::new(q.x, q.y, q.z).dot(axis);
    let norm = (q.w * q.w + along * along).sqrt();
    let (mut c, mut s) = if norm < 1e-12 { (1.0, 0.0) } else { (q.w / norm, along / norm) };
    let asked = (c, s);
    let clamped = if s < lo.1 {
        (c, s) = lo;
        true
    } else if s > hi.1 {
        (c, s) = hi;
        true
    } else {
        false
    };
    (DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c), clamped.then_some(asked))
}

/// The half-angle (cos, sin) `asked`, folded back about the half-angle `bound`: 2·bound − asked,
/// by the angle-difference formulas (no trigonometry).
fn fold_half_angle((c, s): (f64, f64), (cb, sb): (f64, f64)) -> (f64, f64) {
    let (cd, sd) = (cb * c + sb * s, sb * c - cb * s);
    (cb * cd - sb * sd, sb * cd + cb * sd)
}

/// The twist angle of relative rotation `q` about rest direction `d`, radians in [0, π].
#[cfg(test)]
pub(crate) fn twist_angle(q: DQuat, d: DVec3) -> f64 {
    let q = if q.w < 0.0 { -q } else { q };
    let along = DVec3::new(q.x, q.y, q.z).dot(d);
    2.0 * along.abs().atan2(q.w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn small_rotation_turns_about_the_axis_by_about_the_angle() {
        let q = small_rotation(DVec3::new(0.0, 0.0, 0.1));
        let (axis, angle) = q.to_axis_angle();
        assert!(axis.distance(DVec3::Z) < 1e-12);
        assert!(angle <= 0.1 && angle > 0.0999, "{angle}");
        let v = rotation_vector_approx(q);
        assert!(v.distance(DVec3::new(0.0, 0.0, 0.1)) < 1e-3);
    }

    #[test]
    fn twist_clamp_keeps_the_swing_and_limits_the_twist() {
        let d = DVec3::new(0.0, 1.0, 0.0);
        let swing = DQuat::from_rotation_x(0.4);
        let q = swing * DQuat::from_rotation_y(0.9);
        let (s, c) = (0.3f64 * 0.5).sin_cos();
        let limited = twist_clamp(q, d, (c, s)).unwrap();
        assert!((twist_angle(limited, d) - 0.3).abs() < 1e-12);
        // The bone's direction is unchanged: only its roll about itself was clamped.
        assert!((limited * d).distance(q * d) < 1e-12);
        assert!(twist_clamp(swing * DQuat::from_rotation_y(-0.2), d, (c, s)).is_none());
        let neg = twist_clamp(swing * DQuat::from_rotation_y(-0.9), d, (c, s)).unwrap();
        assert!((twist_angle(neg, d) - 0.3).abs() < 1e-12);
    }

    fn half(min: f64, max: f64) -> ((f64, f64), (f64, f64)) {
        let (a, b) = ((min * 0.5).sin_cos(), (max * 0.5).sin_cos());
        ((a.1, a.0), (b.1, b.0))
    }

    #[test]
    fn hinge_clamp_keeps_a_rotation_about_the_axis_within_its_range() {
        let range = half(-0.1, 2.0);
        let inside = DQuat::from_rotation_x(1.2);
        assert!(hinge_clamp(inside, DVec3::X, range).angle_between(inside) < 1e-12);
        // Bent the wrong way: stopped at min; too far: stopped at max.
        let back = hinge_clamp(DQuat::from_rotation_x(-0.8), DVec3::X, range);
        assert!(back.angle_between(DQuat::from_rotation_x(-0.1)) < 1e-12);
        let far = hinge_clamp(DQuat::from_rotation_x(2.9), DVec3::X, range);
        assert!(far.angle_between(DQuat::from_rotation_x(2.0)) < 1e-12);
        // The negative quaternion of the same rotation gives the same answer.
        assert!(hinge_clamp(-DQuat::from_rotation_x(1.2), DVec3::X, range).angle_between(inside) < 1e-12);
    }

    #[test]
    fn hinge_clamp_drops_the_turn_about_other_axes() {
        let range = half(-1.0, 1.0);
        let q = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(0.5);
        let h = hinge_clamp(q, DVec3::X, range);
        let (axis, angle) = h.to_axis_angle();
        assert!(axis.distance(DVec3::X) < 1e-12 && (angle - 0.5).abs() < 1e-12, "{axis} {angle}");
        // A half turn about another axis has no component about this one: the rest.
        let h = hinge_clamp(DQuat::from_rotation_y(PI), DVec3::X, range);
        assert!(h.angle_between(DQuat::IDENTITY) < 1e-12);
        // With 0 outside the range, that lands on the nearest end.
        let h = hinge_clamp(DQuat::from_rotation_y(PI), DVec3::X, half(0.2, 1.0));
        assert!(h.angle_between(DQuat::from_rotation_x(0.2)) < 1e-12);
    }

    #[test]
    fn cone_correction_lands_on_the_cone_boundary() {
        let (s, c) = 0.5f64.sin_cos();
        let corr = cone_correction(DVec3::new(1.0, 1.0, 0.0), DVec3::Y, (c, s)).unwrap();
        let d = corr * DVec3::new(1.0, 1.0, 0.0).normalize();
        assert!((d.dot(DVec3::Y) - c).abs() < 1e-12);
        assert!(d.z.abs() < 1e-12 && d.x > 0.0);
        assert!(cone_correction(DVec3::new(0.1, 1.0, 0.0), DVec3::Y, (c, s)).is_none());
        // Pointing straight back still gives a finite correction.
        let corr = cone_correction(-DVec3::Y, DVec3::Y, (c, s)).unwrap();
        assert!(((corr * -DVec3::Y).dot(DVec3::Y) - c).abs() < 1e-9);
    }
}
