//! The sparse brick mesher (see the module comment in mesh/mod.rs).

use super::bounds::{may_cross, reaching, Bounds};
use super::eval::{evaluate, upper_faces, FACE_POINTS};
use super::faces::{Faces, Lower};
use super::lanes::F4;
use super::tables::{case_table, EDGES, MAX_TRIANGLES};
use super::buffers::{Out, MAX_PARTS};
use super::{MeshBuffers, MeshSettings, MeshStats, Resolution, MAX_CELLS_PER_AXIS};
use crate::field::{Field, Kernel, Profile, Shape, MAX_GROUPS};
use glam::Vec3;
use std::sync::OnceLock;

/// Cells per brick side.
pub(super) const B: usize = 7;
/// Points per brick side.
pub(super) const P: usize = 8;
/// Points per brick.
pub(super) const PTS: usize = P * P * P;
/// Index offset of corner c from a cell's lower corner in a brick's point array.
const CORNER: [usize; 8] = [0, 1, P, P + 1, P * P, P * P + 1, P * P + P, P * P + P + 1];
/// Index step along each axis.
const STEP: [usize; 3] = [1, P, P * P];
/// Most bricks in a grid.
pub(super) const MAX_BRICKS: usize = 1 << 21;
/// Interpolation parameters are kept this far from the corners so no triangle collapses.
const T_MARGIN: f32 = 1e-4;

/// The lattice of one polygonisation.
#[derive(Debug, Clone, Copy)]
pub(super) struct Grid {
    pub(super) origin: Vec3,
    pub(super) h: f32,
    pub(super) cells: [u32; 3],
    pub(super) bricks: [usize; 3],
}

impl Grid {
    fn point(&self, g: [usize; 3]) -> Vec3 {
        // The same expression everywhere a point's coordinate is needed (bit-identical values
        // in neighbouring bricks).
        Vec3::new(self.coord(0, g[0]), self.coord(1, g[1]), self.coord(2, g[2]))
    }

    #[inline(always)]
    pub(super) fn coord(&self, axis: usize, g: usize) -> f32 {
        self.origin[axis] + g as f32 * self.h
    }
}

/// Scratch of one brick: field values, inside flags, per-group accumulators, edge vertices.
///
/// The per-point arrays are fixed power-of-two sizes indexed with a mask (`& (N − 1)`, a
/// no-op for the indices used): WASM then has no bounds check in the hot loops.
#[derive(Clone)]
pub(super) struct BrickScratch {
    /// F at the 8³ points (the upper half is padding for the mask).
    pub(super) value: [f32; VALUES],
    /// Bit i of row j + 8k: point (i, j, k) is inside.
    rows: [u8; P * P],
    /// Per-group sums at the 8³ points when a brick has several groups.
    pub(super) acc: Vec<f32>,
    /// Vertex of each crossed edge (3 per point: x, y, z), valid for this brick's crossings.
    edge_vertex: [u32; SLOTS3],
    /// Vertices made in this brick whose normal is still to compute (the ball-lanes path,
    /// 4 vertices per step at the end of the brick; they are consecutive from `pend_base`):
    /// position x, y, z, and the flat-field fallback (axis · 2 + 1 when the inside corner is
    /// the upper one).
    pend_base: usize,
    pend_p: [[f32; SLOTS3]; 3],
    pend_f: [u8; SLOTS3],
    pend_n: usize,
}

/// Size of the per-point value array (a power of two ≥ PTS + P², the last point + a step).
pub(super) const VALUES: usize = 1024;
/// Size of the per-edge arrays (a power of two ≥ 3 · PTS + 4 lanes of padding).
const SLOTS3: usize = 2048;

impl Default for BrickScratch {
    fn default() -> Self {
        BrickScratch {
            value: [0.0; VALUES],
            rows: [0; P * P],
            acc: vec![0.0; PTS * MAX_GROUPS],
            edge_vertex: [0; SLOTS3],
            pend_base: 0,
            pend_p: [[0.0; SLOTS3]; 3],
            pend_f: [0; SLOTS3],
            pend_n: 0,
        }
    }
}

impl BrickScratch {
    /// The inside bits of layer k (rows j = 0 … 7 at z = k) as one word: row j in byte j.
    #[inline(always)]
    fn layer(&self, k: usize) -> u64 {
        let k = k & (P - 1);
        u64::from_le_bytes(self.rows[P * k..P * k + P].try_into().expect("8 rows"))
    }
}

/// Each byte of a word set to `b`.
#[inline(always)]
fn bytes(b: u8) -> u64 {
    b as u64 * 0x0101_0101_0101_0101
}

/// The low `n` bytes of a word set (n ≤ 8).
#[inline(always)]
fn low_bytes(n: usize) -> u64 {
    if n >= 8 {
        u64::MAX
    } else {
        (1u64 << (8 * n)) - 1
    }
}

/// The polygoniser and its reusable scratch. Create once, call [`Mesher::polygonize`] every
/// frame: after the first calls have sized the scratch, it allocates nothing. Cloning copies
/// the scratch (a fresh `Mesher::new()` is as good).
///
/// A frame can also be made in parts on several threads: [`Mesher::begin`] plans it and cuts
/// the grid into slabs of brick rows, [`Mesher::jobs`] hands out one job per slab (each
/// writes its own range of the buffers), [`Mesher::finish`] welds the vertices where slabs
/// meet and sums the statistics. The mesh is the same as one `polygonize` makes, up to the
/// order of vertices and triangles.
#[derive(Default, Clone)]
pub struct Mesher {
    shared: Shared,
    parts: Vec<Part>,
}

/// What every part reads: per-source data, the bins, the bounds and the plan of the frame.
#[derive(Default, Clone)]
struct Shared {
    profiles: Vec<Profile>,
    colors: Vec<[f32; 3]>,
    support: Vec<(Vec3, Vec3)>,
    brick_range: Vec<[u16; 6]>,
    brick_start: Vec<u32>,
    brick_list: Vec<u32>,
    /// Interval bounds of all bricks at once (one blend set).
    bounds: Bounds,
    plan: Option<Plan>,
    /// Work per brick row (the weights that cut the slabs).
    row_weight: Vec<u32>,
}

/// One frame's lattice and settings.
#[derive(Clone, Copy)]
struct Plan {
    grid: Grid,
    iso: f32,
    /// One blend set: the bounds were scattered for all bricks at once.
    scattered: bool,
    all_positive: bool,
    stats: MeshStats,
}

