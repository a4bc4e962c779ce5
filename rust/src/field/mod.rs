//! The metaball field: sources (balls and capsules, negative strengths subtract), kernels,
//! and blend groups (issue 4).
//!
//! Sources blend (their contributions add) within a group and with the groups that group is
//! declared to blend with; groups that do not blend combine by `max` (a union), so two feet
//! in separate groups stay two feet even when their supports overlap. A sum never mixes two
//! groups that do not blend, even through a third that blends with both (a torso blending
//! with each foot must not bridge the feet). Precisely, with `S_h(p)` the summed
//! contribution of group h's sources and C the maximal cliques of the blend graph:
//!
//! ```text
//! F(p) = max_{c ∈ C} Σ_{h ∈ c} S_h(p)
//! ```
//!
//! Positions are in model space (metres). The surface is the iso-set `F = iso` with
//! `iso > 0`; the inside is `F > iso`.

mod body;
mod error;
mod groups;
mod kernel;
pub mod lanes;
mod sampling;
pub mod skin;
mod sources;

pub use body::{BodyDoc, Binding};
pub use error::{BodyError, ColorError, FieldError, SourceError};
pub use groups::{Group, MAX_BLEND_SETS};
pub use kernel::{InverseSquareLaw, Kernel, KernelLanes, KernelLaw, PolynomialLaw, Profile, ThreeLaw, THREE_EPSILON};
pub use sampling::Sample;
pub use sources::{Shape, Source};

/// The most groups a field can hold (blend sets are 32-bit masks).
pub const MAX_GROUPS: usize = 32;

/// The most sources a field can hold.
pub const MAX_SOURCES: usize = 65_536;

/// Sources and groups. Sources are kept in insertion order; [`Field::clear`] keeps groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    sources: Vec<Source>,
    groups: Vec<Group>,
    /// Maximal cliques of the blend graph, as group masks.
    cliques: Vec<u32>,
}

impl Default for Field {
    fn default() -> Self {
        Field::new()
    }
}

/// Light grey, the colour of the default group.
pub const DEFAULT_COLOR: [f32; 3] = [0.8, 0.8, 0.8];

impl Field {
    /// An empty field with one group, "default" (index 0).
    pub fn new() -> Field {
        Field { sources: Vec::new(), groups: vec![Group { name: "default".into(), color: DEFAULT_COLOR, blend: 1 }], cliques: vec![1] }
    }

    /// Adds a source after validating it; returns its index.
    ///
    /// # Errors
    /// Non-finite numbers, a zero strength, a non-positive radius (or subtract for the three
    /// kernel), an unknown group, or more than [`MAX_SOURCES`] sources.
    pub fn add(&mut self, source: Source) -> Result<usize, FieldError> {
        source.validate(self.groups.len())?;
        if self.sources.len() >= MAX_SOURCES {
            return Err(FieldError::TooManySources);
        }
        self.sources.push(source);
        Ok(self.sources.len() - 1)
    }

    /// Removes every source (keeps the groups and the allocation).
    pub fn clear(&mut self) {
        self.sources.clear();
    }

    /// The sources, in insertion order.
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }

    /// Moves source `i` to a new core (validated: finite). Used to pose a bound body.
    pub(crate) fn set_shape(&mut self, i: usize, shape: Shape) {
        self.sources[i].shape = shape;
    }

    /// The colour of source `i`, its own or its group's.
    pub fn source_color(&self, i: usize) -> [f32; 3] {
        let s = &self.sources[i];
        s.color.unwrap_or(self.groups[s.group as usize].color)
    }
}
