//! Field evaluation over a brick: F at its 8³ points, 4 lanes at a time (wasm simd128 when
//! built with it), each source only over the rows its support reaches, per group when the
//! brick holds several (then the max over blend sets of their sums).

use super::brick::BrickScratch;
use super::grid::{Grid, BRICK_POINTS, FACE_POINTS, LAYER, SIDE};
use crate::field::lanes::F4;
use crate::field::{Field, InverseSquareLaw, Kernel, KernelLanes, KernelLaw, PolynomialLaw, Profile, Shape, ThreeLaw, MAX_GROUPS};
use glam::Vec3;

/// F on a brick's lower z face (its 8 × 8 points, x fastest) or lower y face (8 × 8, x
/// then z) as the neighbour below computed it, with that neighbour's one group.
pub(super) type Face<'a> = Option<(&'a [f32; FACE_POINTS], u8)>;

/// Fills `brick.value` with F at the brick's 8³ points. Returns the brick's group when it
/// has one (F is then a plain sum, and its upper faces may be handed to the bricks above)
/// and how many lower faces were copied.
///
/// `below_z`, `below_y`: F on the lower faces from the neighbours below, when they were
/// evaluated with one group, the same as this brick's: those points are copied, not
/// evaluated again. The values are bit-identical either way (the same sources in the same
/// order; a source that reaches only one of the two bricks adds exact zeros on the face).
#[allow(clippy::too_many_arguments)]
pub(super) fn evaluate(field: &Field, profiles: &[Profile], support: &[(Vec3, Vec3)], list: &[u32], grid: &Grid, g0: [usize; 3], (below_z, below_y): (Face, Face), brick: &mut BrickScratch) -> (Option<u8>, usize) {
    let mut present = 0u32;
    for &i in list {
        present |= 1 << field.sources()[i as usize].group;
    }
    let single = present.count_ones() == 1;
    let group = present.trailing_zeros() as u8;
    // Accumulator slot of each present group.
    let mut slot = [0u8; MAX_GROUPS];
    let mut n = 0;
    let mut m = present;
    while m != 0 {
        slot[m.trailing_zeros() as usize] = n;
        n += 1;
        m &= m - 1;
    }
    let xc: [f32; SIDE] = std::array::from_fn(|i| grid.coord(0, g0[0] + i));
    let xs = [0, 4].map(|o| F4::new(xc[o], xc[o + 1], xc[o + 2], xc[o + 3]));
    let ys: [f32; SIDE] = std::array::from_fn(|j| grid.coord(1, g0[1] + j));
    let zs: [f32; SIDE] = std::array::from_fn(|k| grid.coord(2, g0[2] + k));
    let acc_len = if single { BRICK_POINTS } else { BRICK_POINTS * n as usize };
    let (value, acc) = (&mut brick.value, &mut brick.acc);
    let target: &mut [f32] = if single { &mut value[..BRICK_POINTS] } else { &mut acc[..acc_len] };
    target.fill(0.0);
    // Rows already known from a lower face start the ranges one row up.
    let (mut skip_j, mut skip_k) = (0, 0);
    if single {
        if let Some((face, g)) = below_z {
            if g == group {
                target[..FACE_POINTS].copy_from_slice(face);
                skip_k = 1;
            }
        }
        if let Some((face, g)) = below_y {
            if g == group {
                for k in 0..SIDE {
                    target[LAYER * k..LAYER * k + SIDE].copy_from_slice(&face[SIDE * k..SIDE * k + SIDE]);
                }
                skip_j = 1;
            }
        }
    }
    let base = Vec3::new(grid.coord(0, g0[0]), ys[0], zs[0]);
    for &i in list {
        let i = i as usize;
        let s = &field.sources()[i];
        let (slo, shi) = support[i];
        // Point ranges the support reaches, widened by a point (exact zeros outside it).
        let r = [0, 1, 2].map(|a| {
            let f = (((slo[a] - base[a]) / grid.h).floor() - 1.0).clamp(0.0, (SIDE - 1) as f32) as usize;
            let l = (((shi[a] - base[a]) / grid.h).ceil() + 1.0).clamp(-1.0, (SIDE - 1) as f32);
            (f, l as isize)
        });
        if r.iter().any(|&(f, l)| (f as isize) > l) {
            continue;
        }
        let rows = RowRange { x: (r[0].0 < 4, r[0].1 >= 4), y: (r[1].0.max(skip_j), r[1].1 as usize), z: (r[2].0.max(skip_k), r[2].1 as usize) };
        let out: &mut [f32; BRICK_POINTS] = if single { &mut target[..BRICK_POINTS] } else { &mut target[BRICK_POINTS * slot[s.group as usize] as usize..][..BRICK_POINTS] }.try_into().expect("a brick of values");
        let p = &profiles[i];
        let c = KernelLanes::new(p);
        let shape = s.shape;
        match s.kernel {
            Kernel::Polynomial => accumulate(out, shape, &xs, &ys, &zs, &rows, |d2| PolynomialLaw::value(&c, d2)),
            Kernel::InverseSquare => accumulate(out, shape, &xs, &ys, &zs, &rows, |d2| InverseSquareLaw::value(&c, d2)),
            // The common positive source: no multiply by the sign.
            Kernel::Three if p.sign > 0.0 => accumulate(out, shape, &xs, &ys, &zs, &rows, |d2| ThreeLaw::magnitude(&c, d2)),
            Kernel::Three => accumulate(out, shape, &xs, &ys, &zs, &rows, |d2| ThreeLaw::value(&c, d2)),
        }
    }
    if single {
        return (Some(group), skip_j + skip_k);
    }
    // F = max over the blend sets touching this brick of the sum over the set.
    let mut masks = [0u32; crate::field::MAX_BLEND_SETS];
    let mut nm = 0;
    for &set in field.blend_sets() {
        let m = set & present;
        if m != 0 && !masks[..nm].contains(&m) {
            masks[nm] = m;
            nm += 1;
        }
    }
    for q in (0..BRICK_POINTS).step_by(4) {
        let mut best = F4::splat(f32::NEG_INFINITY);
        for &mask in &masks[..nm] {
            let mut sum = F4::splat(0.0);
            let mut m = mask;
            while m != 0 {
                let h = m.trailing_zeros() as usize;
                sum = sum.add(F4::load(&acc[BRICK_POINTS * slot[h] as usize + q..]));
                m &= m - 1;
            }
            best = best.max(sum);
        }
        best.store(&mut value[q..]);
    }
    (None, 0)
}