/// The scratch of one slab of brick rows (one per thread).
#[derive(Default, Clone)]
struct Part {
    /// Brick rows [first, end), row r = bj + nby · bk (at least a layer's worth, nby rows).
    rows: (usize, usize),
    /// The current brick's sources that reach it (see [`may_cross`]).
    active: Vec<u32>,
    faces: Faces,
    brick: Option<Box<BrickScratch>>,
    /// Ball sources of the current brick as structure-of-arrays lanes (see [`BallLanes`]).
    lanes: Vec<[F4; LANE_FIELDS]>,
    /// The current brick's sources as lanes for the general normal path (see [`SourceLane`]).
    general: Vec<SourceLane>,
    /// F on the upper faces of evaluated one-group bricks, for the bricks above (see
    /// [`evaluate`]).
    values_up: FaceValues,
    /// Vertices this part made on the lower z faces of its first nby rows (one per brick
    /// column), and on the lower y faces of its first row (one per x), for the weld with the
    /// slab below (slots as in [`Faces`], u32::MAX: none); `*_frame`: the frame each was
    /// written.
    seam: Vec<[u32; 2 * P * P]>,
    seam_frame: Vec<u32>,
    seam_y: Vec<[u32; 2 * P * P]>,
    seam_y_frame: Vec<u32>,
    /// Vertices and triangles made in the first nby + 1 rows (local counts): the triangles
    /// that may use the seam vertices.
    first_layer: (usize, usize),
    /// The last run's counts and whether it ran out of room.
    made: (usize, usize, bool),
    stats: MeshStats,
    remap: Vec<u32>,
}

/// One slab of a frame made in parts, ready to run on any thread ([`Job::run`]).
pub struct Job<'a> {
    shared: &'a Shared,
    field: &'a Field,
    part: &'a mut Part,
    out: Out<'a>,
    seam: bool,
}

impl Job<'_> {
    /// Meshes the slab into its range of the buffers.
    pub fn run(mut self) {
        let made = self.part.run(self.shared, self.field, self.seam, &mut self.out);
        self.part.made = (self.out.vertex_count, self.out.triangle_count, !made);
    }
}

/// F on the upper z faces of the last layer of bricks (one per brick column) and the upper
/// y faces of the last row (one per x), each with the brick that wrote it, the frame and the
/// brick's group: a brick takes a face only from its neighbour below, evaluated this frame.
#[derive(Default, Clone)]
struct FaceValues {
    z: Vec<[f32; FACE_POINTS]>,
    z_owner: Vec<(u32, u32, u8)>,
    y: Vec<[f32; FACE_POINTS]>,
    y_owner: Vec<(u32, u32, u8)>,
    frame: u32,
}

impl FaceValues {
    fn begin(&mut self, bricks: [usize; 3]) {
        let (nz, ny) = (bricks[0] * bricks[1], bricks[0]);
        if self.z.len() < nz {
            grow(&mut self.z, nz);
            self.z.resize(nz, [0.0; FACE_POINTS]);
            grow(&mut self.z_owner, nz);
            self.z_owner.resize(nz, (u32::MAX, 0, 0));
        }
        if self.y.len() < ny {
            grow(&mut self.y, ny);
            self.y.resize(ny, [0.0; FACE_POINTS]);
            grow(&mut self.y_owner, ny);
            self.y_owner.resize(ny, (u32::MAX, 0, 0));
        }
        self.frame = self.frame.wrapping_add(1);
        if self.frame == 0 {
            // Frames would repeat: forget every stamp (frame 0 is never used).
            self.z_owner.fill((u32::MAX, 0, 0));
            self.y_owner.fill((u32::MAX, 0, 0));
            self.frame = 1;
        }
    }
}

impl std::fmt::Debug for Mesher {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesher").field("sources", &self.shared.profiles.len()).field("parts", &self.parts.iter().map(|p| p.rows).collect::<Vec<_>>()).finish()
    }
}

impl Mesher {
    pub fn new() -> Mesher {
        Mesher::default()
    }

    /// Polygonises `field` into `out` (reset first), on this thread.
    ///
    /// # Errors
    /// Invalid settings, or a grid larger than [`MAX_CELLS_PER_AXIS`] along an axis (use a
    /// larger cell size). `out` is then empty.
    pub fn polygonize(&mut self, field: &Field, settings: &MeshSettings, out: &mut MeshBuffers) -> Result<MeshStats, String> {
        self.begin(field, settings, out, 1)?;
        for job in self.jobs(field, out) {
            job.run();
        }
        Ok(self.finish(out))
    }

    /// Plans a frame to be made in up to `parts` (1 ..= [`MAX_PARTS`]) slabs: resets `out`,
    /// derives the grid, bins the sources, bounds the bricks and cuts the brick rows (in z,
    /// then y order; at least a layer of rows each) into slabs of about equal work. Returns
    /// the number of slabs (fewer when the grid has fewer layers; 0 when there is nothing to
    /// mesh). Then run every one of [`Mesher::jobs`] and call [`Mesher::finish`], with the
    /// same field and buffers.
    ///
    /// # Errors
    /// As [`Mesher::polygonize`]; `out` is then empty.
    pub fn begin(&mut self, field: &Field, settings: &MeshSettings, out: &mut MeshBuffers, parts: usize) -> Result<usize, String> {
        out.reset();
        let sh = &mut self.shared;
        sh.plan = None;
        settings.validate()?;
        sh.prepare(field);
        let Some(grid) = sh.grid(field, settings)? else {
            return Ok(0);
        };
        let stats = MeshStats { cells: grid.cells, cell_size: grid.h, bricks: grid.bricks.iter().product(), ..MeshStats::default() };
        sh.bin(&grid);
        let scattered = field.blend_sets().len() == 1;
        if scattered {
            // With one blend set, F is a plain sum: the bound is computed for all bricks at
            // once, source by source (cheaper than brick by brick).
            sh.bounds.scatter(field, &sh.profiles, &sh.brick_range, &grid);
        }
        let iso = settings.iso;
        sh.plan = Some(Plan { grid, iso, scattered, all_positive: field.sources().iter().all(|s| s.strength > 0.0), stats });
        // Slabs of about equal weight: the bricks some source touches (and, with scattered
        // bounds, that the bound does not skip). Counting their sources too balanced no
        // better (timed natively: the three_scene example with SKEG_PARTS=2).
        let [nbx, nby, nbz] = grid.bricks;
        let n = parts.clamp(1, MAX_PARTS).min(nbz);
        sh.row_weight.clear();
        let slack = 1e-4 * iso;
        let rows = nby * nbz;
        for r in 0..rows {
            let mut w = 0;
            for b in nbx * r..nbx * (r + 1) {
                let touched = sh.brick_start[b + 1] != sh.brick_start[b];
                w += (touched && (!scattered || sh.bounds.up[b] > iso - slack && sh.bounds.down[b] <= iso + slack)) as u32;
            }
            sh.row_weight.push(w);
        }
        if self.parts.len() < n {
            self.parts.resize_with(n, Part::default);
        }
        let total: u64 = sh.row_weight.iter().map(|&w| w as u64).sum();
        let (mut at, mut acc) = (0, 0u64);
        for p in 0..n {
            let start = at;
            if p + 1 == n {
                at = rows;
            } else {
                // At least a layer of rows in each slab (the weld looks one slab down only).
                let goal = total * (p as u64 + 1) / n as u64;
                while at < rows - (n - 1 - p) * nby && (at < start + nby || acc + (sh.row_weight[at] as u64) / 2 < goal) {
                    acc += sh.row_weight[at] as u64;
                    at += 1;
                }
            }
            self.parts[p].rows = (start, at);
        }
        out.reset_parts(n);
        Ok(n)
    }

