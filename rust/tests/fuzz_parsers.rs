//! Fuzzing of every parser of outside input: skeleton JSON, body JSON (+ binding to a rig),
//! character JSON and the gait document. Inputs are the real character files mutated at the
//! byte level (flips, truncation, deletions, inserted hostile tokens, duplicated keys, deep
//! nesting) and at the tree level (random subtrees, removed or duplicated members, extreme
//! numbers, extra bones that close cycles), plus structured random documents.
//!
//! Every parser must return `Ok` or an `Err` with a non-empty message, never panic; every
//! `Ok` must be sane: finite positions, a solve that keeps bones rigid, a walk and a mesh
//! without NaN. `cargo test` runs a short budget (`CASES` per property); scripts/fuzz-long.sh
//! runs more with `PROPTEST_CASES`. Failing cases are kept in fuzz_parsers.proptest-regressions.

use glam::DVec3;
use proptest::prelude::*;
use serde_json::{json, Value};
use skeg::character::Character;
use skeg::field::BodyDoc;
use skeg::gait::{Gait, GaitDoc};
use skeg::ik::{Axes, Goal, GoalKind, Rig, SolveOptions};
use skeg::skeleton::Skeleton;
use skeg::mesh::{MeshBuffers, MeshSettings, Mesher, Resolution};
use proptest::test_runner::{FileFailurePersistence, TestRunner};
use std::cell::RefCell;

const FILES: [&str; 3] = [
    include_str!("../../public/characters/penguin.json"),
    include_str!("../../public/characters/barbapapa.json"),
    include_str!("../../public/characters/noseguy.json"),
];

/// Cases per property in `cargo test` (PROPTEST_CASES overrides it, for the long run).
fn config(default_cases: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default_cases);
    ProptestConfig { cases, max_shrink_iters: 2000, ..ProptestConfig::default() }
}

// ---------------------------------------------------------------- checks of results

const SKELETON: usize = 0;
const BODY: usize = 1;
const GAIT: usize = 2;
const CHARACTER: usize = 3;
const PARSERS: [&str; 4] = ["skeleton", "body", "gait", "character"];

thread_local! {
    /// Inputs accepted / refused per parser in this test's thread (each test has its own).
    static TALLY: RefCell<[[usize; 2]; 4]> = const { RefCell::new([[0; 2]; 4]) };
}

fn tally(parser: usize, accepted: bool) {
    TALLY.with(|t| t.borrow_mut()[parser][usize::from(!accepted)] += 1);
}

