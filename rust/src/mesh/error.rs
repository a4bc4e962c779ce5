//! Why the mesher refused to run: bad settings, buffers or a grid too large.

use super::MAX_CELLS_PER_AXIS;
use glam::Vec3;
use thiserror::Error;

/// An error of the mesh module; its message says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The iso value is not a positive finite number.
    #[error("iso must be a positive finite number, got {0}")]
    Iso(f32),
    /// A cell count of 0 or above [`MAX_CELLS_PER_AXIS`].
    #[error("resolution must be between 1 and {MAX_CELLS_PER_AXIS} cells, got {0}")]
    Resolution(u32),
    /// A cell size that is not a positive finite number.
    #[error("cell size must be a positive finite number of metres, got {0}")]
    CellSize(f32),
    /// A fixed box whose min is not below its max, or not finite.
    #[error("box min {min} must be below max {max}, finite")]
    Box { min: Vec3, max: Vec3 },
    /// The grid would need more cells along `axis` than [`MAX_CELLS_PER_AXIS`].
    #[error("the grid would need {cells} cells along {axis} (at most {MAX_CELLS_PER_AXIS}); use a larger cell size or a smaller resolution")]
    TooManyCells { cells: f32, axis: &'static str },
    /// The grid would have more bricks than the mesher indexes.
    #[error("the grid {}×{}×{} is too large; use a larger cell size", cells[0], cells[1], cells[2])]
    TooManyBricks { cells: [u32; 3] },
    /// A buffer capacity of 0 or above [`crate::mesh::MeshBuffers::MAX_CAPACITY`].
    #[error("{what} capacity must be between 1 and {max}, got {got}")]
    Capacity { what: &'static str, max: usize, got: usize },
}
