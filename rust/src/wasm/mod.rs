//! The wasm-bindgen boundary: the only module that imports wasm_bindgen.
//!
//! Each `Raw*` type owns a core value and its reused output buffers. JavaScript reads those
//! buffers through views over `memory.buffer` built from `*_ptr()` and `*_len()`; the views
//! stay valid until the buffer is reallocated or WASM memory grows (see web/src/wasm.ts).
//! Errors cross as `JsError` with the core error's message; nothing here panics on bad input.

/// Exposes buffers a `Raw*` type owns to JavaScript as address/length pairs (for
/// `WasmView`), as one separate `#[wasm_bindgen] impl` block:
/// `buffer_views!(RawX { "The joint positions." => positionsPtr / positionsLen: f32 = |s| s.inner.positions(); })`
/// (docs as plain strings: wasm-bindgen would print a `///` comment passed through a macro as a
/// raw string literal, `r"…"`, in the generated .d.ts).
/// Each entry becomes `<name>Ptr()` (the first element's address) and `<name>Len()` (the
/// length in elements).
macro_rules! buffer_views {
    ($ty:ty { $( $doc:literal => $ptr_js:ident / $len_js:ident : $elem:ty = |$s:ident| $slice:expr; )* }) => {
        #[wasm_bindgen::prelude::wasm_bindgen]
        impl $ty {
            $(
                #[doc = $doc]
                #[wasm_bindgen(js_name = $ptr_js)]
                #[allow(non_snake_case)]
                pub fn $ptr_js(&self) -> *const $elem {
                    let $s = self;
                    $slice.as_ptr()
                }

                /// Length of that buffer, in elements.
                #[wasm_bindgen(js_name = $len_js)]
                #[allow(non_snake_case)]
                pub fn $len_js(&self) -> usize {
                    let $s = self;
                    $slice.len()
                }
            )*
        }
    };
}

mod body;
mod gait;
mod rig;
mod swing;

use rig::RawRig;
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

/// A JS number that must be a whole number in [0, `max`] (an id, index, code or count).
///
/// wasm-bindgen's `u32` would take NaN as 0 and 1.5 as 1 without a word, so such arguments
/// cross as f64 and are checked here.
///
/// # Errors
/// "`what` must be a whole number in [0, max], got v".
pub(crate) fn whole(what: &str, v: f64, max: u32) -> Result<u32, JsError> {
    if v.is_finite() && v.fract() == 0.0 && (0.0..=f64::from(max)).contains(&v) {
        Ok(v as u32)
    } else {
        Err(JsError::new(&format!("{what} must be a whole number in [0, {max}], got {v}")))
    }
}

/// Panics on purpose: a test hook for the trap path (tests/unit/boundary-input.test.ts
/// measures what stays usable after a Rust panic). Never called by the library.
#[doc(hidden)]
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic(message: &str) {
    panic!("debugPanic: {message}");
}

#[wasm_bindgen]
impl RawRig {
    /// Panics inside a method of a live rig (test hook, as [`debug_panic`]).
    #[doc(hidden)]
    #[wasm_bindgen(js_name = debugPanic)]
    pub fn debug_panic(&mut self) {
        panic!("RawRig.debugPanic with {} joints", self.inner.skeleton().joint_count());
    }
}

/// The crate version, for diagnostics and for the loader to check it got the right module.
#[wasm_bindgen(js_name = skegVersion)]
pub fn skeg_version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
