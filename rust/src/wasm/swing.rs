//! `RawSwing`: the foundation demo chain for JavaScript, and the reference for the boundary
//! pattern (own the buffer, expose pointer + length, reuse it every frame).

use super::error::to_js;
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
            .map_err(to_js)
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
}

buffer_views!(RawSwing {
    "Address of the joint positions (f32, x, y, z per joint) in WASM memory."
        => positionsPtr / positionsLen: f32 = |s| s.inner.positions();
    "Address of the bones (u32 joint index pairs)."
        => bonesPtr / bonesLen: u32 = |s| s.inner.bones();
});
