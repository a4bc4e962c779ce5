//! `MeshBuffers`: the reusable output of the mesher (positions, normals, colours, indices),
//! allocated once to a documented capacity.

/// Caller-owned output buffers, sized once and reused every frame.
///
/// Capacity: `max_vertices` vertices (3 f32 each in `positions`, `normals`, `colors`: 36 bytes
/// per vertex) and `max_triangles` triangles (3 u32 each: 12 bytes). The slices always have
/// their full capacity length; only the first `vertex_count()` vertices and
/// `triangle_count()` triangles are valid. When a mesh does not fit, the mesher stops at the
/// last complete cell and sets [`MeshBuffers::overflow`]: the output is a valid (partial)
/// mesh, never corrupt indices.
#[derive(Debug, Clone)]
pub struct MeshBuffers {
    pub(crate) positions: Vec<f32>,
    pub(crate) normals: Vec<f32>,
    pub(crate) colors: Vec<f32>,
    pub(crate) indices: Vec<u32>,
    pub(crate) vertex_count: usize,
    pub(crate) triangle_count: usize,
    pub(crate) overflow: bool,
}

impl MeshBuffers {
    /// The largest capacity accepted (vertices or triangles).
    pub const MAX_CAPACITY: usize = 1 << 24;

    /// Buffers for up to `max_vertices` vertices and `max_triangles` triangles.
    ///
    /// # Errors
    /// A capacity of 0 or above [`MeshBuffers::MAX_CAPACITY`].
    pub fn new(max_vertices: usize, max_triangles: usize) -> Result<MeshBuffers, String> {
        for (what, n) in [("vertex", max_vertices), ("triangle", max_triangles)] {
            if n == 0 || n > Self::MAX_CAPACITY {
                return Err(format!("{what} capacity must be between 1 and {}, got {n}", Self::MAX_CAPACITY));
            }
        }
        Ok(MeshBuffers {
            positions: vec![0.0; 3 * max_vertices],
            normals: vec![0.0; 3 * max_vertices],
            colors: vec![0.0; 3 * max_vertices],
            indices: vec![0; 3 * max_triangles],
            vertex_count: 0,
            triangle_count: 0,
            overflow: false,
        })
    }

    /// Empties the mesh (keeps the allocation).
    pub fn reset(&mut self) {
        self.vertex_count = 0;
        self.triangle_count = 0;
        self.overflow = false;
    }

    pub fn max_vertices(&self) -> usize {
        self.positions.len() / 3
    }

    pub fn max_triangles(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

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

    /// The valid triangles.
    pub fn triangles(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.indices[..3 * self.triangle_count].chunks_exact(3).map(|t| [t[0], t[1], t[2]])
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
