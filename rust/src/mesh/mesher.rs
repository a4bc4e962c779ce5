//! The mesher's driver: the public [`Mesher`] / [`Job`] API (plan a frame, run its slabs,
//! finish it), the brick loop of a slab, and per brick the choice between the inlined ball
//! path and the general path (see the module comment in mesh/mod.rs).

use super::bin::Bins;
use super::bounds::{may_cross, reaching, Bounds};
use super::brick::BrickScratch;
use super::brick_sources::{BallLane, BallLanes, SlotMap, SourceLane, VertexCtx};
use super::buffers::{PartWindow, MAX_PARTS};
use super::error::MeshError;
use super::eval::{evaluate, upper_faces};
use super::faces::{FaceValues, Faces, Lower};
use super::grid::{Grid, BRICK_CELLS, BRICK_POINTS, LAYER, SIDE};
use super::normals::compute_normals;
use super::slabs::{self, Seams, SlabSeam};
use super::triangles::emit_triangles;
use super::vertices::make_vertices;
use super::{MeshBuffers, MeshSettings, MeshStats};
use crate::field::lanes::F4;
use crate::field::{Field, Profile};
use glam::Vec3;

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
    frame: Frame,
    parts: Vec<Part>,
}

/// A planned frame: what every slab reads (per-source data, the bins, the bounds, the plan),
/// written only by [`Mesher::begin`].
#[derive(Default, Clone)]
struct Frame {
    /// Per source: kernel constants, colour, support box.
    profiles: Vec<Profile>,
    colors: Vec<[f32; 3]>,
    support: Vec<(Vec3, Vec3)>,
    bins: Bins,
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

/// What a slab's last run made in its window of the buffers (local counts).
#[derive(Default, Clone, Copy)]
struct PartMade {
    vertices: usize,
    triangles: usize,
    /// It ran out of room.
    overflow: bool,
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
    /// Ball sources of the current brick as lanes (see [`BallLanes`]).
    lanes: Vec<BallLane>,
    /// The current brick's sources as lanes for the general normal path (see [`SourceLane`]).
    general: Vec<SourceLane>,
    /// F on the upper faces of evaluated one-group bricks, for the bricks above (see
    /// [`evaluate`]).
    values_up: FaceValues,
    /// The seam vertices for the weld with the slab below.
    seam: SlabSeam,
    made: PartMade,
    stats: MeshStats,
}

/// One slab of a frame made in parts, ready to run on any thread ([`Job::run`]).
pub struct Job<'a> {
    frame: &'a Frame,
    field: &'a Field,
    part: &'a mut Part,
    out: PartWindow<'a>,
    seam: bool,
}

impl Job<'_> {
    /// Meshes the slab into its range of the buffers.
    pub fn run(mut self) {
        let made = self.part.run(self.frame, self.field, self.seam, &mut self.out);
        self.part.made = PartMade { vertices: self.out.vertex_count, triangles: self.out.triangle_count, overflow: !made };
    }
}

impl std::fmt::Debug for Mesher {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesher").field("sources", &self.frame.profiles.len()).field("parts", &self.parts.iter().map(|p| p.rows).collect::<Vec<_>>()).finish()
    }
}

impl Mesher {
    /// A mesher with empty scratch.
    pub fn new() -> Mesher {
        Mesher::default()
    }

