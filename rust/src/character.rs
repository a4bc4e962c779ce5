//! A character: the per-frame unit of the app, from one character file (skeleton + metaball
//! body + gait, README "Character file format"). `tick(dt)` advances the walk and solves the
//! IK; `place_body()` moves the metaball sources with the bones; the mesh module polygonises.

use crate::field::{BodyDoc, BodyError, Binding, Field};
use crate::gait::{Gait, GaitDoc, GaitError};
use crate::ik::Rig;
use crate::json::JsonError;
use crate::mesh::{MeshBuffers, MeshSettings, MeshStats, Mesher, Resolution};
use crate::skeleton::{Skeleton, SkeletonDoc, SkeletonError};
use serde::Deserialize;

/// A character file as parsed from JSON.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct CharacterDoc {
    /// Display name.
    pub name: String,
    /// One sentence about the character (optional).
    #[serde(default)]
    pub description: String,
    pub skeleton: SkeletonDoc,
    pub body: BodyDoc,
    /// The walk; a character without one can be posed but not walked.
    #[serde(default)]
    pub gait: Option<GaitDoc>,
    /// For a character imported from a rigged glTF: which file, and the node names each joint
    /// drives (kept for the web front end, not read here).
    #[serde(default)]
    pub gltf: Option<serde_json::Value>,
}

/// A lower module's error held without naming its type (the mesher's errors).
type Boxed = Box<dyn std::error::Error + Send + Sync>;