/// Runs one property like `proptest!` does (failures shrunk, saved to the regressions file
/// and replayed first), then prints how many inputs each parser accepted and refused.
fn fuzz<S: Strategy>(name: &str, default_cases: u32, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: std::fmt::Debug,
{
    let mut cfg = config(default_cases);
    cfg.failure_persistence = Some(Box::new(FileFailurePersistence::Direct(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_parsers.proptest-regressions"))));
    cfg.test_name = Some(Box::leak(name.to_string().into_boxed_str()));
    let cases = cfg.cases;
    let mut runner = TestRunner::new(cfg);
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{name}: {e}");
    }
    let counts = TALLY.with(|t| *t.borrow());
    let parts: Vec<String> = (0..4).filter(|&p| counts[p] != [0, 0]).map(|p| format!("{} {} accepted / {} refused", PARSERS[p], counts[p][0], counts[p][1])).collect();
    println!("fuzz {name}: {cases} cases, {}", parts.join(", "));
}

fn message_ok(what: &str, message: String) -> Result<(), TestCaseError> {
    prop_assert!(!message.trim().is_empty(), "{what} returned an empty error message");
    Ok(())
}

fn finite(what: &str, values: &[f32]) -> Result<(), TestCaseError> {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(TestCaseError::fail(format!("{what}: value {i} is {}", values[i])));
    }
    Ok(())
}

fn bone_lengths(rig: &Rig) -> Vec<f64> {
    let p = rig.joint_positions();
    rig.bones().chunks(2).map(|b| p[b[0] as usize].distance(p[b[1] as usize])).collect()
}

/// A parsed skeleton must pose and solve: positions stay finite and bones rigid.
fn check_rig(rig: &mut Rig) -> Result<(), TestCaseError> {
    finite("rest positions", rig.positions())?;
    let rest = bone_lengths(rig);
    let scale = rig.joint_positions().iter().fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let n = rig.skeleton().joint_count();
    let root = rig.skeleton().root();
    if let Some(j) = (0..n).rev().find(|&j| j != root) {
        // Goals must lie within the skeleton's distance limit from the origin, like its joints.
        let target = (rig.joint_positions()[j] + DVec3::new(0.1, 0.2, -0.1) * scale.min(10.0)).clamp_length_max(0.999 * Skeleton::MAX_COORDINATE);
        rig.set_goal(Goal { joint: j, target, axes: Axes::XYZ, weight: 1.0, kind: GoalKind::Equality })
            .map_err(|e| TestCaseError::fail(format!("goal on a valid joint refused: {e}")))?;
        let report = rig
            .solve(SolveOptions { max_steps: Some(20), ..SolveOptions::default() })
            .map_err(|e| TestCaseError::fail(format!("solve with default options refused: {e}")))?;
        prop_assert!(report.error.is_finite(), "solve error is {}", report.error);
    }
    finite("solved positions", rig.positions())?;
    for (b, (l0, l)) in rest.iter().zip(bone_lengths(rig)).enumerate() {
        prop_assert!((l - l0).abs() <= 1e-9 * scale + 1e-6 * l0, "bone {b}: length {l0} became {l}");
    }
    Ok(())
}

/// A parsed character must walk, solve and polygonise without NaN.
fn check_character(c: &mut Character) -> Result<(), TestCaseError> {
    finite("rest positions", c.rig.positions())?;
    let rest = bone_lengths(&c.rig);
    let scale = c.rig.joint_positions().iter().fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    if let Some(g) = c.gait.as_mut() {
        g.walk(&mut c.rig).map_err(|e| TestCaseError::fail(format!("walk refused: {e}")))?;
        g.finish(&mut c.rig).map_err(|e| TestCaseError::fail(format!("finish refused: {e}")))?;
        g.turn(&mut c.rig, 0.3).map_err(|e| TestCaseError::fail(format!("turn refused: {e}")))?;
        g.walk(&mut c.rig).map_err(|e| TestCaseError::fail(format!("walk refused: {e}")))?;
        for _ in 0..5 {
            c.tick(1.0 / 60.0).map_err(|e| TestCaseError::fail(format!("tick refused: {e}")))?;
        }
        let s = c.gait.as_ref().unwrap().state(&c.rig);
        prop_assert!(s.head.is_finite(), "head at {}", s.head);
    } else {
        c.tick(1.0 / 60.0).map_err(|e| TestCaseError::fail(format!("tick without gait: {e}")))?;
    }
    finite("walked positions", c.rig.positions())?;
    finite("bone rotations", c.rig.bone_rotations())?;
    for (b, (l0, l)) in rest.iter().zip(bone_lengths(&c.rig)).enumerate() {
        prop_assert!((l - l0).abs() <= 1e-9 * scale + 1e-6 * l0, "bone {b}: length {l0} became {l}");
    }
    match c.polygonize() {
        Ok(_) => check_mesh(&c.mesh)?,
        Err(e) => message_ok("polygonize", e)?,
    }
    Ok(())
}

fn check_mesh(mesh: &MeshBuffers) -> Result<(), TestCaseError> {
    let v = mesh.vertex_count();
    finite("mesh positions", &mesh.positions()[..3 * v])?;
    finite("mesh normals", &mesh.normals()[..3 * v])?;
    let t = mesh.triangle_count();
    if let Some(i) = mesh.indices()[..3 * t].iter().find(|&&i| i as usize >= v) {
        return Err(TestCaseError::fail(format!("index {i} ≥ vertex count {v}")));
    }
    Ok(())
}

// ---------------------------------------------------------------- the parsers under test

fn fuzz_skeleton(text: &str) -> Result<(), TestCaseError> {
    let r = Rig::from_json(text);
    tally(SKELETON, r.is_ok());
    match r {
        Ok(mut rig) => check_rig(&mut rig),
        Err(e) => message_ok("Skeleton::from_json", e.to_string()),
    }
}

fn fuzz_character(text: &str) -> Result<(), TestCaseError> {
    let r = Character::from_json(text);
    tally(CHARACTER, r.is_ok());
    match r {
        Ok(mut c) => check_character(&mut c),
        Err(e) => message_ok("Character::from_json", e.to_string()),
    }
}

/// The body document bound to the penguin's rig, as RawBody::fromDoc does.
fn fuzz_body(text: &str, rig: &Rig) -> Result<(), TestCaseError> {
    let doc = match BodyDoc::from_json(text) {
        Ok(d) => d,
        Err(e) => {
            tally(BODY, false);
            return message_ok("BodyDoc::from_json", e.to_string());
        }
    };
    let rest: Vec<f32> = rig.skeleton().rest_positions().iter().flat_map(|p| p.to_array()).collect();
    let (mut field, binding) = match doc.bind(rig.skeleton().joint_names(), rig.bones(), &rest) {
        Ok(b) => b,
        Err(e) => {
            tally(BODY, false);
            return message_ok("BodyDoc::bind", e.to_string());
        }
    };
    if let Err(e) = binding.place(&mut field, rig.positions(), rig.bone_rotations()) {
        return Err(TestCaseError::fail(format!("placing a bound body on its own rig failed: {e}")));
    }
    let resolution = match (doc.cell_size, doc.resolution) {
        (Some(h), _) => Resolution::CellSize(h),
        (None, Some(n)) => Resolution::Cells(n),
        (None, None) => Resolution::Cells(32),
    };
    let settings = MeshSettings::new(doc.iso, resolution);
    tally(BODY, settings.validate().is_ok());
    if let Err(e) = settings.validate() {
        return message_ok("MeshSettings::validate", e.to_string());
    }
    let mut out = MeshBuffers::new(1 << 15, 1 << 16).unwrap();
    match Mesher::new().polygonize(&field, &settings, &mut out) {
        Ok(_) => check_mesh(&out),
        Err(e) => message_ok("polygonize", e.to_string()),
    }
}

/// The gait document on the penguin's rig, as RawGait's constructor does.
fn fuzz_gait(text: &str) -> Result<(), TestCaseError> {
    let doc: GaitDoc = match serde_json::from_str(text) {
        Ok(d) => d,
        Err(e) => {
            tally(GAIT, false);
            return message_ok("GaitDoc", e.to_string());
        }
    };
    let mut rig = Rig::from_json(&serde_json::to_string(&part(0, "skeleton")).unwrap()).unwrap();
    let rest = bone_lengths(&rig);
    let r = Gait::new(&mut rig, &doc);
    tally(GAIT, r.is_ok());
    match r {
        Ok(mut g) => {
            for k in 0..3 {
                g.walk(&mut rig).map_err(|e| TestCaseError::fail(format!("walk: {e}")))?;
                if k == 1 {
                    g.turn(&mut rig, -0.5).map_err(|e| TestCaseError::fail(format!("turn: {e}")))?;
                }
                g.finish(&mut rig).map_err(|e| TestCaseError::fail(format!("finish: {e}")))?;
            }
            finite("walked positions", rig.positions())?;
            for (b, (l0, l)) in rest.iter().zip(bone_lengths(&rig)).enumerate() {
                prop_assert!((l - l0).abs() <= 1e-6 * l0.max(1.0), "bone {b}: length {l0} became {l}");
            }
            Ok(())
        }
        Err(e) => message_ok("Gait::new", e.to_string()),
    }
}

fn part(file: usize, key: &str) -> Value {
    let v: Value = serde_json::from_str(FILES[file]).unwrap();
    v[key].clone()
}

// ---------------------------------------------------------------- byte-level mutations

/// Tokens that JSON parsers and validators trip on.
const HOSTILE: &[&str] = &[
    "NaN", "\"NaN\"", "Infinity", "-Infinity", "\"Infinity\"", "1e999", "-1e999", "1e308", "-1e308", "1e39", "3.5e38",
    "5e-324", "-0", "0", "null", "true", "[]", "{}", "\"\"", "\"\\u0000\"", "\"\\ud800\"", "18446744073709551616",
    "4294967296", "-1", "1.0000000000000002", "\"footL\"", "\"hip\"", ",", ":", "]", "}", "[", "{", "\"", "\\",
    "[\"hip\", \"hip\"]", "[\"footL\", \"footR\"]", "{\"cone\": -1}", "{\"cone\": 1e9}", "[0, 0]", "[0, 0, 0, 0]",
];

/// Keys that appear in the files: inserted again after a `{` they make duplicated fields.
const KEYS: &[&str] = &[
    "name", "joints", "bones", "root", "position", "limit", "cone", "skeleton", "body", "gait", "groups", "sources",
    "kind", "bone", "center", "from", "to", "radius", "strength", "iso", "cellSize", "resolution", "leftFoot",
    "rightFoot", "head", "front", "stride", "lift", "stepSeconds", "color", "blendsWith", "kernel",
];

#[derive(Debug, Clone)]
enum ByteOp {
    Flip { at: u32, xor: u8 },
    Set { at: u32, byte: u8 },
    Truncate { at: u32 },
    Delete { at: u32, len: u8 },
    Insert { at: u32, token: u8 },
    DuplicateKey { at: u32, key: u8, token: u8 },
    Nest { at: u32, depth: u16 },
    Repeat { at: u32, len: u8, times: u8 },
}

fn byte_op() -> impl Strategy<Value = ByteOp> {
    prop_oneof![
        (any::<u32>(), 1u8..=255).prop_map(|(at, xor)| ByteOp::Flip { at, xor }),
        (any::<u32>(), any::<u8>()).prop_map(|(at, byte)| ByteOp::Set { at, byte }),
        any::<u32>().prop_map(|at| ByteOp::Truncate { at }),
        (any::<u32>(), 1u8..64).prop_map(|(at, len)| ByteOp::Delete { at, len }),
        (any::<u32>(), any::<u8>()).prop_map(|(at, token)| ByteOp::Insert { at, token }),
        (any::<u32>(), any::<u8>(), any::<u8>()).prop_map(|(at, key, token)| ByteOp::DuplicateKey { at, key, token }),
        (any::<u32>(), 1u16..3000).prop_map(|(at, depth)| ByteOp::Nest { at, depth }),
        (any::<u32>(), 1u8..40, 2u8..50).prop_map(|(at, len, times)| ByteOp::Repeat { at, len, times }),
    ]
}

fn apply_bytes(text: &str, ops: &[ByteOp]) -> String {
    let mut b = text.as_bytes().to_vec();
    for op in ops {
        let at = |a: u32, n: usize| if n == 0 { 0 } else { a as usize % (n + 1) };
        match *op {
            ByteOp::Flip { at: a, xor } if !b.is_empty() => {
                let i = a as usize % b.len();
                b[i] ^= xor;
            }
            ByteOp::Set { at: a, byte } if !b.is_empty() => {
                let i = a as usize % b.len();
                b[i] = byte;
            }
            ByteOp::Truncate { at: a } => b.truncate(at(a, b.len())),
            ByteOp::Delete { at: a, len } => {
                let i = at(a, b.len());
                let j = (i + len as usize).min(b.len());
                b.drain(i..j);
            }
            ByteOp::Insert { at: a, token } => {
                let i = at(a, b.len());
                let t = HOSTILE[token as usize % HOSTILE.len()];
                b.splice(i..i, t.bytes());
            }
            ByteOp::DuplicateKey { at: a, key, token } => {
                // After the k-th '{': `"key": value,` — serde refuses duplicated fields.
                let braces: Vec<usize> = b.iter().enumerate().filter(|(_, &c)| c == b'{').map(|(i, _)| i).collect();
                if braces.is_empty() {
                    continue;
                }
                let i = braces[a as usize % braces.len()] + 1;
                let s = format!("\"{}\": {}, ", KEYS[key as usize % KEYS.len()], HOSTILE[token as usize % HOSTILE.len()]);
                b.splice(i..i, s.bytes());
            }
            ByteOp::Nest { at: a, depth } => {
                let i = at(a, b.len());
                let s = format!("{}{}", "[".repeat(depth as usize), "]".repeat(depth as usize));
                b.splice(i..i, s.bytes());
            }
            ByteOp::Repeat { at: a, len, times } => {
                let i = at(a, b.len());
                let j = (i + len as usize).min(b.len());
                let chunk = b[i..j].to_vec();
                for _ in 1..times {
                    b.splice(j..j, chunk.iter().copied());
                }
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

// ---------------------------------------------------------------- tree-level mutations

/// Random JSON trees: scalars of every kind (extreme numbers, names of real joints), nested.
fn random_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        extreme_f64().prop_map(|x| json!(x)),
        any::<i64>().prop_map(|x| json!(x)),
        any::<u64>().prop_map(|x| json!(x)),
        name().prop_map(Value::String),
        "\\PC{0,12}".prop_map(Value::String),
        prop::sample::select(vec!["NaN", "Infinity", "-Infinity", "1e999", "#fff", "#12345g", "ball", "capsule", "three"])
            .prop_map(|s| Value::String(s.into())),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS.to_vec()), inner), 0..6)
                .prop_map(|kv| Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())),
        ]
    })
}

