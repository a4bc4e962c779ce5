//! Skinning weights of a body's surface, for export as a skinned mesh: each point takes the
//! four bones whose sources contribute most to the field there, normalised to sum to 1.
//!
//! Only the sources of the blend set that makes the surface at the point count (the set
//! [`Field::sample`] picks), so blend groups carry over: a vertex of the left foot never
//! follows the right foot, even where the two feet touch.

use super::{Binding, Field};
use glam::Vec3;

/// Bones per vertex (glTF's JOINTS_0 / WEIGHTS_0).
pub const BONES_PER_VERTEX: usize = 4;

/// Reused scratch for [`skin_weights`]: per-bone sums and the bones touched at a point.
#[derive(Debug, Default)]
pub struct SkinScratch {
    sums: Vec<f32>,
    touched: Vec<u32>,
}

/// Writes four bone indices and weights per point of `points` (x, y, z per point, model space)
/// into `joints` and `weights` (resized to 4 per point), from the field's sources as `binding`
/// ties them to bones. Weights are each source's kernel value at the point (its contribution),
/// summed per bone; the four largest are kept and normalised. A point no bound source reaches
/// takes the bone of the nearest bound source, with weight 1. Unused slots are bone 0, weight 0.
pub fn skin_weights(field: &Field, binding: &Binding, points: &[f32], joints: &mut Vec<u16>, weights: &mut Vec<f32>, scratch: &mut SkinScratch) {
    let n = points.len() / 3;
    joints.clear();
    joints.resize(BONES_PER_VERTEX * n, 0);
    weights.clear();
    weights.resize(BONES_PER_VERTEX * n, 0.0);
    scratch.sums.clear();
    scratch.sums.resize(binding.bone_count(), 0.0);
    let sources = field.sources();
    for v in 0..n {
        let p = Vec3::from_slice(&points[3 * v..3 * v + 3]);
        let set = field.winning_set(p);
        scratch.touched.clear();
        let mut nearest = (f32::INFINITY, None);
        for (i, s) in sources.iter().enumerate() {
            let Some(bone) = binding.bone_of(i) else { continue };
            let d2 = (p - s.shape.nearest(p)).length_squared();
            if d2 < nearest.0 {
                nearest = (d2, Some(bone));
            }
            if set & (1 << s.group) == 0 {
                continue;
            }
            let w = s.profile().value(d2);
            if w > 0.0 {
                let sum = &mut scratch.sums[bone as usize];
                if *sum == 0.0 {
                    scratch.touched.push(bone);
                }
                *sum += w;
            }
        }
        let out_j = &mut joints[BONES_PER_VERTEX * v..BONES_PER_VERTEX * (v + 1)];
        let out_w = &mut weights[BONES_PER_VERTEX * v..BONES_PER_VERTEX * (v + 1)];
        if scratch.touched.is_empty() {
            if let (_, Some(bone)) = nearest {
                out_j[0] = bone as u16;
                out_w[0] = 1.0;
            }
            continue;
        }
        // The four largest sums, largest first (ties: lower bone index), then normalised.
        let sums = &scratch.sums;
        scratch.touched.sort_unstable_by(|a, b| sums[*b as usize].total_cmp(&sums[*a as usize]).then(a.cmp(b)));
        let kept = scratch.touched.len().min(BONES_PER_VERTEX);
        let total: f32 = scratch.touched[..kept].iter().map(|&b| sums[b as usize]).sum();
        for (k, &b) in scratch.touched[..kept].iter().enumerate() {
            out_j[k] = b as u16;
            out_w[k] = sums[b as usize] / total;
        }
        for &b in &scratch.touched {
            scratch.sums[b as usize] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::BodyDoc;

    /// Two legs in groups that do not blend, touching at the middle; a body above both.
    fn legs() -> (Field, Binding) {
        let doc = BodyDoc::from_json(r#"{
            "groups": [{ "name": "left" }, { "name": "right" }, { "name": "body", "blendsWith": ["left", "right"] }],
            "sources": [
                { "kind": "capsule", "bone": ["hip", "footL"], "from": [0.04, 0.0, 0.0], "to": [0.0, 0.5, 0.0], "radius": 0.12, "group": "left" },
                { "kind": "capsule", "bone": ["hip", "footR"], "from": [-0.04, 0.0, 0.0], "to": [0.0, 0.5, 0.0], "radius": 0.12, "group": "right" },
                { "kind": "capsule", "bone": ["hip", "head"], "from": [0.0, 0.5, 0.0], "to": [0.0, 1.0, 0.0], "radius": 0.15, "group": "body" }
            ]
        }"#).unwrap();
        let names = ["hip", "footL", "footR", "head"];
        let bones = [0, 1, 0, 2, 0, 3];
        let rest = [0.0, 0.5, 0.0, 0.04, 0.0, 0.0, -0.04, 0.0, 0.0, 0.0, 1.0, 0.0];
        doc.bind(&names, &bones, &rest).unwrap()
    }

    #[test]
    fn weights_sum_to_one_and_follow_the_nearest_bones() {
        let (field, binding) = legs();
        let points = [0.02, 0.05, 0.0, 0.0, 0.9, 0.0, 0.0, 0.52, 0.0];
        let (mut j, mut w, mut scratch) = (Vec::new(), Vec::new(), SkinScratch::default());
        skin_weights(&field, &binding, &points, &mut j, &mut w, &mut scratch);
        assert_eq!(j.len(), 12);
        for v in 0..3 {
            let sum: f32 = w[4 * v..4 * v + 4].iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "vertex {v}: {sum}");
            assert!(w[4 * v..4 * v + 4].windows(2).all(|p| p[0] >= p[1]), "largest first");
        }
        assert_eq!(j[0], 0, "a point near the left foot follows the left leg first");
        assert_eq!(j[4], 2, "a point near the head follows the spine");
    }

    #[test]
    fn feet_do_not_follow_each_other() {
        let (field, binding) = legs();
        // Near the left foot, within reach of the right leg's capsule (the feet are 8 cm apart,
        // the legs 12 cm thick): the right leg is in another blend set, so it has no weight.
        let points = [0.03, 0.02, 0.0, -0.03, 0.02, 0.0];
        let (mut j, mut w, mut scratch) = (Vec::new(), Vec::new(), SkinScratch::default());
        skin_weights(&field, &binding, &points, &mut j, &mut w, &mut scratch);
        assert_eq!((j[0], w[0]), (0, 1.0), "left foot: all on the left leg, {:?} {:?}", &j[..4], &w[..4]);
        assert_eq!((j[4], w[4]), (1, 1.0), "right foot: all on the right leg, {:?} {:?}", &j[4..], &w[4..]);
    }
}
