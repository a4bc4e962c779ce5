use super::*;
use crate::ik::Rig;

const PENGUIN: &str = include_str!("../../../public/characters/penguin.json");

fn penguin() -> (Rig, serde_json::Value) {
    let file: serde_json::Value = serde_json::from_str(PENGUIN).unwrap();
    (Rig::from_json(&file["skeleton"].to_string()).unwrap(), file["gait"].clone())
}

#[test]
fn a_gait_document_with_a_leading_byte_order_mark_is_read() {
    let (mut rig, gait) = penguin();
    let doc = GaitDoc::from_json(&format!("\u{feff}{gait}")).unwrap();
    assert_eq!(doc, GaitDoc::from_json(&gait.to_string()).unwrap());
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    g.walk(&mut rig).unwrap();
    g.finish(&mut rig).unwrap();
    assert_eq!(g.state(&rig).steps, 1);
}

#[test]
fn bad_gait_documents_name_the_place_and_the_value() {
    let e = GaitDoc::from_json("{\"leftFoot\": \"footL\",\n \"head\": 3}").unwrap_err();
    assert!(matches!(e, GaitError::Json(ref j) if j.line == 2), "{e:?}");
    assert!(e.to_string().starts_with("gait: invalid type: integer `3`, expected a string at line 2"), "{e}");
    let (mut rig, gait) = penguin();
    let mut doc = GaitDoc::from_json(&gait.to_string()).unwrap();
    doc.step_seconds = Some(1e300);
    let e = Gait::new(&mut rig, &doc).unwrap_err();
    assert_eq!(e.to_string(), "gait: stepSeconds must be a finite number in [0.05, 60], got 1e300");
    doc.step_seconds = None;
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    let e = g.turn(&mut rig, f64::NAN).unwrap_err();
    assert!(e.to_string().starts_with("gait: turn angle must be a finite number in [-12.566370614359172, 12.566370614359172], got NaN"), "{e}");
}

/// Joint positions every `every` ticks of `dt` while one step is walked, and its seconds.
fn one_step(dt: f64, every: usize) -> (f64, Vec<Vec<glam::DVec3>>) {
    let (mut rig, gait) = penguin();
    let doc = GaitDoc::from_json(&gait.to_string()).unwrap();
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    g.walk(&mut rig).unwrap();
    let (mut t, mut ticks, mut samples) = (0.0, 0, Vec::new());
    while g.state(&rig).phase != Phase::Standing {
        g.tick(&mut rig, dt).unwrap();
        t += dt;
        ticks += 1;
        if ticks % every == 0 {
            samples.push(rig.joint_positions().to_vec());
        }
        assert!(t < 30.0, "the step did not end within 30 s at dt {dt}");
    }
    (t, samples)
}

#[test]
fn a_step_takes_its_time_and_its_path_at_5_fps_as_at_60_fps() {
    // Before: each tick was clamped to 0.1 s, so at 5 fps a 0.7 s step took 1.4 s.
    let (at60, path60) = one_step(1.0 / 60.0, 12);
    let (at5, path5) = one_step(0.2, 1);
    let (at2, _) = one_step(0.5, 1);
    assert!((at60 - 0.7).abs() < 1.5 / 60.0, "60 fps: {at60} s");
    assert!((at5 - at60).abs() <= 0.2 + 1e-9, "5 fps: {at5} s against {at60} s at 60 fps");
    assert!((at2 - at60).abs() <= 0.5 + 1e-9, "2 fps: {at2} s against {at60} s at 60 fps");
    // Every 0.2 s the two walks are at the same place: the same sub-ticks of 1/60 s.
    let mut worst = 0.0_f64;
    for (a, b) in path60.iter().zip(&path5) {
        for (p, q) in a.iter().zip(b) {
            worst = worst.max((*p - *q).length());
        }
    }
    assert!(path5.len() >= 3 && worst < 1e-6, "{} samples, worst joint {worst} m apart", path5.len());
}

