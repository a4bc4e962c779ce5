//! Vertex sharing between bricks: each brick hands the vertices on its upper faces to the
//! bricks above it through face planes (no hash of edges), so every crossed edge of the grid
//! gets one vertex even where bricks meet; and the field values on the upper faces of
//! one-group bricks, handed up the same way (see [`FaceValues`]).

use super::capacity::reserve_len;
use super::grid::{FACE_POINTS, LAYER, MAX_BRICKS};

/// Vertices on bricks' upper faces, handed on to the bricks above them (no hashing).
///
/// Bricks run in x, then y, then z order, and a brick's upper faces are its neighbours'
/// lower faces. Each face plane holds its 64 points' two in-plane edges: one plane for the
/// x neighbour (the next brick), a row of `nbx` planes for the y neighbours, a layer of
/// `nbx · nby` planes for the z neighbours; each is read by the one brick above before that
/// brick overwrites it with its own upper face. A slot is `serial << 32 | vertex`, written by
/// the brick with that serial; a plane's owner is the last brick that wrote it, so a reader
/// takes a slot only when the owner is its neighbour, marched this frame, and wrote that slot.
#[derive(Debug, Clone, Default)]
pub(super) struct Faces {
    pub(super) slots: Vec<u64>,
    /// (brick index, serial) of each plane's last writer: x plane, y row, z layer.
    owner: Vec<(u32, u32)>,
    nbx: usize,
    /// Serial of the last marched brick (never reset within a frame).
    serial: u32,
    /// Serial before this frame's first brick.
    frame_start: u32,
}

/// Slots per face plane: 64 points × 2 in-plane edges.
const FACE: usize = 2 * LAYER;

impl Faces {
    /// Sizes the planes for a grid of `bricks` and starts a frame.
    pub(super) fn begin(&mut self, bricks: [usize; 3]) {
        let planes = 1 + bricks[0] + bricks[0] * bricks[1];
        if self.owner.len() < planes {
            reserve_len(&mut self.owner, planes);
            self.owner.resize(planes, (u32::MAX, 0));
            reserve_len(&mut self.slots, planes * FACE);
            self.slots.resize(planes * FACE, 0);
        }
        self.nbx = bricks[0];
        if self.serial > u32::MAX - 2 * MAX_BRICKS as u32 {
            // Serials would wrap within a frame: forget every stamp.
            self.slots.fill(0);
            self.owner.fill((u32::MAX, 0));
            self.serial = 0;
        }
        self.frame_start = self.serial;
    }

    /// The plane of `face` (0 x, 1 y, 2 z) below brick (bi, bj) in its row and layer.
    #[inline]
    fn plane(&self, face: usize, bi: usize, bj: usize) -> usize {
        match face {
            0 => 0,
            1 => 1 + bi,
            _ => 1 + self.nbx + bi + self.nbx * bj,
        }
    }
}

/// A brick's view of its three lower faces: for each, the plane and the serial its slots
/// must carry (0: no usable neighbour).
#[derive(Clone, Copy)]
pub(super) struct Lower {
    pub(super) base: [usize; 3],
    pub(super) serial: [u32; 3],
    pub(super) own: u32,
}

impl Lower {
    /// Claims brick `b` = (bi, bj, bk)'s upper planes and notes which lower ones hold its
    /// neighbours' vertices.
    pub(super) fn claim(faces: &mut Faces, b: usize, [bi, bj, bk]: [usize; 3], bricks: [usize; 3]) -> Lower {
        faces.serial += 1;
        let own = faces.serial;
        let below = [(bi > 0, b.wrapping_sub(1)), (bj > 0, b.wrapping_sub(bricks[0])), (bk > 0, b.wrapping_sub(bricks[0] * bricks[1]))];
        let mut lower = Lower { base: [0; 3], serial: [0; 3], own };
        for (f, &(exists, nb)) in below.iter().enumerate() {
            let plane = faces.plane(f, bi, bj);
            let (owner, serial) = faces.owner[plane];
            if exists && owner == nb as u32 && serial > faces.frame_start {
                lower.serial[f] = serial;
            }
            lower.base[f] = plane * FACE;
            faces.owner[plane] = (b as u32, own);
        }
        lower
    }
}

impl Faces {
    /// The slots brick `b` left on its upper z face (column `column` = bi + nbx · bj) when it
    /// marched this frame and is still that plane's last writer: its serial and the plane's
    /// 128 slots (a slot holds a vertex of `b` when its upper half is that serial).
    pub(super) fn upper_z(&self, column: usize, b: usize) -> Option<(u32, &[u64])> {
        self.last_written(1 + self.nbx + column, b)
    }

    /// As [`Faces::upper_z`], for brick `b`'s upper y face (in x position `bi` of its row).
    pub(super) fn upper_y(&self, bi: usize, b: usize) -> Option<(u32, &[u64])> {
        self.last_written(1 + bi, b)
    }

    fn last_written(&self, plane: usize, b: usize) -> Option<(u32, &[u64])> {
        let (owner, serial) = *self.owner.get(plane)?;
        (owner == b as u32 && serial > self.frame_start).then(|| (serial, &self.slots[plane * FACE..plane * FACE + FACE]))
    }
}

/// F on the upper z faces of the last layer of bricks (one per brick column) and the upper
/// y faces of the last row (one per x), each with the brick that wrote it, the frame and the
/// brick's group: a brick takes a face only from its neighbour below, evaluated this frame.
#[derive(Default, Clone)]
pub(super) struct FaceValues {
    pub(super) z: Vec<[f32; FACE_POINTS]>,
    pub(super) z_owner: Vec<(u32, u32, u8)>,
    pub(super) y: Vec<[f32; FACE_POINTS]>,
    pub(super) y_owner: Vec<(u32, u32, u8)>,
    /// This frame's stamp (never 0).
    pub(super) frame: u32,
}

impl FaceValues {
    /// Sizes the faces for a grid of `bricks` and starts a frame.
    pub(super) fn begin(&mut self, bricks: [usize; 3]) {
        let (nz, ny) = (bricks[0] * bricks[1], bricks[0]);
        if self.z.len() < nz {
            reserve_len(&mut self.z, nz);
            self.z.resize(nz, [0.0; FACE_POINTS]);
            reserve_len(&mut self.z_owner, nz);
            self.z_owner.resize(nz, (u32::MAX, 0, 0));
        }
        if self.y.len() < ny {
            reserve_len(&mut self.y, ny);
            self.y.resize(ny, [0.0; FACE_POINTS]);
            reserve_len(&mut self.y_owner, ny);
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