    /// The slabs planned by [`Mesher::begin`], one job each (run them on any threads, each
    /// once). Empty when there is nothing to mesh.
    pub fn jobs<'a>(&'a mut self, field: &'a Field, out: &'a mut MeshBuffers) -> impl Iterator<Item = Job<'a>> {
        let n = if self.shared.plan.is_some() { out.part_count() } else { 0 };
        let shared = &self.shared;
        self.parts.iter_mut().zip(out.windows()).take(n).enumerate().map(move |(p, (part, out))| Job { shared, field, part, out, seam: p > 0 })
    }

    /// Ends a frame made by [`Mesher::begin`] and its jobs: welds each slab's first rows'
    /// vertices to the ones the slab below made on the same edges, records the counts in
    /// `out` and returns the statistics.
    pub fn finish(&mut self, out: &mut MeshBuffers) -> MeshStats {
        let Some(plan) = self.shared.plan else {
            return MeshStats::default();
        };
        let n = out.part_count();
        let mut stats = plan.stats;
        for p in 0..n {
            let part = &self.parts[p];
            let (v, t, overflow) = part.made;
            out.set_made(p, v, t, overflow);
            stats.bricks_touched += part.stats.bricks_touched;
            stats.bricks_evaluated += part.stats.bricks_evaluated;
            stats.faces_copied += part.stats.faces_copied;
        }
        for p in 1..n {
            stats.seam_welds += self.weld(p, &plan.grid, out);
        }
        stats.vertices = out.vertex_count();
        stats.triangles = out.triangle_count();
        stats.overflow = out.overflow();
        stats
    }

    /// Points part p's first rows' triangles at the vertices part p − 1 made on the shared
    /// edges (its own copies stay in the buffers, unused). Returns how many were welded.
    fn weld(&mut self, p: usize, grid: &Grid, out: &mut MeshBuffers) -> usize {
        let [nbx, nby, _] = grid.bricks;
        let (below, above) = self.parts.split_at_mut(p);
        let (below, part) = (&below[p - 1], &mut above[0]);
        let range = out.part(p);
        let (nv, nt) = part.first_layer;
        let (r0, frame) = (part.rows.0, part.values_up.frame);
        part.remap.clear();
        grow(&mut part.remap, nv);
        part.remap.extend((0..nv as u32).map(|v| v + range.first_vertex as u32));
        let mut welds = 0;
        let mut weld = |mine: &[u32; 2 * P * P], serial: u32, slots: &[u64], remap: &mut [u32]| {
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
            if part.seam_frame.get(c) != Some(&frame) {
                continue;
            }
            let (bi, bj) = (c % nbx, c / nbx);
            let r = r0 + (bj + nby - r0 % nby) % nby;
            if let Some((serial, slots)) = below.faces.upper_z(c, bi + nbx * (r - nby)) {
                weld(&part.seam[c], serial, slots, &mut part.remap);
            }
        }
        // Lower y faces of the first row, when it does not start a layer.
        if r0 % nby != 0 {
            for bi in 0..nbx {
                if part.seam_y_frame.get(bi) != Some(&frame) {
                    continue;
                }
                if let Some((serial, slots)) = below.faces.upper_y(bi, bi + nbx * (r0 - 1)) {
                    weld(&part.seam_y[bi], serial, slots, &mut part.remap);
                }
            }
        }
        if welds > 0 {
            for i in &mut out.indices[3 * range.first_triangle..3 * (range.first_triangle + nt)] {
                let local = (*i as usize).wrapping_sub(range.first_vertex);
                if local < nv {
                    *i = part.remap[local];
                }
            }
        }
        welds
    }
}

impl Part {
    /// Meshes this part's brick rows into `out`. False when the buffers filled up.
    fn run(&mut self, shared: &Shared, field: &Field, seam: bool, out: &mut Out) -> bool {
        let plan = shared.plan.as_ref().expect("a planned frame");
        let grid = plan.grid;
        let iso = plan.iso;
        let slack = 1e-4 * iso;
        self.faces.begin(grid.bricks);
        self.values_up.begin(grid.bricks);
        self.stats = MeshStats::default();
        let frame = self.values_up.frame;
        let mut brick = self.brick.take().unwrap_or_default();
        let [nbx, nby, _] = grid.bricks;
        if seam && (self.seam.len() < nbx * nby || self.seam_y.len() < nbx) {
            for (table, stamps, n) in [(&mut self.seam, &mut self.seam_frame, nbx * nby), (&mut self.seam_y, &mut self.seam_y_frame, nbx)] {
                grow(table, n);
                table.resize(n.max(table.len()), [u32::MAX; 2 * P * P]);
                grow(stamps, n);
                stamps.resize(n.max(stamps.len()), 0);
            }
        }
        let (r0, r1) = self.rows;
        let mut made = true;
        let mut first_done = false;
        'all: for r in r0..r1 {
            let (bj, bk) = (r % nby, r / nby);
            for bi in 0..nbx {
                let b = bi + nbx * (bj + nby * bk);
                let (s0, s1) = (shared.brick_start[b] as usize, shared.brick_start[b + 1] as usize);
                if s0 == s1 {
                    continue;
                }
                self.stats.bricks_touched += 1;
                let g0 = [bi * B, bj * B, bk * B];
                let ncell = [0, 1, 2].map(|a| B.min(grid.cells[a] as usize - g0[a]));
                let lo = grid.point(g0);
                let hi = grid.point([g0[0] + ncell[0], g0[1] + ncell[1], g0[2] + ncell[2]]);
                let list = &shared.brick_list[s0..s1];
                let crosses = if plan.scattered {
                    shared.bounds.up[b] > iso - slack && shared.bounds.down[b] <= iso + slack && reaching(field, &shared.profiles, list, (lo, hi), &mut self.active)
                } else {
                    may_cross(field, &shared.profiles, list, (lo, hi), iso, plan.all_positive, &mut self.active)
                };
                if !crosses {
                    continue;
                }
                let list = &self.active[..];
                self.stats.bricks_evaluated += 1;
                let (zi, yi) = (bi + nbx * bj, bi);
                let up = &mut self.values_up;
                let below = |owner: (u32, u32, u8), face, nb: usize| (owner.0 == nb as u32 && owner.1 == frame).then_some((face, owner.2));
                let below_z = if bk > 0 { below(up.z_owner[zi], &up.z[zi], b - nbx * nby) } else { None };
                let below_y = if bj > 0 { below(up.y_owner[yi], &up.y[yi], b - nbx) } else { None };
                let (group, copied) = evaluate(field, &shared.profiles, &shared.support, list, &grid, g0, (below_z, below_y), &mut brick);
                self.stats.faces_copied += copied;
                if let Some(g) = group {
                    upper_faces(&brick.value, &mut up.z[zi], &mut up.y[yi]);
                    up.z_owner[zi] = (b as u32, frame, g);
                    up.y_owner[yi] = (b as u32, frame, g);
                }
                let at = Brick { index: b, pos: [bi, bj, bk], g0, ncell };
                // The first nby rows of a slab above another record their lower faces
                // for the weld (z: all of them; y: the first row, inside a layer).
                let mut seams = Seams::default();
                if seam && r < r0 + nby {
                    self.seam_frame[zi] = frame;
                    self.seam[zi].fill(u32::MAX);
                    seams.z = Some(&mut self.seam[zi]);
                    if r == r0 && bj > 0 {
                        self.seam_y_frame[bi] = frame;
                        self.seam_y[bi].fill(u32::MAX);
                        seams.y = Some(&mut self.seam_y[bi]);
                    }
                }
                if !march(field, &shared.profiles, &shared.colors, list, &grid, at, iso, &mut brick, (&mut self.lanes, &mut self.general), &mut self.faces, seams, out) {
                    made = false;
                    break 'all;
                }
            }
            // Seam vertices are used up to row r0 + nby: the first row of the next layer
            // takes some through its lower y face (from row r0 + nby − 1, whose lower z face
            // is a seam) and its lower z face (from row r0, whose lower y face is one).
            if r == r0 + nby {
                self.first_layer = (out.vertex_count, out.triangle_count);
                first_done = true;
            }
        }
        if !first_done {
            // A slab cut short (full buffers) or of just a layer of rows.
            self.first_layer = (out.vertex_count, out.triangle_count);
        }
        self.brick = Some(brick);
        made
    }
}

