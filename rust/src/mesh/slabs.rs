//! Slabs of brick rows for a frame made in parts: each row's weight, the cut into slabs of
//! about equal work, the seam vertices a slab records on its first rows and their weld to the
//! slab below (see ARCHITECTURE.md, "Threads by slabs of brick rows").

use super::bin::Bins;
use super::bounds::Bounds;
use super::brick::{BrickScratch, EDGE_SLOTS};
use super::capacity::reserve_len;
use super::faces::Faces;
use super::grid::{Grid, LAYER, SIDE};
use super::PartRange;

/// Slots of a seam table: a brick face's 64 points × 2 in-plane edges (as a face plane, see
/// [`Faces`]).
const SEAM_SLOTS: usize = 2 * LAYER;

/// Work per brick row r = bj + nby · bk, into `weights`: the bricks some source touches (and,
/// with `scattered` bounds, that the bound does not skip). Counting their sources too
/// balanced no better (timed natively: the three_scene example with SKEG_PARTS=2).
pub(super) fn row_weights(bins: &Bins, bounds: &Bounds, grid: &Grid, iso: f32, scattered: bool, weights: &mut Vec<u32>) {
    let [nbx, nby, nbz] = grid.bricks;
    weights.clear();
    let slack = 1e-4 * iso;
    for r in 0..nby * nbz {
        let mut w = 0;
        for b in nbx * r..nbx * (r + 1) {
            w += (bins.touched(b) && (!scattered || bounds.up[b] > iso - slack && bounds.down[b] <= iso + slack)) as u32;
        }
        weights.push(w);
    }
}

/// Cuts the rows of `weights` into `slabs.len()` slabs of about equal weight, each at least
/// a layer of `nby` rows (the weld looks one slab down only): slab p gets rows
/// [slabs[p].0, slabs[p].1). `slabs.len()` must not exceed the number of layers.
pub(super) fn cut(weights: &[u32], nby: usize, slabs: &mut [(usize, usize)]) {
    let (n, rows) = (slabs.len(), weights.len());
    let total: u64 = weights.iter().map(|&w| w as u64).sum();
    let (mut at, mut acc) = (0, 0u64);
    for (p, slab) in slabs.iter_mut().enumerate() {
        let start = at;
        if p + 1 == n {
            at = rows;
        } else {
            let goal = total * (p as u64 + 1) / n as u64;
            while at < rows - (n - 1 - p) * nby && (at < start + nby || acc + (weights[at] as u64) / 2 < goal) {
                acc += weights[at] as u64;
                at += 1;
            }
        }
        *slab = (start, at);
    }
}

/// Where a brick records the vertices on its lower faces for the weld with the slab below
/// (see [`SlabSeam::weld`]): z face, y face.
#[derive(Default)]
pub(super) struct Seams<'a> {
    pub(super) z: Option<&'a mut [u32; SEAM_SLOTS]>,
    pub(super) y: Option<&'a mut [u32; SEAM_SLOTS]>,
}

/// What a slab above another records for the weld: the vertices it made on the lower z faces
/// of its first nby rows (one table per brick column), and on the lower y faces of its first
/// row (one per x), with the frame each table was written (slots as in [`Faces`],
/// u32::MAX: none).
#[derive(Default, Clone)]
pub(super) struct SlabSeam {
    z: Vec<[u32; SEAM_SLOTS]>,
    z_frame: Vec<u32>,
    y: Vec<[u32; SEAM_SLOTS]>,
    y_frame: Vec<u32>,
    /// Vertices and triangles made in the first nby + 1 rows (local counts): the triangles
    /// that may use the seam vertices.
    pub(super) first_layer: (usize, usize),
    /// Local vertex → the vertex it is welded to.
    remap: Vec<u32>,
}

impl SlabSeam {
    /// Sizes the tables for `nbx` × `nby` brick columns.
    pub(super) fn prepare(&mut self, nbx: usize, nby: usize) {
        if self.z.len() < nbx * nby || self.y.len() < nbx {
            for (table, stamps, n) in [(&mut self.z, &mut self.z_frame, nbx * nby), (&mut self.y, &mut self.y_frame, nbx)] {
                reserve_len(table, n);
                table.resize(n.max(table.len()), [u32::MAX; SEAM_SLOTS]);
                reserve_len(stamps, n);
                stamps.resize(n.max(stamps.len()), 0);
            }
        }
    }

