//! A character: the per-frame unit of the app, from one character file (skeleton + metaball
//! body + gait, README "Character file format"). `tick(dt)` advances the walk and solves the
//! IK; `place_body()` moves the metaball sources with the bones; the mesh module polygonises.

use crate::field::{BodyDoc, Binding, Field};
use crate::gait::{Gait, GaitDoc, GaitError};
use crate::ik::Rig;
use crate::mesh::{MeshBuffers, MeshSettings, MeshStats, Mesher, Resolution};
use crate::skeleton::{Skeleton, SkeletonDoc};
use serde::Deserialize;
use std::fmt;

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
}

/// Why a character file was refused; the message names the part at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct CharacterError(pub String);

impl fmt::Display for CharacterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CharacterError {}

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
    pub const MAX_FILE_BYTES: usize = 8 << 20;
    /// Vertex capacity of the body mesh (36 bytes each).
    pub const MAX_VERTICES: usize = 1 << 17;
    /// Triangle capacity of the body mesh (12 bytes each).
    pub const MAX_TRIANGLES: usize = 1 << 18;

    /// Parses and validates a character file.
    ///
    /// # Errors
    /// [`CharacterError`] with a message such as `"skeleton: bone 'neck'–'head' has zero
    /// length"` or `"body: source 3: ..."`; nothing is built on error.
    pub fn from_json(json: &str) -> Result<Character, CharacterError> {
        if json.len() > Self::MAX_FILE_BYTES {
            return Err(CharacterError(format!("character file is {} bytes; the limit is {}", json.len(), Self::MAX_FILE_BYTES)));
        }
        let doc: CharacterDoc = serde_json::from_str(json).map_err(|e| CharacterError(format!("character file: {e}")))?;
        Self::from_document(doc)
    }

    /// Builds a character from a parsed document.
    ///
    /// # Errors
    /// As [`Character::from_json`].
    pub fn from_document(doc: CharacterDoc) -> Result<Character, CharacterError> {
        let skeleton = Skeleton::from_document(doc.skeleton).map_err(|e| CharacterError(format!("skeleton: {e}")))?;
        let mut rig = Rig::new(skeleton);
        let rest: Vec<f32> = rig.positions().to_vec();
        let (field, binding) = doc
            .body
            .bind(rig.skeleton().joint_names(), rig.bones(), &rest)
            .map_err(|e| CharacterError(format!("body: {e}")))?;
        let gait = doc.gait.as_ref().map(|g| Gait::new(&mut rig, g)).transpose().map_err(|e: GaitError| CharacterError(e.to_string()))?;
        let resolution = match (doc.body.cell_size, doc.body.resolution) {
            (Some(h), _) => Resolution::CellSize(h),
            (None, Some(n)) => Resolution::Cells(n),
            (None, None) => Resolution::Cells(64),
        };
        let mesh_settings = MeshSettings::new(doc.body.iso, resolution);
        mesh_settings.validate().map_err(|e| CharacterError(format!("body: {e}")))?;
        let mesh = MeshBuffers::new(Self::MAX_VERTICES, Self::MAX_TRIANGLES).map_err(|e| CharacterError(e.to_string()))?;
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
    /// The mesher's message for invalid settings (they are validated when set).
    pub fn polygonize(&mut self) -> Result<MeshStats, String> {
        self.place_body();
        self.mesher.polygonize(&self.field, &self.mesh_settings, &mut self.mesh).map_err(|e| e.to_string())
    }

    /// Moves every metaball source with its bone, from the rig's current pose.
    pub fn place_body(&mut self) {
        // Both buffers come from the rig, so their sizes always match the binding.
        let _ = self.binding.place(&mut self.field, self.rig.positions(), self.rig.bone_rotations());
    }
}