    /// Polygonises `field` into `out` (reset first), on this thread.
    ///
    /// # Errors
    /// Invalid settings, or a grid larger than [`super::MAX_CELLS_PER_AXIS`] along an axis
    /// (use a larger cell size). `out` is then empty.
    /// Growing buffers (see [`MeshBuffers::growing`]) that overflow are doubled and the
    /// frame runs again, until it fits or the buffers reach their limit: the mesh is the one
    /// buffers of the limit's size would hold.
    pub fn polygonize(&mut self, field: &Field, settings: &MeshSettings, out: &mut MeshBuffers) -> Result<MeshStats, MeshError> {
        loop {
            self.begin(field, settings, out, 1)?;
            for job in self.jobs(field, out) {
                job.run();
            }
            let stats = self.finish(out);
            if !out.grow() {
                return Ok(stats);
            }
        }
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
    pub fn begin(&mut self, field: &Field, settings: &MeshSettings, out: &mut MeshBuffers, parts: usize) -> Result<usize, MeshError> {
        if parts > 1 {
            // Each slab gets 1/n of the buffers and slabs are only about equal: growing
            // buffers keep 50 % headroom over the last frame, so parts rarely overflow.
            let (v, t) = (out.vertex_count(), out.triangle_count());
            out.reserve(v + v / 2, t + t / 2);
        }
        out.reset();
        let frame = &mut self.frame;
        frame.plan = None;
        settings.validate()?;
        frame.prepare(field);
        let Some(grid) = Grid::derive(field, &frame.support, settings)? else {
            return Ok(0);
        };
        let stats = MeshStats { cells: grid.cells, cell_size: grid.h, bricks: grid.bricks.iter().product(), ..MeshStats::default() };
        frame.bins.sort(&frame.support, &grid);
        let scattered = field.blend_sets().len() == 1;
        if scattered {
            // With one blend set, F is a plain sum: the bound is computed for all bricks at
            // once, source by source (cheaper than brick by brick).
            frame.bounds.scatter(field, &frame.profiles, &frame.bins.range, &grid);
        }
        let iso = settings.iso;
        frame.plan = Some(Plan { grid, iso, scattered, all_positive: field.sources().iter().all(|s| s.strength > 0.0), stats });
        let n = parts.clamp(1, MAX_PARTS).min(grid.bricks[2]);
        slabs::row_weights(&frame.bins, &frame.bounds, &grid, iso, scattered, &mut frame.row_weight);
        if self.parts.len() < n {
            self.parts.resize_with(n, Part::default);
        }
        let mut rows = [(0, 0); MAX_PARTS];
        slabs::cut(&frame.row_weight, grid.bricks[1], &mut rows[..n]);
        for (part, &rows) in self.parts.iter_mut().zip(&rows[..n]) {
            part.rows = rows;
        }
        out.reset_parts(n);
        Ok(n)
    }

    /// The slabs planned by [`Mesher::begin`], one job each (run them on any threads, each
    /// once). Empty when there is nothing to mesh.
    pub fn jobs<'a>(&'a mut self, field: &'a Field, out: &'a mut MeshBuffers) -> impl Iterator<Item = Job<'a>> {
        let n = if self.frame.plan.is_some() { out.part_count() } else { 0 };
        let frame = &self.frame;
        self.parts.iter_mut().zip(out.windows()).take(n).enumerate().map(move |(p, (part, out))| Job { frame, field, part, out, seam: p > 0 })
    }

    /// Ends a frame made by [`Mesher::begin`] and its jobs: welds each slab's first rows'
    /// vertices to the ones the slab below made on the same edges, records the counts in
    /// `out` and returns the statistics.
    pub fn finish(&mut self, out: &mut MeshBuffers) -> MeshStats {
        let Some(plan) = self.frame.plan else {
            return MeshStats::default();
        };
        let n = out.part_count();
        let mut stats = plan.stats;
        for p in 0..n {
            let part = &self.parts[p];
            let PartMade { vertices, triangles, overflow } = part.made;
            out.set_made(p, vertices, triangles, overflow);
            stats.bricks_touched += part.stats.bricks_touched;
            stats.bricks_evaluated += part.stats.bricks_evaluated;
            stats.faces_copied += part.stats.faces_copied;
        }
        for p in 1..n {
            let (below, above) = self.parts.split_at_mut(p);
            let (below, part) = (&below[p - 1], &mut above[0]);
            let range = out.part(p);
            stats.seam_welds += part.seam.weld(&below.faces, part.rows.0, part.values_up.frame, &plan.grid, range, &mut out.indices);
        }
        stats.vertices = out.vertex_count();
        stats.triangles = out.triangle_count();
        stats.overflow = out.overflow();
        stats
    }
}

