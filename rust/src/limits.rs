//! Limits shared by the Rust core and the TypeScript library, each defined once here.
//! web/src/generated/layout.ts carries them to TypeScript (rendered from [`ALL`] by
//! `wasm::layout`'s test; `cargo test` fails when the two disagree).

/// Defines each limit as a `usize` constant and lists them all in [`ALL`] with their docs.
macro_rules! limits {
    ($( $(#[doc = $doc:literal])* $name:ident = $value:expr; )*) => {
        $( $(#[doc = $doc])* pub const $name: usize = $value; )*

        /// Every limit as (name, value, doc), for the TypeScript renderer.
        pub const ALL: &[(&str, usize, &str)] = &[$( (stringify!($name), $name, concat!($($doc, "\n"),*)) ),*];
    };
}

limits! {
    /// The largest character file accepted, in bytes of JSON text (8 MiB).
    MAX_CHARACTER_BYTES = 8 << 20;
    /// Vertex capacity a body's mesh may grow to unless asked otherwise: 131 072 (36 bytes each, 4.5 MiB).
    DEFAULT_MAX_VERTICES = 1 << 17;
    /// Triangle capacity a body's mesh may grow to unless asked otherwise: 262 144 (12 bytes each, 3 MiB).
    DEFAULT_MAX_TRIANGLES = 1 << 18;
}