    /// The tables a brick of column `zi` (x position `bi`) fills in `frame`: its lower z face;
    /// and its lower y face when `first_row` (the slab's first row, inside a layer).
    #[inline]
    pub(super) fn claim(&mut self, zi: usize, bi: usize, first_row: bool, frame: u32) -> Seams<'_> {
        self.z_frame[zi] = frame;
        self.z[zi].fill(u32::MAX);
        let mut seams = Seams { z: Some(&mut self.z[zi]), y: None };
        if first_row {
            self.y_frame[bi] = frame;
            self.y[bi].fill(u32::MAX);
            seams.y = Some(&mut self.y[bi]);
        }
        seams
    }

    /// Points this slab's first rows' triangles (in `indices`, this slab's `range`) at the
    /// vertices the slab below made on the shared edges, read from its last face planes
    /// `below`; this slab's own copies stay in the buffers, unused. `first_row`: this slab's
    /// first brick row; `frame`: this frame's stamp. Returns how many were welded.
    pub(super) fn weld(&mut self, below: &Faces, first_row: usize, frame: u32, grid: &Grid, range: PartRange, indices: &mut [u32]) -> usize {
        let [nbx, nby, _] = grid.bricks;
        let (nv, nt) = self.first_layer;
        let r0 = first_row;
        self.remap.clear();
        reserve_len(&mut self.remap, nv);
        self.remap.extend((0..nv as u32).map(|v| v + range.first_vertex as u32));
        let mut welds = 0;
        let mut weld = |mine: &[u32; SEAM_SLOTS], serial: u32, slots: &[u64], remap: &mut [u32]| {
            for (&mine, &theirs) in mine.iter().zip(slots) {
                if mine != u32::MAX && (theirs >> 32) as u32 == serial {
                    let local = (mine as usize).wrapping_sub(range.first_vertex);
                    // An edge on a column's side is in both columns' tables: count it once.
                    if local < nv && remap[local] == mine {
                        remap[local] = theirs as u32;
                        welds += 1;
                    }
                }
            }
        };
        // Lower z faces: brick (bi, bj) of the first nby rows sits on row r − nby below.
        for c in 0..nbx * nby {
            if self.z_frame.get(c) != Some(&frame) {
                continue;
            }
            let (bi, bj) = (c % nbx, c / nbx);
            let r = r0 + (bj + nby - r0 % nby) % nby;
            if let Some((serial, slots)) = below.upper_z(c, bi + nbx * (r - nby)) {
                weld(&self.z[c], serial, slots, &mut self.remap);
            }
        }
        // Lower y faces of the first row, when it does not start a layer.
        if !r0.is_multiple_of(nby) {
            for bi in 0..nbx {
                if self.y_frame.get(bi) != Some(&frame) {
                    continue;
                }
                if let Some((serial, slots)) = below.upper_y(bi, bi + nbx * (r0 - 1)) {
                    weld(&self.y[bi], serial, slots, &mut self.remap);
                }
            }
        }
        if welds > 0 {
            for i in &mut indices[3 * range.first_triangle..3 * (range.first_triangle + nt)] {
                let local = (*i as usize).wrapping_sub(range.first_vertex);
                if local < nv {
                    *i = self.remap[local];
                }
            }
        }
        welds
    }
}

/// Records the vertices `brick` made on its lower faces into `seams` (x-cell bits `cells_x`,
/// x-point bits `points_x`, row bits `rows_in` / `rows_y` as in the vertex walk; `layers`:
/// the brick's cells along z).
#[inline(always)]
pub(super) fn record_seams(brick: &BrickScratch, seams: Seams, layers: usize, (cells_x, points_x, rows_in, rows_y): (u64, u64, u64, u64)) {
    if let Some(seam) = seams.z {
        // The vertices on the lower z face (x and y edges of layer 0), for the weld with the
        // slab below (the brick below ran on another part).
        let layer = brick.layer(0);
        let wx = (layer ^ layer >> 1) & cells_x & rows_in;
        let wy = (layer ^ layer >> 8) & points_x & rows_y;
        for (axis, w) in [(0, wx), (1, wy)] {
            let mut m = w;
            while m != 0 {
                let bit = m.trailing_zeros() as usize;
                m &= m - 1;
                seam[(LAYER * axis + bit) & (SEAM_SLOTS - 1)] = brick.edge_vertex[(3 * bit + axis) & (EDGE_SLOTS - 1)];
            }
        }
    }
    if let Some(seam) = seams.y {
        // The vertices on the lower y face (row j = 0 of each layer: x edges, and z edges
        // up to the next layer), slots i + 8k and 64 + i + 8k.
        for k in 0..=layers {
            let layer = brick.layer(k);
            let wx = (layer ^ layer >> 1) & cells_x & 0xff;
            let wz = if k < layers { (layer ^ brick.layer(k + 1)) & points_x & 0xff } else { 0 };
            for (axis, w, slot) in [(0, wx, 0), (2, wz, LAYER)] {
                let mut m = w;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    seam[(slot + i + SIDE * k) & (SEAM_SLOTS - 1)] = brick.edge_vertex[(3 * (i + LAYER * k) + axis) & (EDGE_SLOTS - 1)];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_covers_every_row_once_with_at_least_a_layer_per_slab() {
        // 4 layers of 3 rows; the work sits in the last two layers.
        let weights = [0, 0, 0, 0, 0, 0, 5, 5, 5, 5, 5, 5];
        for n in 1..=4 {
            let mut slabs = vec![(0, 0); n];
            cut(&weights, 3, &mut slabs);
            assert_eq!(slabs[0].0, 0);
            assert_eq!(slabs[n - 1].1, weights.len());
            for p in 0..n {
                assert!(slabs[p].1 - slabs[p].0 >= 3, "slab {p} of {n}: {slabs:?}");
                if p > 0 {
                    assert_eq!(slabs[p].0, slabs[p - 1].1);
                }
            }
        }
        let mut two = [(0, 0); 2];
        cut(&weights, 3, &mut two);
        // Half the work (15 of 30) below the cut.
        assert_eq!(two, [(0, 9), (9, 12)]);
    }
}
