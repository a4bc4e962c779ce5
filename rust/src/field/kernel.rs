//! Kernels: how one source's contribution falls off with the squared distance d² (model
//! space, metres²) from its core (a point for balls, a segment for capsules): the maths of
//! each kernel, scalar ([`Profile`]) and over 4 lanes ([`KernelLanes`], [`KernelLaw`]).

use super::lanes::F4;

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

/// One source's kernel constants splat over 4 lanes, for the 4-lane evaluators: the field
/// over a brick (`mesh/eval.rs`) and the normals 4 vertices at a time (`mesh/normals.rs`).
/// The kernel's maths is in [`KernelLaw`], one type per kernel.
#[derive(Clone, Copy)]
pub struct KernelLanes {
    /// Signed strength.
    pub s: F4,
    /// Three: |strength|.
    pub a: F4,
    /// Three: subtract.
    pub b: F4,
    /// Three: the sign of the strength.
    pub sign: F4,
    /// Support radius squared, and its inverse.
    pub r2: F4,
    pub inv_r2: F4,
    /// The d² floor (as [`Profile::eps`]).
    pub eps: F4,
    /// Polynomial: d value / d(d²) per t² (−3 s / R²).
    pub slope_scale: F4,
}

impl KernelLanes {
    /// The constants of `p`, splat.
    #[inline(always)]
    pub fn new(p: &Profile) -> KernelLanes {
        KernelLanes {
            s: F4::splat(p.s),
            a: F4::splat(p.a),
            b: F4::splat(p.b),
            sign: F4::splat(p.sign),
            r2: F4::splat(p.r2),
            inv_r2: F4::splat(p.inv_r2),
            eps: F4::splat(p.eps),
            slope_scale: F4::splat(-3.0 * p.s * p.inv_r2),
        }
    }

    /// The value and dv/d(d²) at 4 points from their squared distances, the kernel chosen at
    /// run time (sources of several kernels in one loop). As [`KernelLaw::value_slope`].
    #[inline(always)]
    pub fn value_slope(&self, kernel: Kernel, d2: F4) -> (F4, F4) {
        match kernel {
            Kernel::Polynomial => PolynomialLaw::value_slope(self, d2),
            Kernel::InverseSquare => InverseSquareLaw::value_slope(self, d2),
            Kernel::Three => ThreeLaw::value_slope(self, d2),
        }
    }
}

/// A kernel's maths at 4 points (the scalar form is [`Profile::value`] /
/// [`Profile::value_slope`]). A loop over sources of one kernel is generic over its law, so
/// the kernel is chosen once, outside the loop.
///
/// The three functions compute the same quantities with the operations in the order each
/// consumer has always used (`value`: the field evaluator; `slope`: the ball path's normals;
/// `value_slope`: the general path's normals and colours). Where those orders differ, the
/// results differ in the last bit, and unifying them would move every mesh by that much.
pub trait KernelLaw {
    /// The kernel this law computes.
    const KERNEL: Kernel;
    /// The contribution at squared distances `d2`.
    fn value(c: &KernelLanes, d2: F4) -> F4;
    /// 2 · dv/d(d²) (the gradient is `slope · (p − q)`, q the nearest core point).
    fn slope(c: &KernelLanes, d2: F4) -> F4;
    /// The contribution and dv/d(d²).
    fn value_slope(c: &KernelLanes, d2: F4) -> (F4, F4);
}

/// [`Kernel::Polynomial`]: `s (1 − d²/R²)³` inside the support.
pub struct PolynomialLaw;
/// [`Kernel::InverseSquare`]: `s / max(d², floor)` inside the support.
pub struct InverseSquareLaw;
/// [`Kernel::Three`]: `sign · max(a / (ε + d²) − b, 0)`.
pub struct ThreeLaw;

impl KernelLaw for PolynomialLaw {
    const KERNEL: Kernel = Kernel::Polynomial;
    #[inline(always)]
    fn value(c: &KernelLanes, d2: F4) -> F4 {
        let t = F4::splat(1.0).sub(d2.mul(c.inv_r2)).max(F4::splat(0.0));
        c.s.mul(t).mul(t).mul(t)
    }
    #[inline(always)]
    fn slope(c: &KernelLanes, d2: F4) -> F4 {
        let t = F4::splat(1.0).sub(d2.mul(c.inv_r2));
        // −3 s / R² · t², where t > 0
        let slope = c.slope_scale.mul(t).mul(t).keep_lt(F4::splat(0.0), t);
        slope.add(slope)
    }
    #[inline(always)]
    fn value_slope(c: &KernelLanes, d2: F4) -> (F4, F4) {
        let zero = F4::splat(0.0);
        let t = F4::splat(1.0).sub(d2.mul(c.inv_r2));
        let t2 = t.mul(t);
        (c.s.mul(t2).mul(t).keep_lt(zero, t), c.slope_scale.mul(t2).keep_lt(zero, t))
    }
}

