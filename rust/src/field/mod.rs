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
mod kernel;
pub mod lanes;

pub use body::{BodyDoc, Binding};
pub use error::{BodyError, ColorError, FieldError, SourceError};
pub use kernel::{InverseSquareLaw, Kernel, KernelLanes, KernelLaw, PolynomialLaw, Profile, ThreeLaw, THREE_EPSILON};

use glam::Vec3;

/// The most groups a field can hold (blend sets are 32-bit masks).
pub const MAX_GROUPS: usize = 32;

/// The most sources a field can hold.
pub const MAX_SOURCES: usize = 65_536;

/// The core of a source: the point or segment distances are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A point (a ball).
    Ball(Vec3),
    /// A segment from the first to the second point (a capsule).
    Capsule(Vec3, Vec3),
}

impl Shape {
    /// The nearest core point to `p`.
    #[inline]
    pub fn nearest(&self, p: Vec3) -> Vec3 {
        match *self {
            Shape::Ball(c) => c,
            Shape::Capsule(a, b) => {
                let ab = b - a;
                let l2 = ab.length_squared();
                let t = if l2 > 0.0 { ((p - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
                a + ab * t
            }
        }
    }

    /// Axis-aligned bounds of the core (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Shape::Ball(c) => (c, c),
            Shape::Capsule(a, b) => (a.min(b), a.max(b)),
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Shape::Ball(c) => c.is_finite(),
            Shape::Capsule(a, b) => a.is_finite() && b.is_finite(),
        }
    }
}

/// One metaball source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    pub shape: Shape,
    pub kernel: Kernel,
    /// Signed strength: the value at the core for [`Kernel::Polynomial`]; negative subtracts.
    pub strength: f32,
    /// Support radius R in metres (ignored by [`Kernel::Three`]).
    pub radius: f32,
    /// [`Kernel::Three`]'s `subtract` (ignored by the others).
    pub subtract: f32,
    /// Index of the source's group in its [`Field`].
    pub group: u8,
    /// Linear RGB in [0, 1]; `None` takes the group's colour.
    pub color: Option<[f32; 3]>,
}

impl Source {
    /// A polynomial ball in group 0.
    pub fn ball(center: Vec3, strength: f32, radius: f32) -> Source {
        Source { shape: Shape::Ball(center), kernel: Kernel::Polynomial, strength, radius, subtract: 0.0, group: 0, color: None }
    }

    /// A polynomial capsule from `a` to `b` in group 0.
    pub fn capsule(a: Vec3, b: Vec3, strength: f32, radius: f32) -> Source {
        Source { shape: Shape::Capsule(a, b), ..Source::ball(a, strength, radius) }
    }

    /// A ball with three.js MarchingCubes' kernel (`strength / (1e-6 + d²) − subtract`).
    pub fn three_ball(center: Vec3, strength: f32, subtract: f32) -> Source {
        Source { kernel: Kernel::Three, subtract, radius: 0.0, ..Source::ball(center, strength, 1.0) }
    }

    /// The same source in group `group`.
    pub fn in_group(self, group: u8) -> Source {
        Source { group, ..self }
    }

    /// The same source with colour `rgb`.
    pub fn with_color(self, rgb: [f32; 3]) -> Source {
        Source { color: Some(rgb), ..self }
    }

    /// The kernel constants of this source.
    pub fn profile(&self) -> Profile {
        Profile::new(self.kernel, self.strength, self.radius, self.subtract)
    }

    /// Bounds of the support (where the contribution can be non-zero).
    pub fn support_bounds(&self) -> (Vec3, Vec3) {
        let r = self.profile().radius();
        let (lo, hi) = self.shape.bounds();
        (lo - Vec3::splat(r), hi + Vec3::splat(r))
    }

    fn validate(&self, groups: usize) -> Result<(), FieldError> {
        if !self.shape.is_finite() {
            return Err(FieldError::NonFinitePosition);
        }
        if !(self.strength.is_finite() && self.strength != 0.0) {
            return Err(FieldError::Strength(self.strength));
        }
        match self.kernel {
            Kernel::Three => {
                if !(self.subtract.is_finite() && self.subtract > 0.0) {
                    return Err(FieldError::Subtract(self.subtract));
                }
            }
            _ => {
                if !(self.radius.is_finite() && self.radius > 0.0) {
                    return Err(FieldError::Radius(self.radius));
                }
            }
        }
        if self.group as usize >= groups {
            return Err(FieldError::NoGroup { group: self.group, groups });
        }
        if let Some(c) = self.color {
            if !c.iter().all(|v| v.is_finite()) {
                return Err(FieldError::NonFiniteColor);
            }
        }
        Ok(())
    }
}

