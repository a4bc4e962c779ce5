//! Test hooks, only in the test build (`--features test-hooks`, `npm run build:wasm:test` into
//! rust/pkg-test): deliberate Rust panics for the trap path (tests/unit/boundary-traps.test.ts
//! measures what stays usable after one). The release module has none of them
//! (tests/unit/build-flavour.test.ts checks).

use super::rig::RawRig;
use wasm_bindgen::prelude::*;

/// Panics on purpose, outside any object.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic(message: &str) {
    panic!("debugPanic: {message}");
}

#[wasm_bindgen]
impl RawRig {
    /// Panics inside a method of a live rig (the rig stays borrowed afterwards).
    #[wasm_bindgen(js_name = debugPanic)]
    pub fn debug_panic(&mut self) {
        panic!("RawRig.debugPanic with {} joints", self.inner.skeleton().joint_count());
    }
}