/// Numbers around every boundary the validators have, and beyond.
fn extreme_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -2.0f64..2.0,
        1 => prop::sample::select(vec![
            0.0, -0.0, 1e-300, 5e-324, 1e-7, 1e-6, 1e-5, 0.05, 1.0, std::f64::consts::PI, std::f64::consts::PI + 1e-4, 1e5, 1.00001e5, 1e9, 3.5e38, 3.5e39,
            1e300, f64::MAX, -f64::MAX, -1e5, -1e-6, 4294967295.0, 4294967296.0, 1e20,
        ]),
        1 => any::<f64>().prop_filter("JSON numbers are finite", |x| x.is_finite()),
    ]
}

/// Joint names of the real files, and others.
fn name() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "footL", "footR", "kneeL", "kneeR", "hip", "tail", "belly", "neck", "head", "beak", "shoulderL", "flipperL",
        "shoulderR", "flipperR", "nose", "top", "base", "", " ", "hip ", "Hip", "toe", "ünïcødé", "a\"b",
    ])
    .prop_map(String::from)
}

#[derive(Debug, Clone)]
enum TreeOp {
    /// Replaces the node at the k-th path (pre-order) with a random tree.
    Replace(u32, Value),
    /// Removes the k-th node from its parent (object member or array element).
    Remove(u32),
    /// Duplicates an array element in place.
    Duplicate(u32),
    /// Replaces the k-th number with an extreme number.
    Number(u32, f64),
    /// Replaces the k-th string with another name.
    Rename(u32, String),
    /// Adds a bone between two joints of the skeleton (closes a cycle, or repeats a bone).
    Bone(u32, u32),
    /// Adds a joint at a position.
    Joint(String, [f64; 3]),
}

