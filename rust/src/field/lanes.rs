//! `F4`: four f32 lanes. On wasm32 with simd128 it is a `v128` (core::arch::wasm32); elsewhere
//! a plain array that LLVM may vectorise on its own. The field evaluator is written once
//! against it, so both paths compute bit-identical values (no fused multiply-add on either).
//! Methods are named like the operators but stay inherent: `F4` is an internal lane type.
#![allow(clippy::should_implement_trait)]

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;

    #[derive(Clone, Copy)]
    pub struct F4(v128);

    impl F4 {
        /// True when this build uses wasm simd128.
        pub const SIMD: bool = true;

        #[inline(always)]
        pub fn splat(x: f32) -> F4 {
            F4(f32x4_splat(x))
        }
        #[inline(always)]
        pub fn new(a: f32, b: f32, c: f32, d: f32) -> F4 {
            F4(f32x4(a, b, c, d))
        }
        #[inline(always)]
        pub fn load(s: &[f32]) -> F4 {
            assert!(s.len() >= 4);
            // SAFETY: 4 floats are in bounds (checked above); v128_load allows unaligned reads.
            F4(unsafe { v128_load(s.as_ptr() as *const v128) })
        }
        #[inline(always)]
        pub fn store(self, s: &mut [f32]) {
            assert!(s.len() >= 4);
            // SAFETY: as in `load`.
            unsafe { v128_store(s.as_mut_ptr() as *mut v128, self.0) }
        }
        #[inline(always)]
        pub fn add(self, o: F4) -> F4 {
            F4(f32x4_add(self.0, o.0))
        }
        #[inline(always)]
        pub fn sub(self, o: F4) -> F4 {
            F4(f32x4_sub(self.0, o.0))
        }
        #[inline(always)]
        pub fn mul(self, o: F4) -> F4 {
            F4(f32x4_mul(self.0, o.0))
        }
        #[inline(always)]
        pub fn div(self, o: F4) -> F4 {
            F4(f32x4_div(self.0, o.0))
        }
        /// Lane-wise max; like `f32::max` for the non-NaN values used here.
        #[inline(always)]
        pub fn max(self, o: F4) -> F4 {
            F4(f32x4_pmax(self.0, o.0))
        }
        #[inline(always)]
        pub fn min(self, o: F4) -> F4 {
            F4(f32x4_pmin(self.0, o.0))
        }
        /// `self` where `a < b`, else 0.
        #[inline(always)]
        pub fn keep_lt(self, a: F4, b: F4) -> F4 {
            F4(v128_and(self.0, f32x4_lt(a.0, b.0)))
        }
        /// Lane-wise `self > t` as a 4-bit mask.
        #[inline(always)]
        pub fn gt_mask(self, t: F4) -> u32 {
            i32x4_bitmask(f32x4_gt(self.0, t.0)) as u32
        }
        #[inline(always)]
        pub fn sqrt(self) -> F4 {
            F4(f32x4_sqrt(self.0))
        }
        /// Sum of the 4 lanes.
        #[inline(always)]
        pub fn sum(self) -> f32 {
            (f32x4_extract_lane::<0>(self.0) + f32x4_extract_lane::<1>(self.0)) + (f32x4_extract_lane::<2>(self.0) + f32x4_extract_lane::<3>(self.0))
        }
        /// Lane-wise `self < t` as a 4-bit mask.
        #[inline(always)]
        pub fn lt_mask(self, t: F4) -> u32 {
            i32x4_bitmask(f32x4_lt(self.0, t.0)) as u32
        }
        /// Stores 4 points given as x, y, z lanes as 12 interleaved floats (x0 y0 z0 x1 …).
        #[inline(always)]
        pub fn store3(x: F4, y: F4, z: F4, s: &mut [f32]) {
            let (x, y, z) = (x.0, y.0, z.0);
            let xy_lo = i32x4_shuffle::<0, 4, 1, 5>(x, y);
            let xy_hi = i32x4_shuffle::<2, 6, 3, 7>(x, y);
            let yz = i32x4_shuffle::<1, 5, 1, 5>(y, z);
            F4(i32x4_shuffle::<0, 1, 4, 2>(xy_lo, z)).store(&mut s[0..4]);
            F4(i32x4_shuffle::<0, 1, 4, 5>(yz, xy_hi)).store(&mut s[4..8]);
            F4(i32x4_shuffle::<2, 6, 7, 3>(z, xy_hi)).store(&mut s[8..12]);
        }
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
mod imp {
    #[derive(Clone, Copy)]
    pub struct F4([f32; 4]);

    macro_rules! lanes {
        ($a:expr, $b:expr, |$x:ident, $y:ident| $e:expr) => {{
            let (p, q) = ($a.0, $b.0);
            F4([0, 1, 2, 3].map(|i| {
                let ($x, $y) = (p[i], q[i]);
                $e
            }))
        }};
    }

    impl F4 {
        /// True when this build uses wasm simd128.
        pub const SIMD: bool = false;

        #[inline(always)]
        pub fn splat(x: f32) -> F4 {
            F4([x; 4])
        }
        #[inline(always)]
        pub fn new(a: f32, b: f32, c: f32, d: f32) -> F4 {
            F4([a, b, c, d])
        }
        #[inline(always)]
        pub fn load(s: &[f32]) -> F4 {
            F4([s[0], s[1], s[2], s[3]])
        }
        #[inline(always)]
        pub fn store(self, s: &mut [f32]) {
            s[..4].copy_from_slice(&self.0);
        }
        #[inline(always)]
        pub fn add(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| x + y)
        }
        #[inline(always)]
        pub fn sub(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| x - y)
        }
        #[inline(always)]
        pub fn mul(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| x * y)
        }
        #[inline(always)]
        pub fn div(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| x / y)
        }
        #[inline(always)]
        pub fn max(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| if x < y { y } else { x })
        }
        #[inline(always)]
        pub fn min(self, o: F4) -> F4 {
            lanes!(self, o, |x, y| if y < x { y } else { x })
        }
        #[inline(always)]
        pub fn sqrt(self) -> F4 {
            F4(self.0.map(f32::sqrt))
        }
        #[inline(always)]
        pub fn keep_lt(self, a: F4, b: F4) -> F4 {
            let (s, a, b) = (self.0, a.0, b.0);
            F4([0, 1, 2, 3].map(|i| if a[i] < b[i] { s[i] } else { 0.0 }))
        }
        #[inline(always)]
        pub fn gt_mask(self, t: F4) -> u32 {
            (0..4).fold(0, |m, i| m | ((self.0[i] > t.0[i]) as u32) << i)
        }
        #[inline(always)]
        pub fn sum(self) -> f32 {
            (self.0[0] + self.0[1]) + (self.0[2] + self.0[3])
        }
        #[inline(always)]
        pub fn lt_mask(self, t: F4) -> u32 {
            (0..4).fold(0, |m, i| m | ((self.0[i] < t.0[i]) as u32) << i)
        }
        #[inline(always)]
        pub fn store3(x: F4, y: F4, z: F4, s: &mut [f32]) {
            for i in 0..4 {
                s[3 * i..3 * i + 3].copy_from_slice(&[x.0[i], y.0[i], z.0[i]]);
            }
        }
    }
}

