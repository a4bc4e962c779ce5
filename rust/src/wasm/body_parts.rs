//! A frame of `RawBody` made in parts, for threads (web/src/body.ts does not use it; the
//! threaded build's pool does): `polygonizeBegin` plans the frame and cuts it into slabs,
//! `meshPart` runs one slab on any thread sharing the memory, `polygonizeFinish` welds them.

use super::body::RawBody;
use super::error::{to_js, InputError};
use super::layout::part_range;
use crate::mesh::{Job, MeshStats, MAX_PARTS};
use wasm_bindgen::prelude::*;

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

#[wasm_bindgen]
impl RawBody {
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
            return Err(to_js(InputError::Parts { parts, max: MAX_PARTS }));
        }
        let settings = self.settings(iso, cell_size, resolution)?;
        let n = match self.mesher.begin(&self.field, &settings, &mut self.out, parts as usize) {
            Ok(n) => n,
            Err(e) => {
                self.stats = MeshStats::default();
                return Err(to_js(e));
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
    /// and returns the triangle count. A frame that overflowed grows the buffers (up to their
    /// limits) and stays cut short: run it again for the whole mesh.
    ///
    /// # Errors
    /// No frame started, or a part that has not run.
    #[wasm_bindgen(js_name = polygonizeFinish)]
    pub fn polygonize_finish(&mut self) -> Result<u32, JsError> {
        if !self.started {
            return Err(to_js(InputError::NoFrame));
        }
        let pending = self.jobs.as_ref().map_or(0, |t| t.iter().filter(|j| j.is_some()).count());
        if pending > 0 {
            return Err(to_js(InputError::PartsPending(pending)));
        }
        self.started = false;
        self.stats = self.mesher.finish(&mut self.out);
        // Growing buffers double for the next frame; this one stays cut short (`overflow`):
        // the caller runs it again when `maxVertices` or `maxTriangles` changed.
        self.out.grow();
        Ok(self.stats.triangles as u32)
    }

    /// How many parts the last mesh was made in (1 after `polygonize`).
    #[wasm_bindgen(getter, js_name = partCount)]
    pub fn part_count(&self) -> u32 {
        self.out.part_count() as u32
    }

    /// Part p's range, laid out as [`part_range`] (first vertex, vertices, first triangle,
    /// triangles).
    ///
    /// # Errors
    /// No such part.
    #[wasm_bindgen(js_name = partRange)]
    pub fn part_range(&self, p: u32) -> Result<Vec<u32>, JsError> {
        let count = self.out.part_count();
        if p as usize >= count {
            return Err(to_js(InputError::PartOutOfRange { part: p, count }));
        }
        let r = self.out.part(p as usize);
        let mut out = vec![0; part_range::LEN];
        out[part_range::FIRST_VERTEX] = r.first_vertex as u32;
        out[part_range::VERTICES] = r.vertices as u32;
        out[part_range::FIRST_TRIANGLE] = r.first_triangle as u32;
        out[part_range::TRIANGLES] = r.triangles as u32;
        Ok(out)
    }

}
