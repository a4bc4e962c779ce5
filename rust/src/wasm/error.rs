//! Errors at the boundary: [`InputError`] for arguments refused before they reach the core, and
//! [`to_js`], the one conversion of any error (the core's enums, this one) into a JS `Error`.

use glam::Vec3;
use std::fmt::Display;
use wasm_bindgen::JsError;

/// Why the boundary refused an argument (the core's own errors have their own enums).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum InputError {
    /// An id, index, code or count that is not a whole number in range (wasm-bindgen's `u32`
    /// would take NaN as 0 and 1.5 as 1 without a word).
    #[error("{what} must be a whole number in [0, {max}], got {value}")]
    NotWhole { what: &'static str, value: f64, max: u32 },
    #[error("colour components must be finite")]
    Colour,
    #[error("unknown kernel code {0} (0 polynomial, 1 inverseSquare, 2 three)")]
    Kernel(u32),
    #[error("body document: iso must be a positive finite number, got {0}")]
    DocumentIso(f32),
    #[error("body document: cellSize must be a positive finite number of metres, got {0}")]
    DocumentCellSize(f32),
    #[error("this body is not bound to a rig (use Body.forRig)")]
    NotBound,
    #[error("box min {lo} must be below max {hi}, finite")]
    Box { lo: Vec3, hi: Vec3 },
    #[error("iso and cell size must be numbers (0: the body's), got {iso} and {cell_size}")]
    MeshNumbers { iso: f32, cell_size: f32 },
    #[error("cell size must be a positive finite number of metres, got {0}")]
    CellSize(f32),
    #[error("parts must be between 1 and {max}, got {parts}")]
    Parts { parts: u32, max: usize },
    #[error("a frame made in parts is running: call polygonizeFinish first")]
    FrameRunning,
    #[error("no frame started: call polygonizeBegin first")]
    NoFrame,
    #[error("{0} part(s) of the frame have not run: call meshPart for each")]
    PartsPending(usize),
    #[error("part {part} out of range (the mesh has {count} parts)")]
    PartOutOfRange { part: u32, count: usize },
    #[error("this gait was built for a rig of {expected} joints, not {got}")]
    OtherRig { expected: usize, got: usize },
    #[error("axes must be a non-empty subset of x, y, z (bits 1..7), got {0}")]
    Axes(u32),
    #[error("goal kind must be 0 (equality), 1 (atLeast) or 2 (atMost), got {0}")]
    GoalKind(u32),
    #[error("maxSteps must be a non-negative integer or Infinity, got {0}")]
    MaxSteps(f64),
}

/// The one conversion of an error into a JS `Error`: its message is the error's `Display`.
pub(crate) fn to_js(e: impl Display) -> JsError {
    JsError::new(&e.to_string())
}

/// A JS number that must be a whole number in [0, `max`] (an id, index, code or count).
///
/// Such arguments cross as f64 and are checked here (see [`InputError::NotWhole`]).
///
/// # Errors
/// "`what` must be a whole number in [0, max], got v".
pub(crate) fn whole(what: &'static str, value: f64, max: u32) -> Result<u32, JsError> {
    if value.is_finite() && value.fract() == 0.0 && (0.0..=f64::from(max)).contains(&value) {
        Ok(value as u32)
    } else {
        Err(to_js(InputError::NotWhole { what, value, max }))
    }
}

#[cfg(test)]
mod tests {
    use super::InputError;

    #[test]
    fn messages_name_the_argument_and_the_value() {
        assert_eq!(InputError::NotWhole { what: "goal id", value: f64::NAN, max: 7 }.to_string(), "goal id must be a whole number in [0, 7], got NaN");
        assert_eq!(InputError::PartOutOfRange { part: 2, count: 2 }.to_string(), "part 2 out of range (the mesh has 2 parts)");
        assert_eq!(InputError::OtherRig { expected: 14, got: 2 }.to_string(), "this gait was built for a rig of 14 joints, not 2");
    }
}
