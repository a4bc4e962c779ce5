//! `RawBody.skinWeights`: four bones and weights per vertex of the mesh made last, for a
//! skinned export (see `field::skin`). Made on request, never per frame.

use super::body::RawBody;
use super::error::{to_js, InputError};
use crate::field::skin::{skin_weights, SkinScratch};
use wasm_bindgen::prelude::*;

/// The weights' buffers and scratch, reused from one request to the next.
#[derive(Debug, Default)]
pub struct SkinBuffers {
    joints: Vec<u16>,
    weights: Vec<f32>,
    scratch: SkinScratch,
}

#[wasm_bindgen]
impl RawBody {
    /// Computes the skinning weights of the current mesh's vertices (bone indices in the rig's
    /// bone order, 4 per vertex, and their weights, summing to 1), read through
    /// `skinJointsPtr/Len` and `skinWeightsPtr/Len`; returns the vertex count.
    ///
    /// # Errors
    /// A body not made from a document bound to a rig, or a frame made in parts still running.
    #[wasm_bindgen(js_name = skinWeights)]
    pub fn skin_weights(&mut self) -> Result<u32, JsError> {
        self.idle()?;
        let binding = self.binding.as_ref().ok_or_else(|| to_js(InputError::NotBound))?;
        let n = self.out.vertex_count();
        let s = &mut self.skin;
        skin_weights(&self.field, binding, &self.out.positions()[..3 * n], &mut s.joints, &mut s.weights, &mut s.scratch);
        Ok(n as u32)
    }
}

buffer_views!(RawBody {
    "Address of the skinning bone indices (u16, 4 per vertex) made by `skinWeights`."
        => skinJointsPtr / skinJointsLen: u16 = |s| s.skin.joints;
    "Address of the skinning weights (f32, 4 per vertex) made by `skinWeights`."
        => skinWeightsPtr / skinWeightsLen: f32 = |s| s.skin.weights;
});
