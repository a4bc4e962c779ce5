//! A procedural swinging chain: the foundation demo's moving skeleton, and the fixture that
//! tests the WASM boundary (a type that owns a reusable buffer read from JS without copying).
//!
//! Joint 0 stays at the origin; each bone turns relative to its parent by angles that
//! oscillate in time, so the chain sways like a plant in the wind. Positions are in model
//! space (metres), packed as x, y, z per joint in one buffer allocated once.

use glam::{Quat, Vec3};

/// A chain of `joint_count` joints, bones of equal length, animated by [`Swing::set_time`].
#[derive(Debug, Clone)]
pub struct Swing {
    bone_length: f32,
    positions: Vec<f32>,
    bones: Vec<u32>,
}

/// Why a [`Swing`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SwingError {
    /// Fewer than 2 or more than [`Swing::MAX_JOINTS`] joints.
    #[error("a swing needs between 2 and {max} joints, got {0}", max = Swing::MAX_JOINTS)]
    JointCount(usize),
    /// The bone length is not a positive finite number.
    #[error("bone length must be a positive finite number of metres, got {0}")]
    BoneLength(f32),
}

impl Swing {
    /// The largest chain accepted (keeps the buffer small and the demo sane).
    pub const MAX_JOINTS: usize = 4096;

    /// A straight chain along +y, joint 0 at the origin.
    ///
    /// # Errors
    /// [`SwingError`] when the joint count or bone length is out of range.
    pub fn new(joint_count: usize, bone_length: f32) -> Result<Self, SwingError> {
        if !(2..=Self::MAX_JOINTS).contains(&joint_count) {
            return Err(SwingError::JointCount(joint_count));
        }
        if !(bone_length.is_finite() && bone_length > 0.0) {
            return Err(SwingError::BoneLength(bone_length));
        }
        let bones = (0..joint_count as u32 - 1).flat_map(|i| [i, i + 1]).collect();
        let mut swing = Swing { bone_length, positions: vec![0.0; joint_count * 3], bones };
        swing.set_time(0.0);
        Ok(swing)
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// Length of every bone, in metres.
    pub fn bone_length(&self) -> f32 {
        self.bone_length
    }

    /// Poses the chain at time `t` (seconds) by a forward pass from joint 0. Non-finite
    /// times are treated as 0 so the buffer never holds NaN. Allocates nothing.
    pub fn set_time(&mut self, t: f32) {
        let t = if t.is_finite() { t } else { 0.0 };
        let mut rotation = Quat::IDENTITY;
        let mut position = Vec3::ZERO;
        let n = self.joint_count();
        self.positions[..3].copy_from_slice(&[0.0; 3]);
        for i in 1..n {
            let k = i as f32;
            let bend_z = 0.35 * (1.3 * t + 0.6 * k).sin();
            let bend_x = 0.2 * (0.9 * t + 0.4 * k).cos();
            rotation = (rotation * Quat::from_rotation_z(bend_z) * Quat::from_rotation_x(bend_x))
                .normalize();
            position += rotation * Vec3::new(0.0, self.bone_length, 0.0);
            self.positions[3 * i..3 * i + 3].copy_from_slice(&position.to_array());
        }
    }

    /// Joint positions, x, y, z per joint (metres).
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }

    /// Bones as pairs of joint indices (parent, child).
    pub fn bones(&self) -> &[u32] {
        &self.bones
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(s: &Swing, i: usize) -> Vec3 {
        Vec3::from_slice(&s.positions()[3 * i..3 * i + 3])
    }

    #[test]
    fn keeps_bone_lengths_at_any_time() {
        let mut s = Swing::new(12, 0.25).unwrap();
        for step in 0..500 {
            s.set_time(step as f32 * 0.037);
            for i in 1..s.joint_count() {
                let d = joint(&s, i).distance(joint(&s, i - 1));
                assert!((d - 0.25).abs() < 1e-5, "bone {i} has length {d}");
            }
        }
    }

    #[test]
    fn root_stays_at_origin_and_chain_moves() {
        let mut s = Swing::new(5, 1.0).unwrap();
        let tip0 = joint(&s, 4);
        s.set_time(1.0);
        assert_eq!(joint(&s, 0), Vec3::ZERO);
        assert!(joint(&s, 4).distance(tip0) > 0.1);
    }

    #[test]
    fn rejects_bad_sizes_with_messages() {
        assert_eq!(Swing::new(1, 1.0).unwrap_err(), SwingError::JointCount(1));
        let e = Swing::new(3, f32::NAN).unwrap_err();
        assert!(e.to_string().contains("positive finite"));
        assert!(Swing::new(Swing::MAX_JOINTS + 1, 1.0).is_err());
    }

    #[test]
    fn nan_time_gives_finite_positions() {
        let mut s = Swing::new(4, 1.0).unwrap();
        s.set_time(f32::NAN);
        assert!(s.positions().iter().all(|v| v.is_finite()));
    }

    #[test]
    fn bones_link_consecutive_joints() {
        let s = Swing::new(4, 1.0).unwrap();
        assert_eq!(s.bones(), &[0, 1, 1, 2, 2, 3]);
    }
}
