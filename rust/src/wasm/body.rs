//! `RawBody`: the metaball body for JavaScript (web/src/body.ts). It owns the field, the
//! optional rig binding, the mesher's scratch and the output buffers (small at construction,
//! doubled when a mesh overflows, up to the limits given); JS reads positions, normals,
//! colours and indices through views (rebuilt when the buffers move).
//!
//! Per frame: write the pose into the pose buffers (or call `place` with arrays), then
//! `polygonize`; both allocate nothing once warm.

use super::error::{to_js, whole, InputError};
use super::layout::grid_stats;
use crate::field::{BodyDoc, Binding, Field, Kernel, Shape, Source};
use crate::limits::{DEFAULT_MAX_TRIANGLES, DEFAULT_MAX_VERTICES};
use crate::mesh::lanes::F4;
use crate::mesh::{Job, MeshBuffers, MeshSettings, MeshStats, Mesher, Resolution, MAX_PARTS};
use glam::Vec3;
use wasm_bindgen::prelude::*;

/// A metaball body owned by WASM.
#[wasm_bindgen]
pub struct RawBody {
    pub(super) field: Field,
    pub(super) binding: Option<Binding>,
    pose_positions: Vec<f32>,
    pose_rotations: Vec<f32>,
    pub(super) mesher: Mesher,
    pub(super) out: MeshBuffers,
    iso: f32,
    cell_size: Option<f32>,
    resolution: u32,
    bounds: Option<(Vec3, Vec3)>,
    pub(super) stats: MeshStats,
    /// The jobs of a frame made in parts (see `polygonizeBegin`), taken by `meshPart`.
    pub(super) jobs: Option<Box<[Option<Job<'static>>; MAX_PARTS]>>,
    pub(super) started: bool,
    /// Skinning weights of the mesh's vertices, made on request (`skinWeights`, for export).
    pub(super) skin: super::body_skin::SkinBuffers,
}

impl RawBody {
    fn with_field(field: Field, max_vertices: f64, max_triangles: f64) -> Result<RawBody, JsError> {
        let max = MeshBuffers::MAX_CAPACITY as u32;
        let (max_vertices, max_triangles) = (whole("maxVertices", max_vertices, max)?, whole("maxTriangles", max_triangles, max)?);
        let mv = if max_vertices == 0 { DEFAULT_MAX_VERTICES } else { max_vertices as usize };
        let mt = if max_triangles == 0 { DEFAULT_MAX_TRIANGLES } else { max_triangles as usize };
        Ok(RawBody {
            field,
            binding: None,
            pose_positions: Vec::new(),
            pose_rotations: Vec::new(),
            mesher: Mesher::new(),
            out: MeshBuffers::growing(mv, mt).map_err(to_js)?,
            iso: 0.5,
            cell_size: None,
            resolution: 64,
            bounds: None,
            stats: MeshStats::default(),
            jobs: None,
            started: false,
            skin: Default::default(),
        })
    }

    fn color(r: f32, g: f32, b: f32) -> Result<Option<[f32; 3]>, JsError> {
        // A finite negative red means "no colour of its own"; NaN is an error, not a default.
        if r < 0.0 && r.is_finite() {
            return Ok(None);
        }
        if !(g.is_finite() && b.is_finite() && r.is_finite()) {
            return Err(to_js(InputError::Colour));
        }
        Ok(Some([r, g, b]))
    }

    #[allow(clippy::too_many_arguments)]
    fn add_source(&mut self, shape: Shape, strength: f32, radius: f32, subtract: f32, group: u32, kernel: f64, rgb: [f32; 3]) -> Result<u32, JsError> {
        let source = Source {
            shape,
            kernel: RawBody::kernel(kernel)?,
            strength,
            radius,
            subtract,
            group: u8::try_from(group).unwrap_or(u8::MAX),
            color: RawBody::color(rgb[0], rgb[1], rgb[2])?,
        };
        self.field.add(source).map(|i| i as u32).map_err(to_js)
    }

    fn kernel(code: f64) -> Result<Kernel, JsError> {
        let code = whole("kernel code", code, u32::MAX)?;
        Kernel::from_code(code).ok_or_else(|| to_js(InputError::Kernel(code)))
    }
}

#[wasm_bindgen]
impl RawBody {
    /// An empty body with one group ("default") whose buffers grow up to `max_vertices`
    /// vertices and `max_triangles` triangles (0: the defaults of `crate::limits`, 131 072
    /// and 262 144); they start at 4 096 and 8 192 (or the limits, when smaller).
    ///
    /// # Errors
    /// A capacity above 16 777 216.
    #[wasm_bindgen(constructor)]
    pub fn new(max_vertices: f64, max_triangles: f64) -> Result<RawBody, JsError> {
        RawBody::with_field(Field::new(), max_vertices, max_triangles)
    }

