//! `MeshBuffers`: the reusable output of the mesher (positions, normals, colours, indices),
//! allocated to a documented capacity, either fixed or growing by doubling up to a limit.

use super::error::MeshError;

/// Caller-owned output buffers, reused every frame.
///
/// Capacity: `max_vertices` vertices (3 f32 each in `positions`, `normals`, `colors`: 36 bytes
/// per vertex) and `max_triangles` triangles (3 u32 each: 12 bytes). The slices always have
/// their full capacity length; only the first `vertex_count()` vertices and
/// `triangle_count()` triangles are valid. When a mesh does not fit, the mesher stops at the
/// last complete cell and sets [`MeshBuffers::overflow`]: the output is a valid (partial)
/// mesh, never corrupt indices.
///
/// Buffers made by [`MeshBuffers::growing`] start small and double (both capacities) on
/// [`MeshBuffers::grow`] up to their limit; `Mesher::polygonize` grows and runs the frame
/// again when it overflowed, so a body pays for the mesh it makes, not for the limit, and
/// the hot loop keeps its one capacity test per vertex (no reservation inside it). Once
/// grown, a steady body allocates nothing.
///
/// A mesh made in parts (see [`crate::mesh::Mesher::begin`]) lies in up to [`MAX_PARTS`]
/// ranges: part p owns vertices and triangles from [`MeshBuffers::part`]`(p)`, 1/n of the
/// capacity each. A one-part mesh starts at 0.
#[derive(Debug, Clone)]
pub struct MeshBuffers {
    pub(crate) positions: Vec<f32>,
    pub(crate) normals: Vec<f32>,
    pub(crate) colors: Vec<f32>,
    pub(crate) indices: Vec<u32>,
    pub(crate) vertex_count: usize,
    pub(crate) triangle_count: usize,
    pub(crate) overflow: bool,
    pub(crate) parts: [PartRange; MAX_PARTS],
    pub(crate) part_count: usize,
    /// The capacities `grow` may reach (equal to the capacities for fixed buffers).
    limit_vertices: usize,
    limit_triangles: usize,
}

/// Capacities growing buffers start with (vertices; twice as many triangles): 147 KB + 98 KB.
pub const INITIAL_VERTICES: usize = 1 << 12;

/// Most parts a mesh is made in (threads).
pub const MAX_PARTS: usize = 4;

/// Where one part of a mesh lies in the buffers: its first vertex and triangle and how many
/// it made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PartRange {
    pub first_vertex: usize,
    pub vertices: usize,
    pub first_triangle: usize,
    pub triangles: usize,
}

/// One part's window on the buffers: what the mesher writes through. Vertex numbers in the
/// indices are global (`first_vertex` + the local number).
pub(crate) struct PartWindow<'a> {
    pub(crate) positions: &'a mut [f32],
    pub(crate) normals: &'a mut [f32],
    pub(crate) colors: &'a mut [f32],
    pub(crate) indices: &'a mut [u32],
    /// Vertices and triangles made (local counts).
    pub(crate) vertex_count: usize,
    pub(crate) triangle_count: usize,
    pub(crate) first_vertex: u32,
}

impl PartWindow<'_> {
    pub(crate) fn max_vertices(&self) -> usize {
        self.positions.len() / 3
    }

    pub(crate) fn max_triangles(&self) -> usize {
        self.indices.len() / 3
    }
}

/// The first `len` items of `s`, which keeps the rest.
fn take<'a, T>(s: &mut &'a mut [T], len: usize) -> &'a mut [T] {
    let (a, b) = std::mem::take(s).split_at_mut(len);
    *s = b;
    a
}

/// Part p of n of `len` items: (first, count).
fn share(len: usize, p: usize, n: usize) -> (usize, usize) {
    let first = len * p / n;
    (first, len * (p + 1) / n - first)
}

impl MeshBuffers {
    /// The largest capacity accepted (vertices or triangles).
    pub const MAX_CAPACITY: usize = 1 << 24;

