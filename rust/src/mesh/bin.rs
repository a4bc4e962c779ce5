//! Binning: a counting sort of the sources into the bricks their support boxes touch, so a
//! brick loops over its own sources only (no allocation once warm).

use super::capacity::reserve_len;
use super::grid::{Grid, BRICK_CELLS};
use glam::Vec3;

/// The sources of each brick, sorted once per frame.
#[derive(Debug, Default, Clone)]
pub(super) struct Bins {
    /// Per source, the brick ranges it touches: x first, x last, y first, y last, z first,
    /// z last (inclusive; first > last: none).
    pub(super) range: Vec<[u16; 6]>,
    /// Brick b's sources are `list[start[b] .. start[b + 1]]`, in source order.
    pub(super) start: Vec<u32>,
    pub(super) list: Vec<u32>,
}

impl Bins {
    /// Sorts the sources (their support boxes `support`, in source order) into the bricks of
    /// `grid`.
    pub(super) fn sort(&mut self, support: &[(Vec3, Vec3)], grid: &Grid) {
        let [nbx, nby, nbz] = grid.bricks;
        let nb = nbx * nby * nbz;
        self.start.clear();
        reserve_len(&mut self.start, nb + 1);
        self.start.resize(nb + 1, 0);
        self.range.clear();
        let inv = 1.0 / (grid.h * BRICK_CELLS as f32);
        for &(lo, hi) in support {
            // Brick b holds points [7b, 7b + 7]: it is touched when 7b ≤ max and 7b + 7 ≥ min
            // (in cells), with a margin of one cell so shared points see the same sources.
            let r = [0, 1, 2].map(|a| {
                let n = grid.bricks[a] as f32;
                let first = (((lo[a] - grid.origin[a]) - grid.h) * inv - 1.0).ceil().clamp(0.0, n);
                let last = (((hi[a] - grid.origin[a]) + grid.h) * inv).floor().clamp(-1.0, n - 1.0);
                (first as i32, last as i32)
            });
            if r.iter().any(|&(f, l)| f > l) {
                self.range.push([1, 0, 1, 0, 1, 0]);
                continue;
            }
            self.range.push([r[0].0 as u16, r[0].1 as u16, r[1].0 as u16, r[1].1 as u16, r[2].0 as u16, r[2].1 as u16]);
            for k in r[2].0..=r[2].1 {
                for j in r[1].0..=r[1].1 {
                    let row = nbx * (j as usize + nby * k as usize);
                    for i in r[0].0..=r[0].1 {
                        self.start[row + i as usize + 1] += 1;
                    }
                }
            }
        }
        for b in 0..nb {
            self.start[b + 1] += self.start[b];
        }
        let total = self.start[nb] as usize;
        self.list.clear();
        reserve_len(&mut self.list, total);
        self.list.resize(total, 0);
        // Fill with a moving cursor per brick (start[b] is restored afterwards by a shift).
        for (si, r) in self.range.iter().enumerate() {
            if r[0] > r[1] {
                continue;
            }
            for k in r[4]..=r[5] {
                for j in r[2]..=r[3] {
                    let row = nbx * (j as usize + nby * k as usize);
                    for i in r[0]..=r[1] {
                        let b = row + i as usize;
                        let at = self.start[b] as usize;
                        self.list[at] = si as u32;
                        self.start[b] += 1;
                    }
                }
            }
        }
        // Each start now equals the next brick's original start: shift back by one.
        for b in (1..=nb).rev() {
            self.start[b] = self.start[b - 1];
        }
        self.start[0] = 0;
    }

    /// Whether some source touches brick `b`.
    #[inline(always)]
    pub(super) fn touched(&self, b: usize) -> bool {
        self.start[b + 1] != self.start[b]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_land_in_the_bricks_their_support_touches() {
        let grid = Grid { origin: Vec3::ZERO, h: 0.1, cells: [21; 3], bricks: [3; 3] };
        // Inside brick (0, 0, 0) only (with the one-cell margin); across bricks x 1–2 at y, z 2.
        let support = [(Vec3::splat(0.2), Vec3::splat(0.4)), (Vec3::new(0.9, 1.6, 1.6), Vec3::new(1.9, 1.9, 1.9)), (Vec3::splat(5.0), Vec3::splat(6.0))];
        let mut bins = Bins::default();
        bins.sort(&support, &grid);
        let at = |i: usize, j: usize, k: usize| i + 3 * (j + 3 * k);
        let sources = |b: usize| &bins.list[bins.start[b] as usize..bins.start[b + 1] as usize];
        assert_eq!(sources(at(0, 0, 0)), &[0]);
        assert_eq!(sources(at(1, 2, 2)), &[1]);
        assert_eq!(sources(at(2, 2, 2)), &[1]);
        assert_eq!(sources(at(0, 2, 2)), &[] as &[u32]);
        assert!(!bins.touched(at(1, 1, 1)));
        assert_eq!(bins.list.len(), 3, "the source outside the grid is in no brick");
        assert_eq!(bins.range[2], [1, 0, 1, 0, 1, 0]);
    }
}
