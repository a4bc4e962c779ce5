//! Per-bone mobility: the weights of the rig's damped least squares (natural posing: the bones
//! that carry more of the body turn less, so a drag moves the nearest joints first).

use super::Rig;
use crate::ik::error::IkError;
use crate::skeleton::Skeleton;

impl Rig {
    /// Per bone (document order): how readily the solver turns it, the weights of a weighted
    /// damped least squares (Δθ = W Jᵀ (J W Jᵀ + λ²I)⁻¹ e). 1 for every bone by default; a
    /// bone of mobility 0.1 is ten times as stiff.
    pub fn mobility(&self) -> &[f64] {
        &self.mobility
    }

    /// Sets every bone's mobility (see [`Rig::mobility`]).
    ///
    /// # Errors
    /// [`IkError::Setting`] for a wrong count or a value outside [1e-6, 1e6]; nothing changes.
    pub fn set_mobility(&mut self, mobility: &[f64]) -> Result<(), IkError> {
        if mobility.len() != self.mobility.len() {
            return Err(IkError::MobilityCount { expected: self.mobility.len(), got: mobility.len() });
        }
        if let Some(&value) = mobility.iter().find(|v| !(v.is_finite() && (1e-6..=1e6).contains(*v))) {
            return Err(IkError::Setting { name: "mobility", value, range: (1e-6, 1e6) });
        }
        self.mobility.copy_from_slice(mobility);
        self.gain = self.settings.damping_gain;
        Ok(())
    }

    /// Mobilities that make a drag move the nearest joints first: each bone's is the inverse of
    /// the number of joints it carries from the current root (a bone that moves the whole body
    /// is that many times as stiff as one that moves a hand).
    pub fn natural_mobility(&self) -> Vec<f64> {
        let s = &self.skeleton;
        let mut below = vec![1usize; s.joint_count()];
        for &j in s.order().iter().rev() {
            let p = s.parents()[j as usize];
            if p != Skeleton::NONE {
                below[p as usize] += below[j as usize];
            }
        }
        let mut out = vec![1.0; s.bone_count()];
        for &j in &s.order()[1..] {
            out[s.parent_bones()[j as usize] as usize] = 1.0 / below[j as usize] as f64;
        }
        out
    }
}