    /// A body from a body document (JSON text) bound to a rig: `joint_names`, `bones` (pairs
    /// of joint indices in the rig's order) and `rest_positions` (x, y, z per joint).
    ///
    /// # Errors
    /// The document's parse or binding error, e.g. "source 3: bone hip–toe does not exist".
    #[wasm_bindgen(js_name = fromDoc)]
    pub fn from_doc(doc_json: &str, joint_names: Vec<String>, bones: &[u32], rest_positions: &[f32], max_vertices: f64, max_triangles: f64) -> Result<RawBody, JsError> {
        let doc = BodyDoc::from_json(doc_json).map_err(to_js)?;
        let (field, binding) = doc.bind(&joint_names, bones, rest_positions).map_err(to_js)?;
        let mut body = RawBody::with_field(field, max_vertices, max_triangles)?;
        if !(doc.iso.is_finite() && doc.iso > 0.0) {
            return Err(to_js(InputError::DocumentIso(doc.iso)));
        }
        body.iso = doc.iso;
        if let Some(h) = doc.cell_size {
            if !(h.is_finite() && h > 0.0) {
                return Err(to_js(InputError::DocumentCellSize(h)));
            }
            body.cell_size = Some(h);
        }
        if let Some(n) = doc.resolution {
            body.resolution = n;
        }
        body.pose_positions = rest_positions.to_vec();
        body.pose_rotations = [0.0, 0.0, 0.0, 1.0].repeat(binding.bone_count());
        body.binding = Some(binding);
        Ok(body)
    }

    /// True when this module was built with wasm simd128.
    #[wasm_bindgen(js_name = simd)]
    pub fn simd() -> bool {
        F4::SIMD
    }

    /// Removes every source (keeps groups) and drops the rig binding.
    ///
    /// # Errors
    /// A frame made in parts is running (see `polygonizeBegin`).
    pub fn clear(&mut self) -> Result<(), JsError> {
        self.idle()?;
        self.field.clear();
        self.binding = None;
        Ok(())
    }

    /// Adds a group; returns its index.
    ///
    /// # Errors
    /// A repeated name, more than 32 groups, or a non-finite colour.
    #[wasm_bindgen(js_name = addGroup)]
    pub fn add_group(&mut self, name: &str, r: f32, g: f32, b: f32) -> Result<u32, JsError> {
        self.idle()?;
        let c = RawBody::color(r, g, b)?.unwrap_or(crate::field::DEFAULT_COLOR);
        self.field.add_group(name, c).map(u32::from).map_err(to_js)
    }

    /// Makes groups `a` and `b` blend (sum) with each other.
    #[wasm_bindgen(js_name = setBlend)]
    pub fn set_blend(&mut self, a: f64, b: f64) -> Result<(), JsError> {
        self.idle()?;
        let (a, b) = (whole("group", a, u32::MAX)?, whole("group", b, u32::MAX)?);
        let (a, b) = (u8::try_from(a).unwrap_or(u8::MAX), u8::try_from(b).unwrap_or(u8::MAX));
        self.field.set_blend(a, b).map_err(to_js)
    }

    /// The index of a group by name, or -1.
    #[wasm_bindgen(js_name = groupIndex)]
    pub fn group_index(&self, name: &str) -> i32 {
        self.field.group_index(name).map_or(-1, i32::from)
    }

    #[wasm_bindgen(getter, js_name = groupCount)]
    pub fn group_count(&self) -> u32 {
        self.field.groups().len() as u32
    }

    #[wasm_bindgen(getter, js_name = sourceCount)]
    pub fn source_count(&self) -> u32 {
        self.field.sources().len() as u32
    }

    /// Adds a ball at (x, y, z) (metres); `radius` is the support radius (ignored by the
    /// three kernel, which uses `subtract`); `kernel` 0 polynomial, 1 inverseSquare, 2 three;
    /// colour (r, g, b) linear in [0, 1], r < 0 for the group's. Returns the source index.
    ///
    /// # Errors
    /// NaN or infinite numbers, zero strength, negative radius, unknown group or kernel.
    #[wasm_bindgen(js_name = addBall)]
    #[allow(clippy::too_many_arguments)]
    pub fn add_ball(&mut self, x: f32, y: f32, z: f32, strength: f32, radius: f32, subtract: f32, group: f64, kernel: f64, r: f32, g: f32, b: f32) -> Result<u32, JsError> {
        self.idle()?;
        let group = whole("group", group, u32::MAX)?;
        self.add_source(Shape::Ball(Vec3::new(x, y, z)), strength, radius, subtract, group, kernel, [r, g, b])
    }