impl Shared {
    fn prepare(&mut self, field: &Field) {
        self.profiles.clear();
        self.support.clear();
        self.colors.clear();
        for (i, s) in field.sources().iter().enumerate() {
            self.profiles.push(s.profile());
            self.support.push(s.support_bounds());
            self.colors.push(field.source_color(i));
        }
    }

    fn grid(&self, field: &Field, settings: &MeshSettings) -> Result<Option<Grid>, String> {
        let (lo, hi, fixed) = match settings.bounds {
            Some((lo, hi)) => (lo, hi, true),
            None => {
                let mut b: Option<(Vec3, Vec3)> = None;
                for (s, &(lo, hi)) in field.sources().iter().zip(&self.support) {
                    if s.strength > 0.0 {
                        b = Some(b.map_or((lo, hi), |(a, c)| (a.min(lo), c.max(hi))));
                    }
                }
                let Some((lo, hi)) = b else { return Ok(None) };
                (lo, hi, false)
            }
        };
        let extent = hi - lo;
        let (h, origin, top) = match settings.resolution {
            Resolution::Cells(n) => {
                let h = extent.max_element() / n as f32;
                if fixed {
                    (h, lo, hi)
                } else {
                    (h, lo - Vec3::splat(h), hi + Vec3::splat(h))
                }
            }
            Resolution::CellSize(h) => {
                if fixed {
                    (h, lo, hi)
                } else {
                    // Anchor the lattice at multiples of h, padded by a cell.
                    ((h), ((lo / h).floor() - Vec3::ONE) * h, ((hi / h).ceil() + Vec3::ONE) * h)
                }
            }
        };
        let mut cells = [0u32; 3];
        for a in 0..3 {
            let n = ((top[a] - origin[a]) / h).round().max(1.0);
            if n > MAX_CELLS_PER_AXIS as f32 {
                return Err(format!(
                    "the grid would need {n} cells along {} (at most {MAX_CELLS_PER_AXIS}); use a larger cell size or a smaller resolution",
                    ["x", "y", "z"][a]
                ));
            }
            cells[a] = n as u32;
        }
        let bricks = cells.map(|c| (c as usize).div_ceil(B));
        if bricks.iter().product::<usize>() > MAX_BRICKS {
            return Err(format!("the grid {}×{}×{} is too large; use a larger cell size", cells[0], cells[1], cells[2]));
        }
        Ok(Some(Grid { origin, h, cells, bricks }))
    }

    /// Counting sort of the sources into the bricks their support boxes touch.
    fn bin(&mut self, grid: &Grid) {
        let [nbx, nby, nbz] = grid.bricks;
        let nb = nbx * nby * nbz;
        self.brick_start.clear();
        grow(&mut self.brick_start, nb + 1);
        self.brick_start.resize(nb + 1, 0);
        self.brick_range.clear();
        let inv = 1.0 / (grid.h * B as f32);
        for &(lo, hi) in &self.support {
            // Brick b holds points [7b, 7b + 7]: it is touched when 7b ≤ max and 7b + 7 ≥ min
            // (in cells), with a margin of one cell so shared points see the same sources.
            let r = [0, 1, 2].map(|a| {
                let n = grid.bricks[a] as f32;
                let first = (((lo[a] - grid.origin[a]) - grid.h) * inv - 1.0).ceil().clamp(0.0, n);
                let last = (((hi[a] - grid.origin[a]) + grid.h) * inv).floor().clamp(-1.0, n - 1.0);
                (first as i32, last as i32)
            });
            if r.iter().any(|&(f, l)| f > l) {
                self.brick_range.push([1, 0, 1, 0, 1, 0]);
                continue;
            }
            self.brick_range.push([r[0].0 as u16, r[0].1 as u16, r[1].0 as u16, r[1].1 as u16, r[2].0 as u16, r[2].1 as u16]);
            for k in r[2].0..=r[2].1 {
                for j in r[1].0..=r[1].1 {
                    let row = nbx * (j as usize + nby * k as usize);
                    for i in r[0].0..=r[0].1 {
                        self.brick_start[row + i as usize + 1] += 1;
                    }
                }
            }
        }
        for b in 0..nb {
            self.brick_start[b + 1] += self.brick_start[b];
        }
        let total = self.brick_start[nb] as usize;
        self.brick_list.clear();
        grow(&mut self.brick_list, total);
        self.brick_list.resize(total, 0);
        // Fill with a moving cursor per brick (brick_start[b] is restored afterwards by a shift).
        for (si, r) in self.brick_range.iter().enumerate() {
            if r[0] > r[1] {
                continue;
            }
            for k in r[4]..=r[5] {
                for j in r[2]..=r[3] {
                    let row = nbx * (j as usize + nby * k as usize);
                    for i in r[0]..=r[1] {
                        let b = row + i as usize;
                        let at = self.brick_start[b] as usize;
                        self.brick_list[at] = si as u32;
                        self.brick_start[b] += 1;
                    }
                }
            }
        }
        // Each start now equals the next brick's original start: shift back by one.
        for b in (1..=nb).rev() {
            self.brick_start[b] = self.brick_start[b - 1];
        }
        self.brick_start[0] = 0;
    }
}

