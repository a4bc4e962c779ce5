//! Normals (and colours) of a brick's vertices: 4 vertices per step from the analytic
//! gradient over the brick's balls (the ball path) or over any of its sources with per-group
//! sums (the general path), or one vertex at a time from the field's sampler; with one
//! flat-field fallback for all three.

use super::brick::BrickScratch;
use super::brick_sources::{BallLane, SourceLane, VertexCtx, SLOTS};
use super::buffers::PartWindow;
use crate::field::lanes::F4;
use crate::field::{InverseSquareLaw, Kernel, KernelLaw, PolynomialLaw, ThreeLaw};
use glam::Vec3;

/// The normal where the field is flat (a zero or non-finite gradient) at a vertex whose edge
/// fallback code is `f` (axis · 2, + 1 when the edge's upper corner is the inside one): from
/// the inside corner towards the outside one.
#[inline(always)]
fn flat_normal(f: u8) -> [f32; 3] {
    let mut n = [0.0; 3];
    n[(f >> 1) as usize] = if f & 1 == 1 { -1.0 } else { 1.0 };
    n
}

/// The fallback code of a vertex on an edge along `axis` (see [`flat_normal`]); `rising`: the
/// upper corner is the inside one.
#[inline(always)]
pub(super) fn flat_code(axis: usize, rising: bool) -> u8 {
    (2 * axis) as u8 | rising as u8
}

/// Normals (and colours on the general path) of the brick's pending vertices, 4 vertices per
/// step; then none is pending.
pub(super) fn compute_normals(ctx: &VertexCtx, brick: &mut BrickScratch, out: &mut PartWindow) {
    if let Some(sources) = ctx.general {
        general_normals(ctx, sources, brick, out);
        brick.pend_n = 0;
        return;
    }
    let Some(b) = &ctx.balls else { return };
    match b.kind {
        Kernel::Polynomial => ball_normals::<PolynomialLaw>(b.lanes, brick, out),
        Kernel::InverseSquare => ball_normals::<InverseSquareLaw>(b.lanes, brick, out),
        Kernel::Three => ball_normals::<ThreeLaw>(b.lanes, brick, out),
    }
    brick.pend_n = 0;
}

/// The ball path: normals of the pending vertices from the gradient over the brick's balls
/// of kernel `L`.
#[inline(always)]
fn ball_normals<L: KernelLaw>(sources: &[BallLane], brick: &mut BrickScratch, out: &mut PartWindow) {
    let n = brick.pend_n;
    let zero = F4::splat(0.0);
    let [xs, ys, zs] = &brick.pend_p;
    let normals = &mut out.normals;
    for q in (0..n).step_by(4) {
        let (px, py, pz) = (F4::load(&xs[q..]), F4::load(&ys[q..]), F4::load(&zs[q..]));
        let (mut gx, mut gy, mut gz) = (zero, zero, zero);
        for l in sources {
            let (dx, dy, dz) = (px.sub(l.center[0]), py.sub(l.center[1]), pz.sub(l.center[2]));
            let d2 = dx.mul(dx).add(dy.mul(dy)).add(dz.mul(dz));
            let s2 = L::slope(&l.kernel, d2);
            gx = gx.add(dx.mul(s2));
            gy = gy.add(dy.mul(s2));
            gz = gz.add(dz.mul(s2));
        }
        let len = gx.mul(gx).add(gy.mul(gy)).add(gz.mul(gz)).sqrt();
        let (nx, ny, nz) = (zero.sub(gx).div(len), zero.sub(gy).div(len), zero.sub(gz).div(len));
        let at = 3 * (brick.pend_base + q);
        if len.gt_mask(zero) & len.lt_mask(F4::splat(f32::INFINITY)) == 0b1111 && at + 12 <= normals.len() {
            // 4 normals in 3 stores. Past the brick's last vertex (n − q < 4) they land on the
            // next vertices, which the next brick writes (or past the mesh's end).
            F4::store3(nx, ny, nz, &mut normals[at..at + 12]);
            continue;
        }
        let (mut nxs, mut nys, mut nzs, mut ls) = ([0f32; 4], [0f32; 4], [0f32; 4], [0f32; 4]);
        nx.store(&mut nxs);
        ny.store(&mut nys);
        nz.store(&mut nzs);
        len.store(&mut ls);
        let (nx, ny, nz) = (nxs, nys, nzs);
        for k in 0..(n - q).min(4) {
            let mut nv = [nx[k], ny[k], nz[k]];
            if !(ls[k] > 0.0 && ls[k].is_finite()) {
                nv = flat_normal(brick.pend_f[q + k]);
            }
            let v = brick.pend_base + q + k;
            normals[3 * v..3 * v + 3].copy_from_slice(&nv);
        }
    }
}

/// Normal and colour of a vertex at `p` whose fallback code is `flat` (see [`flat_code`]),
/// one vertex at a time (bricks with more groups than [`SLOTS`] or an unusual blend graph).
#[inline]
pub(super) fn normal_color(ctx: &VertexCtx, p: Vec3, flat: u8) -> ([f32; 3], [f32; 3]) {
    let s = ctx.field.sample_subset(p, ctx.list, ctx.profiles);
    let (gradient, color) = (s.gradient, s.color);
    let len = gradient.length();
    let n = if len > 0.0 && len.is_finite() { (-gradient / len).to_array() } else { flat_normal(flat) };
    (n, color)
}