/// Saves the brick's upper z and y faces (see [`evaluate`]) into `z`, `y`.
pub(super) fn upper_faces(value: &[f32], z: &mut [f32; FACE_POINTS], y: &mut [f32; FACE_POINTS]) {
    z.copy_from_slice(&value[LAYER * (SIDE - 1)..BRICK_POINTS]);
    for k in 0..SIDE {
        let row = SIDE * (SIDE - 1) + LAYER * k;
        y[SIDE * k..SIDE * k + SIDE].copy_from_slice(&value[row..row + SIDE]);
    }
}

/// The rows (y, z inclusive ranges) and x halves of a brick a source reaches.
struct RowRange {
    x: (bool, bool),
    y: (usize, usize),
    z: (usize, usize),
}

/// Adds `kernel(d²)` to `out` over the reached rows; d² from the ball centre or capsule axis.
#[inline(always)]
fn accumulate(out: &mut [f32; BRICK_POINTS], shape: Shape, xs: &[F4; 2], ys: &[f32; SIDE], zs: &[f32; SIDE], rows: &RowRange, kernel: impl Fn(F4) -> F4) {
    match shape {
        Shape::Ball(c) => {
            let dxs = [xs[0].sub(F4::splat(c.x)), xs[1].sub(F4::splat(c.x))];
            let dx2 = [dxs[0].mul(dxs[0]), dxs[1].mul(dxs[1])];
            // dy² + dz² once per row (dz² once per layer), splat for both halves.
            add_rows(
                out,
                ys,
                zs,
                rows,
                |z| (z - c.z) * (z - c.z),
                |y, dz2| F4::splat((y - c.y) * (y - c.y) + dz2),
                |h, dyz| kernel(dx2[h].add(*dyz)),
            );
        }
        Shape::Capsule(a, b) => {
            let ab = b - a;
            let l2 = ab.length_squared();
            let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
            let (abx, aby, abz, invl) = (F4::splat(ab.x), F4::splat(ab.y), F4::splat(ab.z), F4::splat(inv));
            let apx = [xs[0].sub(F4::splat(a.x)), xs[1].sub(F4::splat(a.x))];
            let (zero, one) = (F4::splat(0.0), F4::splat(1.0));
            add_rows(
                out,
                ys,
                zs,
                rows,
                |z| z - a.z,
                |y, apz| {
                    let apy = y - a.y;
                    (F4::splat(apy * ab.y + apz * ab.z), F4::splat(apy), F4::splat(apz))
                },
                |h, &(dyz, apy, apz)| {
                    let t = apx[h].mul(abx).add(dyz).mul(invl).max(zero).min(one);
                    let dx = apx[h].sub(t.mul(abx));
                    let dy = apy.sub(t.mul(aby));
                    let dz = apz.sub(t.mul(abz));
                    kernel(dx.mul(dx).add(dy.mul(dy)).add(dz.mul(dz)))
                },
            );
        }
    }
}