fn tree_op() -> impl Strategy<Value = TreeOp> {
    prop_oneof![
        3 => (any::<u32>(), random_value()).prop_map(|(k, v)| TreeOp::Replace(k, v)),
        2 => any::<u32>().prop_map(TreeOp::Remove),
        1 => any::<u32>().prop_map(TreeOp::Duplicate),
        4 => (any::<u32>(), extreme_f64()).prop_map(|(k, x)| TreeOp::Number(k, x)),
        2 => (any::<u32>(), name()).prop_map(|(k, s)| TreeOp::Rename(k, s)),
        2 => (any::<u32>(), any::<u32>()).prop_map(|(a, b)| TreeOp::Bone(a, b)),
        1 => (name(), prop::array::uniform3(extreme_f64())).prop_map(|(n, p)| TreeOp::Joint(n, p)),
    ]
}

/// JSON pointers of every node, pre-order (the root is "").
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| pointers(x, format!("{at}/{i}"), out)),
        Value::Object(o) => o.iter().for_each(|(k, x)| pointers(x, format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")), out)),
        _ => {}
    }
    out.push(at);
}

fn split(pointer: &str) -> (&str, String) {
    let i = pointer.rfind('/').unwrap_or(0);
    (&pointer[..i], pointer[i + 1..].replace("~1", "/").replace("~0", "~"))
}

