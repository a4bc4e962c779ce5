//! Fuzzing of every parser of outside input: skeleton JSON, body JSON (+ binding to a rig),
//! character JSON and the gait document. Inputs are the real character files mutated at the
//! byte level (flips, truncation, deletions, inserted hostile tokens, duplicated keys, deep
//! nesting) and at the tree level (random subtrees, removed or duplicated members, extreme
//! numbers, extra bones that close cycles), plus structured random documents.
//!
//! Every parser must return `Ok` or an `Err` with a non-empty message, never panic; every
//! `Ok` must be sane: finite positions, a solve that keeps bones rigid, a walk and a mesh
//! without NaN. So that both sides are exercised, each property draws mostly valid documents
//! (the real files or structured ones, with edits that keep them valid: a BOM, renamed or
//! jittered joints, another root, added leaves, numbers within range), which must be
//! accepted, and otherwise hostile ones; each run must accept at least [`MIN_ACCEPTED`] and
//! refuse at least [`MIN_REFUSED`] of its documents. `cargo test` runs a short budget per
//! property; scripts/fuzz-long.sh runs more with `PROPTEST_CASES`. Failing cases are kept in
//! fuzz_parsers.proptest-regressions (beside this file) and replayed first.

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
use std::f64::consts::{PI, TAU};

/// The least share of a run's documents that each parser must accept.
const MIN_ACCEPTED: f64 = 0.4;
/// The least share of a run's documents that each parser must refuse.
const MIN_REFUSED: f64 = 0.2;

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
/// beside this source file and replayed first), prints how many inputs each parser accepted
/// and refused, and checks both shares.
fn fuzz<S: Strategy>(name: &str, default_cases: u32, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: std::fmt::Debug,
{
    let mut cfg = config(default_cases);
    // Integration tests have no lib.rs above them, so proptest's default (a parallel
    // proptest-regressions/ tree) cannot place the file: keep it beside this one.
    cfg.failure_persistence = Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions")));
    cfg.source_file = Some(file!());
    cfg.test_name = Some(Box::leak(name.to_string().into_boxed_str()));
    let cases = cfg.cases;
    TALLY.with(|t| *t.borrow_mut() = [[0; 2]; 4]);
    let mut runner = TestRunner::new(cfg);
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{name}: {e}");
    }
    let counts = TALLY.with(|t| *t.borrow());
    let parts: Vec<String> = (0..4).filter(|&p| counts[p] != [0, 0]).map(|p| format!("{} {} accepted / {} refused", PARSERS[p], counts[p][0], counts[p][1])).collect();
    println!("fuzz {name}: {cases} cases, {}", parts.join(", "));
    for (p, &[accepted, refused]) in counts.iter().enumerate().filter(|(_, c)| **c != [0, 0]) {
        let total = (accepted + refused) as f64;
        assert!(accepted as f64 >= MIN_ACCEPTED * total, "{name}: {} accepted only {accepted} of {total} documents", PARSERS[p]);
        assert!(refused as f64 >= MIN_REFUSED * total, "{name}: {} refused only {refused} of {total} documents", PARSERS[p]);
    }
}