pub use imp::F4;

#[cfg(test)]
mod tests {
    use super::F4;

    #[test]
    fn lanes_do_arithmetic_per_lane() {
        let a = F4::new(1.0, 2.0, 3.0, 4.0);
        let b = F4::splat(2.0);
        let mut out = [0.0; 4];
        a.mul(b).sub(F4::splat(1.0)).div(b).max(F4::splat(1.0)).store(&mut out);
        assert_eq!(out, [1.0, 1.5, 2.5, 3.5]);
        assert_eq!(a.gt_mask(F4::splat(2.5)), 0b1100);
        assert_eq!(a.sum(), 10.0);
        a.mul(a).sqrt().store(&mut out);
        assert_eq!(out, [1.0, 2.0, 3.0, 4.0]);
        a.keep_lt(a, F4::splat(3.0)).store(&mut out);
        assert_eq!(out, [1.0, 2.0, 0.0, 0.0]);
        assert_eq!(a.lt_mask(F4::splat(2.5)), 0b0011);
        let mut xyz = [0.0; 12];
        F4::store3(a, a.mul(b), a.add(b), &mut xyz);
        assert_eq!(xyz, [1.0, 2.0, 3.0, 2.0, 4.0, 4.0, 3.0, 6.0, 5.0, 4.0, 8.0, 6.0]);
    }
}
