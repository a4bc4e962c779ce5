//! The wasm-bindgen boundary: the only module that imports wasm_bindgen.
//!
//! Each `Raw*` type owns a core value and its reused output buffers. JavaScript reads those
//! buffers through views over `memory.buffer` built from `*_ptr()` and `*_len()`; the views
//! stay valid until the buffer is reallocated or WASM memory grows (see web/src/wasm.ts).
//! The layout of every array returned is named in [`layout`]; errors cross as `JsError` with
//! the core error's message, converted in one place (`error::to_js`); nothing here panics on
//! bad input. Test hooks exist only with the `test-hooks` feature (`npm run build:wasm:test`).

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
mod body_parts;
mod body_skin;
mod error;
mod gait;
#[cfg(feature = "test-hooks")]
mod hooks;
pub mod layout;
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
