//! Sparse, output-sensitive marching cubes into reusable buffers (issue 4).
//!
//! The grid box is derived from the sources' supports (or fixed by the caller) and cut into
//! bricks of 7³ cells (8³ corner points: two 4-lane rows per x run). Each frame:
//! 1. sources are binned into the bricks their support touches (counting sort, no allocation);
//! 2. an interval bound on each touched brick (nearest/farthest distance to each source) skips
//!    bricks that are wholly inside or outside (bounds.rs; for a plain sum, all bricks at once,
//!    source by source);
//! 3. the remaining bricks evaluate the field at their 512 points, 4 lanes at a time
//!    (wasm simd128 when built with it), each source only over the rows its support reaches
//!    (eval.rs); a one-group brick copies its lower z and y faces from the bricks below;
//! 4. each crossed edge gets one vertex (made by the first brick that meets it and handed to
//!    the bricks above through face planes, see faces.rs), with analytic normals (4 vertices
//!    at a time over the brick's balls) and colours from the brick's sources; then the mixed
//!    cells emit triangles from the 256-case table as indices into those vertices.
//!
//! Grid bricks are untouched where no source reaches: the cost follows the surface, not the
//! box volume.

mod bin;
mod bounds;
mod brick;
mod brick_sources;
mod buffers;
mod capacity;
mod error;
mod eval;
mod faces;
mod grid;
mod mesher;
mod normals;
mod slabs;
pub mod tables;
mod triangles;
mod vertices;

/// The 4-lane type the evaluators are written against (it lives with the field's kernels).
pub use crate::field::lanes;
pub use buffers::{MeshBuffers, PartRange, INITIAL_VERTICES, MAX_PARTS};
pub use error::MeshError;
pub use mesher::{Job, Mesher};

use glam::Vec3;

/// The most cells along one axis of the grid.
pub const MAX_CELLS_PER_AXIS: u32 = 1024;

/// How fine the grid is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution {
    /// Cells along the longest side of the box (the cell size then follows the box).
    Cells(u32),
    /// Cell size in metres; the lattice is anchored at multiples of it in model space, so a
    /// moving body does not make the surface swim.
    CellSize(f32),
}

/// What to polygonise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSettings {
    /// The iso value (> 0): the surface is F = iso, the inside F > iso.
    pub iso: f32,
    pub resolution: Resolution,
    /// A fixed box (min, max) in model space instead of the sources' support box. Surfaces
    /// crossing its sides are left open there.
    pub bounds: Option<(Vec3, Vec3)>,
}

impl MeshSettings {
    /// Iso value and resolution, box from the sources.
    pub fn new(iso: f32, resolution: Resolution) -> MeshSettings {
        MeshSettings { iso, resolution, bounds: None }
    }

    /// Checks the numbers.
    ///
    /// # Errors
    /// A non-positive or non-finite iso value, cell size or cell count, or a bad box.
    pub fn validate(&self) -> Result<(), MeshError> {
        if !(self.iso.is_finite() && self.iso > 0.0) {
            return Err(MeshError::Iso(self.iso));
        }
        match self.resolution {
            Resolution::Cells(n) if n == 0 || n > MAX_CELLS_PER_AXIS => return Err(MeshError::Resolution(n)),
            Resolution::CellSize(h) if !(h.is_finite() && h > 0.0) => return Err(MeshError::CellSize(h)),
            _ => {}
        }
        if let Some((lo, hi)) = self.bounds {
            if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
                return Err(MeshError::Box { min: lo, max: hi });
            }
        }
        Ok(())
    }
}

/// What one polygonisation did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshStats {
    pub vertices: usize,
    pub triangles: usize,
    /// The mesh did not fit the buffers and was cut short.
    pub overflow: bool,
    /// Cells along x, y, z.
    pub cells: [u32; 3],
    /// Cell size (metres).
    pub cell_size: f32,
    /// Bricks in the grid box.
    pub bricks: usize,
    /// Bricks some source's support reaches.
    pub bricks_touched: usize,
    /// Bricks whose field was evaluated (not skipped by the interval bound).
    pub bricks_evaluated: usize,
    /// Lower brick faces whose values were copied from the brick below instead of evaluated
    /// (z and y faces of one-group bricks; at most 2 per evaluated brick).
    pub faces_copied: usize,
    /// Vertices of a slab's first layer replaced by the slab below's (a frame made in parts;
    /// the replaced copies stay in the buffers, unused).
    pub seam_welds: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_settings_are_refused_with_what_to_change() {
        let msg = |s: MeshSettings| s.validate().unwrap_err().to_string();
        assert_eq!(msg(MeshSettings::new(-1.0, Resolution::Cells(10))), "iso must be a positive finite number, got -1");
        assert_eq!(msg(MeshSettings::new(0.5, Resolution::Cells(0))), "resolution must be between 1 and 1024 cells, got 0");
        assert_eq!(msg(MeshSettings::new(0.5, Resolution::CellSize(f32::NAN))), "cell size must be a positive finite number of metres, got NaN");
        let boxed = MeshSettings { bounds: Some((Vec3::ONE, Vec3::ZERO)), ..MeshSettings::new(0.5, Resolution::Cells(10)) };
        assert_eq!(msg(boxed), "box min [1, 1, 1] must be below max [0, 0, 0], finite");
        assert_eq!(MeshBuffers::new(0, 10).unwrap_err().to_string(), "vertex capacity must be between 1 and 16777216, got 0");
    }
}