    /// Buffers for up to `max_vertices` vertices and `max_triangles` triangles.
    ///
    /// # Errors
    /// A capacity of 0 or above [`MeshBuffers::MAX_CAPACITY`].
    pub fn new(max_vertices: usize, max_triangles: usize) -> Result<MeshBuffers, MeshError> {
        Self::check(max_vertices, max_triangles)?;
        Ok(Self::sized(max_vertices, max_triangles, max_vertices, max_triangles))
    }

    /// Buffers that start at [`INITIAL_VERTICES`] vertices and twice as many triangles (or
    /// the limits, when smaller) and grow by doubling, on [`MeshBuffers::grow`], up to
    /// `max_vertices` and `max_triangles`.
    ///
    /// # Errors
    /// As [`MeshBuffers::new`].
    pub fn growing(max_vertices: usize, max_triangles: usize) -> Result<MeshBuffers, MeshError> {
        Self::check(max_vertices, max_triangles)?;
        Ok(Self::sized(INITIAL_VERTICES.min(max_vertices), (2 * INITIAL_VERTICES).min(max_triangles), max_vertices, max_triangles))
    }

    fn check(max_vertices: usize, max_triangles: usize) -> Result<(), MeshError> {
        for (what, n) in [("vertex", max_vertices), ("triangle", max_triangles)] {
            if n == 0 || n > Self::MAX_CAPACITY {
                return Err(MeshError::Capacity { what, max: Self::MAX_CAPACITY, got: n });
            }
        }
        Ok(())
    }

    fn sized(vertices: usize, triangles: usize, limit_vertices: usize, limit_triangles: usize) -> MeshBuffers {
        MeshBuffers {
            positions: vec![0.0; 3 * vertices],
            normals: vec![0.0; 3 * vertices],
            colors: vec![0.0; 3 * vertices],
            indices: vec![0; 3 * triangles],
            vertex_count: 0,
            triangle_count: 0,
            overflow: false,
            parts: [PartRange::default(); MAX_PARTS],
            part_count: 1,
            limit_vertices,
            limit_triangles,
        }
    }

    /// After a mesh that overflowed: doubles both capacities (each at most its limit); the
    /// partial mesh stays valid where it was. False, and nothing changed, when the mesh
    /// fitted or the buffers are at their limits: the overflow then stands.
    pub fn grow(&mut self) -> bool {
        if !self.overflow {
            return false;
        }
        let v = (2 * self.max_vertices()).min(self.limit_vertices);
        let t = (2 * self.max_triangles()).min(self.limit_triangles);
        self.reserve(v, t)
    }

    /// Makes room for at least `vertices` and `triangles` (each at most its limit; never
    /// shrinks; the mesh made stays). True when a capacity changed.
    pub fn reserve(&mut self, vertices: usize, triangles: usize) -> bool {
        let v = vertices.min(self.limit_vertices).max(self.max_vertices());
        let t = triangles.min(self.limit_triangles).max(self.max_triangles());
        if v == self.max_vertices() && t == self.max_triangles() {
            return false;
        }
        for b in [&mut self.positions, &mut self.normals, &mut self.colors] {
            b.reserve_exact(3 * v - b.len());
            b.resize(3 * v, 0.0);
        }
        self.indices.reserve_exact(3 * t - self.indices.len());
        self.indices.resize(3 * t, 0);
        true
    }

    /// The vertex capacity [`MeshBuffers::grow`] may reach.
    pub fn limit_vertices(&self) -> usize {
        self.limit_vertices
    }

    /// The triangle capacity [`MeshBuffers::grow`] may reach.
    pub fn limit_triangles(&self) -> usize {
        self.limit_triangles
    }

    /// Bytes held by the four buffers (their capacity, not the mesh made).
    pub fn bytes(&self) -> usize {
        4 * (self.positions.capacity() + self.normals.capacity() + self.colors.capacity() + self.indices.capacity())
    }

    /// Empties the mesh (keeps the allocation).
    pub fn reset(&mut self) {
        self.vertex_count = 0;
        self.triangle_count = 0;
        self.overflow = false;
        self.parts = [PartRange::default(); MAX_PARTS];
        self.part_count = 1;
    }

