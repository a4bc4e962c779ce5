//! Vertex making: one vertex per crossed edge of a brick, found a layer at a time from its
//! inside bits, or taken from the brick below through the face planes (see faces.rs); each
//! with its colour and, unless deferred to the 4-lane pass of normals.rs, its normal.

use super::brick::{bytes, low_bytes, BrickScratch, EDGE_SLOTS, VALUES};
use super::buffers::PartWindow;
use super::faces::{Faces, Lower};
use super::grid::{LAYER, SIDE, STEP};
use super::brick_sources::VertexCtx;
use super::normals::{flat_code, normal_color};
use super::slabs::{record_seams, Seams};
use glam::Vec3;

/// Interpolation parameters are kept this far from the corners so no triangle collapses.
const T_MARGIN: f32 = 1e-4;

/// One vertex per crossed edge of the brick (those of its cells), into `brick.edge_vertex`;
/// an edge on a lower face takes the vertex the neighbour below made. Rows run in z, then y
/// order and points in x order, so a lower face's slots are read before the same plane's
/// slots are overwritten with this brick's upper face.
pub(super) fn make_vertices(ctx: &VertexCtx, ncell: [usize; 3], lower: Lower, brick: &mut BrickScratch, faces: &mut Faces, seam: Seams, out: &mut PartWindow) -> bool {
    let point_mask = ((1u32 << (ncell[0] + 1)) - 1) as u8;
    let cell_mask = ((1u32 << ncell[0]) - 1) as u8;
    let (o, h) = (ctx.grid.origin, ctx.grid.h);
    // The same expression as `Grid::point` (bit-identical lattice coordinates).
    let xs: [f32; SIDE] = std::array::from_fn(|i| o.x + (ctx.g0[0] + i) as f32 * h);
    let ys: [f32; SIDE] = std::array::from_fn(|j| o.y + (ctx.g0[1] + j) as f32 * h);
    let mut maker = EdgeVertexMaker {
        ctx,
        xs,
        ys,
        color: ctx.uniform.unwrap_or(crate::field::DEFAULT_COLOR),
        base_x: lower.base[0],
        base_y: lower.base[1],
        base_z: lower.base[2],
        serial_x: lower.serial[0],
        serial_y: lower.serial[1],
        serial_z: lower.serial[2],
        own: (lower.own as u64) << 32,
        first: out.first_vertex,
        base: out.vertex_count,
        next: out.vertex_count,
        cap: out.max_vertices(),
        deferred: ctx.balls.is_some() || ctx.general.is_some(),
    };
    // Per layer k, the crossed edges of all its rows as one word per axis (row j in byte j):
    // x edges between neighbouring bits, y edges between neighbouring bytes, z edges between
    // layers; only the rows and points of the brick's cells.
    let (cells_x, points_x) = (bytes(cell_mask), bytes(point_mask));
    let (rows_in, rows_y) = (low_bytes(ncell[1] + 1), low_bytes(ncell[1]));
    let mut made = true;
    for k in 0..=ncell[2] {
        let z = o.z + (ctx.g0[2] + k) as f32 * h;
        let layer = brick.layer(k);
        let wx = (layer ^ layer >> 1) & cells_x & rows_in;
        let wy = (layer ^ layer >> 8) & points_x & rows_y;
        let wz = if k < ncell[2] { (layer ^ brick.layer(k + 1)) & points_x & rows_in } else { 0 };
        if wx != 0 && !maker.layer::<0>(wx, k, z, brick, faces, out) || wy != 0 && !maker.layer::<1>(wy, k, z, brick, faces, out) || wz != 0 && !maker.layer::<2>(wz, k, z, brick, faces, out) {
            made = false;
            break;
        }
    }
    // Also when the buffers filled up: the vertices made so far still get their normals.
    out.vertex_count = maker.next;
    brick.pend_base = maker.base;
    brick.pend_n = if maker.deferred { maker.next - maker.base } else { 0 };
    if !made {
        // Some crossed edges have no vertex: record no seam (its triangles are dropped).
        return false;
    }
    record_seams(brick, seam, ncell[2], (cells_x, points_x, rows_in, rows_y));
    true
}

/// The state of [`make_vertices`]'s walk over a brick's crossed edges: the lattice
/// coordinates, the face planes to read and write, and where the next vertex goes (plain
/// fields: WASM keeps them in locals).
struct EdgeVertexMaker<'c, 'a> {
    ctx: &'c VertexCtx<'a>,
    /// Lattice x and y of the brick's points.
    xs: [f32; SIDE],
    ys: [f32; SIDE],
    color: [f32; 3],
    /// Slot bases of the face planes normal to x, y, z (see [`Faces`]).
    base_x: usize,
    base_y: usize,
    base_z: usize,
    /// Serial a lower plane's slots must carry (0: no neighbour below there).
    serial_x: u32,
    serial_y: u32,
    serial_z: u32,
    /// This brick's serial, shifted into a slot's upper half.
    own: u64,
    /// Global number of the part's local vertex 0.
    first: u32,
    /// First vertex made by this brick.
    base: usize,
    /// The next vertex to make (the buffers' count is written back at the end) and the
    /// buffers' capacity in vertices.
    next: usize,
    cap: usize,
    /// Normals come later, 4 at a time (ball lanes).
    deferred: bool,
}