#[test]
fn a_tick_longer_than_the_bound_advances_the_bound() {
    // A tab in the background returns after minutes: one tick does at most MAX_TICK of work.
    let (mut rig, gait) = penguin();
    let doc = GaitDoc::from_json(&gait.to_string()).unwrap();
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    g.set_step_seconds(60.0).unwrap();
    g.walk(&mut rig).unwrap();
    g.tick(&mut rig, 1e6).unwrap();
    let progress = g.state(&rig).phase_progress;
    assert!((progress - MAX_TICK / 30.0).abs() < 1e-9, "progress {progress}");
}

/// A biped whose feet have toes: each foot joint carries a toe bone 12 cm forward, 5 cm lower.
const TOED: &str = r#"{"name": "toed", "root": "pelvis",
  "joints": [
    {"name": "pelvis", "position": [0, 0.9, 0]}, {"name": "chest", "position": [0, 1.3, 0]}, {"name": "head", "position": [0, 1.6, 0]},
    {"name": "hipL", "position": [0.1, 0.9, 0]}, {"name": "kneeL", "position": [0.1, 0.5, 0.02]}, {"name": "footL", "position": [0.1, 0.1, 0]}, {"name": "toeL", "position": [0.1, 0.05, 0.12]},
    {"name": "hipR", "position": [-0.1, 0.9, 0]}, {"name": "kneeR", "position": [-0.1, 0.5, 0.02]}, {"name": "footR", "position": [-0.1, 0.1, 0]}, {"name": "toeR", "position": [-0.1, 0.05, 0.12]}],
  "bones": [["pelvis", "chest"], ["chest", "head"], ["pelvis", "hipL"], ["hipL", "kneeL"], ["kneeL", "footL"], ["footL", "toeL"],
            ["pelvis", "hipR"], ["hipR", "kneeR"], ["kneeR", "footR"], ["footR", "toeR"]]}"#;

#[test]
fn the_whole_foot_keeps_to_the_ground_toes_included() {
    // Before, only the ankles had goals: the toe bones turned with the legs and sank.
    let mut rig = Rig::from_json(TOED).unwrap();
    let doc = GaitDoc::from_json(r#"{"leftFoot": "footL", "rightFoot": "footR", "head": "head", "stride": 0.25}"#).unwrap();
    let mut g = Gait::new(&mut rig, &doc).unwrap();
    let idx = |n: &str| rig.skeleton().joint_index(n).unwrap();
    let (feet, toes) = ([idx("footL"), idx("footR")], [idx("toeL"), idx("toeR")]);
    let rest: Vec<glam::DVec3> = (0..2).map(|k| rig.joint_positions()[toes[k]] - rig.joint_positions()[feet[k]]).collect();
    let rest_y = rig.joint_positions()[toes[0]].y;
    let (mut sink, mut shape) = (0.0f64, 0.0f64);
    for n in 1..=4u64 {
        g.walk(&mut rig).unwrap();
        while g.state(&rig).steps < n {
            g.tick(&mut rig, 1.0 / 60.0).unwrap();
            for &t in &toes {
                sink = sink.max(rest_y - rig.joint_positions()[t].y);
            }
        }
        for k in 0..2 {
            let p = rig.joint_positions();
            shape = shape.max((p[toes[k]] - p[feet[k]] - rest[k]).length());
        }
    }
    let s = g.state(&rig);
    eprintln!("toed biped, 4 steps: toes sank {sink:e} m, rest shape within {shape:e} m, rails {:e} m", s.max_rail_error);
    // Measured: 2.0e-6 m (1.76e-3 before), 4.7e-8 m, rails 5.1e-8 m.
    assert!(sink < 5e-6, "a toe sank {sink} m below its rest height");
    assert!(shape < 1.5e-7, "after a step a foot was {shape} m off its rest shape");
    assert!(s.max_rail_error < 1.5e-7, "rails {}", s.max_rail_error);
    assert!((s.head.z - 4.0 * 0.25 / 2.0 - 0.0).abs() < 1e-3, "the head advanced to z {}", s.head.z);
}