/// A blend group: a name, a colour, and the groups it blends with.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub name: String,
    /// Linear RGB in [0, 1], the colour of its sources without their own.
    pub color: [f32; 3],
    /// Bit h set: this group blends with group h (always includes itself; symmetric).
    pub blend: u32,
}

/// The field's value, gradient and colour at one point (see [`Field::sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub value: f32,
    /// ∇F (points inwards: the outward normal is `-gradient`).
    pub gradient: Vec3,
    /// Colour blended from the winning group's sources, weighted by their contribution.
    pub color: [f32; 3],
    /// The lowest group of the winning blend set.
    pub group: u8,
}

/// Sources and groups. Sources are kept in insertion order; [`Field::clear`] keeps groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    sources: Vec<Source>,
    groups: Vec<Group>,
    /// Maximal cliques of the blend graph, as group masks.
    cliques: Vec<u32>,
}

/// The most blend sets (maximal cliques of the blend graph) a field accepts.
pub const MAX_BLEND_SETS: usize = 256;

/// Maximal cliques of a graph on ≤ 32 nodes given as neighbour masks (Bron–Kerbosch with
/// pivoting on bit sets).
fn maximal_cliques(adj: &[u32], out: &mut Vec<u32>) {
    fn bk(r: u32, mut p: u32, mut x: u32, adj: &[u32], out: &mut Vec<u32>) {
        if p == 0 && x == 0 {
            out.push(r);
            return;
        }
        let pivot = (p | x).trailing_zeros() as usize;
        let mut todo = p & !adj[pivot];
        while todo != 0 {
            let v = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            bk(r | 1 << v, p & adj[v], x & adj[v], adj, out);
            p &= !(1 << v);
            x |= 1 << v;
        }
    }
    out.clear();
    let all = if adj.len() == 32 { u32::MAX } else { (1u32 << adj.len()) - 1 };
    bk(0, all, 0, adj, out);
    out.sort_unstable();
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

    /// An empty field whose groups are exactly `names` (at least one), none blending yet.
    ///
    /// # Errors
    /// No names, more than [`MAX_GROUPS`], or a repeated name.
    pub fn with_groups(names: &[&str]) -> Result<Field, FieldError> {
        if names.is_empty() {
            return Err(FieldError::NoGroups);
        }
        let mut f = Field { sources: Vec::new(), groups: Vec::new(), cliques: Vec::new() };
        for n in names {
            f.add_group(n, DEFAULT_COLOR)?;
        }
        Ok(f)
    }

    /// Adds a group and returns its index.
    ///
    /// # Errors
    /// More than [`MAX_GROUPS`] groups, a repeated name, or a non-finite colour.
    pub fn add_group(&mut self, name: &str, color: [f32; 3]) -> Result<u8, FieldError> {
        if self.groups.len() >= MAX_GROUPS {
            return Err(FieldError::TooManyGroups);
        }
        if self.group_index(name).is_some() {
            return Err(FieldError::DuplicateGroup(name.to_string()));
        }
        if !color.iter().all(|c| c.is_finite()) {
            return Err(FieldError::NonFiniteColor);
        }
        let i = self.groups.len();
        self.groups.push(Group { name: name.to_string(), color, blend: 1 << i });
        self.cliques.push(1 << i);
        self.cliques.sort_unstable();
        Ok(i as u8)
    }

    /// Makes groups `a` and `b` blend with each other (symmetric).
    ///
    /// # Errors
    /// An index out of range.
    pub fn set_blend(&mut self, a: u8, b: u8) -> Result<(), FieldError> {
        let n = self.groups.len();
        if a as usize >= n || b as usize >= n {
            return Err(FieldError::NoGroup { group: a.max(b), groups: n });
        }
        let before = (self.groups[a as usize].blend, self.groups[b as usize].blend);
        self.groups[a as usize].blend |= 1 << b;
        self.groups[b as usize].blend |= 1 << a;
        let adj: Vec<u32> = self.groups.iter().enumerate().map(|(i, g)| g.blend & !(1 << i)).collect();
        let mut cliques = Vec::new();
        maximal_cliques(&adj, &mut cliques);
        if cliques.len() > MAX_BLEND_SETS {
            self.groups[a as usize].blend = before.0;
            self.groups[b as usize].blend = before.1;
            return Err(FieldError::TooManyBlendSets);
        }
        self.cliques = cliques;
        Ok(())
    }

    /// The blend sets: maximal sets of groups that all blend with each other, as bit masks.
    /// F is the max over these sets of the sum of their groups' contributions.
    pub fn blend_sets(&self) -> &[u32] {
        &self.cliques
    }

    /// Sets a group's colour.
    pub fn set_group_color(&mut self, group: u8, color: [f32; 3]) -> Result<(), FieldError> {
        let g = self.groups.get_mut(group as usize).ok_or(FieldError::UnknownGroup(group))?;
        g.color = color;
        Ok(())
    }

    /// The index of the group named `name`.
    pub fn group_index(&self, name: &str) -> Option<u8> {
        self.groups.iter().position(|g| g.name == name).map(|i| i as u8)
    }

    /// The groups, in index order.
    pub fn groups(&self) -> &[Group] {
        &self.groups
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

    /// F(p), the field's value at `p` (reference implementation, all sources).
    pub fn value(&self, p: Vec3) -> f32 {
        self.sample(p).value
    }

    /// Value, analytic gradient and colour at `p`, over all sources (the reference the mesher
    /// is tested against; the mesher uses [`Field::sample_subset`] with a brick's sources).
    pub fn sample(&self, p: Vec3) -> Sample {
        let mut acc = GroupSums::new();
        for (i, s) in self.sources.iter().enumerate() {
            acc.add(self, i, s, &s.profile(), p);
        }
        acc.finish(self)
    }

    /// Like [`Field::sample`] over the sources whose indices are listed, with their profiles
    /// precomputed (`profiles[i]` for source i).
    pub fn sample_subset(&self, p: Vec3, list: &[u32], profiles: &[Profile]) -> Sample {
        let mut acc = GroupSums::new();
        for &i in list {
            let i = i as usize;
            acc.add(self, i, &self.sources[i], &profiles[i], p);
        }
        acc.finish(self)
    }
}

/// Per-group sums of value, gradient and colour weights (a scratch on the stack).
struct GroupSums {
    present: u32,
    value: [f32; MAX_GROUPS],
    grad: [Vec3; MAX_GROUPS],
    weight: [f32; MAX_GROUPS],
    color: [Vec3; MAX_GROUPS],
}

impl GroupSums {
    #[inline]
    fn new() -> GroupSums {
        GroupSums { present: 0, value: [0.0; MAX_GROUPS], grad: [Vec3::ZERO; MAX_GROUPS], weight: [0.0; MAX_GROUPS], color: [Vec3::ZERO; MAX_GROUPS] }
    }

    #[inline]
    fn add(&mut self, field: &Field, i: usize, s: &Source, prof: &Profile, p: Vec3) {
        let q = s.shape.nearest(p);
        let d = p - q;
        let (v, slope) = prof.value_slope(d.length_squared());
        let g = s.group as usize;
        self.present |= 1 << g;
        self.value[g] += v;
        self.grad[g] += d * (2.0 * slope);
        if v > 0.0 {
            self.weight[g] += v;
            self.color[g] += Vec3::from(field.source_color(i)) * v;
        }
    }

    #[inline]
    fn finish(&self, field: &Field) -> Sample {
        let mut best = Sample { value: 0.0, gradient: Vec3::ZERO, color: DEFAULT_COLOR, group: 0 };
        if self.present == 0 {
            return best;
        }
        let mut best_value = f32::NEG_INFINITY;
        let mut best_mask = 0;
        for &set in &field.cliques {
            let mask = set & self.present;
            if mask == 0 {
                continue;
            }
            let mut v = 0.0;
            let mut m = mask;
            while m != 0 {
                let h = m.trailing_zeros() as usize;
                v += self.value[h];
                m &= m - 1;
            }
            if v > best_value {
                best_value = v;
                best_mask = mask;
            }
        }
        best.group = best_mask.trailing_zeros() as u8;
        let mask = best_mask;
        let (mut grad, mut w, mut c) = (Vec3::ZERO, 0.0, Vec3::ZERO);
        let mut m = mask;
        while m != 0 {
            let h = m.trailing_zeros() as usize;
            grad += self.grad[h];
            w += self.weight[h];
            c += self.color[h];
            m &= m - 1;
        }
        best.value = best_value;
        best.gradient = grad;
        best.color = if w > 0.0 { (c / w).to_array() } else { field.groups[best.group as usize].color };
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_matches_finite_difference_for_every_kernel_and_shape() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.6)).unwrap();
        f.add(Source::capsule(Vec3::new(-0.3, 0.2, 0.0), Vec3::new(0.2, 0.4, 0.1), 0.7, 0.5)).unwrap();
        f.add(Source { kernel: Kernel::InverseSquare, ..Source::ball(Vec3::new(0.0, -0.2, 0.1), 0.05, 0.7) }).unwrap();
        f.add(Source::three_ball(Vec3::new(0.05, 0.1, -0.1), 0.3, 1.5)).unwrap();
        f.add(Source::ball(Vec3::new(0.0, 0.3, 0.3), -0.4, 0.3)).unwrap();
        for p in [Vec3::new(0.05, 0.1, 0.05), Vec3::new(-0.2, 0.25, 0.02), Vec3::new(0.3, -0.1, 0.1)] {
            let g = f.sample(p).gradient;
            let h = 1e-3;
            let fd = Vec3::new(
                f.value(p + Vec3::X * h) - f.value(p - Vec3::X * h),
                f.value(p + Vec3::Y * h) - f.value(p - Vec3::Y * h),
                f.value(p + Vec3::Z * h) - f.value(p - Vec3::Z * h),
            ) / (2.0 * h);
            assert!((g - fd).length() <= 0.02 * fd.length() + 1e-3, "at {p}: analytic {g} vs numeric {fd}");
        }
    }

    #[test]
    fn groups_without_blend_combine_by_max() {
        let mut f = Field::with_groups(&["footL", "footR"]).unwrap();
        f.add(Source::ball(Vec3::new(-0.1, 0.0, 0.0), 1.0, 0.5)).unwrap();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.5).in_group(1)).unwrap();
        let p = Vec3::ZERO;
        let single = Profile::new(Kernel::Polynomial, 1.0, 0.5, 0.0).value(0.01);
        assert!((f.value(p) - single).abs() < 1e-6, "max, not sum");
        f.set_blend(0, 1).unwrap();
        assert!((f.value(p) - 2.0 * single).abs() < 1e-6, "blended groups sum");
    }

    #[test]
    fn a_group_blending_with_two_others_does_not_bridge_them() {
        let mut f = Field::with_groups(&["torso", "footL", "footR"]).unwrap();
        f.set_blend(0, 1).unwrap();
        f.set_blend(0, 2).unwrap();
        assert_eq!(f.blend_sets(), &[0b011, 0b101]);
        f.add(Source::ball(Vec3::new(-0.1, 0.0, 0.0), 1.0, 0.5).in_group(1)).unwrap();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.5).in_group(2)).unwrap();
        let single = Profile::new(Kernel::Polynomial, 1.0, 0.5, 0.0).value(0.01);
        assert!((f.value(Vec3::ZERO) - single).abs() < 1e-6, "the feet do not sum through the torso");
        f.set_blend(1, 2).unwrap();
        assert_eq!(f.blend_sets(), &[0b111]);
    }

    #[test]
    fn negative_strength_subtracts() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::ZERO, 1.0, 0.5)).unwrap();
        let before = f.value(Vec3::ZERO);
        f.add(Source::ball(Vec3::ZERO, -0.25, 0.5)).unwrap();
        assert!((f.value(Vec3::ZERO) - (before - 0.25)).abs() < 1e-6);
    }

    #[test]
    fn rejects_bad_sources_with_messages() {
        let mut f = Field::new();
        let e = f.add(Source::ball(Vec3::new(f32::NAN, 0.0, 0.0), 1.0, 0.5)).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 1.0, -0.5)).unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 0.0, 0.5)).unwrap_err();
        assert!(e.to_string().contains("strength"), "{e}");
        let e = f.add(Source::three_ball(Vec3::ZERO, 1.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("subtract"), "{e}");
        let e = f.add(Source::ball(Vec3::ZERO, 1.0, 0.5).in_group(3)).unwrap_err();
        assert!(e.to_string().contains("group 3"), "{e}");
        assert!(f.sources().is_empty());
    }

    #[test]
    fn colour_is_weighted_by_contribution() {
        let mut f = Field::new();
        f.add(Source::ball(Vec3::new(-0.1, 0.0, 0.0), 1.0, 0.5).with_color([1.0, 0.0, 0.0])).unwrap();
        f.add(Source::ball(Vec3::new(0.1, 0.0, 0.0), 1.0, 0.5).with_color([0.0, 0.0, 1.0])).unwrap();
        let mid = f.sample(Vec3::ZERO).color;
        assert!((mid[0] - 0.5).abs() < 1e-5 && (mid[2] - 0.5).abs() < 1e-5);
        let left = f.sample(Vec3::new(-0.15, 0.0, 0.0)).color;
        // Weights (1 − 0.05²/0.25)³ ≈ 0.970 and (1 − 0.25²/0.25)³ ≈ 0.422.
        assert!((left[0] - 0.970 / 1.392).abs() < 1e-3, "{left:?}");
    }
}