/// A document drawn valid must be accepted: the message of its refusal fails the case.
fn refused(what: &str, valid: bool, message: String) -> Result<(), TestCaseError> {
    prop_assert!(!valid, "{what} refused a valid document: {message}");
    message_ok(what, message)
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

/// The invariants every accepted skeleton holds, and a round trip: the skeleton written back
/// as a document (names, rest positions, bones, limits, root) parses to the same skeleton.
fn check_skeleton(s: &Skeleton) -> Result<(), TestCaseError> {
    let n = s.joint_count();
    prop_assert!((2..=Skeleton::MAX_JOINTS).contains(&n) && s.bone_count() == n - 1, "{n} joints, {} bones", s.bone_count());
    let names: std::collections::HashSet<&String> = s.joint_names().iter().collect();
    prop_assert_eq!(names.len(), n, "joint names repeat");
    for name in s.joint_names() {
        let chars = name.chars().count();
        prop_assert!(chars > 0 && chars <= Skeleton::MAX_NAME_CHARS && !name.chars().any(char::is_control), "name {name:?} accepted");
    }
    for (j, p) in s.rest_positions_f64().iter().enumerate() {
        prop_assert!(p.is_finite() && p.length() <= Skeleton::MAX_COORDINATE, "joint {j} at {p}");
    }
    for b in 0..s.bone_count() {
        prop_assert!(s.bone_length(b) >= Skeleton::MIN_BONE_LENGTH, "bone {b} of length {}", s.bone_length(b));
    }
    let mut seen = vec![false; n];
    for &j in s.order() {
        let parent = s.parent(j as usize);
        prop_assert!(parent.is_none_or(|p| seen[p]), "joint {j} comes before its parent");
        seen[j as usize] = true;
    }
    prop_assert!(seen.iter().all(|&x| x), "the order misses joints");
    let limit = |j: usize| {
        s.limit(j).map(|l| match l.hinge_limit() {
            Some(h) => json!({"hinge": {"axis": h.axis().to_array(), "min": h.range().0, "max": h.range().1}}),
            None => json!({"cone": l.cone_angle(), "twist": l.twist_angle()}),
        })
    };
    let joints: Vec<Value> = (0..n).map(|j| {
        let mut doc = json!({"name": s.joint_name(j), "position": s.rest_positions_f64()[j].to_array()});
        if let Some(l) = limit(j) {
            doc["limit"] = l;
        }
        doc
    }).collect();
    let bones: Vec<Value> = (0..s.bone_count()).map(|b| json!([s.joint_name(s.bone(b)[0]), s.joint_name(s.bone(b)[1])])).collect();
    let doc = json!({"name": s.name(), "joints": joints, "bones": bones, "root": s.joint_name(s.root())});
    let again = Skeleton::from_json(&doc.to_string()).map_err(|e| TestCaseError::fail(format!("written back, the skeleton is refused: {e}")))?;
    prop_assert_eq!(again.joint_names(), s.joint_names());
    prop_assert_eq!(again.rest_positions_f64(), s.rest_positions_f64());
    prop_assert_eq!(again.bones(), s.bones());
    prop_assert_eq!(again.order(), s.order());
    prop_assert!((0..n).all(|j| again.limit(j) == s.limit(j)), "limits changed in the round trip");
    prop_assert!((0..n).all(|j| again.hinge_parent(j) == s.hinge_parent(j)), "hinge references changed in the round trip");
    Ok(())
}

/// A parsed skeleton must hold its invariants, pose and solve: positions stay finite and
/// bones rigid.
fn check_rig(rig: &mut Rig) -> Result<(), TestCaseError> {
    check_skeleton(rig.skeleton())?;
    finite("rest positions", rig.positions())?;
    let rest = bone_lengths(rig);
    let scale = rig.joint_positions().iter().fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let n = rig.skeleton().joint_count();
    let root = rig.skeleton().root();
    if let Some(j) = (0..n).rev().find(|&j| j != root) {
        // Goals must lie within the skeleton's distance limit from the origin, like its joints.
        let target = (rig.joint_positions()[j] + DVec3::new(0.1, 0.2, -0.1) * scale.min(10.0)).clamp_length_max(0.999 * Skeleton::MAX_COORDINATE);
        rig.set_goal(Goal { joint: j, target, axes: Axes::XYZ, weight: 1.0, kind: GoalKind::Equality, chain: 0 })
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
    check_skeleton(c.rig.skeleton())?;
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
        Err(e) => message_ok("polygonize", e.to_string())?,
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

/// `valid`: the document was drawn valid, so it must be accepted.
fn fuzz_skeleton(text: &str, valid: bool) -> Result<(), TestCaseError> {
    let r = Rig::from_json(text);
    tally(SKELETON, r.is_ok());
    match r {
        Ok(mut rig) => check_rig(&mut rig),
        Err(e) => refused("Skeleton::from_json", valid, e.to_string()),
    }
}

fn fuzz_character(text: &str, valid: bool) -> Result<(), TestCaseError> {
    let r = Character::from_json(text);
    tally(CHARACTER, r.is_ok());
    match r {
        Ok(mut c) => check_character(&mut c),
        Err(e) => refused("Character::from_json", valid, e.to_string()),
    }
}

/// The body document bound to the penguin's rig, as RawBody::fromDoc does.
fn fuzz_body(text: &str, rig: &Rig, valid: bool) -> Result<(), TestCaseError> {
    let doc = match BodyDoc::from_json(text) {
        Ok(d) => d,
        Err(e) => {
            tally(BODY, false);
            return refused("BodyDoc::from_json", valid, e.to_string());
        }
    };
    let rest: Vec<f32> = rig.skeleton().rest_positions().iter().flat_map(|p| p.to_array()).collect();
    let (mut field, binding) = match doc.bind(rig.skeleton().joint_names(), rig.bones(), &rest) {
        Ok(b) => b,
        Err(e) => {
            tally(BODY, false);
            return refused("BodyDoc::bind", valid, e.to_string());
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
        return refused("MeshSettings::validate", valid, e.to_string());
    }
    let mut out = MeshBuffers::new(1 << 15, 1 << 16).unwrap();
    match Mesher::new().polygonize(&field, &settings, &mut out) {
        Ok(_) => check_mesh(&out),
        Err(e) => message_ok("polygonize", e.to_string()),
    }
}

/// The gait document on the penguin's rig, as RawGait's constructor does.
fn fuzz_gait(text: &str, valid: bool) -> Result<(), TestCaseError> {
    let doc = match GaitDoc::from_json(text) {
        Ok(d) => d,
        Err(e) => {
            tally(GAIT, false);
            return refused("GaitDoc::from_json", valid, e.to_string());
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
        Err(e) => refused("Gait::new", valid, e.to_string()),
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
    "{\"hinge\": {\"axis\": [0, 0, 0], \"min\": 0, \"max\": 1}}", "{\"hinge\": {\"axis\": [1, 0, 0], \"min\": 1, \"max\": -1}}",
];

/// Keys that appear in the files: inserted again after a `{` they make duplicated fields.
const KEYS: &[&str] = &[
    "name", "joints", "bones", "root", "position", "limit", "cone", "hinge", "axis", "min", "max", "skeleton", "body", "gait", "groups", "sources",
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
    prop_oneof![
        12 => prop::sample::select(vec![
            "footL", "footR", "kneeL", "kneeR", "hip", "tail", "belly", "neck", "head", "beak", "shoulderL", "flipperL",
            "shoulderR", "flipperR", "nose", "top", "base", "", " ", "hip ", "Hip", "toe", "ünïcødé", "a\"b", "tab\there", "nul\u{0}",
        ])
        .prop_map(String::from),
        1 => (250usize..300).prop_map(|n| "n".repeat(n)),
    ]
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
    /// Adds a joint's name to a bone (three names).
    Triple(u32, u32),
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
        1 => (any::<u32>(), any::<u32>()).prop_map(|(b, j)| TreeOp::Triple(b, j)),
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
        TreeOp::Triple(b, j) => {
            let Some(sk) = skeleton_of(doc) else { return };
            let names: Vec<Value> = sk["joints"].as_array().map(|j| j.iter().map(|j| j["name"].clone()).collect()).unwrap_or_default();
            if let (false, Some(bones)) = (names.is_empty(), sk.get_mut("bones").and_then(Value::as_array_mut)) {
                if let Some(Value::Array(bone)) = (!bones.is_empty()).then(|| *b as usize % bones.len()).map(|k| &mut bones[k]) {
                    bone.push(names[*j as usize % names.len()].clone());
                }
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
        prop::option::weighted(0.15, (prop::array::uniform3(extreme_f64()), extreme_f64(), extreme_f64())),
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
                .map(|((_, wild, tame, cone, hinge), n)| {
                    let p = wild.unwrap_or(*tame);
                    match (cone, hinge) {
                        (_, Some((axis, min, max))) => json!({"name": n, "position": p, "limit": {"hinge": {"axis": axis, "min": min, "max": max}}}),
                        (Some(c), None) => json!({"name": n, "position": p, "limit": {"cone": c}}),
                        (None, None) => json!({"name": n, "position": p}),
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

// ---------------------------------------------------------------- valid documents, and edits that keep them valid

/// An edit after which a valid skeleton (alone or in a character) stays valid.
#[derive(Debug, Clone)]
enum Edit {
    /// Scales every joint position (bones stay far longer than the shortest allowed).
    Scale(f64),
    /// Moves the k-th joint by at most 2 mm.
    Jitter(u32, [f64; 3]),
    /// Renames the k-th joint everywhere its name appears (bones, root, body, gait).
    Rename(u32, u8),
    /// Makes the k-th joint the root.
    Root(u32),
    /// Rotates the list of joints: indices change, names and positions do not.
    Rotate(u32),
    /// Swaps the two names of the k-th bone.
    Flip(u32),
    /// Gives the k-th joint a limit within range (cone, and maybe twist).
    Limit(u32, f64, Option<f64>),
    /// Gives the k-th joint a hinge within range (axis, min, max) if one bone ends at it.
    Hinge(u32, [f64; 3], f64, f64),
    /// Adds a leaf joint hanging from the k-th joint, `r` metres away in direction (θ, φ).
    Leaf(u32, f64, f64, f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.5f64..2.0).prop_map(Edit::Scale),
        (any::<u32>(), prop::array::uniform3(-1e-3f64..1e-3)).prop_map(|(k, d)| Edit::Jitter(k, d)),
        (any::<u32>(), any::<u8>()).prop_map(|(k, x)| Edit::Rename(k, x)),
        any::<u32>().prop_map(Edit::Root),
        any::<u32>().prop_map(Edit::Rotate),
        any::<u32>().prop_map(Edit::Flip),
        (any::<u32>(), 0.3f64..=PI, prop::option::of(0.0f64..=PI)).prop_map(|(k, c, t)| Edit::Limit(k, c, t)),
        (any::<u32>(), hinge_axis(), -PI..=0.0, 0.0f64..=PI).prop_map(|(k, a, lo, hi)| Edit::Hinge(k, a, lo, hi)),
        (any::<u32>(), 0.05f64..0.3, 0.0f64..PI, 0.0f64..TAU).prop_map(|(k, r, t, f)| Edit::Leaf(k, r, t, f)),
    ]
}

/// A hinge axis: any direction of length 0.1 to 1 (the parser normalises it).
fn hinge_axis() -> impl Strategy<Value = [f64; 3]> {
    (0.0f64..PI, 0.0f64..TAU, 0.1f64..1.0).prop_map(|(t, f, r)| unit(t, f).map(|x| x * r))
}

/// How many bones of skeleton document `sk` end at joint `name` (a hinge needs exactly one).
fn bones_ending_at(sk: &Value, name: &str) -> usize {
    sk["bones"].as_array().map_or(0, |b| b.iter().filter(|pair| pair.get(1).and_then(Value::as_str) == Some(name)).count())
}

/// Turns a hinge at joint `name` into a cone limit once a bone flip leaves it without exactly one
/// bone ending at it (an edit that keeps the document valid).
fn unhinge_if_needed(sk: &mut Value, name: &str) {
    if bones_ending_at(sk, name) == 1 {
        return;
    }
    if let Some(j) = sk["joints"].as_array_mut().unwrap().iter_mut().find(|j| j["name"] == name) {
        if j["limit"].get("hinge").is_some() {
            j["limit"] = json!({"cone": 1.0});
        }
    }
}

/// The unit vector at polar angle `theta` from +y and azimuth `phi`.
fn unit(theta: f64, phi: f64) -> [f64; 3] {
    [theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin()]
}

/// Replaces every string equal to `from` by `to`, anywhere in the tree.
fn rename_all(v: &mut Value, from: &str, to: &str) {
    match v {
        Value::String(s) if s == from => *s = to.to_string(),
        Value::Array(a) => a.iter_mut().for_each(|x| rename_all(x, from, to)),
        Value::Object(o) => o.values_mut().for_each(|x| rename_all(x, from, to)),
        _ => {}
    }
}

fn apply_edit(doc: &mut Value, e: &Edit) {
    if let Edit::Rename(k, x) = e {
        let Some(old) = skeleton_of(doc).and_then(|sk| sk["joints"].as_array()?.get(*k as usize % sk["joints"].as_array()?.len().max(1))?["name"].as_str().map(String::from)) else { return };
        return rename_all(doc, &old, &format!("{old}_{x}"));
    }
    let Some(sk) = skeleton_of(doc) else { return };
    let n = sk["joints"].as_array().map_or(0, Vec::len);
    let nb = sk["bones"].as_array().map_or(0, Vec::len);
    if n == 0 || nb == 0 {
        return;
    }
    let pick = |k: u32| k as usize % n;
    let name = |sk: &Value, k: u32| sk["joints"][pick(k)]["name"].as_str().unwrap().to_string();
    match e {
        Edit::Scale(f) => {
            for j in sk["joints"].as_array_mut().unwrap() {
                let p: Vec<f64> = j["position"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap() * f).collect();
                j["position"] = json!(p);
            }
        }
        Edit::Jitter(k, d) => {
            let j = &mut sk["joints"][pick(*k)];
            let p: Vec<f64> = j["position"].as_array().unwrap().iter().zip(d).map(|(x, d)| x.as_f64().unwrap() + d).collect();
            j["position"] = json!(p);
        }
        Edit::Rename(..) => {}
        Edit::Root(k) => sk["root"] = json!(name(sk, *k)),
        Edit::Rotate(k) => sk["joints"].as_array_mut().unwrap().rotate_left(pick(*k)),
        Edit::Flip(b) => {
            let bone = sk["bones"][*b as usize % nb].as_array_mut().unwrap();
            bone.reverse();
            let ends: Vec<String> = bone.iter().filter_map(|v| v.as_str().map(String::from)).collect();
            ends.iter().for_each(|e| unhinge_if_needed(sk, e));
        }
        Edit::Hinge(k, axis, min, max) => {
            let joint = name(sk, *k);
            if bones_ending_at(sk, &joint) == 1 {
                sk["joints"][pick(*k)]["limit"] = json!({"hinge": {"axis": axis, "min": min, "max": max}});
            }
        }
        Edit::Limit(k, cone, twist) => {
            let limit = match twist {
                Some(t) => json!({"cone": cone, "twist": t}),
                None => json!({"cone": cone}),
            };
            sk["joints"][pick(*k)]["limit"] = limit;
        }
        Edit::Leaf(k, r, theta, phi) => {
            let parent = name(sk, *k);
            let at: Vec<f64> = sk["joints"][pick(*k)]["position"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            let d = unit(*theta, *phi);
            let leaf = format!("leaf{n}");
            sk["joints"].as_array_mut().unwrap().push(json!({"name": leaf, "position": [at[0] + r * d[0], at[1] + r * d[1], at[2] + r * d[2]]}));
            sk["bones"].as_array_mut().unwrap().push(json!([parent, leaf]));
        }
    }
}

/// How a valid document is written: a byte-order mark or not, pretty or compact.
fn text_of(doc: &Value, bom: bool, pretty: bool) -> String {
    let text = if pretty { serde_json::to_string_pretty(doc).unwrap() } else { serde_json::to_string(doc).unwrap() };
    if bom {
        format!("\u{feff}{text}")
    } else {
        text
    }
}

/// An edit after which the penguin's body (bound to the penguin) stays valid.
#[derive(Debug, Clone)]
enum BodyEdit {
    Radius(u32, f64),
    Strength(u32, f64),
    Drop(u32),
    Duplicate(u32),
    Iso(f64),
    Resolution(u32),
}

fn body_edit() -> impl Strategy<Value = BodyEdit> {
    prop_oneof![
        (any::<u32>(), 0.7f64..1.3).prop_map(|(k, f)| BodyEdit::Radius(k, f)),
        (any::<u32>(), 0.5f64..1.5).prop_map(|(k, f)| BodyEdit::Strength(k, f)),
        any::<u32>().prop_map(BodyEdit::Drop),
        any::<u32>().prop_map(BodyEdit::Duplicate),
        (0.3f64..0.7).prop_map(BodyEdit::Iso),
        (8u32..40).prop_map(BodyEdit::Resolution),
    ]
}

fn apply_body_edit(body: &mut Value, e: &BodyEdit) {
    if let BodyEdit::Iso(x) = e {
        body["iso"] = json!(x);
        return;
    }
    if let BodyEdit::Resolution(r) = e {
        body["resolution"] = json!(r);
        body.as_object_mut().unwrap().remove("cellSize");
        return;
    }
    let sources = body["sources"].as_array_mut().unwrap();
    if sources.is_empty() {
        return;
    }
    let n = sources.len();
    match *e {
        BodyEdit::Radius(k, f) => {
            if let Some(r) = sources[k as usize % n]["radius"].as_f64() {
                sources[k as usize % n]["radius"] = json!(r * f);
            }
        }
        BodyEdit::Strength(k, f) => {
            let s = sources[k as usize % n]["strength"].as_f64().unwrap_or(1.0);
            sources[k as usize % n]["strength"] = json!(s * f);
        }
        BodyEdit::Drop(k) => {
            sources.remove(k as usize % n);
        }
        BodyEdit::Duplicate(k) => {
            let s = sources[k as usize % n].clone();
            sources.push(s);
        }
        BodyEdit::Iso(_) | BodyEdit::Resolution(_) => {}
    }
}

/// Numbers of a gait within their ranges, and maybe no front joint.
fn gait_edit(gait: &mut Value, numbers: &[Option<f64>; 3], drop_front: bool) {
    for (key, v) in ["stride", "lift", "stepSeconds"].iter().zip(numbers) {
        if let Some(v) = v {
            gait[*key] = json!(v);
        }
    }
    if drop_front {
        gait.as_object_mut().unwrap().remove("front");
    }
}

fn gait_numbers() -> impl Strategy<Value = [Option<f64>; 3]> {
    (prop::option::of(0.0f64..0.3), prop::option::of(0.0f64..0.1), prop::option::of(0.2f64..1.5)).prop_map(|(a, b, c)| [a, b, c])
}

/// A valid skeleton: a tree of 2 to 13 uniquely named joints, bones of 5 to 50 cm, limits
/// (cones, twists, hinges) within range, any root.
fn valid_skeleton() -> impl Strategy<Value = Value> {
    let joint = (
        any::<u16>(),
        0.05f64..0.5,
        0.0f64..PI,
        0.0f64..TAU,
        prop::option::weighted(0.3, (0.2f64..3.1, prop::option::of(0.0f64..3.1))),
        prop::option::weighted(0.2, (hinge_axis(), -PI..=0.0, 0.0f64..=PI)),
    );
    (prop::sample::select(vec!["j", "bone ", "ünï", "Hip-"]), prop::array::uniform3(-1.0f64..1.0), prop::collection::vec(joint, 1..13), any::<u16>(), any::<bool>()).prop_map(
        |(prefix, start, joints, root, with_root)| {
            let mut names = vec![format!("{prefix}0")];
            let mut positions = vec![start];
            let mut out = vec![json!({"name": names[0], "position": start})];
            let mut bones = Vec::new();
            for (i, (parent, r, theta, phi, limit, hinge)) in joints.iter().enumerate() {
                let parent = *parent as usize % positions.len();
                let p = positions[parent];
                let d = unit(*theta, *phi);
                let at = [p[0] + r * d[0], p[1] + r * d[1], p[2] + r * d[2]];
                let name = format!("{prefix}{}", i + 1);
                let mut j = json!({"name": name, "position": at});
                if let Some((cone, twist)) = limit {
                    j["limit"] = match twist {
                        Some(t) => json!({"cone": cone, "twist": t}),
                        None => json!({"cone": cone}),
                    };
                }
                // The bone [parent, name] ends at this joint: a hinge is valid here.
                if let Some((axis, min, max)) = hinge {
                    j["limit"] = json!({"hinge": {"axis": axis, "min": min, "max": max}});
                }
                bones.push(json!([names[parent], name]));
                out.push(j);
                names.push(name);
                positions.push(at);
            }
            let mut doc = json!({"name": "valid", "joints": out, "bones": bones});
            if with_root {
                doc["root"] = json!(names[root as usize % names.len()]);
            }
            doc
        },
    )
}

/// A valid body for `skeleton`: balls and capsules along its bones, numbers within range.
fn valid_body_for(skeleton: &Value, picks: &[(u16, bool, f64, f64)], iso: Option<f64>, resolution: u32) -> Value {
    let bones = skeleton["bones"].as_array().unwrap();
    let position = |name: &Value| skeleton["joints"].as_array().unwrap().iter().find(|j| &j["name"] == name).unwrap()["position"].clone();
    let sources: Vec<Value> = picks
        .iter()
        .map(|&(b, capsule, radius, strength)| {
            let bone = &bones[b as usize % bones.len()];
            if capsule {
                json!({"kind": "capsule", "bone": bone, "from": position(&bone[0]), "to": position(&bone[1]), "radius": radius, "strength": strength})
            } else {
                json!({"kind": "ball", "bone": bone, "center": position(&bone[1]), "radius": radius, "strength": strength})
            }
        })
        .collect();
    let mut body = json!({"sources": sources, "resolution": resolution});
    if let Some(iso) = iso {
        body["iso"] = json!(iso);
    }
    body
}

fn body_picks() -> impl Strategy<Value = Vec<(u16, bool, f64, f64)>> {
    prop::collection::vec((any::<u16>(), any::<bool>(), 0.03f64..0.3, 0.5f64..2.0), 0..6)
}

/// A valid gait for `skeleton` when it has 3 joints or more: distinct joints for the roles.
fn valid_gait_for(skeleton: &Value, pick: u16, front: bool, numbers: &[Option<f64>; 3]) -> Option<Value> {
    let names: Vec<&Value> = skeleton["joints"].as_array().unwrap().iter().map(|j| &j["name"]).collect();
    let n = names.len();
    if n < 3 {
        return None;
    }
    let at = |k: usize| names[(pick as usize + k) % n].clone();
    let mut gait = json!({"leftFoot": at(0), "rightFoot": at(1), "head": at(2)});
    if front && n > 3 {
        gait["front"] = at(3);
    }
    gait_edit(&mut gait, numbers, false);
    Some(gait)
}

// ---------------------------------------------------------------- properties

fn penguin_rig() -> Rig {
    Rig::from_json(&serde_json::to_string(&part(0, "skeleton")).unwrap()).unwrap()
}

/// A case: a valid document (edited so that it stays valid), or a hostile one.
#[derive(Debug, Clone)]
enum Case<V, W> {
    Valid(V),
    Hostile(W),
}

/// 55 % valid, 45 % hostile. Valid documents must be accepted and hostile ones are mostly
/// refused (80–99 %), so over 200 cases or more both shares lie over 4 standard deviations
/// above [`MIN_ACCEPTED`] and [`MIN_REFUSED`]: a run falls below only if a parser changed.
fn case<V: Strategy, W: Strategy>(valid: V, hostile: W) -> impl Strategy<Value = Case<V::Value, W::Value>>
where
    V::Value: Clone + std::fmt::Debug,
    W::Value: Clone + std::fmt::Debug,
{
    prop_oneof![11 => valid.prop_map(Case::Valid), 9 => hostile.prop_map(Case::Hostile)]
}

/// Valid edits of a skeleton or character file, and how the result is written.
fn edits() -> impl Strategy<Value = (Vec<Edit>, bool, bool)> {
    (prop::collection::vec(edit(), 0..5), prop::bool::weighted(0.3), any::<bool>())
}

/// The skeleton or character file `file` (its `key` part, or all of it), edited validly.
fn edited(file: usize, key: Option<&str>, edits: &[Edit]) -> Value {
    let mut doc = match key {
        Some(k) => part(file, k),
        None => serde_json::from_str(FILES[file]).unwrap(),
    };
    edits.iter().for_each(|e| apply_edit(&mut doc, e));
    doc
}

#[test]
fn mutated_skeleton_bytes_never_panic() {
    fuzz("mutated_skeleton_bytes", 300, (0usize..3, case(edits(), prop::collection::vec(byte_op(), 1..6))), |(file, c)| match c {
        Case::Valid((edits, bom, pretty)) => fuzz_skeleton(&text_of(&edited(file, Some("skeleton"), &edits), bom, pretty), true),
        Case::Hostile(ops) => fuzz_skeleton(&apply_bytes(&serde_json::to_string_pretty(&part(file, "skeleton")).unwrap(), &ops), false),
    });
}

#[test]
fn mutated_skeleton_trees_are_refused_or_sane() {
    fuzz("mutated_skeleton_trees", 300, (0usize..3, case(edits(), prop::collection::vec(tree_op(), 1..5))), |(file, c)| match c {
        Case::Valid((edits, bom, pretty)) => fuzz_skeleton(&text_of(&edited(file, Some("skeleton"), &edits), bom, pretty), true),
        Case::Hostile(ops) => {
            let mut doc = part(file, "skeleton");
            ops.iter().for_each(|op| apply_tree(&mut doc, op));
            fuzz_skeleton(&serde_json::to_string(&doc).unwrap(), false)
        }
    });
}

#[test]
fn random_skeletons_are_refused_or_sane() {
    fuzz("random_skeletons", 300, case((valid_skeleton(), edits()), random_skeleton()), |c| match c {
        Case::Valid((mut doc, (edits, bom, pretty))) => {
            edits.iter().for_each(|e| apply_edit(&mut doc, e));
            fuzz_skeleton(&text_of(&doc, bom, pretty), true)
        }
        Case::Hostile(doc) => fuzz_skeleton(&serde_json::to_string(&doc).unwrap(), false),
    });
}

#[test]
fn mutated_gait_documents_are_refused_or_walk() {
    let valid = (gait_numbers(), any::<bool>(), prop::bool::weighted(0.3));
    let hostile = (prop::collection::vec(tree_op(), 0..4), prop::collection::vec(byte_op(), 0..3));
    fuzz("mutated_gait", 300, case(valid, hostile), |c| match c {
        Case::Valid((numbers, drop_front, bom)) => {
            let mut doc = part(0, "gait");
            gait_edit(&mut doc, &numbers, drop_front);
            fuzz_gait(&text_of(&doc, bom, false), true)
        }
        Case::Hostile((ops, bytes)) => {
            let mut doc = part(0, "gait");
            ops.iter().for_each(|op| apply_tree(&mut doc, op));
            // With no edit at all, the real gait: accepted, so not counted as hostile.
            let valid = ops.is_empty() && bytes.is_empty();
            fuzz_gait(&apply_bytes(&serde_json::to_string(&doc).unwrap(), &bytes), valid)
        }
    });
}

#[test]
fn random_gait_documents_are_refused_or_walk() {
    fuzz("random_gait", 300, case((any::<u16>(), any::<bool>(), gait_numbers()), random_gait()), |c| match c {
        Case::Valid((pick, front, numbers)) => {
            let gait = valid_gait_for(&part(0, "skeleton"), pick, front, &numbers).unwrap();
            fuzz_gait(&serde_json::to_string(&gait).unwrap(), true)
        }
        Case::Hostile(doc) => fuzz_gait(&serde_json::to_string(&doc).unwrap(), false),
    });
}

#[test]
fn mutated_body_documents_are_refused_or_mesh() {
    // Bodies of the other files bind to the penguin only by chance: mostly "bone … does not exist".
    let valid = (prop::collection::vec(body_edit(), 0..5), prop::bool::weighted(0.3));
    let hostile = (0usize..3, prop::collection::vec(tree_op(), 1..5), prop::collection::vec(byte_op(), 0..3));
    fuzz("mutated_body", 200, case(valid, hostile), |c| match c {
        Case::Valid((edits, bom)) => {
            let mut doc = part(0, "body");
            edits.iter().for_each(|e| apply_body_edit(&mut doc, e));
            fuzz_body(&text_of(&doc, bom, false), &penguin_rig(), true)
        }
        Case::Hostile((file, ops, bytes)) => {
            let mut doc = part(file, "body");
            ops.iter().for_each(|op| apply_tree(&mut doc, op));
            fuzz_body(&apply_bytes(&serde_json::to_string(&doc).unwrap(), &bytes), &penguin_rig(), false)
        }
    });
}

#[test]
fn random_body_documents_are_refused_or_mesh() {
    let valid = (body_picks(), prop::option::of(0.3f64..0.7), 8u32..32);
    fuzz("random_body", 200, case(valid, random_body()), |c| match c {
        Case::Valid((picks, iso, resolution)) => {
            let body = valid_body_for(&part(0, "skeleton"), &picks, iso, resolution);
            fuzz_body(&serde_json::to_string(&body).unwrap(), &penguin_rig(), true)
        }
        Case::Hostile(doc) => fuzz_body(&serde_json::to_string(&doc).unwrap(), &penguin_rig(), false),
    });
}

#[test]
fn mutated_character_bytes_never_panic() {
    fuzz("mutated_character_bytes", 200, (0usize..3, case(edits(), prop::collection::vec(byte_op(), 1..6))), |(file, c)| match c {
        Case::Valid((edits, bom, pretty)) => fuzz_character(&text_of(&edited(file, None, &edits), bom, pretty), true),
        Case::Hostile(ops) => fuzz_character(&apply_bytes(FILES[file], &ops), false),
    });
}

#[test]
fn mutated_character_trees_are_refused_or_sane() {
    fuzz("mutated_character_trees", 200, (0usize..3, case(edits(), prop::collection::vec(tree_op(), 1..5))), |(file, c)| match c {
        Case::Valid((edits, bom, pretty)) => fuzz_character(&text_of(&edited(file, None, &edits), bom, pretty), true),
        Case::Hostile(ops) => {
            let mut doc: Value = serde_json::from_str(FILES[file]).unwrap();
            ops.iter().for_each(|op| apply_tree(&mut doc, op));
            fuzz_character(&serde_json::to_string(&doc).unwrap(), false)
        }
    });
}

#[test]
fn random_characters_are_refused_or_sane() {
    let valid = (valid_skeleton(), body_picks(), 8u32..24, prop::option::of((any::<u16>(), any::<bool>(), gait_numbers())));
    let hostile = (random_skeleton(), random_body(), prop::collection::vec(any::<u16>(), 8), prop::option::of(random_gait()));
    fuzz("random_characters", 200, case(valid, hostile), |c| match c {
        Case::Valid((skeleton, picks, resolution, gait)) => {
            let body = valid_body_for(&skeleton, &picks, None, resolution);
            let mut doc = json!({"name": "valid", "skeleton": skeleton, "body": body});
            if let Some(g) = gait.and_then(|(pick, front, numbers)| valid_gait_for(&doc["skeleton"], pick, front, &numbers)) {
                doc["gait"] = g;
            }
            fuzz_character(&serde_json::to_string(&doc).unwrap(), true)
        }
        Case::Hostile((skeleton, mut body, picks, gait)) => {
            bind_to(&mut body, &skeleton, &picks);
            let mut doc = json!({"name": "fuzz", "skeleton": skeleton, "body": body});
            if let Some(g) = gait {
                doc["gait"] = g;
            }
            fuzz_character(&serde_json::to_string(&doc).unwrap(), false)
        }
    });
}

#[test]
fn the_real_files_parse_and_are_sane() {
    for (i, f) in FILES.iter().enumerate() {
        let mut c = Character::from_json(f).unwrap_or_else(|e| panic!("file {i}: {e}"));
        check_character(&mut c).unwrap();
        fuzz_skeleton(&serde_json::to_string(&part(i, "skeleton")).unwrap(), true).unwrap();
    }
    fuzz_gait(&serde_json::to_string(&part(0, "gait")).unwrap(), true).unwrap();
    fuzz_body(&serde_json::to_string(&part(0, "body")).unwrap(), &penguin_rig(), true).unwrap();
}