/// Reserves room for `n` items with 50 % headroom, so a body that moves a little from frame
/// to frame does not reallocate.
pub(super) fn grow<T>(v: &mut Vec<T>, n: usize) {
    if v.capacity() < n {
        v.reserve_exact(n + n / 2 - v.len());
    }
}

/// Where a brick is: index, position in the brick grid, first point, cells per axis.
#[derive(Clone, Copy)]
struct Brick {
    index: usize,
    pos: [usize; 3],
    g0: [usize; 3],
    ncell: [usize; 3],
}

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

/// Meshes the brick's cells: first one vertex per crossed edge (taken from a lower
/// neighbour's face where that brick made it), then the triangles of each mixed cell from
/// the table. False when the buffers are full (the brick's triangles are then dropped whole,
/// so the output stays a valid mesh).
#[allow(clippy::too_many_arguments)]
fn march(field: &Field, profiles: &[Profile], colors: &[[f32; 3]], list: &[u32], grid: &Grid, at: Brick, iso: f32, brick: &mut BrickScratch, (lanes, general): (&mut Vec<[F4; LANE_FIELDS]>, &mut Vec<SourceLane>), faces: &mut Faces, seam: Seams, out: &mut Out) -> bool {
    let isos = F4::splat(iso);
    let mut count = 0u32;
    for r in 0..P * P {
        let lo = F4::load(&brick.value[P * r..]).gt_mask(isos);
        let hi = F4::load(&brick.value[P * r + 4..]).gt_mask(isos);
        let bits = (lo | hi << 4) as u8;
        brick.rows[r] = bits;
        count += bits.count_ones();
    }
    if count == 0 || count == PTS as u32 {
        return true;
    }
    let first = colors[list[0] as usize];
    let uniform = list.iter().all(|&i| colors[i as usize] == first).then_some(first);
    let mut present = 0u32;
    for &i in list {
        present |= 1 << field.sources()[i as usize].group;
    }
    let balls = if present.count_ones() == 1 && uniform.is_some() { BallLanes::new(field, profiles, list, lanes) } else { None };
    let ctx = VertexCtx { field, profiles, colors, list, grid, g0: at.g0, iso, single: true, uniform, slots: SlotMap::default(), balls, general: None };
    if ctx.balls.is_none() {
        return march_general(ctx, present, at, brick, general, faces, seam, out);
    }
    let lower = Lower::claim(faces, at.index, at.pos, grid.bricks);
    let made = make_vertices(&ctx, at.ncell, lower, brick, faces, seam, out);
    flush(&ctx, brick, out);
    made && emit(at.ncell, brick, out)
}

/// [`march`] for the bricks that are not balls of one kernel, group and colour (capsules,
/// several groups or colours): normals and colours 4 vertices per step over the sources
/// ([`flush_general`]), or vertex by vertex past [`SLOTS`] groups. Out of line, so that the
/// common ball path keeps its own compact code.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn march_general<'a>(mut ctx: VertexCtx<'a>, present: u32, at: Brick, brick: &mut BrickScratch, general: &'a mut Vec<SourceLane>, faces: &mut Faces, seam: Seams, out: &mut Out) -> bool {
    if present.count_ones() > 1 {
        ctx.single = false;
        ctx.slots = SlotMap::new(ctx.field, present);
    }
    if ctx.single || ctx.slots.n > 0 {
        ctx.general = Some(SourceLane::fill(&ctx, general));
    }
    let lower = Lower::claim(faces, at.index, at.pos, ctx.grid.bricks);
    let made = make_vertices(&ctx, at.ncell, lower, brick, faces, seam, out);
    flush(&ctx, brick, out);
    made && emit(at.ncell, brick, out)
}

/// One vertex per crossed edge of the brick (those of its cells), into `brick.edge_vertex`;
/// an edge on a lower face takes the vertex the neighbour below made. Rows run in z, then y
/// order and points in x order, so a lower face's slots are read before the same plane's
/// slots are overwritten with this brick's upper face.
fn make_vertices(ctx: &VertexCtx, ncell: [usize; 3], lower: Lower, brick: &mut BrickScratch, faces: &mut Faces, seam: Seams, out: &mut Out) -> bool {
    let point_mask = ((1u32 << (ncell[0] + 1)) - 1) as u8;
    let cell_mask = ((1u32 << ncell[0]) - 1) as u8;
    let (o, h) = (ctx.grid.origin, ctx.grid.h);
    // The same expression as `Grid::point` (bit-identical lattice coordinates).
    let xs: [f32; P] = std::array::from_fn(|i| o.x + (ctx.g0[0] + i) as f32 * h);
    let ys: [f32; P] = std::array::from_fn(|j| o.y + (ctx.g0[1] + j) as f32 * h);
    let mut maker = Maker {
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
    if let Some(seam) = seam.z {
        // The vertices on the lower z face (x and y edges of layer 0), for the weld with the
        // slab below (the brick below ran on another part: see [`Mesher::finish`]).
        let layer = brick.layer(0);
        let wx = (layer ^ layer >> 1) & cells_x & rows_in;
        let wy = (layer ^ layer >> 8) & points_x & rows_y;
        for (axis, w) in [(0, wx), (1, wy)] {
            let mut m = w;
            while m != 0 {
                let bit = m.trailing_zeros() as usize;
                m &= m - 1;
                seam[(P * P * axis + bit) & (2 * P * P - 1)] = brick.edge_vertex[(3 * bit + axis) & (SLOTS3 - 1)];
            }
        }
    }
    if let Some(seam) = seam.y {
        // The vertices on the lower y face (row j = 0 of each layer: x edges, and z edges
        // up to the next layer), slots i + 8k and 64 + i + 8k.
        for k in 0..=ncell[2] {
            let layer = brick.layer(k);
            let wx = (layer ^ layer >> 1) & cells_x & 0xff;
            let wz = if k < ncell[2] { (layer ^ brick.layer(k + 1)) & points_x & 0xff } else { 0 };
            for (axis, w, slot) in [(0, wx, 0), (2, wz, P * P)] {
                let mut m = w;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    seam[(slot + i + P * k) & (2 * P * P - 1)] = brick.edge_vertex[(3 * (i + P * P * k) + axis) & (SLOTS3 - 1)];
                }
            }
        }
    }
    true
}