fn skeleton_of(doc: &mut Value) -> Option<&mut Value> {
    if doc.get("joints").is_some() {
        Some(doc)
    } else {
        doc.get_mut("skeleton")
    }
}

fn apply_tree(doc: &mut Value, op: &TreeOp) {
    let mut all = Vec::new();
    pointers(doc, String::new(), &mut all);
    let pick = |k: u32, filter: &dyn Fn(&Value) -> bool, doc: &Value| {
        let matching: Vec<&String> = all.iter().filter(|p| doc.pointer(p).is_some_and(filter)).collect();
        (!matching.is_empty()).then(|| matching[k as usize % matching.len()].clone())
    };
    match op {
        TreeOp::Replace(k, v) => {
            if let Some(p) = pick(*k, &|_| true, doc) {
                *doc.pointer_mut(&p).unwrap() = v.clone();
            }
        }
        TreeOp::Remove(k) | TreeOp::Duplicate(k) => {
            let Some(p) = pick(*k, &|_| true, doc).filter(|p| !p.is_empty()) else { return };
            let (parent, key) = split(&p);
            match doc.pointer_mut(parent) {
                Some(Value::Object(o)) if matches!(op, TreeOp::Remove(_)) => {
                    o.remove(&key);
                }
                Some(Value::Array(a)) => {
                    let i: usize = key.parse().unwrap();
                    if matches!(op, TreeOp::Remove(_)) {
                        a.remove(i);
                    } else {
                        let x = a[i].clone();
                        a.insert(i, x);
                    }
                }
                _ => {}
            }
        }
        TreeOp::Number(k, x) => {
            if let Some(p) = pick(*k, &Value::is_number, doc) {
                *doc.pointer_mut(&p).unwrap() = json!(x);
            }
        }
        TreeOp::Rename(k, s) => {
            if let Some(p) = pick(*k, &Value::is_string, doc) {
                *doc.pointer_mut(&p).unwrap() = Value::String(s.clone());
            }
        }
        TreeOp::Bone(a, b) => {
            let Some(sk) = skeleton_of(doc) else { return };
            let names: Vec<Value> = sk["joints"].as_array().map(|j| j.iter().map(|j| j["name"].clone()).collect()).unwrap_or_default();
            if names.is_empty() {
                return;
            }
            let bone = json!([names[*a as usize % names.len()], names[*b as usize % names.len()]]);
            if let Some(bones) = sk.get_mut("bones").and_then(Value::as_array_mut) {
                bones.push(bone);
            }
        }
        TreeOp::Joint(n, p) => {
            if let Some(joints) = skeleton_of(doc).and_then(|s| s.get_mut("joints")).and_then(Value::as_array_mut) {
                joints.push(json!({"name": n, "position": p}));
            }
        }
    }
}

