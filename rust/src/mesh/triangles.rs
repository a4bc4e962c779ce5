//! Triangle emission: the mixed cells of a brick, a layer at a time from its inside bits,
//! each emitting its triangles from the 256-case table as indices into the brick's edge
//! vertices.

use super::brick::{bytes, low_bytes, BrickScratch, EDGE_SLOTS};
use super::buffers::PartWindow;
use super::grid::{CORNER, LAYER};
use super::tables::{case_table, EDGES, MAX_TRIANGLES};
use std::sync::OnceLock;

/// Offset in `edge_vertex` of cell edge e from 3 × the cell's lower corner.
const EDGE_SLOT: [usize; 12] = {
    let mut o = [0; 12];
    let mut e = 0;
    while e < 12 {
        o[e] = 3 * CORNER[EDGES[e].0 as usize] + e / 4;
        e += 1;
    }
    o
};

/// Per case, each triangle corner's offset in `edge_vertex` from 3 × the cell's lower
/// corner (the case table's edges mapped through [`EDGE_SLOT`]).
fn corner_slots() -> &'static [[u16; 3 * MAX_TRIANGLES]; 256] {
    static SLOTS: OnceLock<[[u16; 3 * MAX_TRIANGLES]; 256]> = OnceLock::new();
    SLOTS.get_or_init(|| {
        let table = case_table();
        std::array::from_fn(|case| std::array::from_fn(|q| EDGE_SLOT[table.tris[case][q] as usize % 12] as u16))
    })
}

/// Triangles of the brick's mixed cells, from the vertices of `make_vertices`.
pub(super) fn emit_triangles(ncell: [usize; 3], brick: &BrickScratch, out: &mut PartWindow) -> bool {
    let table = case_table();
    let slots = corner_slots();
    let point_mask = ((1u32 << (ncell[0] + 1)) - 1) as u8;
    let cell_mask = ((1u32 << ncell[0]) - 1) as u8;
    let max = out.max_triangles();
    let mut t = out.triangle_count;
    let indices = &mut out.indices[..];
    // A layer's cells at once: rows j (byte j) of layers k and k + 1, and the rows above them.
    let (points_x, cells) = (bytes(point_mask), bytes(cell_mask) & low_bytes(ncell[1]));
    for k in 0..ncell[2] {
        let (r00, r01) = (brick.layer(k), brick.layer(k + 1));
        let (r10, r11) = (r00 >> 8, r01 >> 8);
        let all = r00 & r10 & r01 & r11 & points_x;
        let any = (r00 | r10 | r01 | r11) & points_x;
        // A cell is mixed when its corner columns differ among the 4 rows, or one column is
        // all inside and the next all outside.
        let diff = all ^ any;
        let mut mixed = (diff | diff >> 1 | (all ^ all >> 1)) & cells;
        while mixed != 0 {
            let bit = mixed.trailing_zeros() as usize;
            mixed &= mixed - 1;
            let case = ((r00 >> bit) & 3 | ((r10 >> bit) & 3) << 2 | ((r01 >> bit) & 3) << 4 | ((r11 >> bit) & 3) << 6) as usize;
            let n = 3 * table.tri_count[case] as usize;
            if 3 * t + n > 3 * max {
                out.triangle_count = t;
                return false;
            }
            // Cell (i, j, k) = point bit + 64k.
            let c3 = 3 * (bit + LAYER * k);
            let corners = &slots[case];
            let at = 3 * t;
            if at + 16 <= indices.len() {
                // A fixed 8 corners (most cells have 1 or 2 triangles), then 8 more if needed:
                // no loop whose length changes from cell to cell. Entries past n are written
                // and then overwritten by the next cell (or lie past the draw range).
                let run: &mut [u32; 16] = (&mut indices[at..at + 16]).try_into().expect("16 indices");
                for q in 0..8 {
                    run[q] = brick.edge_vertex[(c3 + corners[q] as usize) & (EDGE_SLOTS - 1)];
                }
                if n > 8 {
                    for q in 8..16 {
                        run[q] = brick.edge_vertex[(c3 + corners[q] as usize) & (EDGE_SLOTS - 1)];
                    }
                }
            } else {
                for (slot, &o) in indices[at..at + n].iter_mut().zip(&corners[..n]) {
                    *slot = brick.edge_vertex[(c3 + o as usize) & (EDGE_SLOTS - 1)];
                }
            }
            t += n / 3;
        }
    }
    out.triangle_count = t;
    true
}
