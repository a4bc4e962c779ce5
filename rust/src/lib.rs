//! Skeg: skeleton animation by inverse kinematics, with a body of metaballs.
//!
//! The core modules are plain Rust (no wasm-bindgen), testable with `cargo test`:
//! - [`skeleton`]: named joints and rigid bones, validation, re-rooting, forward pass;
//! - [`ik`]: goals and the damped least-squares solver (`step`, `solve`);
//! - [`field`]: metaball sources, kernels and blend groups;
//! - [`mesh`]: sparse marching cubes into reusable buffers;
//! - [`gait`]: the walk, a state machine of IK moves advanced by `tick(dt)`;
//! - [`character`]: a character file (skeleton + body + gait) as one per-frame unit;
//! - [`swing`]: a small procedural chain used by the foundation demo and boundary tests;
//! - [`json`]: the one JSON parse of every document (a leading byte-order mark ignored);
//! - [`limits`]: limits shared with the TypeScript library (file size, mesh capacity).
//!
//! [`wasm`] is the only module that touches wasm-bindgen: it wraps the core types for
//! JavaScript (types prefixed `Raw`), exposing pointer + length of reused buffers.
//!
//! Units: model space, metres, radians, seconds.

pub mod character;
pub mod field;
pub mod gait;
pub mod ik;
pub mod json;
pub mod limits;
pub mod mesh;
mod message;
pub mod skeleton;
pub mod swing;
pub mod wasm;
