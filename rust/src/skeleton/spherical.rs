//! Spherical coordinates of a bone direction, as the original adjacency constructor used them,
//! computed with `atan2` so that they are right in all eight octants (the seed's θ formula was
//! valid only for x ≥ 0). The solver itself never uses angles: rotations are quaternions.

use glam::DVec3;

/// A vector as length and two angles (model space, y up; metres and radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spherical {
    /// Length, metres (≥ 0).
    pub r: f64,
    /// Polar angle from +y, in [0, π].
    pub theta: f64,
    /// Azimuth around +y, measured from +z towards +x, in (−π, π].
    pub phi: f64,
}

impl Spherical {
    /// The spherical coordinates of `v`; the zero vector gives all zeros.
    pub fn from_vector(v: DVec3) -> Self {
        let horizontal = (v.x * v.x + v.z * v.z).sqrt();
        Spherical { r: v.length(), theta: horizontal.atan2(v.y), phi: v.x.atan2(v.z) }
    }

    /// The cartesian vector back.
    pub fn to_vector(self) -> DVec3 {
        let (st, ct) = self.theta.sin_cos();
        let (sp, cp) = self.phi.sin_cos();
        DVec3::new(self.r * st * sp, self.r * ct, self.r * st * cp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_in_all_eight_octants() {
        for octant in 0..8 {
            let sx = if octant & 1 == 0 { 1.0 } else { -1.0 };
            let sy = if octant & 2 == 0 { 1.0 } else { -1.0 };
            let sz = if octant & 4 == 0 { 1.0 } else { -1.0 };
            let v = DVec3::new(0.3 * sx, 0.7 * sy, 0.5 * sz);
            let s = Spherical::from_vector(v);
            assert!((0.0..=std::f64::consts::PI).contains(&s.theta));
            assert!((s.theta > std::f64::consts::FRAC_PI_2) == (sy < 0.0), "octant {octant}: theta {}", s.theta);
            assert!((s.phi > 0.0) == (sx > 0.0), "octant {octant}: phi {}", s.phi);
            assert!(s.to_vector().distance(v) < 1e-12, "octant {octant}: {:?} vs {v:?}", s.to_vector());
        }
    }

    #[test]
    fn axes_have_the_documented_angles() {
        let y = Spherical::from_vector(DVec3::Y);
        assert_eq!((y.r, y.theta, y.phi), (1.0, 0.0, 0.0));
        let x = Spherical::from_vector(DVec3::new(2.0, 0.0, 0.0));
        assert!((x.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((x.phi - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(x.r, 2.0);
        let back = Spherical::from_vector(DVec3::new(0.0, 0.0, -1.0));
        assert!((back.phi - std::f64::consts::PI).abs() < 1e-15);
    }
}
