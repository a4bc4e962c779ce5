//! `RawBody`: the metaball body for JavaScript (web/src/body.ts). It owns the field, the
//! optional rig binding, the mesher's scratch and the output buffers (allocated once at
//! construction); JS reads positions, normals, colours and indices through views.
//!
//! Per frame: write the pose into the pose buffers (or call `place` with arrays), then
//! `polygonize`; both allocate nothing once warm.

use crate::field::{BodyDoc, Binding, Field, Kernel, Shape, Source};
use crate::mesh::lanes::F4;
use crate::mesh::{Job, MeshBuffers, MeshSettings, MeshStats, Mesher, Resolution, MAX_PARTS};
use glam::Vec3;
use wasm_bindgen::prelude::*;

/// Default capacity: 131 072 vertices (4.5 MiB) and 262 144 triangles (3 MiB).
pub const DEFAULT_MAX_VERTICES: u32 = 1 << 17;
/// See [`DEFAULT_MAX_VERTICES`].
pub const DEFAULT_MAX_TRIANGLES: u32 = 1 << 18;

fn js(msg: impl AsRef<str>) -> JsError {
    JsError::new(msg.as_ref())
}

/// A metaball body owned by WASM.
#[wasm_bindgen]
pub struct RawBody {
    field: Field,
    binding: Option<Binding>,
    pose_positions: Vec<f32>,
    pose_rotations: Vec<f32>,
    mesher: Mesher,
    out: MeshBuffers,
    iso: f32,
    cell_size: Option<f32>,
    resolution: u32,
    bounds: Option<(Vec3, Vec3)>,
    stats: MeshStats,
    /// The jobs of a frame made in parts (see `polygonizeBegin`), taken by `meshPart`.
    jobs: Option<Box<[Option<Job<'static>>; MAX_PARTS]>>,
    started: bool,
}

/// Runs part `part` of the frame whose jobs are at `jobs` (`RawBody.jobsPtr`), on the
/// calling thread. Returns false when that part has already run or does not exist.
///
/// Each part runs once; parts may run at the same time on different threads.
#[wasm_bindgen(js_name = meshPart)]
pub fn mesh_part(jobs: usize, part: u32) -> bool {
    if jobs == 0 || part as usize >= MAX_PARTS || !jobs.is_multiple_of(std::mem::align_of::<Option<Job<'static>>>()) {
        return false;
    }
    // SAFETY: `jobs` is the address of a body's job table (`jobsPtr`), alive until its
    // `polygonizeFinish`; each slot is touched only by the one call that takes its job.
    let slot = unsafe { &mut *(jobs as *mut Option<Job<'static>>).add(part as usize) };
    match slot.take() {
        Some(job) => {
            job.run();
            true
        }
        None => false,
    }
}

impl RawBody {
    fn with_field(field: Field, max_vertices: f64, max_triangles: f64) -> Result<RawBody, JsError> {
        let max = MeshBuffers::MAX_CAPACITY as u32;
        let (max_vertices, max_triangles) = (super::whole("maxVertices", max_vertices, max)?, super::whole("maxTriangles", max_triangles, max)?);
        let mv = if max_vertices == 0 { DEFAULT_MAX_VERTICES } else { max_vertices };
        let mt = if max_triangles == 0 { DEFAULT_MAX_TRIANGLES } else { max_triangles };
        Ok(RawBody {
            field,
            binding: None,
            pose_positions: Vec::new(),
            pose_rotations: Vec::new(),
            mesher: Mesher::new(),
            out: MeshBuffers::new(mv as usize, mt as usize).map_err(|e| js(e.to_string()))?,
            iso: 0.5,
            cell_size: None,
            resolution: 64,
            bounds: None,
            stats: MeshStats::default(),
            jobs: None,
            started: false,
        })
    }

    fn color(r: f32, g: f32, b: f32) -> Result<Option<[f32; 3]>, JsError> {
        // A finite negative red means "no colour of its own"; NaN is an error, not a default.
        if r < 0.0 && r.is_finite() {
            return Ok(None);
        }
        if !(g.is_finite() && b.is_finite() && r.is_finite()) {
            return Err(js("colour components must be finite"));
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
        self.field.add(source).map(|i| i as u32).map_err(|e| js(e.to_string()))
    }

    fn kernel(code: f64) -> Result<Kernel, JsError> {
        let code = super::whole("kernel code", code, u32::MAX)?;
        Kernel::from_code(code).ok_or_else(|| js(format!("unknown kernel code {code} (0 polynomial, 1 inverseSquare, 2 three)")))
    }
}

#[wasm_bindgen]
impl RawBody {
    /// An empty body with one group ("default") and room for `max_vertices` vertices and
    /// `max_triangles` triangles (0: the defaults, 131 072 and 262 144).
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
        let doc = BodyDoc::from_json(doc_json).map_err(|e| js(e.to_string()))?;
        let (field, binding) = doc.bind(&joint_names, bones, rest_positions).map_err(|e| js(e.to_string()))?;
        let mut body = RawBody::with_field(field, max_vertices, max_triangles)?;
        if !(doc.iso.is_finite() && doc.iso > 0.0) {
            return Err(js(format!("body document: iso must be a positive finite number, got {}", doc.iso)));
        }
        body.iso = doc.iso;
        if let Some(h) = doc.cell_size {
            if !(h.is_finite() && h > 0.0) {
                return Err(js(format!("body document: cellSize must be a positive finite number of metres, got {h}")));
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
        self.field.add_group(name, c).map(u32::from).map_err(|e| js(e.to_string()))
    }

    /// Makes groups `a` and `b` blend (sum) with each other.
    #[wasm_bindgen(js_name = setBlend)]
    pub fn set_blend(&mut self, a: f64, b: f64) -> Result<(), JsError> {
        self.idle()?;
        let (a, b) = (super::whole("group", a, u32::MAX)?, super::whole("group", b, u32::MAX)?);
        let (a, b) = (u8::try_from(a).unwrap_or(u8::MAX), u8::try_from(b).unwrap_or(u8::MAX));
        self.field.set_blend(a, b).map_err(|e| js(e.to_string()))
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
        let group = super::whole("group", group, u32::MAX)?;
        self.add_source(Shape::Ball(Vec3::new(x, y, z)), strength, radius, subtract, group, kernel, [r, g, b])
    }

    /// Adds a capsule from (ax, ay, az) to (bx, by, bz); other arguments as `addBall`.
    #[wasm_bindgen(js_name = addCapsule)]
    #[allow(clippy::too_many_arguments)]
    pub fn add_capsule(&mut self, ax: f32, ay: f32, az: f32, bx: f32, by: f32, bz: f32, strength: f32, radius: f32, subtract: f32, group: f64, kernel: f64, r: f32, g: f32, b: f32) -> Result<u32, JsError> {
        self.idle()?;
        let group = super::whole("group", group, u32::MAX)?;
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
        let binding = self.binding.as_ref().ok_or_else(|| js("this body is not bound to a rig (use Body.forRig)"))?;
        binding.place(&mut self.field, &self.pose_positions, &self.pose_rotations).map_err(|e| js(e.to_string()))
    }

    /// Moves the bound sources to a pose given as arrays (copied in by wasm-bindgen).
    ///
    /// # Errors
    /// As `placeFromPose`, plus wrong lengths.
    pub fn place(&mut self, positions: &[f32], rotations: &[f32]) -> Result<(), JsError> {
        self.idle()?;
        let binding = self.binding.as_ref().ok_or_else(|| js("this body is not bound to a rig (use Body.forRig)"))?;
        binding.place(&mut self.field, positions, rotations).map_err(|e| js(e.to_string()))?;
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
            return Err(js(format!("box min {lo} must be below max {hi}, finite")));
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
                Err(js(e.to_string()))
            }
        }
    }

    /// Starts a frame made in up to `parts` slabs on several threads (the arguments as
    /// [`RawBody::polygonize`]): returns the number of slabs n (0: nothing to mesh). Then
    /// call `meshPart(jobsPtr, p)` once for each p < n, from any threads sharing this
    /// module's memory, and `polygonizeFinish()` when all have returned. Until then, call
    /// nothing else on this body. Part p's mesh lies in `partRange(p)`.
    ///
    /// # Errors
    /// As `polygonize`; and a frame already started.
    #[wasm_bindgen(js_name = polygonizeBegin)]
    pub fn polygonize_begin(&mut self, iso: f32, cell_size: f32, resolution: f64, parts: u32) -> Result<u32, JsError> {
        self.idle()?;
        if parts == 0 || parts as usize > MAX_PARTS {
            return Err(js(format!("parts must be between 1 and {MAX_PARTS}, got {parts}")));
        }
        let settings = self.settings(iso, cell_size, resolution)?;
        let n = match self.mesher.begin(&self.field, &settings, &mut self.out, parts as usize) {
            Ok(n) => n,
            Err(e) => {
                self.stats = MeshStats::default();
                return Err(js(e.to_string()));
            }
        };
        let mut jobs = self.mesher.jobs(&self.field, &mut self.out);
        let table = self.jobs.get_or_insert_with(Default::default);
        for slot in table.iter_mut() {
            // SAFETY: the jobs borrow this body's field, mesher and buffers, which stay in
            // place (the body is boxed by wasm-bindgen) and untouched until
            // `polygonizeFinish` drops the jobs: every other method checks `idle` first.
            *slot = jobs.next().map(|job| unsafe { std::mem::transmute::<Job<'_>, Job<'static>>(job) });
        }
        self.started = true;
        Ok(n as u32)
    }

    /// Address of the jobs of the frame started by `polygonizeBegin` (for `meshPart`).
    #[wasm_bindgen(js_name = jobsPtr)]
    pub fn jobs_ptr(&self) -> usize {
        self.jobs.as_ref().map_or(0, |t| t.as_ptr() as usize)
    }

    /// Ends a frame started by `polygonizeBegin` once every part has run: welds the slabs
    /// and returns the triangle count.
    ///
    /// # Errors
    /// No frame started, or a part that has not run.
    #[wasm_bindgen(js_name = polygonizeFinish)]
    pub fn polygonize_finish(&mut self) -> Result<u32, JsError> {
        if !self.started {
            return Err(js("no frame started: call polygonizeBegin first"));
        }
        let pending = self.jobs.as_ref().map_or(0, |t| t.iter().filter(|j| j.is_some()).count());
        if pending > 0 {
            return Err(js(format!("{pending} part(s) of the frame have not run: call meshPart for each")));
        }
        self.started = false;
        self.stats = self.mesher.finish(&mut self.out);
        Ok(self.stats.triangles as u32)
    }

    /// How many parts the last mesh was made in (1 after `polygonize`).
    #[wasm_bindgen(getter, js_name = partCount)]
    pub fn part_count(&self) -> u32 {
        self.out.part_count() as u32
    }

    /// Part p's range: first vertex, vertices, first triangle, triangles.
    #[wasm_bindgen(js_name = partRange)]
    pub fn part_range(&self, p: u32) -> Result<Vec<u32>, JsError> {
        if p as usize >= self.out.part_count() {
            return Err(js(format!("part {p} out of range (the mesh has {} parts)", self.out.part_count())));
        }
        let r = self.out.part(p as usize);
        Ok(vec![r.first_vertex as u32, r.vertices as u32, r.first_triangle as u32, r.triangles as u32])
    }

    /// Refuses calls while a frame made in parts runs (see `polygonizeBegin`).
    fn idle(&self) -> Result<(), JsError> {
        if self.started {
            return Err(js("a frame made in parts is running: call polygonizeFinish first"));
        }
        Ok(())
    }

    /// The mesh settings from `polygonize`'s arguments.
    fn settings(&self, iso: f32, cell_size: f32, resolution: f64) -> Result<MeshSettings, JsError> {
        let resolution = super::whole("resolution", resolution, u32::MAX)?;
        if iso.is_nan() || cell_size.is_nan() {
            return Err(js(format!("iso and cell size must be numbers (0: the body's), got {iso} and {cell_size}")));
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
            return Err(js(format!("cell size must be a positive finite number of metres, got {cell_size}")));
        }
        let settings = MeshSettings { iso, resolution: res, bounds: self.bounds };
        // Refused settings leave the last mesh as it was.
        settings.validate().map_err(|e| js(e.to_string()))?;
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

    #[wasm_bindgen(getter, js_name = maxVertices)]
    pub fn max_vertices(&self) -> u32 {
        self.out.max_vertices() as u32
    }

    #[wasm_bindgen(getter, js_name = maxTriangles)]
    pub fn max_triangles(&self) -> u32 {
        self.out.max_triangles() as u32
    }

    /// The default iso value (document or 0.5).
    #[wasm_bindgen(getter)]
    pub fn iso(&self) -> f32 {
        self.iso
    }

    /// Last grid: cells x, y, z, cell size, bricks, touched, evaluated.
    #[wasm_bindgen(js_name = gridStats)]
    pub fn grid_stats(&self) -> Vec<f32> {
        let s = &self.stats;
        vec![s.cells[0] as f32, s.cells[1] as f32, s.cells[2] as f32, s.cell_size, s.bricks as f32, s.bricks_touched as f32, s.bricks_evaluated as f32]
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