// ---------------------------------------------------------------- structured documents

fn random_skeleton() -> impl Strategy<Value = Value> {
    // Tame joints (unique names, positions in a 2 m box) with some wild ones mixed in, so
    // that both the validators' refusals and the solver on accepted skeletons get exercised.
    let joint = (
        prop::option::weighted(0.15, name()),
        prop::option::weighted(0.1, prop::array::uniform3(extreme_f64())),
        prop::array::uniform3(-1.0f64..1.0),
        prop::option::weighted(0.3, prop_oneof![3 => 0.05f64..3.2, 1 => extreme_f64()]),
    );
    (
        prop::collection::vec(joint, 0..14),
        prop::collection::vec((any::<u16>(), any::<u16>()), 0..16),
        prop::option::weighted(0.2, name()),
        prop::bool::weighted(0.7),
    )
        .prop_map(|(joints, bones, root, tree)| {
            let n = joints.len().max(1);
            let names: Vec<String> = joints.iter().enumerate().map(|(i, j)| j.0.clone().unwrap_or_else(|| format!("j{i}"))).collect();
            let bones: Vec<Value> = if tree && !joints.is_empty() {
                // A tree: joint i hangs from an earlier one.
                (1..joints.len()).map(|i| json!([names[bones.get(i).map_or(0, |b| b.0 as usize) % i], names[i]])).collect()
            } else {
                bones.iter().map(|(a, b)| json!([names.get(*a as usize % n), names.get(*b as usize % n)])).collect()
            };
            let joints: Vec<Value> = joints
                .iter()
                .zip(&names)
                .map(|((_, wild, tame, cone), n)| {
                    let p = wild.unwrap_or(*tame);
                    match cone {
                        Some(c) => json!({"name": n, "position": p, "limit": {"cone": c}}),
                        None => json!({"name": n, "position": p}),
                    }
                })
                .collect();
            let mut doc = json!({"name": "fuzz", "joints": joints, "bones": bones});
            if let Some(r) = root {
                doc["root"] = json!(r);
            }
            doc
        })
}

