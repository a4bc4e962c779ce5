//! The wasm-bindgen boundary: the only module that imports wasm_bindgen.
//!
//! Each `Raw*` type owns a core value and its reused output buffers. JavaScript reads those
//! buffers through views over `memory.buffer` built from `*_ptr()` and `*_len()`; the views
//! stay valid until the buffer is reallocated or WASM memory grows (see web/src/wasm.ts).
//! Errors cross as `JsError` with the core error's message; nothing here panics on bad input.

mod body;
mod gait;
mod rig;
mod swing;

use wasm_bindgen::prelude::*;

/// Called once by the JS loader after instantiation.
///
/// With the `panic-hook` feature (debug builds), Rust panics print their message to the
/// browser console instead of an opaque "unreachable" trap.
#[wasm_bindgen(js_name = skegStart)]
pub fn skeg_start() {
    #[cfg(feature = "panic-hook")]
    console_error_panic_hook::set_once();
}

/// The crate version, for diagnostics and for the loader to check it got the right module.
#[wasm_bindgen(js_name = skegVersion)]
pub fn skeg_version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
