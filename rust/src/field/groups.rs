//! Blend groups: a field's groups, their colours and blends, and the blend sets (maximal
//! cliques of the blend graph) F is the max over.

use super::{Field, FieldError, DEFAULT_COLOR, MAX_GROUPS};

/// A blend group: a name, a colour, and the groups it blends with.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub name: String,
    /// Linear RGB in [0, 1], the colour of its sources without their own.
    pub color: [f32; 3],
    /// Bit h set: this group blends with group h (always includes itself; symmetric).
    pub blend: u32,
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

impl Field {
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
}

#[cfg(test)]
mod tests {
    use super::super::{Field, Kernel, Profile, Source};
    use glam::Vec3;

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
}
