//! The lattice of one polygonisation and the brick layout: how many cells and points a brick
//! has, how a brick's points are indexed, and the grid box derived from the settings.

use super::error::MeshError;
use super::{MeshSettings, Resolution, MAX_CELLS_PER_AXIS};
use crate::field::Field;
use glam::Vec3;

/// Cells along each side of a brick.
pub(super) const BRICK_CELLS: usize = 7;
/// Points along each side of a brick (one more than its cells): a row of points along x, two
/// 4-lane halves.
pub(super) const SIDE: usize = BRICK_CELLS + 1;
/// Points in one layer of a brick (a face: `SIDE` rows of `SIDE`); the index step along z.
pub(super) const LAYER: usize = SIDE * SIDE;
/// Points on a brick face (its 8 × 8 points).
pub(super) const FACE_POINTS: usize = LAYER;
/// Points in a brick. Point (i, j, k) has index `i + SIDE · j + LAYER · k`.
pub(super) const BRICK_POINTS: usize = LAYER * SIDE;
/// Index offset of corner c (bit 0: +x, bit 1: +y, bit 2: +z) from a cell's lower corner.
pub(super) const CORNER: [usize; 8] = [0, 1, SIDE, SIDE + 1, LAYER, LAYER + 1, LAYER + SIDE, LAYER + SIDE + 1];
/// Index step along each axis.
pub(super) const STEP: [usize; 3] = [1, SIDE, LAYER];
/// Most bricks in a grid.
pub(super) const MAX_BRICKS: usize = 1 << 21;

/// The lattice of one polygonisation: origin (model space), cell size h (metres), cells and
/// bricks along x, y, z.
#[derive(Debug, Clone, Copy)]
pub(super) struct Grid {
    pub(super) origin: Vec3,
    pub(super) h: f32,
    pub(super) cells: [u32; 3],
    pub(super) bricks: [usize; 3],
}

impl Grid {
    /// Lattice point `g` (in cells from the origin).
    pub(super) fn point(&self, g: [usize; 3]) -> Vec3 {
        // The same expression everywhere a point's coordinate is needed (bit-identical values
        // in neighbouring bricks).
        Vec3::new(self.coord(0, g[0]), self.coord(1, g[1]), self.coord(2, g[2]))
    }

    /// Coordinate along `axis` of lattice index `g`.
    #[inline(always)]
    pub(super) fn coord(&self, axis: usize, g: usize) -> f32 {
        self.origin[axis] + g as f32 * self.h
    }

    /// The grid of `settings` over the sources' supports (`support[i]` for source i), padded
    /// by a cell unless the box is fixed. None when no source has a positive strength (and no
    /// box is given).
    ///
    /// # Errors
    /// A grid of more than [`MAX_CELLS_PER_AXIS`] cells along an axis or [`MAX_BRICKS`] bricks.
    pub(super) fn derive(field: &Field, support: &[(Vec3, Vec3)], settings: &MeshSettings) -> Result<Option<Grid>, MeshError> {
        let (lo, hi, fixed) = match settings.bounds {
            Some((lo, hi)) => (lo, hi, true),
            None => {
                let mut b: Option<(Vec3, Vec3)> = None;
                for (s, &(lo, hi)) in field.sources().iter().zip(support) {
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
                    (h, ((lo / h).floor() - Vec3::ONE) * h, ((hi / h).ceil() + Vec3::ONE) * h)
                }
            }
        };
        let mut cells = [0u32; 3];
        for a in 0..3 {
            let n = ((top[a] - origin[a]) / h).round().max(1.0);
            if n > MAX_CELLS_PER_AXIS as f32 {
                return Err(MeshError::TooManyCells { cells: n, axis: ["x", "y", "z"][a] });
            }
            cells[a] = n as u32;
        }
        let bricks = cells.map(|c| (c as usize).div_ceil(BRICK_CELLS));
        if bricks.iter().product::<usize>() > MAX_BRICKS {
            return Err(MeshError::TooManyBricks { cells });
        }
        Ok(Some(Grid { origin, h, cells, bricks }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Source;

    #[test]
    fn cell_size_grids_are_anchored_at_multiples_of_the_cell_and_padded() {
        let mut field = Field::new();
        field.add(Source::ball(Vec3::new(0.33, 0.0, 0.0), 1.0, 0.5)).unwrap();
        let support: Vec<_> = field.sources().iter().map(|s| s.support_bounds()).collect();
        let grid = Grid::derive(&field, &support, &MeshSettings::new(0.5, Resolution::CellSize(0.1))).unwrap().unwrap();
        // Support x in [−0.17, 0.83]: floor −0.2 − 0.1, ceil 0.9 + 0.1.
        assert!((grid.origin.x + 0.3).abs() < 1e-6, "{}", grid.origin);
        assert_eq!(grid.cells, [13, 12, 12]);
        assert_eq!(grid.bricks, [2, 2, 2]);
    }

    #[test]
    fn too_fine_a_grid_is_refused_with_the_axis() {
        let mut field = Field::new();
        field.add(Source::ball(Vec3::ZERO, 1.0, 1.0)).unwrap();
        let support: Vec<_> = field.sources().iter().map(|s| s.support_bounds()).collect();
        let e = Grid::derive(&field, &support, &MeshSettings::new(0.5, Resolution::CellSize(1e-3))).unwrap_err();
        assert_eq!(e.to_string(), "the grid would need 2002 cells along x (at most 1024); use a larger cell size or a smaller resolution");
        let empty = Field::new();
        assert!(Grid::derive(&empty, &[], &MeshSettings::new(0.5, Resolution::Cells(10))).unwrap().is_none());
    }
}