    /// Adds a capsule from (ax, ay, az) to (bx, by, bz); other arguments as `addBall`.
    #[wasm_bindgen(js_name = addCapsule)]
    #[allow(clippy::too_many_arguments)]
    pub fn add_capsule(&mut self, ax: f32, ay: f32, az: f32, bx: f32, by: f32, bz: f32, strength: f32, radius: f32, subtract: f32, group: f64, kernel: f64, r: f32, g: f32, b: f32) -> Result<u32, JsError> {
        self.idle()?;
        let group = whole("group", group, u32::MAX)?;
        self.add_source(Shape::Capsule(Vec3::new(ax, ay, az), Vec3::new(bx, by, bz)), strength, radius, subtract, group, kernel, [r, g, b])
    }

    /// True when the body follows a rig (made by `fromDoc`, not cleared since).
    #[wasm_bindgen(getter)]
    pub fn bound(&self) -> bool {
        self.binding.is_some()
    }

    /// Moves the bound sources to the pose held in the pose buffers. Allocates nothing.
    ///
    /// # Errors
    /// Not bound, or NaN in the pose (the sources then keep their previous place).
    #[wasm_bindgen(js_name = placeFromPose)]
    pub fn place_from_pose(&mut self) -> Result<(), JsError> {
        self.idle()?;
        let binding = self.binding.as_ref().ok_or_else(|| to_js(InputError::NotBound))?;
        binding.place(&mut self.field, &self.pose_positions, &self.pose_rotations).map_err(to_js)
    }

    /// Moves the bound sources to a pose given as arrays (copied in by wasm-bindgen).
    ///
    /// # Errors
    /// As `placeFromPose`, plus wrong lengths.
    pub fn place(&mut self, positions: &[f32], rotations: &[f32]) -> Result<(), JsError> {
        self.idle()?;
        let binding = self.binding.as_ref().ok_or_else(|| to_js(InputError::NotBound))?;
        binding.place(&mut self.field, positions, rotations).map_err(to_js)?;
        self.pose_positions.copy_from_slice(positions);
        self.pose_rotations.copy_from_slice(rotations);
        Ok(())
    }

    /// Polygonises over a fixed box instead of the sources' support box (e.g. to match
    /// three.js MarchingCubes' grid).
    #[wasm_bindgen(js_name = setBounds)]
    pub fn set_bounds(&mut self, min_x: f32, min_y: f32, min_z: f32, max_x: f32, max_y: f32, max_z: f32) -> Result<(), JsError> {
        let (lo, hi) = (Vec3::new(min_x, min_y, min_z), Vec3::new(max_x, max_y, max_z));
        if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
            return Err(to_js(InputError::Box { lo, hi }));
        }
        self.bounds = Some((lo, hi));
        Ok(())
    }

    /// Back to the box derived from the sources.
    #[wasm_bindgen(js_name = clearBounds)]
    pub fn clear_bounds(&mut self) {
        self.bounds = None;
    }

    /// Polygonises the field. `iso` ≤ 0: the body's (0.5, or the document's); NaN is refused;
    /// `cell_size` > 0 wins over `resolution` (cells along the longest side); both 0: the
    /// document's cell size, else its resolution (64). Returns the triangle count.
    ///
    /// # Errors
    /// Bad numbers (the last mesh stays) or a grid too large (the mesh is then empty).
    pub fn polygonize(&mut self, iso: f32, cell_size: f32, resolution: f64) -> Result<u32, JsError> {
        self.idle()?;
        let settings = self.settings(iso, cell_size, resolution)?;
        match self.mesher.polygonize(&self.field, &settings, &mut self.out) {
            Ok(s) => {
                self.stats = s;
                Ok(s.triangles as u32)
            }
            Err(e) => {
                self.stats = MeshStats::default();
                Err(to_js(e))
            }
        }
    }

    /// Refuses calls while a frame made in parts runs (see `polygonizeBegin`).
    pub(super) fn idle(&self) -> Result<(), JsError> {
        if self.started {
            return Err(to_js(InputError::FrameRunning));
        }
        Ok(())
    }