impl Part {
    /// Meshes this part's brick rows into `out`. False when the buffers filled up.
    fn run(&mut self, frame: &Frame, field: &Field, seam: bool, out: &mut PartWindow) -> bool {
        let plan = frame.plan.as_ref().expect("a planned frame");
        let grid = plan.grid;
        let iso = plan.iso;
        let slack = 1e-4 * iso;
        self.faces.begin(grid.bricks);
        self.values_up.begin(grid.bricks);
        self.stats = MeshStats::default();
        let stamp = self.values_up.frame;
        let mut brick = self.brick.take().unwrap_or_default();
        let [nbx, nby, _] = grid.bricks;
        if seam {
            self.seam.prepare(nbx, nby);
        }
        let (r0, r1) = self.rows;
        let mut made = true;
        let mut first_done = false;
        'all: for r in r0..r1 {
            let (bj, bk) = (r % nby, r / nby);
            for bi in 0..nbx {
                let b = bi + nbx * (bj + nby * bk);
                let (s0, s1) = (frame.bins.start[b] as usize, frame.bins.start[b + 1] as usize);
                if s0 == s1 {
                    continue;
                }
                self.stats.bricks_touched += 1;
                let g0 = [bi * BRICK_CELLS, bj * BRICK_CELLS, bk * BRICK_CELLS];
                let ncell = [0, 1, 2].map(|a| BRICK_CELLS.min(grid.cells[a] as usize - g0[a]));
                let lo = grid.point(g0);
                let hi = grid.point([g0[0] + ncell[0], g0[1] + ncell[1], g0[2] + ncell[2]]);
                let list = &frame.bins.list[s0..s1];
                let crosses = if plan.scattered {
                    frame.bounds.up[b] > iso - slack && frame.bounds.down[b] <= iso + slack && reaching(field, &frame.profiles, list, (lo, hi), &mut self.active)
                } else {
                    may_cross(field, &frame.profiles, list, (lo, hi), iso, plan.all_positive, &mut self.active)
                };
                if !crosses {
                    continue;
                }
                let list = &self.active[..];
                self.stats.bricks_evaluated += 1;
                let (zi, yi) = (bi + nbx * bj, bi);
                let up = &mut self.values_up;
                let below = |owner: (u32, u32, u8), face, nb: usize| (owner.0 == nb as u32 && owner.1 == stamp).then_some((face, owner.2));
                let below_z = if bk > 0 { below(up.z_owner[zi], &up.z[zi], b - nbx * nby) } else { None };
                let below_y = if bj > 0 { below(up.y_owner[yi], &up.y[yi], b - nbx) } else { None };
                let (group, copied) = evaluate(field, &frame.profiles, &frame.support, list, &grid, g0, (below_z, below_y), &mut brick);
                self.stats.faces_copied += copied;
                if let Some(g) = group {
                    upper_faces(&brick.value, &mut up.z[zi], &mut up.y[yi]);
                    up.z_owner[zi] = (b as u32, stamp, g);
                    up.y_owner[yi] = (b as u32, stamp, g);
                }
                let at = Brick { index: b, pos: [bi, bj, bk], g0, ncell };
                // The first nby rows of a slab above another record their lower faces
                // for the weld (z: all of them; y: the first row, inside a layer).
                let seams = if seam && r < r0 + nby { self.seam.claim(zi, bi, r == r0 && bj > 0, stamp) } else { Seams::default() };
                if !march(field, &frame.profiles, &frame.colors, list, &grid, at, iso, &mut brick, (&mut self.lanes, &mut self.general), &mut self.faces, seams, out) {
                    made = false;
                    break 'all;
                }
            }
            // Seam vertices are used up to row r0 + nby: the first row of the next layer
            // takes some through its lower y face (from row r0 + nby − 1, whose lower z face
            // is a seam) and its lower z face (from row r0, whose lower y face is one).
            if r == r0 + nby {
                self.seam.first_layer = (out.vertex_count, out.triangle_count);
                first_done = true;
            }
        }
        if !first_done {
            // A slab cut short (full buffers) or of just a layer of rows.
            self.seam.first_layer = (out.vertex_count, out.triangle_count);
        }
        self.brick = Some(brick);
        made
    }
}


impl Frame {
    /// Per-source data of `field` for this frame.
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
}

/// Where a brick is: index, position in the brick grid, first point, cells per axis.
#[derive(Clone, Copy)]
struct Brick {
    index: usize,
    pos: [usize; 3],
    g0: [usize; 3],
    ncell: [usize; 3],
}

/// Meshes the brick's cells: first one vertex per crossed edge (taken from a lower
/// neighbour's face where that brick made it), then the triangles of each mixed cell from
/// the table. False when the buffers are full (the brick's triangles are then dropped whole,
/// so the output stays a valid mesh).
#[allow(clippy::too_many_arguments)]
fn march(field: &Field, profiles: &[Profile], colors: &[[f32; 3]], list: &[u32], grid: &Grid, at: Brick, iso: f32, brick: &mut BrickScratch, (lanes, general): (&mut Vec<BallLane>, &mut Vec<SourceLane>), faces: &mut Faces, seam: Seams, out: &mut PartWindow) -> bool {
    let isos = F4::splat(iso);
    let mut count = 0u32;
    for r in 0..LAYER {
        let lo = F4::load(&brick.value[SIDE * r..]).gt_mask(isos);
        let hi = F4::load(&brick.value[SIDE * r + 4..]).gt_mask(isos);
        let bits = (lo | hi << 4) as u8;
        brick.rows[r] = bits;
        count += bits.count_ones();
    }
    if count == 0 || count == BRICK_POINTS as u32 {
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
    compute_normals(&ctx, brick, out);
    made && emit_triangles(at.ncell, brick, out)
}

/// [`march`] for the bricks that are not balls of one kernel, group and colour (capsules,
/// several groups or colours): normals and colours 4 vertices per step over the sources
/// (`normals::general_normals`), or vertex by vertex past [`SLOTS`] groups. PartWindow of line, so that the
/// common ball path keeps its own compact code.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn march_general<'a>(mut ctx: VertexCtx<'a>, present: u32, at: Brick, brick: &mut BrickScratch, general: &'a mut Vec<SourceLane>, faces: &mut Faces, seam: Seams, out: &mut PartWindow) -> bool {
    if present.count_ones() > 1 {
        ctx.single = false;
        ctx.slots = SlotMap::new(ctx.field, present);
    }
    if ctx.single || ctx.slots.n > 0 {
        ctx.general = Some(SourceLane::fill(&ctx, general));
    }
    let lower = Lower::claim(faces, at.index, at.pos, ctx.grid.bricks);
    let made = make_vertices(&ctx, at.ncell, lower, brick, faces, seam, out);
    compute_normals(&ctx, brick, out);
    made && emit_triangles(at.ncell, brick, out)
}
