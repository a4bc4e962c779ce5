//! The body document: metaball sources attached to a skeleton's bones (serde JSON), and the
//! binding that turns a rig's pose into source positions.
//!
//! A source attached to bone b = (a, c) with rest-space position s (model space, rest pose)
//! is placed at `p_a + R_b · (s − rest_a)`, where p_a is joint a's current position and R_b
//! the bone's rotation relative to the rest pose. Capsule endpoints likewise. Sources
//! without a bone stay where the document puts them. See README.md, "Body file format".

use super::error::{BodyError, ColorError, SourceError};
use super::{Field, Kernel, Shape, Source};
use glam::{Quat, Vec3};
use serde::Deserialize;

/// A parsed body document (see README.md, "Body file format").
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct BodyDoc {
    /// Blend groups, in index order; none: one group "body".
    #[serde(default)]
    pub groups: Vec<GroupDoc>,
    pub sources: Vec<SourceDoc>,
    /// The iso value (default 0.5).
    #[serde(default = "default_iso")]
    pub iso: f32,
    /// Cell size in metres for polygonisation (default: `resolution` cells instead).
    #[serde(default)]
    pub cell_size: Option<f32>,
    /// Cells along the longest side of the box (used when `cellSize` is absent; default 64).
    #[serde(default)]
    pub resolution: Option<u32>,
    /// The default kernel of the sources (default "polynomial").
    #[serde(default)]
    pub kernel: Option<String>,
}

fn default_iso() -> f32 {
    0.5
}

/// A group of a [`BodyDoc`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct GroupDoc {
    pub name: String,
    #[serde(default)]
    pub color: Option<ColorDoc>,
    #[serde(default)]
    pub blends_with: Vec<String>,
}

/// A colour: `"#rgb"`, `"#rrggbb"` or `[r, g, b]` in [0, 1].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ColorDoc {
    Hex(String),
    Rgb([f32; 3]),
}

/// A source of a [`BodyDoc`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct SourceDoc {
    /// "ball" or "capsule".
    pub kind: String,
    /// The bone it follows, as the names of its two joints (either order).
    #[serde(default)]
    pub bone: Option<[String; 2]>,
    /// Ball centre, model space at rest (metres).
    #[serde(default)]
    pub center: Option<[f32; 3]>,
    /// Capsule start, model space at rest.
    #[serde(default)]
    pub from: Option<[f32; 3]>,
    /// Capsule end, model space at rest.
    #[serde(default)]
    pub to: Option<[f32; 3]>,
    /// Support radius (metres).
    #[serde(default)]
    pub radius: Option<f32>,
    /// Signed strength (default 1).
    #[serde(default)]
    pub strength: Option<f32>,
    /// For the three kernel.
    #[serde(default)]
    pub subtract: Option<f32>,
    #[serde(default)]
    pub group: Option<String>,
    #[serde(default)]
    pub color: Option<ColorDoc>,
    #[serde(default)]
    pub kernel: Option<String>,
}