    /// Empties the mesh and cuts the buffers into `n` (1 ..= MAX_PARTS) equal parts.
    pub(crate) fn reset_parts(&mut self, n: usize) {
        self.reset();
        self.part_count = n;
        for p in 0..n {
            let (first_vertex, _) = share(self.max_vertices(), p, n);
            let (first_triangle, _) = share(self.max_triangles(), p, n);
            self.parts[p] = PartRange { first_vertex, vertices: 0, first_triangle, triangles: 0 };
        }
    }

    /// The windows of the parts (see [`MeshBuffers::reset_parts`]); those past the part count
    /// are empty.
    pub(crate) fn windows(&mut self) -> [PartWindow<'_>; MAX_PARTS] {
        let (n, nv, nt) = (self.part_count, self.max_vertices(), self.max_triangles());
        let (mut pos, mut nor, mut col, mut ind) = (&mut self.positions[..], &mut self.normals[..], &mut self.colors[..], &mut self.indices[..]);
        std::array::from_fn(|p| {
            let ((v0, v), (_, t)) = if p < n { (share(nv, p, n), share(nt, p, n)) } else { ((nv, 0), (nt, 0)) };
            let (positions, normals, colors) = (take(&mut pos, 3 * v), take(&mut nor, 3 * v), take(&mut col, 3 * v));
            let indices = take(&mut ind, 3 * t);
            PartWindow { positions, normals, colors, indices, vertex_count: 0, triangle_count: 0, first_vertex: v0 as u32 }
        })
    }

    /// Records what the parts made (counts from their windows).
    pub(crate) fn set_made(&mut self, p: usize, vertices: usize, triangles: usize, overflow: bool) {
        self.parts[p].vertices = vertices;
        self.parts[p].triangles = triangles;
        self.overflow |= overflow;
        self.vertex_count = self.parts[..self.part_count].iter().map(|r| r.vertices).sum();
        self.triangle_count = self.parts[..self.part_count].iter().map(|r| r.triangles).sum();
    }

    /// How many parts the last mesh was made in (1 unless [`crate::mesh::Mesher::begin`]
    /// split it).
    pub fn part_count(&self) -> usize {
        self.part_count
    }

    /// Where part `p` lies (see [`MeshBuffers`]).
    pub fn part(&self, p: usize) -> PartRange {
        self.parts[p]
    }

    /// The vertex capacity now (it grows with [`MeshBuffers::grow`]).
    pub fn max_vertices(&self) -> usize {
        self.positions.len() / 3
    }

    /// The triangle capacity now.
    pub fn max_triangles(&self) -> usize {
        self.indices.len() / 3
    }

    /// Vertices made, over all parts (with one part: the first `vertex_count` vertices).
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Triangles made, over all parts (with one part: the first `triangle_count` triangles).
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// True when the last mesh did not fit and was cut short.
    pub fn overflow(&self) -> bool {
        self.overflow
    }

    /// Positions, x, y, z per vertex (model space, metres); full capacity length.
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }

    /// Unit outward normals, 3 per vertex; full capacity length.
    pub fn normals(&self) -> &[f32] {
        &self.normals
    }

    /// Linear RGB colours, 3 per vertex; full capacity length.
    pub fn colors(&self) -> &[f32] {
        &self.colors
    }

    /// Triangle vertex indices, 3 per triangle, counter-clockwise seen from outside.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// The valid triangles (of every part).
    pub fn triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.parts[..self.part_count].iter().flat_map(|r| self.indices[3 * r.first_triangle..3 * (r.first_triangle + r.triangles)].chunks_exact(3).map(|t| [t[0], t[1], t[2]]))
    }

    /// Vertex `i`'s position.
    pub fn position(&self, i: usize) -> [f32; 3] {
        [self.positions[3 * i], self.positions[3 * i + 1], self.positions[3 * i + 2]]
    }

    /// Vertex `i`'s normal.
    pub fn normal(&self, i: usize) -> [f32; 3] {
        [self.normals[3 * i], self.normals[3 * i + 1], self.normals[3 * i + 2]]
    }
}