/// A body whose sources name the skeleton's own bones (by index), for random characters.
fn bind_to(body: &mut Value, skeleton: &Value, picks: &[u16]) {
    let Some(bones) = skeleton["bones"].as_array().filter(|b| !b.is_empty()) else { return };
    if let Some(sources) = body["sources"].as_array_mut() {
        for (s, k) in sources.iter_mut().zip(picks) {
            s["bone"] = bones[*k as usize % bones.len()].clone();
            if let Some(a) = s["bone"][0].as_str().and_then(|a| skeleton["joints"].as_array()?.iter().find(|j| j["name"] == a)) {
                s["center"] = a["position"].clone();
            }
        }
    }
}

fn random_body() -> impl Strategy<Value = Value> {
    let source = (
        prop::sample::select(vec!["ball", "capsule", "cube"]),
        prop::option::weighted(0.8, (name(), name())),
        prop::collection::vec(prop_oneof![6 => 0.02f64..0.5, 1 => extreme_f64()], 9),
        prop::option::weighted(0.3, prop::sample::select(vec!["polynomial", "inverseSquare", "three", "cubic"])),
        prop::option::weighted(0.3, prop::sample::select(vec!["body", "feet", "head", "none"])),
        prop::option::weighted(0.2, prop::sample::select(vec!["#fff", "#f80", "#12", "red", "#ffffff", "#gggggg"])),
    )
        .prop_map(|(kind, bone, x, kernel, group, color)| {
            let mut s = json!({"kind": kind, "center": [x[0], x[1], x[2]], "from": [x[0], x[1], x[2]], "to": [x[3], x[4], x[5]],
                               "radius": x[6], "strength": x[7]});
            if let Some((a, b)) = bone {
                s["bone"] = json!([a, b]);
            }
            if let Some(k) = kernel {
                s["kernel"] = json!(k);
                s["subtract"] = json!(x[8]);
            }
            if let Some(g) = group {
                s["group"] = json!(g);
            }
            if let Some(c) = color {
                s["color"] = json!(c);
            }
            s
        });
    (
        prop::collection::vec(source, 0..8),
        prop::option::weighted(0.3, prop_oneof![3 => 0.1f64..0.9, 1 => extreme_f64()]),
        prop::option::weighted(0.3, prop_oneof![3 => 0.01f64..0.1, 1 => extreme_f64()]),
        prop::option::weighted(0.3, prop_oneof![3 => 8u32..64, 1 => any::<u32>()]),
        any::<bool>(),
    )
        .prop_map(|(sources, iso, cell, res, groups)| {
            let mut doc = json!({"sources": sources});
            if groups {
                doc["groups"] = json!([{"name": "body", "blendsWith": ["head"]}, {"name": "head", "color": "#f80"}, {"name": "feet"}]);
            }
            if let Some(i) = iso {
                doc["iso"] = json!(i);
            }
            if let Some(h) = cell {
                doc["cellSize"] = json!(h);
            }
            if let Some(r) = res {
                doc["resolution"] = json!(r);
            }
            doc
        })
}

fn random_gait() -> impl Strategy<Value = Value> {
    (name(), name(), name(), prop::option::of(name()), prop::collection::vec(prop::option::of(extreme_f64()), 3)).prop_map(
        |(l, r, h, f, x)| {
            let mut g = json!({"leftFoot": l, "rightFoot": r, "head": h});
            if let Some(f) = f {
                g["front"] = json!(f);
            }
            for (key, v) in ["stride", "lift", "stepSeconds"].iter().zip(x) {
                if let Some(v) = v {
                    g[*key] = json!(v);
                }
            }
            g
        },
    )
}

// ---------------------------------------------------------------- properties

fn penguin_rig() -> Rig {
    Rig::from_json(&serde_json::to_string(&part(0, "skeleton")).unwrap()).unwrap()
}

#[test]
fn mutated_skeleton_bytes_never_panic() {
    fuzz("mutated_skeleton_bytes", 300, (0usize..3, prop::collection::vec(byte_op(), 1..6)), |(file, ops)| {
        fuzz_skeleton(&apply_bytes(&serde_json::to_string_pretty(&part(file, "skeleton")).unwrap(), &ops))
    });
}