    /// The mesh settings from `polygonize`'s arguments.
    pub(super) fn settings(&self, iso: f32, cell_size: f32, resolution: f64) -> Result<MeshSettings, JsError> {
        let resolution = whole("resolution", resolution, u32::MAX)?;
        if iso.is_nan() || cell_size.is_nan() {
            return Err(to_js(InputError::MeshNumbers { iso, cell_size }));
        }
        let iso = if iso > 0.0 { iso } else if iso.is_nan() || iso == 0.0 { self.iso } else { iso };
        let res = if cell_size > 0.0 || cell_size.is_infinite() {
            Resolution::CellSize(cell_size)
        } else if resolution > 0 {
            Resolution::Cells(resolution)
        } else if let Some(h) = self.cell_size {
            Resolution::CellSize(h)
        } else {
            Resolution::Cells(self.resolution)
        };
        if cell_size < 0.0 {
            return Err(to_js(InputError::CellSize(cell_size)));
        }
        let settings = MeshSettings { iso, resolution: res, bounds: self.bounds };
        // Refused settings leave the last mesh as it was.
        settings.validate().map_err(to_js)?;
        Ok(settings)
    }

    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> u32 {
        self.out.vertex_count() as u32
    }

    #[wasm_bindgen(getter, js_name = triangleCount)]
    pub fn triangle_count(&self) -> u32 {
        self.out.triangle_count() as u32
    }

    /// True when the last mesh did not fit the buffers (it was cut short, still valid).
    #[wasm_bindgen(getter)]
    pub fn overflow(&self) -> bool {
        self.out.overflow()
    }

    /// The vertex capacity now (the views' length / 3); it doubles when a mesh overflows.
    #[wasm_bindgen(getter, js_name = maxVertices)]
    pub fn max_vertices(&self) -> u32 {
        self.out.max_vertices() as u32
    }

    /// The triangle capacity now (the index view's length / 3).
    #[wasm_bindgen(getter, js_name = maxTriangles)]
    pub fn max_triangles(&self) -> u32 {
        self.out.max_triangles() as u32
    }

    /// The vertex capacity the buffers may grow to (the constructor's `max_vertices`).
    #[wasm_bindgen(getter, js_name = vertexLimit)]
    pub fn vertex_limit(&self) -> u32 {
        self.out.limit_vertices() as u32
    }

    /// The triangle capacity the buffers may grow to.
    #[wasm_bindgen(getter, js_name = triangleLimit)]
    pub fn triangle_limit(&self) -> u32 {
        self.out.limit_triangles() as u32
    }

    /// Bytes held by the mesh buffers now (positions, normals, colours, indices).
    #[wasm_bindgen(getter, js_name = bufferBytes)]
    pub fn buffer_bytes(&self) -> u32 {
        self.out.bytes() as u32
    }

    /// The default iso value (document or 0.5).
    #[wasm_bindgen(getter)]
    pub fn iso(&self) -> f32 {
        self.iso
    }

    /// The last grid, laid out as [`grid_stats`] (cells, cell size, bricks, touched, evaluated).
    #[wasm_bindgen(js_name = gridStats)]
    pub fn grid_stats(&self) -> Vec<f32> {
        let s = &self.stats;
        let mut out = vec![0.0; grid_stats::LEN];
        for (k, &n) in s.cells.iter().enumerate() {
            out[grid_stats::CELLS + k] = n as f32;
        }
        out[grid_stats::CELL_SIZE] = s.cell_size;
        out[grid_stats::BRICKS] = s.bricks as f32;
        out[grid_stats::TOUCHED] = s.bricks_touched as f32;
        out[grid_stats::EVALUATED] = s.bricks_evaluated as f32;
        out
    }
}

buffer_views!(RawBody {
    "Address of the pose positions input (f32, 3 per joint): write the rig's joint positions here, then call `placeFromPose`."
        => posePositionsPtr / posePositionsLen: f32 = |s| s.pose_positions;
    "Address of the pose rotations input (f32, x, y, z, w per bone, rest-relative)."
        => poseRotationsPtr / poseRotationsLen: f32 = |s| s.pose_rotations;
    "Address of the vertex positions (f32, 3 per vertex, full capacity)."
        => positionsPtr / positionsLen: f32 = |s| s.out.positions();
    "Address of the vertex normals (f32, 3 per vertex, full capacity)."
        => normalsPtr / normalsLen: f32 = |s| s.out.normals();
    "Address of the vertex colours (f32, linear RGB per vertex, full capacity)."
        => colorsPtr / colorsLen: f32 = |s| s.out.colors();
    "Address of the triangle indices (u32, 3 per triangle, full capacity)."
        => indicesPtr / indicesLen: u32 = |s| s.out.indices();
});
