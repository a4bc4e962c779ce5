//! The `gait` part of a character file (README, "Character file format"): which joints are
//! the feet, the head and the front, and the walk's numbers.

use super::error::GaitError;
use serde::Deserialize;

/// The `gait` part of a character file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct GaitDoc {
    /// Name of the left foot joint.
    pub left_foot: String,
    /// Name of the right foot joint.
    pub right_foot: String,
    /// Name of the head joint (it advances, and must not dip).
    pub head: String,
    /// A joint ahead of the head (beak, nose) that turns the body towards the heading.
    #[serde(default)]
    pub front: Option<String>,
    /// Stride in metres: how far a moving foot goes per step (default 0.2).
    #[serde(default)]
    pub stride: Option<f64>,
    /// Height of the foot's arc in metres (default 0.05).
    #[serde(default)]
    pub lift: Option<f64>,
    /// Duration of one step in seconds (default 0.7).
    #[serde(default)]
    pub step_seconds: Option<f64>,
    /// Where the character faces in its rest pose, as a heading in radians from +z towards +x
    /// (default 0: facing +z; π: a character modelled facing −z). The walk starts that way.
    #[serde(default)]
    pub heading: Option<f64>,
}

impl GaitDoc {
    /// Parses a gait document from JSON (a leading byte-order mark is ignored).
    ///
    /// # Errors
    /// [`GaitError::Json`] for malformed JSON, missing or unknown fields.
    pub fn from_json(text: &str) -> Result<GaitDoc, GaitError> {
        crate::json::parse(text).map_err(|e| GaitError::Json(e.into()))
    }
}
