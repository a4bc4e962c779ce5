//! `RawSwing`: the foundation demo chain for JavaScript, and the reference for the boundary
//! pattern (own the buffer, expose pointer + length, reuse it every frame).

use crate::swing::Swing;
use wasm_bindgen::prelude::*;

/// A swinging chain owned by WASM; JS reads its positions through a view (web/src/swing.ts).
#[wasm_bindgen]
pub struct RawSwing {
    inner: Swing,
}

#[wasm_bindgen]
impl RawSwing {
    /// A straight chain of `joint_count` joints with bones of `bone_length` metres.
    ///
    /// # Errors
    /// A message when the count or length is out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(joint_count: usize, bone_length: f32) -> Result<RawSwing, JsError> {
        Swing::new(joint_count, bone_length)
            .map(|inner| RawSwing { inner })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Poses the chain at time `t` seconds (one call per frame; allocates nothing).
    #[wasm_bindgen(js_name = setTime)]
    pub fn set_time(&mut self, t: f32) {
        self.inner.set_time(t);
    }

    #[wasm_bindgen(getter, js_name = jointCount)]
    pub fn joint_count(&self) -> usize {
        self.inner.joint_count()
    }

    #[wasm_bindgen(getter, js_name = boneLength)]
    pub fn bone_length(&self) -> f32 {
        self.inner.bone_length()
    }

    /// Address of the positions buffer (f32, 3 per joint) in WASM memory.
    #[wasm_bindgen(js_name = positionsPtr)]
    pub fn positions_ptr(&self) -> *const f32 {
        self.inner.positions().as_ptr()
    }

    /// Length of the positions buffer, in f32 elements.
    #[wasm_bindgen(js_name = positionsLen)]
    pub fn positions_len(&self) -> usize {
        self.inner.positions().len()
    }

    /// Address of the bone index buffer (u32 pairs).
    #[wasm_bindgen(js_name = bonesPtr)]
    pub fn bones_ptr(&self) -> *const u32 {
        self.inner.bones().as_ptr()
    }

    /// Length of the bone index buffer, in u32 elements.
    #[wasm_bindgen(js_name = bonesLen)]
    pub fn bones_len(&self) -> usize {
        self.inner.bones().len()
    }
}