/// Where a brick records the vertices on its lower faces for the weld with the slab below
/// (see [`Mesher::finish`]): z face, y face.
#[derive(Default)]
struct Seams<'a> {
    z: Option<&'a mut [u32; 2 * P * P]>,
    y: Option<&'a mut [u32; 2 * P * P]>,
}

/// What `make_vertices` needs per crossed edge (plain fields: WASM keeps them in locals).
struct Maker<'c, 'a> {
    ctx: &'c VertexCtx<'a>,
    /// Lattice x and y of the brick's points.
    xs: [f32; P],
    ys: [f32; P],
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

impl Maker<'_, '_> {
    /// The crossed edges along AXIS from the points `bits` of layer k (bit i + 8j: point
    /// (i, j)), at lattice z. Bits run in j, then i order: a lower face's slot is read before
    /// the same slot of the upper face is written.
    ///
    /// An edge along AXIS lies in two face planes, normal to the two other axes (a, b);
    /// `ca`, `cb` are its coordinates along those normals (0: on the lower face, P − 1: on
    /// the upper one) and `sa`, `sb` its slots in the two planes (see [`Faces`]: in-plane
    /// point u + 8v, plus 64 for the second in-plane axis).
    #[inline(always)]
    fn layer<const AXIS: usize>(&mut self, bits: u64, k: usize, z: f32, brick: &mut BrickScratch, faces: &mut Faces, out: &mut Out) -> bool {
        let (base_a, base_b, serial_a, serial_b) = match AXIS {
            0 => (self.base_y, self.base_z, self.serial_y, self.serial_z),
            1 => (self.base_x, self.base_z, self.serial_x, self.serial_z),
            _ => (self.base_x, self.base_y, self.serial_x, self.serial_y),
        };
        let mut m = bits;
        while m != 0 {
            let bit = m.trailing_zeros() as usize;
            m &= m - 1;
            let (i, j) = (bit & (P - 1), bit >> 3);
            let r = j + P * k;
            let y = self.ys[j & (P - 1)];
            let (ca, cb, sa, sb) = match AXIS {
                0 => (j, k, i + P * k, i + P * j),
                1 => (i, k, j + P * k, P * P + i + P * j),
                _ => (i, j, P * P + j + P * k, P * P + i + P * k),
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
            brick.edge_vertex[(3 * (i + P * r) + AXIS) & (SLOTS3 - 1)] = v;
            if ca == P - 1 {
                faces.slots[base_a + sa] = self.own | v as u64;
            }
            if cb == P - 1 {
                faces.slots[base_b + sb] = self.own | v as u64;
            }
        }
        true
    }

    /// Makes the vertex on the crossed edge along AXIS from point (i, j, k) at lattice y, z.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn make<const AXIS: usize>(&mut self, i: usize, j: usize, k: usize, y: f32, z: f32, brick: &mut BrickScratch, out: &mut Out) -> Option<u32> {
        let v = self.next;
        if v >= self.cap {
            return None;
        }
        let pt = i + P * j + P * P * k;
        let (v0, v1) = (brick.value[pt & (VALUES - 1)], brick.value[(pt + STEP[AXIS]) & (VALUES - 1)]);
        let t = ((self.ctx.iso - v0) / (v1 - v0)).clamp(T_MARGIN, 1.0 - T_MARGIN);
        let dt = t * self.ctx.grid.h;
        let x = self.xs[i & (P - 1)];
        let p = match AXIS {
            0 => [x + dt, y, z],
            1 => [x, y + dt, z],
            _ => [x, y, z + dt],
        };
        out.positions[3 * v..3 * v + 3].copy_from_slice(&p);
        if self.deferred {
            let q = (v - self.base) & (SLOTS3 - 1);
            brick.pend_p[0][q] = p[0];
            brick.pend_p[1][q] = p[1];
            brick.pend_p[2][q] = p[2];
            brick.pend_f[q] = (2 * AXIS) as u8 | (v1 > v0) as u8;
            out.colors[3 * v..3 * v + 3].copy_from_slice(&self.color);
        } else {
            let (n, c) = normal_color(self.ctx, Vec3::from(p), AXIS, v1 > v0);
            out.normals[3 * v..3 * v + 3].copy_from_slice(&n);
            out.colors[3 * v..3 * v + 3].copy_from_slice(&c);
        }
        self.next = v + 1;
        Some(v as u32 + self.first)
    }
}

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
fn emit(ncell: [usize; 3], brick: &BrickScratch, out: &mut Out) -> bool {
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
            let c3 = 3 * (bit + P * P * k);
            let corners = &slots[case];
            let at = 3 * t;
            if at + 16 <= indices.len() {
                // A fixed 8 corners (most cells have 1 or 2 triangles), then 8 more if needed:
                // no loop whose length changes from cell to cell. Entries past n are written
                // and then overwritten by the next cell (or lie past the draw range).
                let run: &mut [u32; 16] = (&mut indices[at..at + 16]).try_into().expect("16 indices");
                for q in 0..8 {
                    run[q] = brick.edge_vertex[(c3 + corners[q] as usize) & (SLOTS3 - 1)];
                }
                if n > 8 {
                    for q in 8..16 {
                        run[q] = brick.edge_vertex[(c3 + corners[q] as usize) & (SLOTS3 - 1)];
                    }
                }
            } else {
                for (slot, &o) in indices[at..at + n].iter_mut().zip(&corners[..n]) {
                    *slot = brick.edge_vertex[(c3 + o as usize) & (SLOTS3 - 1)];
                }
            }
            t += n / 3;
        }
    }
    out.triangle_count = t;
    true
}

/// Normals of the brick's pending vertices, 4 vertices per step over the brick's balls.
fn flush(ctx: &VertexCtx, brick: &mut BrickScratch, out: &mut Out) {
    if let Some(sources) = ctx.general {
        flush_general(ctx, sources, brick, out);
        brick.pend_n = 0;
        return;
    }
    let Some(b) = &ctx.balls else { return };
    match b.kind {
        Kernel::Polynomial => flush_kernel::<0>(b.lanes, brick, out),
        Kernel::InverseSquare => flush_kernel::<1>(b.lanes, brick, out),
        Kernel::Three => flush_kernel::<2>(b.lanes, brick, out),
    }
    brick.pend_n = 0;
}