#[test]
fn mutated_skeleton_trees_are_refused_or_sane() {
    fuzz("mutated_skeleton_trees", 300, (0usize..3, prop::collection::vec(tree_op(), 1..5)), |(file, ops)| {
        let mut doc = part(file, "skeleton");
        ops.iter().for_each(|op| apply_tree(&mut doc, op));
        fuzz_skeleton(&serde_json::to_string(&doc).unwrap())
    });
}

#[test]
fn random_skeletons_are_refused_or_sane() {
    fuzz("random_skeletons", 300, random_skeleton(), |doc| fuzz_skeleton(&serde_json::to_string(&doc).unwrap()));
}

#[test]
fn mutated_gait_documents_are_refused_or_walk() {
    fuzz("mutated_gait", 300, (prop::collection::vec(tree_op(), 0..4), prop::collection::vec(byte_op(), 0..3)), |(ops, bytes)| {
        let mut doc = part(0, "gait");
        ops.iter().for_each(|op| apply_tree(&mut doc, op));
        fuzz_gait(&apply_bytes(&serde_json::to_string(&doc).unwrap(), &bytes))
    });
}

#[test]
fn random_gait_documents_are_refused_or_walk() {
    fuzz("random_gait", 300, random_gait(), |doc| fuzz_gait(&serde_json::to_string(&doc).unwrap()));
}

#[test]
fn mutated_body_documents_are_refused_or_mesh() {
    // Bodies of the other files bind to the penguin only by chance: mostly "bone … does not exist".
    let strategy = (0usize..3, prop::collection::vec(tree_op(), 1..5), prop::collection::vec(byte_op(), 0..3));
    fuzz("mutated_body", 150, strategy, |(file, ops, bytes)| {
        let mut doc = part(file, "body");
        ops.iter().for_each(|op| apply_tree(&mut doc, op));
        fuzz_body(&apply_bytes(&serde_json::to_string(&doc).unwrap(), &bytes), &penguin_rig())
    });
}

#[test]
fn random_body_documents_are_refused_or_mesh() {
    fuzz("random_body", 150, random_body(), |doc| fuzz_body(&serde_json::to_string(&doc).unwrap(), &penguin_rig()));
}

#[test]
fn mutated_character_bytes_never_panic() {
    fuzz("mutated_character_bytes", 100, (0usize..3, prop::collection::vec(byte_op(), 1..6)), |(file, ops)| {
        fuzz_character(&apply_bytes(FILES[file], &ops))
    });
}

#[test]
fn mutated_character_trees_are_refused_or_sane() {
    fuzz("mutated_character_trees", 100, (0usize..3, prop::collection::vec(tree_op(), 1..5)), |(file, ops)| {
        let mut doc: Value = serde_json::from_str(FILES[file]).unwrap();
        ops.iter().for_each(|op| apply_tree(&mut doc, op));
        fuzz_character(&serde_json::to_string(&doc).unwrap())
    });
}

#[test]
fn random_characters_are_refused_or_sane() {
    let strategy = (random_skeleton(), random_body(), prop::collection::vec(any::<u16>(), 8), prop::option::of(random_gait()));
    fuzz("random_characters", 100, strategy, |(skeleton, mut body, picks, gait)| {
        bind_to(&mut body, &skeleton, &picks);
        let mut doc = json!({"name": "fuzz", "skeleton": skeleton, "body": body});
        if let Some(g) = gait {
            doc["gait"] = g;
        }
        fuzz_character(&serde_json::to_string(&doc).unwrap())
    });
}

#[test]
fn the_real_files_parse_and_are_sane() {
    for (i, f) in FILES.iter().enumerate() {
        let mut c = Character::from_json(f).unwrap_or_else(|e| panic!("file {i}: {e}"));
        check_character(&mut c).unwrap();
        fuzz_skeleton(&serde_json::to_string(&part(i, "skeleton")).unwrap()).unwrap();
    }
    fuzz_gait(&serde_json::to_string(&part(0, "gait")).unwrap()).unwrap();
    fuzz_body(&serde_json::to_string(&part(0, "body")).unwrap(), &penguin_rig()).unwrap();
}