/// Parses `"#rgb"`, `"#rrggbb"` (sRGB hex, as CSS) into linear RGB, or takes `[r, g, b]`.
///
/// # Errors
/// Non-finite components, or a string that is not `#` and 3 or 6 hexadecimal digits.
pub fn parse_color(c: &ColorDoc) -> Result<[f32; 3], ColorError> {
    match c {
        ColorDoc::Rgb(rgb) if rgb.iter().all(|v| v.is_finite()) => Ok(*rgb),
        ColorDoc::Rgb(_) => Err(ColorError::NonFinite),
        ColorDoc::Hex(s) => {
            let h = s.strip_prefix('#').ok_or_else(|| ColorError::NoHash(s.clone()))?;
            let digits: Vec<u32> = h.chars().map(|ch| ch.to_digit(16)).collect::<Option<_>>().ok_or_else(|| ColorError::NotHex(s.clone()))?;
            let bytes = match digits.len() {
                3 => [digits[0] * 17, digits[1] * 17, digits[2] * 17],
                6 => [digits[0] * 16 + digits[1], digits[2] * 16 + digits[3], digits[4] * 16 + digits[5]],
                _ => return Err(ColorError::Length(s.clone())),
            };
            Ok(bytes.map(|b| srgb_to_linear(b as f32 / 255.0)))
        }
    }
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl BodyDoc {
    /// Parses a body document from JSON (a leading byte-order mark is ignored).
    ///
    /// # Errors
    /// The JSON parser's message (with line and column) for malformed or unknown fields.
    pub fn from_json(text: &str) -> Result<BodyDoc, BodyError> {
        crate::json::parse(text).map_err(|e| BodyError::Json(e.to_string()))
    }

    /// Builds the field and the binding for a rig.
    ///
    /// `joint_names[i]` names joint i; `bones` holds pairs of joint indices (a, c) in the
    /// rig's order (bone b = `bones[2b], bones[2b+1]`); `rest_positions` holds x, y, z per
    /// joint in the rest pose (model space, metres).
    ///
    /// # Errors
    /// Precise messages: "source 3: bone hip–toe does not exist", unknown groups, kinds,
    /// kernels, missing fields, bad numbers, mismatched array lengths.
    pub fn bind<S: AsRef<str>>(&self, joint_names: &[S], bones: &[u32], rest_positions: &[f32]) -> Result<(Field, Binding), BodyError> {
        let n = joint_names.len();
        if rest_positions.len() != 3 * n {
            return Err(BodyError::RestLength { got: rest_positions.len(), expected: 3 * n });
        }
        if !bones.len().is_multiple_of(2) {
            return Err(BodyError::OddBoneList(bones.len()));
        }
        if let Some(&j) = bones.iter().find(|&&j| j as usize >= n) {
            return Err(BodyError::BoneJoint { joint: j, joints: n });
        }
        if !rest_positions.iter().all(|v| v.is_finite()) {
            return Err(BodyError::NonFiniteRest);
        }
        let mut field = self.build_groups()?;
        let default_kernel = match &self.kernel {
            None => Kernel::Polynomial,
            Some(k) => Kernel::from_name(k).ok_or_else(|| BodyError::UnknownKernel(k.clone()))?,
        };
        let joint = |name: &str| joint_names.iter().position(|j| j.as_ref() == name);
        let rest = |j: usize| Vec3::from_slice(&rest_positions[3 * j..3 * j + 3]);
        let mut entries = Vec::with_capacity(self.sources.len());
        for (i, sd) in self.sources.iter().enumerate() {
            let at = |error: SourceError| BodyError::Source { index: i, error };
            let (bone, anchor) = match &sd.bone {
                None => (None, None),
                Some([x, y]) => {
                    let b = match (joint(x), joint(y)) {
                        (Some(ja), Some(jc)) => (0..bones.len() / 2).find(|&b| {
                            let (a, c) = (bones[2 * b] as usize, bones[2 * b + 1] as usize);
                            (a, c) == (ja, jc) || (a, c) == (jc, ja)
                        }),
                        _ => None,
                    };
                    let Some(b) = b else {
                        let missing = [x, y].into_iter().filter(|s| joint(s).is_none()).cloned().collect();
                        return Err(at(SourceError::NoBone { from: x.clone(), to: y.clone(), missing }));
                    };
                    (Some(b as u32), Some(bones[2 * b] as usize))
                }
            };
            let kernel = match &sd.kernel {
                None => default_kernel,
                Some(k) => Kernel::from_name(k).ok_or_else(|| at(SourceError::UnknownKernel(k.clone())))?,
            };
            let group = match &sd.group {
                None => 0,
                Some(g) => field.group_index(g).ok_or_else(|| at(SourceError::UndeclaredGroup(g.clone())))?,
            };
            let color = sd.color.as_ref().map(parse_color).transpose().map_err(|e| at(e.into()))?;
            let shape = match sd.kind.as_str() {
                "ball" => Shape::Ball(Vec3::from(sd.center.ok_or_else(|| at(SourceError::Missing("a ball needs center: [x, y, z]")))?)),
                "capsule" => {
                    let a = sd.from.ok_or_else(|| at(SourceError::Missing("a capsule needs from: [x, y, z]")))?;
                    let b = sd.to.ok_or_else(|| at(SourceError::Missing("a capsule needs to: [x, y, z]")))?;
                    Shape::Capsule(Vec3::from(a), Vec3::from(b))
                }
                k => return Err(at(SourceError::UnknownKind(k.to_string()))),
            };
            if kernel != Kernel::Three && sd.radius.is_none() {
                return Err(at(SourceError::Missing("radius is required")));
            }
            let source = Source {
                shape,
                kernel,
                strength: sd.strength.unwrap_or(1.0),
                radius: sd.radius.unwrap_or(0.0),
                subtract: sd.subtract.unwrap_or(0.0),
                group,
                color,
            };
            field.add(source).map_err(|e| at(e.into()))?;
            let (la, lb) = match (anchor, shape) {
                (None, _) => (Vec3::ZERO, Vec3::ZERO),
                (Some(j), Shape::Ball(c)) => (c - rest(j), Vec3::ZERO),
                (Some(j), Shape::Capsule(a, b)) => (a - rest(j), b - rest(j)),
            };
            entries.push(BoundSource { bone, joint: anchor.unwrap_or(0) as u32, local_a: la, local_b: lb });
        }
        Ok((field, Binding { entries, joints: n, bones: bones.len() / 2 }))
    }

    /// The groups of the document as a field without sources.
    fn build_groups(&self) -> Result<Field, BodyError> {
        if self.groups.is_empty() {
            let mut f = Field::with_groups(&["body"])?;
            f.set_group_color(0, super::DEFAULT_COLOR)?;
            return Ok(f);
        }
        let names: Vec<&str> = self.groups.iter().map(|g| g.name.as_str()).collect();
        let mut f = Field::with_groups(&names).map_err(BodyError::Groups)?;
        for (i, g) in self.groups.iter().enumerate() {
            if let Some(c) = &g.color {
                let rgb = parse_color(c).map_err(|error| BodyError::GroupColor { group: g.name.clone(), error })?;
                f.set_group_color(i as u8, rgb)?;
            }
            for other in &g.blends_with {
                let j = f.group_index(other).ok_or_else(|| BodyError::UndeclaredBlend { group: g.name.clone(), other: other.clone() })?;
                f.set_blend(i as u8, j)?;
            }
        }
        Ok(f)
    }
}

/// One bound source: which bone moves it, from which joint, by which rest offsets.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BoundSource {
    bone: Option<u32>,
    joint: u32,
    local_a: Vec3,
    local_b: Vec3,
}