/// Per slot of the general path's sums, at 4 vertices: F, its gradient (x, y, z), the colour
/// weight and the weighted colour (r, g, b).
const SUM_VALUE: usize = 0;
const SUM_GRADIENT: usize = 1;
const SUM_WEIGHT: usize = 4;
const SUM_COLOR: usize = 5;
const SUMS: usize = 8;

/// The general path: normals (and colours, unless uniform) of the brick's pending vertices,
/// 4 vertices per step: per-slot sums over the brick's sources, then per vertex the blend set
/// with the largest F gives the gradient and colour (as [`crate::field::Field::sample_subset`],
/// without its 32-group scratch).
#[allow(clippy::needless_range_loop)] // e indexes the lanes of several arrays
fn general_normals(ctx: &VertexCtx, sources: &[SourceLane], brick: &BrickScratch, out: &mut PartWindow) {
    let n = brick.pend_n;
    let zero = F4::splat(0.0);
    let nslots = if ctx.single { 1 } else { ctx.slots.n };
    let sets: &[u8] = if ctx.single { &[1] } else { &ctx.slots.sets[..ctx.slots.nsets] };
    let fallback = ctx.field.groups()[ctx.field.sources()[ctx.list[0] as usize].group as usize].color;
    let [xs, ys, zs] = &brick.pend_p;
    let mut sums = [[zero; SUMS]; SLOTS];
    let mut lanes = [[[0f32; 4]; SUMS]; SLOTS];
    for q in (0..n).step_by(4) {
        let p = [F4::load(&xs[q..]), F4::load(&ys[q..]), F4::load(&zs[q..])];
        for sum in &mut sums[..nslots] {
            *sum = [zero; SUMS];
        }
        for l in sources {
            let mut d = [p[0].sub(l.a[0]), p[1].sub(l.a[1]), p[2].sub(l.a[2])];
            if l.capsule {
                let t = d[0].mul(l.ab[0]).add(d[1].mul(l.ab[1])).add(d[2].mul(l.ab[2])).mul(l.inv_l2).max(zero).min(F4::splat(1.0));
                d = [d[0].sub(l.ab[0].mul(t)), d[1].sub(l.ab[1].mul(t)), d[2].sub(l.ab[2].mul(t))];
            }
            let d2 = d[0].mul(d[0]).add(d[1].mul(d[1])).add(d[2].mul(d[2]));
            let (v, slope) = l.constants.value_slope(l.kernel, d2);
            let s2 = slope.add(slope);
            let acc = &mut sums[l.slot & (SLOTS - 1)];
            acc[SUM_VALUE] = acc[SUM_VALUE].add(v);
            for a in 0..3 {
                acc[SUM_GRADIENT + a] = acc[SUM_GRADIENT + a].add(d[a].mul(s2));
            }
            if ctx.uniform.is_none() {
                let w = v.keep_lt(zero, v);
                acc[SUM_WEIGHT] = acc[SUM_WEIGHT].add(w);
                for c in 0..3 {
                    acc[SUM_COLOR + c] = acc[SUM_COLOR + c].add(l.color[c].mul(w));
                }
            }
        }
        for (k, sum) in sums.iter().enumerate().take(nslots) {
            for (f, v) in sum.iter().enumerate() {
                v.store(&mut lanes[k][f]);
            }
        }
        for e in 0..(n - q).min(4) {
            let lane = |k: usize, f: usize| lanes[k][f][e];
            // The blend set with the largest F at this vertex.
            let mut best = (f32::NEG_INFINITY, 1u8);
            for &set in sets {
                let v = for_slots(set, |k| lane(k, SUM_VALUE));
                if v > best.0 {
                    best = (v, set);
                }
            }
            let g = Vec3::from_array([0, 1, 2].map(|a| for_slots(best.1, |k| lane(k, SUM_GRADIENT + a))));
            let len = g.length();
            let v = brick.pend_base + q + e;
            let nv = if len > 0.0 && len.is_finite() { (-g / len).to_array() } else { flat_normal(brick.pend_f[q + e]) };
            out.normals[3 * v..3 * v + 3].copy_from_slice(&nv);
            if ctx.uniform.is_none() {
                let w = for_slots(best.1, |k| lane(k, SUM_WEIGHT));
                let c = if w > 0.0 { [0, 1, 2].map(|c| for_slots(best.1, |k| lane(k, SUM_COLOR + c)) / w) } else { fallback };
                out.colors[3 * v..3 * v + 3].copy_from_slice(&c);
            }
        }
    }
}

/// The sum of `f(k)` over the slots k of the mask `set`.
#[inline(always)]
fn for_slots(set: u8, f: impl Fn(usize) -> f32) -> f32 {
    let (mut sum, mut m) = (0.0, set);
    while m != 0 {
        sum += f(m.trailing_zeros() as usize);
        m &= m - 1;
    }
    sum
}