#[inline(always)]
fn flush_kernel<const K: u8>(sources: &[[F4; LANE_FIELDS]], brick: &mut BrickScratch, out: &mut Out) {
    let n = brick.pend_n;
    let zero = F4::splat(0.0);
    let [xs, ys, zs] = &brick.pend_p;
    let normals = &mut out.normals;
    for q in (0..n).step_by(4) {
        let (px, py, pz) = (F4::load(&xs[q..]), F4::load(&ys[q..]), F4::load(&zs[q..]));
        let (mut gx, mut gy, mut gz) = (zero, zero, zero);
        for l in sources {
            let (dx, dy, dz) = (px.sub(l[0]), py.sub(l[1]), pz.sub(l[2]));
            let d2 = dx.mul(dx).add(dy.mul(dy)).add(dz.mul(dz));
            let s2 = slope2::<K>(d2, l);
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
                // Flat field: point from the inside corner towards the outside one.
                let f = brick.pend_f[q + k];
                nv = [0.0; 3];
                nv[(f >> 1) as usize] = if f & 1 == 1 { -1.0 } else { 1.0 };
            }
            let v = brick.pend_base + q + k;
            normals[3 * v..3 * v + 3].copy_from_slice(&nv);
        }
    }
}

/// 2 · dv/d(d²) for 4 points from one ball's splatted constants (K: 0 polynomial,
/// 1 inverse square, 2 three).
#[inline(always)]
fn slope2<const K: u8>(d2: F4, l: &[F4; LANE_FIELDS]) -> F4 {
    let zero = F4::splat(0.0);
    let slope = match K {
        0 => {
            let t = F4::splat(1.0).sub(d2.mul(l[7]));
            // −3 s / R² · t², where t > 0
            F4::splat(-3.0).mul(l[3]).mul(l[7]).mul(t).mul(t).keep_lt(zero, t)
        }
        1 => {
            // −s / d⁴ inside the support (d² · (1/R²) < 1), above the floor
            let inside = d2.mul(l[7]);
            zero.sub(l[3]).div(d2.mul(d2)).keep_lt(inside, F4::splat(1.0)).keep_lt(l[8], d2)
        }
        _ => {
            let q = F4::splat(1.0).div(l[8].add(d2));
            let v = l[4].mul(q).sub(l[5]);
            zero.sub(l[6]).mul(l[4]).mul(q).mul(q).keep_lt(zero, v)
        }
    };
    slope.add(slope)
}

struct VertexCtx<'a> {
    field: &'a Field,
    profiles: &'a [Profile],
    colors: &'a [[f32; 3]],
    /// All the brick's sources are in one group: F is their plain sum.
    single: bool,
    /// All the brick's sources have this colour.
    uniform: Option<[f32; 3]>,
    /// Groups present in the brick, when several.
    slots: SlotMap,
    /// The brick's sources as lanes of 4 (one group, balls of one kernel, one colour).
    balls: Option<BallLanes<'a>>,
    /// The brick's sources as lanes of 4 for the other bricks with at most [`SLOTS`] groups.
    general: Option<&'a [SourceLane]>,
    list: &'a [u32],
    grid: &'a Grid,
    g0: [usize; 3],
    iso: f32,
}

/// Normal and colour of a vertex at `p` on an edge along `axis`, one vertex at a time (bricks
/// with more groups than [`SLOTS`] or an unusual blend graph). `rising`: the upper corner is
/// the inside one.
#[inline]
fn normal_color(ctx: &VertexCtx, p: Vec3, axis: usize, rising: bool) -> ([f32; 3], [f32; 3]) {
    let s = ctx.field.sample_subset(p, ctx.list, ctx.profiles);
    let (gradient, color) = (s.gradient, s.color);
    let len = gradient.length();
    let n = if len > 0.0 && len.is_finite() {
        -gradient / len
    } else {
        // Flat field: point from the inside corner towards the outside one.
        let mut n = Vec3::ZERO;
        n[axis] = if rising { -1.0 } else { 1.0 };
        n
    };
    (n.to_array(), color)
}

/// Slots for the groups present in a brick (up to [`SLOTS`]) and the blend sets over them.
#[derive(Default, Clone, Copy)]
struct SlotMap {
    /// Number of slots in use; 0: too many groups, use the general sampler.
    n: usize,
    slot: [u8; MAX_GROUPS],
    /// Distinct blend sets restricted to the present groups, as slot masks.
    sets: [u8; 16],
    nsets: usize,
}

const SLOTS: usize = 8;

impl SlotMap {
    fn new(field: &Field, present: u32) -> SlotMap {
        let mut m = SlotMap::default();
        if present.count_ones() as usize > SLOTS {
            return m;
        }
        let mut bits = present;
        while bits != 0 {
            let g = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            m.slot[g] = m.n as u8;
            m.n += 1;
        }
        for &set in field.blend_sets() {
            let mut g = set & present;
            if g == 0 {
                continue;
            }
            let mut sm = 0u8;
            while g != 0 {
                sm |= 1 << m.slot[g.trailing_zeros() as usize];
                g &= g - 1;
            }
            if !m.sets[..m.nsets].contains(&sm) {
                if m.nsets == m.sets.len() {
                    m.n = 0; // unusual blend graph: fall back to the general sampler
                    return m;
                }
                m.sets[m.nsets] = sm;
                m.nsets += 1;
            }
        }
        m
    }
}

/// Fields of one ball: centre x, y, z, then the kernel constants (each splat over 4 lanes).
const LANE_FIELDS: usize = 9;

/// A brick's ball sources with their constants splat over 4 lanes, for the gradient at 4
/// vertices per step (see [`flush`]).
#[derive(Clone, Copy)]
struct BallLanes<'a> {
    kind: Kernel,
    lanes: &'a [[F4; LANE_FIELDS]],
}

