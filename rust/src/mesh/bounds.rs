//! Interval bounds on F over a brick: which bricks the surface may cross (the others are
//! wholly inside or outside and are skipped), and which sources reach a brick at all.

use super::capacity::reserve_len;
use super::grid::{Grid, BRICK_CELLS};
use crate::field::lanes::F4;
use crate::field::{Field, Profile, Shape, MAX_GROUPS};
use glam::Vec3;

/// Per brick, the interval [down, up] on F summed source by source, for a field that is a
/// plain sum (one blend set); with its scratch. Sized by the grid, reused across frames.
#[derive(Debug, Clone, Default)]
pub(super) struct Bounds {
    pub(super) up: Vec<f32>,
    pub(super) down: Vec<f32>,
    /// Per axis, each brick slab's (min, max) coordinate.
    slabs: [Vec<(f32, f32)>; 3],
    /// Per axis, a source's squared nearest and farthest distance to each slab it touches.
    near_far: [Vec<(f32, f32)>; 3],
}

impl Bounds {
    /// The interval bound of [`may_cross`] for every brick at once, when F is a plain sum
    /// (one blend set): each source adds its [value at the farthest, value at the nearest]
    /// distance to every brick its support box touches. For a ball the squared distances
    /// split by axis (per slab of bricks), so the inner loop is two additions and two kernel
    /// values per brick. Sums run in source order per brick, as in `may_cross`.
    pub(super) fn scatter(&mut self, field: &Field, profiles: &[Profile], brick_range: &[[u16; 6]], grid: &Grid) {
        let [nbx, nby, nbz] = grid.bricks;
        let nb = nbx * nby * nbz;
        for v in [&mut self.up, &mut self.down] {
            v.clear();
            reserve_len(v, nb);
            v.resize(nb, 0.0);
        }
        for a in 0..3 {
            let slabs = &mut self.slabs[a];
            slabs.clear();
            reserve_len(slabs, grid.bricks[a]);
            for i in 0..grid.bricks[a] {
                let last = (i * BRICK_CELLS + BRICK_CELLS).min(grid.cells[a] as usize);
                slabs.push((grid.coord(a, i * BRICK_CELLS), grid.coord(a, last)));
            }
        }
        for (si, r) in brick_range.iter().enumerate() {
            if r[0] > r[1] {
                continue;
            }
            let (s, p) = (&field.sources()[si], &profiles[si]);
            let range = [(r[0] as usize, r[1] as usize), (r[2] as usize, r[3] as usize), (r[4] as usize, r[5] as usize)];
            match s.shape {
                Shape::Ball(c) => {
                    for a in 0..3 {
                        let nf = &mut self.near_far[a];
                        nf.clear();
                        reserve_len(nf, grid.bricks[a]);
                        for &(l, h) in &self.slabs[a][range[a].0..=range[a].1] {
                            let x = c[a];
                            let n = if x < l { l - x } else if x > h { x - h } else { 0.0 };
                            let f = if x - l > h - x { x - l } else { h - x };
                            nf.push((n * n, f * f));
                        }
                    }
                    let [nx, ny, nz] = &self.near_far;
                    for (k, &(nzk, fzk)) in nz.iter().enumerate() {
                        for (j, &(nyj, fyj)) in ny.iter().enumerate() {
                            let n_yz = nyj + nzk;
                            if n_yz >= p.r2 {
                                continue;
                            }
                            let row = nbx * (range[1].0 + j + nby * (range[2].0 + k)) + range[0].0;
                            for (i, &(nxi, fxi)) in nx.iter().enumerate() {
                                // Summed as in may_cross: x² + y² + z², in that order.
                                let near2 = nxi + nyj + nzk;
                                if near2 >= p.r2 {
                                    continue;
                                }
                                let far2 = fxi + fyj + fzk;
                                let (vn, vf) = (p.value(near2), p.value(far2));
                                let (u, d) = if vn > vf { (vn, vf) } else { (vf, vn) };
                                self.up[row + i] += u;
                                self.down[row + i] += d;
                            }
                        }
                    }
                }
                Shape::Capsule(..) => {
                    for k in range[2].0..=range[2].1 {
                        for j in range[1].0..=range[1].1 {
                            for i in range[0].0..=range[0].1 {
                                let lo = Vec3::new(self.slabs[0][i].0, self.slabs[1][j].0, self.slabs[2][k].0);
                                let hi = Vec3::new(self.slabs[0][i].1, self.slabs[1][j].1, self.slabs[2][k].1);
                                let (near2, far2) = capsule_box_distances(s.shape, lo, hi);
                                if near2 >= p.r2 {
                                    continue;
                                }
                                let (vn, vf) = (p.value(near2), p.value(far2));
                                let (u, d) = if vn > vf { (vn, vf) } else { (vf, vn) };
                                let b = i + nbx * (j + nby * k);
                                self.up[b] += u;
                                self.down[b] += d;
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Squared nearest and farthest distances from a capsule's axis to the box [lo, hi]: bounds
/// from the box centre's distance ± half the diagonal. (Balls split the distance by axis,
/// see `scatter` and `reaching`.)
#[inline(always)]
fn capsule_box_distances(capsule: Shape, lo: Vec3, hi: Vec3) -> (f32, f32) {
    let center = (lo + hi) * 0.5;
    let half_diag = (hi - lo).length() * 0.5;
    let d = (center - capsule.nearest(center)).length();
    let near = if d > half_diag { d - half_diag } else { 0.0 };
    (near * near, (d + half_diag) * (d + half_diag))
}

/// The sources of `list` whose support reaches the box [lo, hi] into `active` (see
/// [`may_cross`]); true when there is any.
///
/// Branch-free for balls: V8 compiles a scalar float choice (`if x < l …`) to a jump, which
/// mispredicts often here (sources lie on all sides of a brick); the lanes' max is one
/// instruction, and the list is compacted by index arithmetic.
pub(super) fn reaching(field: &Field, profiles: &[Profile], list: &[u32], (lo, hi): (Vec3, Vec3), active: &mut Vec<u32>) -> bool {
    active.clear();
    active.resize(list.len(), 0);
    let (lo4, hi4, zero) = (F4::new(lo.x, lo.y, lo.z, 0.0), F4::new(hi.x, hi.y, hi.z, 0.0), F4::splat(0.0));
    let mut n = 0;
    for &i in list {
        let near2 = match field.sources()[i as usize].shape {
            Shape::Ball(c) => {
                // Per axis: distance to the box (0 inside its slab); summed x² + y² + z².
                let c4 = F4::new(c.x, c.y, c.z, 0.0);
                let d = lo4.sub(c4).max(c4.sub(hi4)).max(zero);
                d.mul(d).sum()
            }
            capsule => capsule_box_distances(capsule, lo, hi).0,
        };
        active[n] = i; // n ≤ this entry's index: in bounds
        n += (near2 * (1.0 - 1e-4) < profiles[i as usize].r2) as usize;
    }
    active.truncate(n);
    n > 0
}

/// Whether the surface may cross the brick box [lo, hi]: an interval bound on F from each
/// source's nearest and farthest distance to the box. `active` receives the sources of `list`
/// that reach the box: those whose support the box's nearest point is inside (with a margin
/// far above rounding). The others add exact zeros to F and its gradient at every point of
/// the brick, so leaving them out changes nothing; only when the brick has several groups and
/// a negative source (a group's sum may then be below 0, and a group of zeros would raise the
/// max) are they all kept. `all_positive` (no negative source in the field) lets a brick stop
/// early once one group's lower bound alone is above iso: wholly inside.
pub(super) fn may_cross(field: &Field, profiles: &[Profile], list: &[u32], (lo, hi): (Vec3, Vec3), iso: f32, all_positive: bool, active: &mut Vec<u32>) -> bool {
    let mut up = [0f32; MAX_GROUPS];
    let mut down = [0f32; MAX_GROUPS];
    let mut present = 0u32;
    let mut negative = false;
    active.clear();
    // Rounding slack: the bound must never skip a brick the exact evaluation would mesh.
    let slack = 1e-4 * iso;
    for &i in list {
        let s = &field.sources()[i as usize];
        let p = &profiles[i as usize];
        let g = s.group as usize;
        present |= 1 << g;
        negative |= s.strength < 0.0;
        let (near2, far2) = match s.shape {
            Shape::Ball(c) => {
                // Per axis: distance to the box (0 inside its slab), then to its far side.
                // Comparisons, not f32::max (a libm call in WASM).
                let near = |x: f32, l: f32, h: f32| if x < l { l - x } else if x > h { x - h } else { 0.0 };
                let (nx, ny, nz) = (near(c.x, lo.x, hi.x), near(c.y, lo.y, hi.y), near(c.z, lo.z, hi.z));
                let near2 = nx * nx + ny * ny + nz * nz;
                if near2 >= p.r2 {
                    // The support misses the box: the source adds 0 everywhere in it.
                    continue;
                }
                let far = |x: f32, l: f32, h: f32| if x - l > h - x { x - l } else { h - x };
                let (fx, fy, fz) = (far(c.x, lo.x, hi.x), far(c.y, lo.y, hi.y), far(c.z, lo.z, hi.z));
                (near2, fx * fx + fy * fy + fz * fz)
            }
            capsule => capsule_box_distances(capsule, lo, hi),
        };
        if near2 * (1.0 - 1e-4) < p.r2 {
            active.push(i);
        }
        let (vn, vf) = (p.value(near2), p.value(far2));
        let (u, d) = if vn > vf { (vn, vf) } else { (vf, vn) };
        up[g] += u;
        down[g] += d;
        if all_positive && down[g] > iso + slack {
            // F ≥ this group's sum > iso everywhere in the box: wholly inside.
            return false;
        }
    }
    let (mut fmax, mut fmin) = (f32::NEG_INFINITY, f32::NEG_INFINITY);
    for &set in field.blend_sets() {
        let mut m = set & present;
        if m == 0 {
            continue;
        }
        let (mut u, mut d) = (0.0, 0.0);
        while m != 0 {
            let h = m.trailing_zeros() as usize;
            u += up[h];
            d += down[h];
            m &= m - 1;
        }
        if u > fmax {
            fmax = u;
        }
        if d > fmin {
            fmin = d;
        }
    }
    if negative && present.count_ones() > 1 {
        active.clear();
        active.extend_from_slice(list);
    }
    fmax > iso - slack && fmin <= iso + slack && !active.is_empty()
}