/// The link from a rig's pose to the first sources of a [`Field`] (made by
/// [`BodyDoc::bind`]; source i of the field follows entry i).
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    entries: Vec<BoundSource>,
    joints: usize,
    bones: usize,
}

impl Binding {
    /// Number of joints the rig must have.
    pub fn joint_count(&self) -> usize {
        self.joints
    }

    /// Number of bones the rig must have.
    pub fn bone_count(&self) -> usize {
        self.bones
    }

    /// The bone that moves source `i`, or None for a source fixed in model space (or not bound).
    pub fn bone_of(&self, i: usize) -> Option<u32> {
        self.entries.get(i).and_then(|e| e.bone)
    }

    /// Number of bound sources.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when no source is bound.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Moves the bound sources of `field` to the pose: `positions` x, y, z per joint (model
    /// space, metres), `rotations` x, y, z, w per bone (unit quaternions relative to the rest
    /// pose). Allocates nothing.
    ///
    /// # Errors
    /// Wrong lengths, non-finite numbers, or a field with fewer sources than bound; the field
    /// is then unchanged.
    pub fn place(&self, field: &mut Field, positions: &[f32], rotations: &[f32]) -> Result<(), BodyError> {
        if positions.len() != 3 * self.joints {
            return Err(BodyError::PosePositions { got: positions.len(), expected: 3 * self.joints });
        }
        if rotations.len() != 4 * self.bones {
            return Err(BodyError::PoseRotations { got: rotations.len(), expected: 4 * self.bones });
        }
        if !positions.iter().chain(rotations).all(|v| v.is_finite()) {
            return Err(BodyError::NonFinitePose);
        }
        if field.sources().len() < self.entries.len() {
            return Err(BodyError::Cleared { sources: field.sources().len(), bound: self.entries.len() });
        }
        for (i, e) in self.entries.iter().enumerate() {
            let Some(b) = e.bone else { continue };
            let b = b as usize;
            let j = e.joint as usize;
            let p = Vec3::from_slice(&positions[3 * j..3 * j + 3]);
            let q = Quat::from_slice(&rotations[4 * b..4 * b + 4]);
            // Tolerate slightly non-unit input; a zero quaternion is treated as identity.
            let q = if q.length_squared() > 1e-12 { q.normalize() } else { Quat::IDENTITY };
            let shape = match field.sources()[i].shape {
                Shape::Ball(_) => Shape::Ball(p + q * e.local_a),
                Shape::Capsule(..) => Shape::Capsule(p + q * e.local_a, p + q * e.local_b),
            };
            field.set_shape(i, shape);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = r##"{
        "groups": [{"name": "torso", "color": "#222", "blendsWith": ["head"]}, {"name": "head"}, {"name": "footL"}],
        "sources": [
            {"bone": ["hip", "neck"], "kind": "capsule", "from": [0, 0.5, 0], "to": [0, 1, 0], "radius": 0.4, "group": "torso"},
            {"bone": ["neck", "head"], "kind": "ball", "center": [0, 1.3, 0], "radius": 0.3, "strength": 1, "group": "head", "color": "#f80"},
            {"bone": ["hip", "footL"], "kind": "ball", "center": [0.2, 0, 0.1], "radius": 0.2, "group": "footL"}
        ],
        "iso": 0.5, "cellSize": 0.03
    }"##;

    fn rig() -> (Vec<&'static str>, Vec<u32>, Vec<f32>) {
        (vec!["hip", "neck", "head", "footL"], vec![0, 1, 1, 2, 0, 3], vec![0.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 1.3, 0.0, 0.2, 0.0, 0.0])
    }

    #[test]
    fn binds_names_to_bones_and_places_by_bone_rotation() {
        let doc = BodyDoc::from_json(DOC).unwrap();
        assert_eq!(doc.cell_size, Some(0.03));
        let (names, bones, rest) = rig();
        let (mut field, binding) = doc.bind(&names, &bones, &rest).unwrap();
        assert_eq!(field.sources().len(), 3);
        assert_eq!(field.groups()[0].blend, 0b011);
        assert_eq!(field.sources()[2].group, 2);
        // Rotate the foot bone (hip–footL, bone 2) by 90° about y and lift the hip by 0.1.
        let mut pos = rest.clone();
        for j in 0..4 {
            pos[3 * j + 1] += 0.1;
        }
        let mut rot = [0.0, 0.0, 0.0, 1.0].repeat(3);
        let q = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
        rot[8..12].copy_from_slice(&q.to_array());
        binding.place(&mut field, &pos, &rot).unwrap();
        let Shape::Ball(c) = field.sources()[2].shape else { panic!() };
        // s − rest_hip = (0.2, −0.5, 0.1); rotated by 90° about y → (0.1, −0.5, −0.2).
        assert!((c - Vec3::new(0.1, 0.1, -0.2)).length() < 1e-5, "{c}");
        let Shape::Capsule(a, b) = field.sources()[0].shape else { panic!() };
        assert!((a - Vec3::new(0.0, 0.6, 0.0)).length() < 1e-6 && (b - Vec3::new(0.0, 1.1, 0.0)).length() < 1e-6);
    }

    #[test]
    fn reports_missing_bone_with_source_index() {
        let text = DOC.replace(r#"["hip", "footL"]"#, r#"["hip", "toe"]"#);
        let (names, bones, rest) = rig();
        let e = BodyDoc::from_json(&text).unwrap().bind(&names, &bones, &rest).unwrap_err();
        assert_eq!(e.to_string(), "source 2: bone hip–toe does not exist (no joint named 'toe')");
        let text = DOC.replace(r#"["hip", "footL"]"#, r#"["head", "footL"]"#);
        let e = BodyDoc::from_json(&text).unwrap().bind(&names, &bones, &rest).unwrap_err();
        assert_eq!(e.to_string(), "source 2: bone head–footL does not exist");
    }

    #[test]
    fn reports_bad_documents_precisely() {
        let (names, bones, rest) = rig();
        let bind = |t: &str| BodyDoc::from_json(t).and_then(|d| d.bind(&names, &bones, &rest).map(|_| ()));
        let e = bind(&DOC.replace("\"group\": \"footL\"", "\"group\": \"feet\"")).unwrap_err();
        assert_eq!(e.to_string(), "source 2: group 'feet' is not declared in groups");
        let e = bind(&DOC.replace("\"radius\": 0.2,", "\"radius\": -0.2,")).unwrap_err();
        assert!(e.to_string().starts_with("source 2: radius must be a positive"), "{e}");
        let e = bind(&DOC.replace("\"center\"", "\"centre\"")).unwrap_err();
        assert!(e.to_string().contains("unknown field `centre`"), "{e}");
        let e = bind(&DOC.replace("\"blendsWith\": [\"head\"]", "\"blendsWith\": [\"neck\"]")).unwrap_err();
        assert_eq!(e.to_string(), "group 'torso' blends with 'neck', which is not declared");
        let e = bind(&DOC.replace("\"#f80\"", "\"orange\"")).unwrap_err();
        assert_eq!(e.to_string(), "source 1: colour 'orange' must start with #");
    }

    #[test]
    fn place_rejects_bad_pose_and_keeps_field() {
        let (names, bones, rest) = rig();
        let (mut field, binding) = BodyDoc::from_json(DOC).unwrap().bind(&names, &bones, &rest).unwrap();
        let before = field.clone();
        let rot = [0.0, 0.0, 0.0, 1.0].repeat(3);
        assert!(binding.place(&mut field, &rest[..9], &rot).unwrap_err().to_string().contains("expected 3 per joint"));
        let mut bad = rest.clone();
        bad[4] = f32::NAN;
        assert!(binding.place(&mut field, &bad, &rot).unwrap_err().to_string().contains("NaN"));
        assert_eq!(field, before);
    }

    #[test]
    fn parses_colours() {
        assert_eq!(parse_color(&ColorDoc::Hex("#fff".into())).unwrap(), [1.0, 1.0, 1.0]);
        let c = parse_color(&ColorDoc::Hex("#ff8000".into())).unwrap();
        assert!((c[1] - 0.2158).abs() < 1e-3 && c[2] == 0.0);
        assert!(parse_color(&ColorDoc::Hex("#12345".into())).is_err());
    }
}