impl<'a> BallLanes<'a> {
    /// Lanes when every source of `list` is a ball with the same kernel.
    fn new(field: &Field, profiles: &[Profile], list: &[u32], store: &'a mut Vec<[F4; LANE_FIELDS]>) -> Option<BallLanes<'a>> {
        let kind = field.sources()[list[0] as usize].kernel;
        if !list.iter().all(|&i| {
            let s = &field.sources()[i as usize];
            s.kernel == kind && matches!(s.shape, Shape::Ball(_))
        }) {
            return None;
        }
        store.clear();
        for &i in list {
            let Shape::Ball(c) = field.sources()[i as usize].shape else { unreachable!() };
            let p = profiles[i as usize];
            store.push([c.x, c.y, c.z, p.s, p.a, p.b, p.sign, p.inv_r2, p.eps].map(F4::splat));
        }
        Some(BallLanes { kind, lanes: store })
    }
}

/// One source of a brick splat over 4 lanes, for the normals and colours of 4 vertices per
/// step on the general path (capsules, mixed kernels, several groups or colours).
#[derive(Clone, Copy)]
pub(super) struct SourceLane {
    kernel: Kernel,
    capsule: bool,
    /// Accumulator slot: the source's group's slot in the brick (0 with one group).
    slot: usize,
    /// Ball centre or capsule start, capsule axis (b − a) and 1 / |b − a|² (0 if degenerate).
    a: [F4; 3],
    ab: [F4; 3],
    inv_l2: F4,
    /// Kernel constants: polynomial (s, 1/R², −3 s/R²), inverse square (s, R², floor),
    /// three (a, b, sign, 1e-6).
    k: [F4; 4],
    color: [F4; 3],
}

impl SourceLane {
    /// The lanes of the brick's sources (`ctx.list`) into `store`.
    fn fill<'a>(ctx: &VertexCtx, store: &'a mut Vec<SourceLane>) -> &'a [SourceLane] {
        store.clear();
        for &i in ctx.list {
            let (s, p) = (&ctx.field.sources()[i as usize], &ctx.profiles[i as usize]);
            let (a, ab, capsule) = match s.shape {
                Shape::Ball(c) => (c, Vec3::ZERO, false),
                Shape::Capsule(a, b) => (a, b - a, true),
            };
            let l2 = ab.length_squared();
            let k = match s.kernel {
                Kernel::Polynomial => [p.s, p.inv_r2, -3.0 * p.s * p.inv_r2, 0.0],
                Kernel::InverseSquare => [p.s, p.r2, p.eps, 0.0],
                Kernel::Three => [p.a, p.b, p.sign, p.eps],
            };
            store.push(SourceLane {
                kernel: s.kernel,
                capsule,
                slot: if ctx.single { 0 } else { ctx.slots.slot[s.group as usize] as usize },
                a: a.to_array().map(F4::splat),
                ab: ab.to_array().map(F4::splat),
                inv_l2: F4::splat(if l2 > 0.0 { 1.0 / l2 } else { 0.0 }),
                k: k.map(F4::splat),
                color: ctx.colors[i as usize].map(F4::splat),
            });
        }
        store
    }

    /// The source's value and dv/d(d²) at 4 points from their squared distances (as
    /// [`Profile::value_slope`]).
    #[inline(always)]
    fn value_slope(&self, d2: F4) -> (F4, F4) {
        let (zero, one) = (F4::splat(0.0), F4::splat(1.0));
        let k = &self.k;
        match self.kernel {
            Kernel::Polynomial => {
                let t = one.sub(d2.mul(k[1]));
                let t2 = t.mul(t);
                (k[0].mul(t2).mul(t).keep_lt(zero, t), k[2].mul(t2).keep_lt(zero, t))
            }
            Kernel::InverseSquare => {
                let v = k[0].div(d2.max(k[2])).keep_lt(d2, k[1]);
                (v, zero.sub(k[0]).div(d2.mul(d2)).keep_lt(d2, k[1]).keep_lt(k[2], d2))
            }
            Kernel::Three => {
                let q = one.div(k[3].add(d2));
                let v = k[0].mul(q).sub(k[1]);
                (k[2].mul(v).keep_lt(zero, v), zero.sub(k[2]).mul(k[0]).mul(q).mul(q).keep_lt(zero, v))
            }
        }
    }
}

/// Normals (and colours, unless uniform) of the brick's pending vertices on the general
/// path, 4 vertices per step: per-slot sums over the brick's sources, then per vertex the
/// blend set with the largest F gives the gradient and colour (as [`Field::sample_subset`],
/// without its 32-group scratch).
#[allow(clippy::needless_range_loop)] // e indexes the lanes of several arrays
fn flush_general(ctx: &VertexCtx, sources: &[SourceLane], brick: &BrickScratch, out: &mut Out) {
    let n = brick.pend_n;
    let zero = F4::splat(0.0);
    let nslots = if ctx.single { 1 } else { ctx.slots.n };
    let sets: &[u8] = if ctx.single { &[1] } else { &ctx.slots.sets[..ctx.slots.nsets] };
    let fallback = ctx.field.groups()[ctx.field.sources()[ctx.list[0] as usize].group as usize].color;
    let [xs, ys, zs] = &brick.pend_p;
    // Per slot, at 4 vertices: F, its gradient, the colour weight and the weighted colour.
    let mut sums = [[zero; 8]; SLOTS];
    let mut lanes = [[[0f32; 4]; 8]; SLOTS];
    for q in (0..n).step_by(4) {
        let p = [F4::load(&xs[q..]), F4::load(&ys[q..]), F4::load(&zs[q..])];
        for sum in &mut sums[..nslots] {
            *sum = [zero; 8];
        }
        for l in sources {
            let mut d = [p[0].sub(l.a[0]), p[1].sub(l.a[1]), p[2].sub(l.a[2])];
            if l.capsule {
                let t = d[0].mul(l.ab[0]).add(d[1].mul(l.ab[1])).add(d[2].mul(l.ab[2])).mul(l.inv_l2).max(zero).min(F4::splat(1.0));
                d = [d[0].sub(l.ab[0].mul(t)), d[1].sub(l.ab[1].mul(t)), d[2].sub(l.ab[2].mul(t))];
            }
            let d2 = d[0].mul(d[0]).add(d[1].mul(d[1])).add(d[2].mul(d[2]));
            let (v, slope) = l.value_slope(d2);
            let s2 = slope.add(slope);
            let acc = &mut sums[l.slot & (SLOTS - 1)];
            acc[0] = acc[0].add(v);
            acc[1] = acc[1].add(d[0].mul(s2));
            acc[2] = acc[2].add(d[1].mul(s2));
            acc[3] = acc[3].add(d[2].mul(s2));
            if ctx.uniform.is_none() {
                let w = v.keep_lt(zero, v);
                acc[4] = acc[4].add(w);
                acc[5] = acc[5].add(l.color[0].mul(w));
                acc[6] = acc[6].add(l.color[1].mul(w));
                acc[7] = acc[7].add(l.color[2].mul(w));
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
                let v = for_slots(set, |k| lane(k, 0));
                if v > best.0 {
                    best = (v, set);
                }
            }
            let g = Vec3::new(for_slots(best.1, |k| lane(k, 1)), for_slots(best.1, |k| lane(k, 2)), for_slots(best.1, |k| lane(k, 3)));
            let len = g.length();
            let v = brick.pend_base + q + e;
            let nv = if len > 0.0 && len.is_finite() {
                (-g / len).to_array()
            } else {
                // Flat field: point from the inside corner towards the outside one.
                let f = brick.pend_f[q + e];
                let mut nv = [0.0; 3];
                nv[(f >> 1) as usize] = if f & 1 == 1 { -1.0 } else { 1.0 };
                nv
            };
            out.normals[3 * v..3 * v + 3].copy_from_slice(&nv);
            if ctx.uniform.is_none() {
                let w = for_slots(best.1, |k| lane(k, 4));
                let c = if w > 0.0 { [5, 6, 7].map(|f| for_slots(best.1, |k| lane(k, f)) / w) } else { fallback };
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