impl KernelLaw for InverseSquareLaw {
    const KERNEL: Kernel = Kernel::InverseSquare;
    #[inline(always)]
    fn value(c: &KernelLanes, d2: F4) -> F4 {
        c.s.div(d2.max(c.eps)).keep_lt(d2, c.r2)
    }
    #[inline(always)]
    fn slope(c: &KernelLanes, d2: F4) -> F4 {
        // −s / d⁴ inside the support (d² · (1/R²) < 1), above the floor
        let inside = d2.mul(c.inv_r2);
        let slope = F4::splat(0.0).sub(c.s).div(d2.mul(d2)).keep_lt(inside, F4::splat(1.0)).keep_lt(c.eps, d2);
        slope.add(slope)
    }
    #[inline(always)]
    fn value_slope(c: &KernelLanes, d2: F4) -> (F4, F4) {
        (Self::value(c, d2), F4::splat(0.0).sub(c.s).div(d2.mul(d2)).keep_lt(d2, c.r2).keep_lt(c.eps, d2))
    }
}

impl ThreeLaw {
    /// `max(a / (ε + d²) − b, 0)`: the value of a positive source (no multiply by the sign).
    #[inline(always)]
    pub fn magnitude(c: &KernelLanes, d2: F4) -> F4 {
        c.a.div(c.eps.add(d2)).sub(c.b).max(F4::splat(0.0))
    }

    /// dv/d(d²) = −sign · a / (ε + d²)² where the value is above 0, and the unclamped
    /// magnitude `a / (ε + d²) − b` (from 1 / (ε + d²)).
    #[inline(always)]
    fn raw_slope(c: &KernelLanes, d2: F4) -> (F4, F4) {
        let q = F4::splat(1.0).div(c.eps.add(d2));
        let v = c.a.mul(q).sub(c.b);
        (F4::splat(0.0).sub(c.sign).mul(c.a).mul(q).mul(q).keep_lt(F4::splat(0.0), v), v)
    }
}

impl KernelLaw for ThreeLaw {
    const KERNEL: Kernel = Kernel::Three;
    #[inline(always)]
    fn value(c: &KernelLanes, d2: F4) -> F4 {
        c.sign.mul(Self::magnitude(c, d2))
    }
    #[inline(always)]
    fn slope(c: &KernelLanes, d2: F4) -> F4 {
        let (slope, _) = Self::raw_slope(c, d2);
        slope.add(slope)
    }
    #[inline(always)]
    fn value_slope(c: &KernelLanes, d2: F4) -> (F4, F4) {
        let (slope, v) = Self::raw_slope(c, d2);
        (c.sign.mul(v).keep_lt(F4::splat(0.0), v), slope)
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

    /// The 4-lane laws compute the scalar kernel's quantities (to rounding: their operation
    /// orders differ, see [`KernelLaw`]).
    #[test]
    fn lane_laws_match_the_scalar_kernels() {
        fn check<L: KernelLaw>(p: &Profile) {
            let c = KernelLanes::new(p);
            for d2 in [0.0001f32, 0.01, 0.05, 0.2, 0.6, 3.0] {
                let (v, s) = p.value_slope(d2);
                let lanes = |x: F4| {
                    let mut o = [0.0; 4];
                    x.store(&mut o);
                    o[0]
                };
                let d = F4::splat(d2);
                let (lv, ls) = L::value_slope(&c, d);
                let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs() + 1e-7;
                assert!(close(lanes(L::value(&c, d)), p.value(d2)) && close(lanes(lv), v), "{:?} value at d² {d2}", L::KERNEL);
                assert!(close(lanes(L::slope(&c, d)), 2.0 * s) && close(lanes(ls), s), "{:?} slope at d² {d2}", L::KERNEL);
            }
        }
        for strength in [0.8, -1.3] {
            check::<PolynomialLaw>(&Profile::new(Kernel::Polynomial, strength, 0.7, 0.0));
            check::<InverseSquareLaw>(&Profile::new(Kernel::InverseSquare, strength, 0.7, 0.0));
            check::<ThreeLaw>(&Profile::new(Kernel::Three, strength, 0.0, 2.0));
        }
        let p = Profile::new(Kernel::Three, 0.5, 0.0, 2.0);
        let mut o = [0.0; 4];
        ThreeLaw::magnitude(&KernelLanes::new(&p), F4::splat(0.1)).store(&mut o);
        assert_eq!(o[0], p.value(0.1), "a positive source's magnitude is its value");
    }
}
