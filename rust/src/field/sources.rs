//! Metaball sources: the core shape (ball or capsule), kernel, strength, support, group and
//! colour of one source, and its validation.

use super::{FieldError, Kernel, Profile};
use glam::Vec3;

/// The core of a source: the point or segment distances are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A point (a ball).
    Ball(Vec3),
    /// A segment from the first to the second point (a capsule).
    Capsule(Vec3, Vec3),
}

impl Shape {
    /// The nearest core point to `p`.
    #[inline]
    pub fn nearest(&self, p: Vec3) -> Vec3 {
        match *self {
            Shape::Ball(c) => c,
            Shape::Capsule(a, b) => {
                let ab = b - a;
                let l2 = ab.length_squared();
                let t = if l2 > 0.0 { ((p - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
                a + ab * t
            }
        }
    }

    /// Axis-aligned bounds of the core (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Shape::Ball(c) => (c, c),
            Shape::Capsule(a, b) => (a.min(b), a.max(b)),
        }
    }

    pub(super) fn is_finite(&self) -> bool {
        match self {
            Shape::Ball(c) => c.is_finite(),
            Shape::Capsule(a, b) => a.is_finite() && b.is_finite(),
        }
    }
}

/// One metaball source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    pub shape: Shape,
    pub kernel: Kernel,
    /// Signed strength: the value at the core for [`Kernel::Polynomial`]; negative subtracts.
    pub strength: f32,
    /// Support radius R in metres (ignored by [`Kernel::Three`]).
    pub radius: f32,
    /// [`Kernel::Three`]'s `subtract` (ignored by the others).
    pub subtract: f32,
    /// Index of the source's group in its [`Field`].
    pub group: u8,
    /// Linear RGB in [0, 1]; `None` takes the group's colour.
    pub color: Option<[f32; 3]>,
}

impl Source {
    /// A polynomial ball in group 0.
    pub fn ball(center: Vec3, strength: f32, radius: f32) -> Source {
        Source { shape: Shape::Ball(center), kernel: Kernel::Polynomial, strength, radius, subtract: 0.0, group: 0, color: None }
    }

    /// A polynomial capsule from `a` to `b` in group 0.
    pub fn capsule(a: Vec3, b: Vec3, strength: f32, radius: f32) -> Source {
        Source { shape: Shape::Capsule(a, b), ..Source::ball(a, strength, radius) }
    }

    /// A ball with three.js MarchingCubes' kernel (`strength / (1e-6 + d²) − subtract`).
    pub fn three_ball(center: Vec3, strength: f32, subtract: f32) -> Source {
        Source { kernel: Kernel::Three, subtract, radius: 0.0, ..Source::ball(center, strength, 1.0) }
    }

    /// The same source in group `group`.
    pub fn in_group(self, group: u8) -> Source {
        Source { group, ..self }
    }

    /// The same source with colour `rgb`.
    pub fn with_color(self, rgb: [f32; 3]) -> Source {
        Source { color: Some(rgb), ..self }
    }

    /// The kernel constants of this source.
    pub fn profile(&self) -> Profile {
        Profile::new(self.kernel, self.strength, self.radius, self.subtract)
    }

    /// Bounds of the support (where the contribution can be non-zero).
    pub fn support_bounds(&self) -> (Vec3, Vec3) {
        let r = self.profile().radius();
        let (lo, hi) = self.shape.bounds();
        (lo - Vec3::splat(r), hi + Vec3::splat(r))
    }

    /// Checks the numbers and the group index (< `groups`).
    ///
    /// # Errors
    /// Non-finite numbers, a zero strength, a non-positive radius (or subtract for the three
    /// kernel), or an unknown group.
    pub(super) fn validate(&self, groups: usize) -> Result<(), FieldError> {
        if !self.shape.is_finite() {
            return Err(FieldError::NonFinitePosition);
        }
        if !(self.strength.is_finite() && self.strength != 0.0) {
            return Err(FieldError::Strength(self.strength));
        }
        match self.kernel {
            Kernel::Three => {
                if !(self.subtract.is_finite() && self.subtract > 0.0) {
                    return Err(FieldError::Subtract(self.subtract));
                }
            }
            _ => {
                if !(self.radius.is_finite() && self.radius > 0.0) {
                    return Err(FieldError::Radius(self.radius));
                }
            }
        }
        if self.group as usize >= groups {
            return Err(FieldError::NoGroup { group: self.group, groups });
        }
        if let Some(c) = self.color {
            if !c.iter().all(|v| v.is_finite()) {
                return Err(FieldError::NonFiniteColor);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Field, Source};
    use glam::Vec3;

    #[test]
    fn negative_strength_subtracts() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::ZERO, 1.0, 0.5)).unwrap();
        let before = f.value(Vec3::ZERO);
        f.add(Source::ball(Vec3::ZERO, -0.25, 0.5)).unwrap();
        assert!((f.value(Vec3::ZERO) - (before - 0.25)).abs() < 1e-6);
    }

    #[test]
    fn rejects_bad_sources_with_messages() {
        let mut f = Field::new();
        let e = f.add(Source::ball(Vec3::new(f32::NAN, 0.0, 0.0), 1.0, 0.5)).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 1.0, -0.5)).unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 0.0, 0.5)).unwrap_err();
        assert!(e.to_string().contains("strength"), "{e}");
        let e = f.add(Source::three_ball(Vec3::ZERO, 1.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("subtract"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 1.0, 0.5).in_group(3)).unwrap_err();
        assert!(e.to_string().contains("group 3"), "{e}");
        assert!(f.sources().is_empty());
    }
}
