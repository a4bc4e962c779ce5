//! Kernels: how one source's contribution falls off with the squared distance d² (model
//! space, metres²) from its core (a point for balls, a segment for capsules).

/// The fall-off law of a source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kernel {
    /// `strength · (1 − d²/R²)³` inside the support radius R, 0 beyond: smooth (C²) with a
    /// finite support, cheap to evaluate. The default.
    #[default]
    Polynomial,
    /// The seed's gravity-like `strength / d²`, cut off (0) at the support radius R. d² is
    /// floored at (R/100)² so the centre stays finite.
    InverseSquare,
    /// three.js MarchingCubes' field: `strength / (1e-6 + d²) − subtract`, clamped at 0 (the
    /// sign of a negative strength is applied after the clamp, as three.js does). Its support
    /// radius is `sqrt(|strength| / subtract)`. In three.js' normalised coordinates (ball
    /// positions in [0, 1]) this gives exactly three's field.
    Three,
}

impl Kernel {
    /// The kernel's name in body documents and the JS API.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Polynomial => "polynomial",
            Kernel::InverseSquare => "inverseSquare",
            Kernel::Three => "three",
        }
    }

    /// Parses a name from [`Kernel::name`].
    pub fn from_name(name: &str) -> Option<Kernel> {
        match name {
            "polynomial" => Some(Kernel::Polynomial),
            "inverseSquare" | "seed" => Some(Kernel::InverseSquare),
            "three" => Some(Kernel::Three),
            _ => None,
        }
    }

    /// The numeric code used across the WASM boundary (0, 1, 2).
    pub fn from_code(code: u32) -> Option<Kernel> {
        [Kernel::Polynomial, Kernel::InverseSquare, Kernel::Three].get(code as usize).copied()
    }
}

/// The epsilon three.js adds to d² (in its normalised units).
pub const THREE_EPSILON: f32 = 0.000001;

/// Precomputed constants of one source's kernel, shared by the scalar and SIMD evaluators.
///
/// `value(d²)` is the signed contribution; `slope(d²)` is d value / d(d²), so the spatial
/// gradient is `2 (p − q) · slope` with q the nearest core point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    pub kind: Kernel,
    /// Signed strength.
    pub s: f32,
    /// Three: |strength|; others: unused.
    pub a: f32,
    /// Three: subtract; others: unused.
    pub b: f32,
    /// Three: the sign of the strength (±1).
    pub sign: f32,
    /// Support radius squared.
    pub r2: f32,
    /// 1 / r2.
    pub inv_r2: f32,
    /// The d² floor (Three: 1e-6 added; InverseSquare: (R/100)²).
    pub eps: f32,
}

impl Profile {
    /// Constants for `kernel`; `radius` is the support radius (ignored by [`Kernel::Three`],
    /// which derives it from `subtract`). Inputs must be validated by the caller.
    pub fn new(kernel: Kernel, strength: f32, radius: f32, subtract: f32) -> Profile {
        let (r2, eps, a, b) = match kernel {
            Kernel::Three => (strength.abs() / subtract, THREE_EPSILON, strength.abs(), subtract),
            Kernel::InverseSquare => (radius * radius, 1e-4 * radius * radius, 0.0, 0.0),
            Kernel::Polynomial => (radius * radius, 0.0, 0.0, 0.0),
        };
        Profile { kind: kernel, s: strength, a, b, sign: strength.signum(), r2, inv_r2: 1.0 / r2, eps }
    }

    /// The support radius R: the contribution is exactly 0 at distances ≥ R.
    pub fn radius(&self) -> f32 {
        self.r2.sqrt()
    }

    /// The signed contribution at squared distance `d2`.
    #[inline(always)]
    pub fn value(&self, d2: f32) -> f32 {
        match self.kind {
            // Comparisons rather than f32::max, which is a libm call in WASM (f32.max has
            // other NaN rules); the values here are never NaN.
            Kernel::Polynomial => {
                let t = 1.0 - d2 * self.inv_r2;
                if t > 0.0 {
                    self.s * t * t * t
                } else {
                    0.0
                }
            }
            Kernel::InverseSquare => {
                if d2 < self.r2 {
                    self.s / if d2 > self.eps { d2 } else { self.eps }
                } else {
                    0.0
                }
            }
            Kernel::Three => {
                let v = self.a / (self.eps + d2) - self.b;
                if v > 0.0 {
                    self.sign * v
                } else {
                    0.0
                }
            }
        }
    }

    /// The contribution and its derivative with respect to d².
    #[inline(always)]
    pub fn value_slope(&self, d2: f32) -> (f32, f32) {
        match self.kind {
            Kernel::Polynomial => {
                let t = 1.0 - d2 * self.inv_r2;
                if t <= 0.0 {
                    (0.0, 0.0)
                } else {
                    (self.s * t * t * t, -3.0 * self.s * self.inv_r2 * t * t)
                }
            }
            Kernel::InverseSquare => {
                if d2 >= self.r2 {
                    (0.0, 0.0)
                } else if d2 <= self.eps {
                    (self.s / self.eps, 0.0)
                } else {
                    (self.s / d2, -self.s / (d2 * d2))
                }
            }
            Kernel::Three => {
                let q = 1.0 / (self.eps + d2);
                let v = self.a * q - self.b;
                if v <= 0.0 {
                    (0.0, 0.0)
                } else {
                    (self.sign * v, -self.sign * self.a * q * q)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_vanish_at_their_support_radius() {
        for k in [Kernel::Polynomial, Kernel::InverseSquare, Kernel::Three] {
            let p = Profile::new(k, 0.8, 0.5, 3.2);
            let r = p.radius();
            assert_eq!(p.value(r * r * 1.0001), 0.0, "{k:?}");
            assert!(p.value(0.25 * r * r) > 0.0, "{k:?}");
        }
    }

    #[test]
    fn slope_matches_finite_difference() {
        for k in [Kernel::Polynomial, Kernel::InverseSquare, Kernel::Three] {
            let p = Profile::new(k, -1.3, 0.7, 2.0);
            for d2 in [0.01f32, 0.05, 0.1, 0.2] {
                if d2 >= p.r2 * 0.95 {
                    continue;
                }
                let h = 1e-2 * d2;
                let fd = (p.value(d2 + h) as f64 - p.value(d2 - h) as f64) / (2.0 * h as f64);
                let (_, s) = p.value_slope(d2);
                assert!((fd - s as f64).abs() <= 1e-2 * s.abs() as f64 + 1e-3, "{k:?} d2 {d2}: {fd} vs {s}");
            }
        }
    }

    #[test]
    fn three_kernel_equals_three_js_formula() {
        // strength / (0.000001 + d²) − subtract, clamped at 0 (MarchingCubes.addBall).
        let p = Profile::new(Kernel::Three, 0.566, 0.0, 12.0);
        for d2 in [0.0f32, 0.001, 0.01, 0.04, 0.05] {
            let three = (0.566f32 / (0.000001 + d2) - 12.0).max(0.0);
            assert_eq!(p.value(d2), three);
        }
    }

    #[test]
    fn kernel_names_round_trip() {
        for k in [Kernel::Polynomial, Kernel::InverseSquare, Kernel::Three] {
            assert_eq!(Kernel::from_name(k.name()), Some(k));
        }
        assert_eq!(Kernel::from_code(2), Some(Kernel::Three));
        assert_eq!(Kernel::from_code(3), None);
    }
}
