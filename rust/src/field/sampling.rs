//! Sampling the field at a point: value, analytic gradient and colour over all sources or a
//! subset (the reference the mesher is tested against, and its per-vertex fallback).

use super::{Field, Profile, Source, DEFAULT_COLOR, MAX_GROUPS};
use glam::Vec3;

/// The field's value, gradient and colour at one point (see [`Field::sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub value: f32,
    /// ∇F (points inwards: the outward normal is `-gradient`).
    pub gradient: Vec3,
    /// Colour blended from the winning group's sources, weighted by their contribution.
    pub color: [f32; 3],
    /// The lowest group of the winning blend set.
    pub group: u8,
}

impl Field {
    /// F(p), the field's value at `p` (reference implementation, all sources).
    pub fn value(&self, p: Vec3) -> f32 {
        self.sample(p).value
    }

    /// Value, analytic gradient and colour at `p`, over all sources (the reference the mesher
    /// is tested against; the mesher uses [`Field::sample_subset`] with a brick's sources).
    pub fn sample(&self, p: Vec3) -> Sample {
        let mut acc = GroupSums::new();
        for (i, s) in self.sources.iter().enumerate() {
            acc.add(self, i, s, &s.profile(), p);
        }
        acc.finish(self)
    }

    /// The groups (a mask) of the blend set that makes the surface at `p`: the set whose summed
    /// value is the largest there, as in [`Field::sample`]; 0 where no source reaches.
    pub fn winning_set(&self, p: Vec3) -> u32 {
        let mut acc = GroupSums::new();
        for (i, s) in self.sources.iter().enumerate() {
            acc.add(self, i, s, &s.profile(), p);
        }
        acc.best_set(self).0
    }

    /// Like [`Field::sample`] over the sources whose indices are listed, with their profiles
    /// precomputed (`profiles[i]` for source i).
    pub fn sample_subset(&self, p: Vec3, list: &[u32], profiles: &[Profile]) -> Sample {
        let mut acc = GroupSums::new();
        for &i in list {
            let i = i as usize;
            acc.add(self, i, &self.sources[i], &profiles[i], p);
        }
        acc.finish(self)
    }
}

/// Per-group sums of value, gradient and colour weights (a scratch on the stack).
struct GroupSums {
    present: u32,
    value: [f32; MAX_GROUPS],
    grad: [Vec3; MAX_GROUPS],
    weight: [f32; MAX_GROUPS],
    color: [Vec3; MAX_GROUPS],
}

impl GroupSums {
    #[inline]
    fn new() -> GroupSums {
        GroupSums { present: 0, value: [0.0; MAX_GROUPS], grad: [Vec3::ZERO; MAX_GROUPS], weight: [0.0; MAX_GROUPS], color: [Vec3::ZERO; MAX_GROUPS] }
    }

    #[inline]
    fn add(&mut self, field: &Field, i: usize, s: &Source, prof: &Profile, p: Vec3) {
        let q = s.shape.nearest(p);
        let d = p - q;
        let (v, slope) = prof.value_slope(d.length_squared());
        let g = s.group as usize;
        self.present |= 1 << g;
        self.value[g] += v;
        self.grad[g] += d * (2.0 * slope);
        if v > 0.0 {
            self.weight[g] += v;
            self.color[g] += Vec3::from(field.source_color(i)) * v;
        }
    }

    /// The blend set (group mask, only groups present) whose summed value is the largest, and
    /// that value; (0, -∞) when no source is present.
    #[inline]
    fn best_set(&self, field: &Field) -> (u32, f32) {
        let mut best_value = f32::NEG_INFINITY;
        let mut best_mask = 0;
        for &set in &field.cliques {
            let mask = set & self.present;
            if mask == 0 {
                continue;
            }
            let mut v = 0.0;
            let mut m = mask;
            while m != 0 {
                let h = m.trailing_zeros() as usize;
                v += self.value[h];
                m &= m - 1;
            }
            if v > best_value {
                best_value = v;
                best_mask = mask;
            }
        }
        (best_mask, best_value)
    }

    #[inline]
    fn finish(&self, field: &Field) -> Sample {
        let mut best = Sample { value: 0.0, gradient: Vec3::ZERO, color: DEFAULT_COLOR, group: 0 };
        if self.present == 0 {
            return best;
        }
        let (best_mask, best_value) = self.best_set(field);
        best.group = best_mask.trailing_zeros() as u8;
        let mask = best_mask;
        let (mut grad, mut w, mut c) = (Vec3::ZERO, 0.0, Vec3::ZERO);
        let mut m = mask;
        while m != 0 {
            let h = m.trailing_zeros() as usize;
            grad += self.grad[h];
            w += self.weight[h];
            c += self.color[h];
            m &= m - 1;
        }
        best.value = best_value;
        best.gradient = grad;
        best.color = if w > 0.0 { (c / w).to_array() } else { field.groups[best.group as usize].color };
        best
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Field, Kernel, Source};
    use glam::Vec3;

    #[test]
    fn gradient_matches_finite_difference_for_every_kernel_and_shape() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.6)).unwrap();
        f.add(Source::capsule(Vec3::new(-0.3, 0.2, 0.0), Vec3::new(0.2, 0.4, 0.1), 0.7, 0.5)).unwrap();
        f.add(Source { kernel: Kernel::InverseSquare, ..Source::ball(Vec3::new(0.0, -0.2, 0.1), 0.05, 0.7) }).unwrap();
        f.add(Source::three_ball(Vec3::new(0.05, 0.1, -0.1), 0.3, 1.5)).unwrap();
        f.add(Source::ball(Vec3::new(0.0, 0.3, 0.3), -0.4, 0.3)).unwrap();
        for p in [Vec3::new(0.05, 0.1, 0.05), Vec3::new(-0.2, 0.25, 0.02), Vec3::new(0.3, -0.1, 0.1)] {
            let g = f.sample(p).gradient;
            let h = 1e-3;
            let fd = Vec3::new(
                f.value(p + Vec3::X * h) - f.value(p - Vec3::X * h),
                f.value(p + Vec3::Y * h) - f.value(p - Vec3::Y * h),
                f.value(p + Vec3::Z * h) - f.value(p - Vec3::Z * h),
            ) / (2.0 * h);
            assert!((g - fd).length() <= 0.02 * fd.length() + 1e-3, "at {p}: analytic {g} vs numeric {fd}");
        }
    }

    #[test]
    fn colour_is_weighted_by_contribution() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::new(-0.1, 0.0, 0.0), 1.0, 0.5).with_color([1.0, 0.0, 0.0])).unwrap();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.5).with_color([0.0, 0.0, 1.0])).unwrap();
        let mid = f.sample(Vec3::ZERO).color;
        assert!((mid[0] - 0.5).abs() < 1e-5 && (mid[2] - 0.5).abs() < 1e-5);
        let left = f.sample(Vec3::new(-0.15, 0.0, 0.0)).color;
        // Weights (1 − 0.05²/0.25)³ ≈ 0.970 and (1 − 0.25²/0.25)³ ≈ 0.422.
        assert!((left[0] - 0.970 / 1.392).abs() < 1e-3, "{left:?}");
    }
}
