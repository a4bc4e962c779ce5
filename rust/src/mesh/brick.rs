//! The scratch of one brick (field values, inside bits, per-group sums, edge vertices, the
//! vertices waiting for their normals) and the word tricks its loops use.

use super::grid::{BRICK_POINTS, LAYER, SIDE};
use crate::field::MAX_GROUPS;

/// Size of the per-point value array (a power of two ≥ BRICK_POINTS + LAYER, the last point +
/// a step).
pub(super) const VALUES: usize = 1024;
/// Size of the per-edge arrays (a power of two ≥ 3 · BRICK_POINTS + 4 lanes of padding).
pub(super) const EDGE_SLOTS: usize = 2048;

/// Scratch of one brick: field values, inside flags, per-group accumulators, edge vertices.
///
/// The per-point arrays are fixed power-of-two sizes indexed with a mask (`& (N − 1)`, a
/// no-op for the indices used): WASM then has no bounds check in the hot loops.
#[derive(Clone)]
pub(super) struct BrickScratch {
    /// F at the 8³ points (the upper half is padding for the mask).
    pub(super) value: [f32; VALUES],
    /// Bit i of row j + 8k: point (i, j, k) is inside.
    pub(super) rows: [u8; LAYER],
    /// Per-group sums at the 8³ points when a brick has several groups.
    pub(super) acc: Vec<f32>,
    /// Vertex of each crossed edge (3 per point: x, y, z), valid for this brick's crossings.
    pub(super) edge_vertex: [u32; EDGE_SLOTS],
    /// Vertices made in this brick whose normal is still to compute (4 vertices per step at
    /// the end of the brick, see normals.rs; they are consecutive from `pend_base`):
    /// position x, y, z, and the flat-field fallback (axis · 2 + 1 when the inside corner is
    /// the upper one).
    pub(super) pend_base: usize,
    pub(super) pend_p: [[f32; EDGE_SLOTS]; 3],
    pub(super) pend_f: [u8; EDGE_SLOTS],
    pub(super) pend_n: usize,
}

impl Default for BrickScratch {
    fn default() -> Self {
        BrickScratch {
            value: [0.0; VALUES],
            rows: [0; LAYER],
            acc: vec![0.0; BRICK_POINTS * MAX_GROUPS],
            edge_vertex: [0; EDGE_SLOTS],
            pend_base: 0,
            pend_p: [[0.0; EDGE_SLOTS]; 3],
            pend_f: [0; EDGE_SLOTS],
            pend_n: 0,
        }
    }
}

impl BrickScratch {
    /// The inside bits of layer k (rows j = 0 … 7 at z = k) as one word: row j in byte j.
    #[inline(always)]
    pub(super) fn layer(&self, k: usize) -> u64 {
        let k = k & (SIDE - 1);
        u64::from_le_bytes(self.rows[SIDE * k..SIDE * k + SIDE].try_into().expect("8 rows"))
    }
}

/// Each byte of a word set to `b`.
#[inline(always)]
pub(super) fn bytes(b: u8) -> u64 {
    b as u64 * 0x0101_0101_0101_0101
}

/// The low `n` bytes of a word set (n ≤ 8).
#[inline(always)]
pub(super) fn low_bytes(n: usize) -> u64 {
    if n >= 8 {
        u64::MAX
    } else {
        (1u64 << (8 * n)) - 1
    }
}