impl EdgeVertexMaker<'_, '_> {
    /// The crossed edges along AXIS from the points `bits` of layer k (bit i + 8j: point
    /// (i, j)), at lattice z. Bits run in j, then i order: a lower face's slot is read before
    /// the same slot of the upper face is written.
    ///
    /// An edge along AXIS lies in two face planes, normal to the two other axes (a, b);
    /// `ca`, `cb` are its coordinates along those normals (0: on the lower face, SIDE − 1: on
    /// the upper one) and `sa`, `sb` its slots in the two planes (see [`Faces`]: in-plane
    /// point u + 8v, plus 64 for the second in-plane axis).
    #[inline(always)]
    fn layer<const AXIS: usize>(&mut self, bits: u64, k: usize, z: f32, brick: &mut BrickScratch, faces: &mut Faces, out: &mut PartWindow) -> bool {
        let (base_a, base_b, serial_a, serial_b) = match AXIS {
            0 => (self.base_y, self.base_z, self.serial_y, self.serial_z),
            1 => (self.base_x, self.base_z, self.serial_x, self.serial_z),
            _ => (self.base_x, self.base_y, self.serial_x, self.serial_y),
        };
        let mut m = bits;
        while m != 0 {
            let bit = m.trailing_zeros() as usize;
            m &= m - 1;
            let (i, j) = (bit & (SIDE - 1), bit >> 3);
            let r = j + SIDE * k;
            let y = self.ys[j & (SIDE - 1)];
            let (ca, cb, sa, sb) = match AXIS {
                0 => (j, k, i + SIDE * k, i + SIDE * j),
                1 => (i, k, j + SIDE * k, LAYER + i + SIDE * j),
                _ => (i, j, LAYER + j + SIDE * k, LAYER + i + SIDE * k),
            };
            let mut got = u64::MAX;
            if ca == 0 && serial_a != 0 {
                let s = faces.slots[base_a + sa];
                if (s >> 32) as u32 == serial_a {
                    got = s;
                }
            }
            if got == u64::MAX && cb == 0 && serial_b != 0 {
                let s = faces.slots[base_b + sb];
                if (s >> 32) as u32 == serial_b {
                    got = s;
                }
            }
            let v = if got != u64::MAX {
                got as u32
            } else {
                match self.make::<AXIS>(i, j, k, y, z, brick, out) {
                    Some(v) => v,
                    None => return false,
                }
            };
            brick.edge_vertex[(3 * (i + SIDE * r) + AXIS) & (EDGE_SLOTS - 1)] = v;
            if ca == SIDE - 1 {
                faces.slots[base_a + sa] = self.own | v as u64;
            }
            if cb == SIDE - 1 {
                faces.slots[base_b + sb] = self.own | v as u64;
            }
        }
        true
    }

    /// Makes the vertex on the crossed edge along AXIS from point (i, j, k) at lattice y, z.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn make<const AXIS: usize>(&mut self, i: usize, j: usize, k: usize, y: f32, z: f32, brick: &mut BrickScratch, out: &mut PartWindow) -> Option<u32> {
        let v = self.next;
        if v >= self.cap {
            return None;
        }
        let pt = i + SIDE * j + LAYER * k;
        let (v0, v1) = (brick.value[pt & (VALUES - 1)], brick.value[(pt + STEP[AXIS]) & (VALUES - 1)]);
        let t = ((self.ctx.iso - v0) / (v1 - v0)).clamp(T_MARGIN, 1.0 - T_MARGIN);
        let dt = t * self.ctx.grid.h;
        let x = self.xs[i & (SIDE - 1)];
        let p = match AXIS {
            0 => [x + dt, y, z],
            1 => [x, y + dt, z],
            _ => [x, y, z + dt],
        };
        out.positions[3 * v..3 * v + 3].copy_from_slice(&p);
        if self.deferred {
            let q = (v - self.base) & (EDGE_SLOTS - 1);
            brick.pend_p[0][q] = p[0];
            brick.pend_p[1][q] = p[1];
            brick.pend_p[2][q] = p[2];
            brick.pend_f[q] = flat_code(AXIS, v1 > v0);
            out.colors[3 * v..3 * v + 3].copy_from_slice(&self.color);
        } else {
            let (n, c) = normal_color(self.ctx, Vec3::from(p), flat_code(AXIS, v1 > v0));
            out.normals[3 * v..3 * v + 3].copy_from_slice(&n);
            out.colors[3 * v..3 * v + 3].copy_from_slice(&c);
        }
        self.next = v + 1;
        Some(v as u32 + self.first)
    }
}