/// Why a character file was refused, or a frame failed; the message starts with the part at
/// fault ("skeleton: ", "body: ", "gait: ").
#[derive(Debug, thiserror::Error)]
pub enum CharacterError {
    /// The text is larger than [`Character::MAX_FILE_BYTES`].
    #[error("character file is {bytes} bytes; the limit is {max}")]
    TooLarge { bytes: usize, max: usize },
    /// Not valid JSON, or not a character file (missing or unknown fields).
    #[error("character file: {0}")]
    Json(JsonError),
    /// The skeleton is invalid.
    #[error("skeleton: {0}")]
    Skeleton(#[from] SkeletonError),
    /// The body does not fit the skeleton or has bad numbers.
    #[error("body: {0}")]
    Body(#[from] BodyError),
    /// The gait is invalid (its message starts with "gait: ").
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// The body's mesh settings (iso value, resolution) are invalid, or polygonising failed.
    #[error("body: {0}")]
    Mesh(#[source] Boxed),
    /// The mesh buffers could not be allocated.
    #[error("mesh buffers: {0}")]
    Buffers(#[source] Boxed),
}

/// A skeleton rig, its metaball body and (optionally) its walk.
pub struct Character {
    pub name: String,
    pub rig: Rig,
    pub field: Field,
    pub binding: Binding,
    pub gait: Option<Gait>,
    /// Iso value and resolution, from the body document (changeable by the app).
    pub mesh_settings: MeshSettings,
    pub mesher: Mesher,
    pub mesh: MeshBuffers,
}

impl std::fmt::Debug for Character {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Character").field("name", &self.name).field("joints", &self.rig.skeleton().joint_count()).finish_non_exhaustive()
    }
}

impl Character {
    /// The largest character file accepted, in bytes.
    pub const MAX_FILE_BYTES: usize = crate::limits::MAX_CHARACTER_BYTES;
    /// Vertex capacity the body mesh may grow to (36 bytes each; it starts small).
    pub const MAX_VERTICES: usize = crate::limits::DEFAULT_MAX_VERTICES;
    /// Triangle capacity the body mesh may grow to (12 bytes each).
    pub const MAX_TRIANGLES: usize = crate::limits::DEFAULT_MAX_TRIANGLES;

    /// Parses and validates a character file (a leading byte-order mark is ignored).
    ///
    /// # Errors
    /// [`CharacterError`] with a message such as `"skeleton: bone 'neck'–'head' has zero
    /// length"` or `"body: source 3: ..."`; nothing is built on error.
    pub fn from_json(json: &str) -> Result<Character, CharacterError> {
        if json.len() > Self::MAX_FILE_BYTES {
            return Err(CharacterError::TooLarge { bytes: json.len(), max: Self::MAX_FILE_BYTES });
        }
        let doc: CharacterDoc = crate::json::parse(json).map_err(|e| CharacterError::Json(e.into()))?;
        Self::from_document(doc)
    }

    /// Builds a character from a parsed document.
    ///
    /// # Errors
    /// As [`Character::from_json`].
    pub fn from_document(doc: CharacterDoc) -> Result<Character, CharacterError> {
        let mut rig = Rig::new(Skeleton::from_document(doc.skeleton)?);
        let rest: Vec<f32> = rig.positions().to_vec();
        let (field, binding) = doc.body.bind(rig.skeleton().joint_names(), rig.bones(), &rest)?;
        let gait = doc.gait.as_ref().map(|g| Gait::new(&mut rig, g)).transpose()?;
        let resolution = match (doc.body.cell_size, doc.body.resolution) {
            (Some(h), _) => Resolution::CellSize(h),
            (None, Some(n)) => Resolution::Cells(n),
            (None, None) => Resolution::Cells(64),
        };
        let mesh_settings = MeshSettings::new(doc.body.iso, resolution);
        mesh_settings.validate().map_err(|e| CharacterError::Mesh(e.into()))?;
        let mesh = MeshBuffers::growing(Self::MAX_VERTICES, Self::MAX_TRIANGLES).map_err(|e| CharacterError::Buffers(e.into()))?;
        let mut character = Character { name: doc.name, rig, field, binding, gait, mesh_settings, mesher: Mesher::new(), mesh };
        character.place_body();
        Ok(character)
    }

    /// Advances the walk by `dt` seconds (no-op without a gait or when standing).
    ///
    /// # Errors
    /// [`GaitError`] if the rig refused a goal (it cannot with a validated character).
    pub fn tick(&mut self, dt: f64) -> Result<(), GaitError> {
        match self.gait.as_mut() {
            Some(g) => g.tick(&mut self.rig, dt),
            None => Ok(()),
        }
    }

    /// Places the body on the current pose and polygonises it into [`Character::mesh`].
    ///
    /// # Errors
    /// [`CharacterError::Mesh`] with the mesher's message for invalid settings (they are
    /// validated when set).
    pub fn polygonize(&mut self) -> Result<MeshStats, CharacterError> {
        self.place_body();
        self.mesher.polygonize(&self.field, &self.mesh_settings, &mut self.mesh).map_err(|e| CharacterError::Mesh(e.into()))
    }

    /// Moves every metaball source with its bone, from the rig's current pose.
    pub fn place_body(&mut self) {
        // Both buffers come from the rig, so their sizes always match the binding.
        let _ = self.binding.place(&mut self.field, self.rig.positions(), self.rig.bone_rotations());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    const PENGUIN: &str = include_str!("../../public/characters/penguin.json");

    #[test]
    fn a_character_file_with_a_leading_byte_order_mark_is_read() {
        let c = Character::from_json(&format!("\u{feff}{PENGUIN}")).unwrap();
        assert_eq!((c.name.as_str(), c.rig.skeleton().joint_count()), ("penguin", 14));
        assert!(c.gait.is_some());
    }

    #[test]
    fn errors_name_the_part_at_fault_and_keep_their_cause() {
        let e = Character::from_json(&" ".repeat(Character::MAX_FILE_BYTES + 1)).unwrap_err();
        assert_eq!(e.to_string(), format!("character file is {} bytes; the limit is {}", Character::MAX_FILE_BYTES + 1, Character::MAX_FILE_BYTES));
        let e = Character::from_json("{\"name\": \"x\",\n  \"skeleton\": 1").unwrap_err();
        assert!(matches!(e, CharacterError::Json(ref j) if j.line == 2), "{e:?}");
        assert!(e.to_string().starts_with("character file: invalid type: integer `1`"), "{e}");
        let e = Character::from_json(&PENGUIN.replace(r#"["head", "beak"]"#, r#"["head", "head"]"#)).unwrap_err();
        assert!(matches!(e, CharacterError::Skeleton(_)), "{e:?}");
        assert!(e.to_string().starts_with("skeleton: "), "{e}");
        assert!(e.source().is_some());
        let e = Character::from_json(&PENGUIN.replace("\"head\": \"head\"", "\"head\": \"noggin\"")).unwrap_err();
        assert_eq!(e.to_string(), "gait: the head joint 'noggin' is not in the skeleton");
        let e = Character::from_json(&PENGUIN.replace("\"iso\": ", "\"iso\": -")).unwrap_err();
        assert!(matches!(e, CharacterError::Mesh(_)) && e.to_string().starts_with("body: "), "{e:?}");
    }
}