/// Adds `term(h, row)` (the 4 lanes of half h of a row) to `out` over the reached rows and
/// halves, where `row = per_row(y, per_layer(z))` at lattice y, z: what does not change along
/// a row is computed once for both halves (V8 does not hoist it on its own).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // j, k index the value rows as well as ys, zs
#[allow(clippy::too_many_arguments)]
fn add_rows<L: Copy, R>(out: &mut [f32; BRICK_POINTS], ys: &[f32; SIDE], zs: &[f32; SIDE], rows: &RowRange, per_layer: impl Fn(f32) -> L, per_row: impl Fn(f32, L) -> R, term: impl Fn(usize, &R) -> F4) {
    let halves = [rows.x.0, rows.x.1];
    for k in rows.z.0..=rows.z.1 {
        // k, j < SIDE already (the ranges are clamped): the masks change nothing but let the
        // compiler drop the bounds checks.
        let k = k & (SIDE - 1);
        let layer = per_layer(zs[k]);
        for j in rows.y.0..=rows.y.1 {
            let j = j & (SIDE - 1);
            let row = SIDE * j + LAYER * k;
            let r = per_row(ys[j], layer);
            for h in 0..2 {
                if halves[h] {
                    let at = &mut out[row + 4 * h..row + 4 * h + 4];
                    F4::load(at).add(term(h, &r)).store(at);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Source;
    use crate::mesh::grid::BRICK_CELLS;

    /// Evaluates the brick at brick coordinates `at` (all of the field's sources listed, as a
    /// brick whose bin holds them all).
    fn brick_values(field: &Field, grid: &Grid, at: [usize; 3], faces: (Face, Face)) -> (Box<BrickScratch>, Option<u8>, usize) {
        let profiles: Vec<Profile> = field.sources().iter().map(|s| s.profile()).collect();
        let support: Vec<(Vec3, Vec3)> = field.sources().iter().map(|s| s.support_bounds()).collect();
        let list: Vec<u32> = (0..field.sources().len() as u32).collect();
        let mut brick = Box::<BrickScratch>::default();
        let (group, copied) = evaluate(field, &profiles, &support, &list, grid, at.map(|b| b * BRICK_CELLS), faces, &mut brick);
        (brick, group, copied)
    }

    #[test]
    fn copied_lower_faces_equal_evaluating_them() {
        let mut field = Field::new();
        // Reaches both bricks, reaches only the lower z neighbour, a capsule, a negative source.
        field.add(Source::three_ball(Vec3::new(-0.1, -0.15, -0.3), 0.05, 1.0)).unwrap();
        field.add(Source::ball(Vec3::new(-0.1, -0.1, -0.6), 1.0, 0.2)).unwrap();
        field.add(Source::capsule(Vec3::new(-0.2, -0.4, -0.1), Vec3::new(0.0, -0.2, -0.2), 0.8, 0.15)).unwrap();
        field.add(Source::ball(Vec3::new(0.0, -0.1, -0.15), -0.3, 0.1)).unwrap();
        let grid = Grid { origin: Vec3::splat(-1.0), h: 0.05, cells: [42; 3], bricks: [6; 3] };
        let (below_z, gz, _) = brick_values(&field, &grid, [2, 2, 1], (None, None));
        let (below_y, gy, _) = brick_values(&field, &grid, [2, 1, 2], (None, None));
        assert_eq!((gz, gy), (Some(0), Some(0)));
        let (mut z, mut y, mut scratch) = ([0.0; FACE_POINTS], [0.0; FACE_POINTS], [0.0; FACE_POINTS]);
        upper_faces(&below_z.value, &mut z, &mut scratch);
        upper_faces(&below_y.value, &mut scratch, &mut y);
        assert!(z.iter().chain(&y).any(|&v| v > 0.0), "the faces carry field values");

        let (plain, _, copied) = brick_values(&field, &grid, [2, 2, 2], (None, None));
        assert_eq!(copied, 0);
        let (reused, group, copied) = brick_values(&field, &grid, [2, 2, 2], (Some((&z, 0)), Some((&y, 0))));
        assert_eq!((group, copied), (Some(0), 2));
        let bits = |b: &BrickScratch| b.value[..BRICK_POINTS].iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&reused), bits(&plain), "copied faces are bit-identical to evaluated ones");
        assert!(plain.value[..BRICK_POINTS].iter().any(|&v| v > 0.0) && plain.value[..BRICK_POINTS].iter().any(|&v| v < 0.0));

        // A face from another group's brick is not taken.
        let (_, _, copied) = brick_values(&field, &grid, [2, 2, 2], (Some((&z, 1)), Some((&y, 1))));
        assert_eq!(copied, 0);
    }

    #[test]
    fn bricks_of_several_groups_evaluate_every_point() {
        let mut field = Field::with_groups(&["a", "b"]).unwrap();
        field.add(Source::ball(Vec3::new(-0.15, -0.15, -0.15), 1.0, 0.3)).unwrap();
        field.add(Source::ball(Vec3::new(-0.05, -0.15, -0.15), 1.0, 0.3).in_group(1)).unwrap();
        let grid = Grid { origin: Vec3::splat(-1.0), h: 0.05, cells: [42; 3], bricks: [6; 3] };
        let face = [1e6; FACE_POINTS];
        let (brick, group, copied) = brick_values(&field, &grid, [2, 2, 2], (Some((&face, 0)), Some((&face, 0))));
        assert_eq!((group, copied), (None, 0));
        assert!(brick.value[..BRICK_POINTS].iter().all(|&v| v < 1e6));
    }
}
