//! Hinge limits through the whole solver: a knee that bends forward only.
use super::*;

/// A leg: pelvis → hip → knee → ankle, the knee bent a little forward (+z) at rest, with a
/// hinge about +x from straight (−rest bend) to 2.4 rad more, when `hinge` is true.
fn leg(hinge: bool) -> Rig {
    let limit = if hinge { r#","limit":{"hinge":{"axis":[1,0,0],"min":-0.19933,"max":2.4}}"# } else { "" };
    Rig::from_json(&format!(
        r#"{{"joints":[{{"name":"pelvis","position":[0,1.1,0]}},{{"name":"hip","position":[0,1,0]}},
            {{"name":"knee","position":[0,0.5,0.05]{limit}}},{{"name":"ankle","position":[0,0,0]}}],
            "bones":[["pelvis","hip"],["hip","knee"],["knee","ankle"]],"root":"pelvis"}}"#
    ))
    .unwrap()
}

/// The knee's bend, radians: the signed angle from the thigh to the shin about the hinge axis
/// as the thigh carries it (rest ≈ 0.199, straight 0, negative = bent backwards).
fn bend(rig: &Rig) -> f64 {
    let p = rig.joint_positions();
    let (hip, knee, ankle) = (p[1], p[2], p[3]);
    let axis = rig.bone_rotations_f64()[1] * DVec3::X;
    let (d1, d2) = ((knee - hip).normalize(), (ankle - knee).normalize());
    d1.cross(d2).dot(axis).atan2(d1.dot(d2))
}

fn lengths(rig: &Rig) -> Vec<f64> {
    let p = rig.joint_positions();
    rig.bones().chunks(2).map(|b| p[b[0] as usize].distance(p[b[1] as usize])).collect()
}

fn drag(rig: &mut Rig, joint: usize, target: DVec3, chain: usize) -> SolveReport {
    rig.set_goal(Goal::reach(joint, target).with_chain(chain)).unwrap();
    rig.solve(SolveOptions { max_steps: Some(400), ..SolveOptions::default() }).unwrap()
}

#[test]
fn a_free_knee_bends_backwards_a_hinged_one_stops_straight() {
    // The ankle pulled forward with only the shin free to turn: the free shin swings forward
    // past straight, the hinged one stops there.
    let target = DVec3::new(0.0, 0.5, 0.5);
    let mut free = leg(false);
    drag(&mut free, 3, target, 1);
    assert!(bend(&free) < -0.5, "the free knee bent {} rad: the test would prove nothing", bend(&free));
    let mut hinged = leg(true);
    let rest = lengths(&hinged);
    drag(&mut hinged, 3, target, 1);
    let b = bend(&hinged);
    assert!((-1e-6..0.01).contains(&b), "the hinged knee bent {b} rad");
    for (a, b) in rest.iter().zip(lengths(&hinged)) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn a_hinged_leg_reaches_in_front_by_bending_forward() {
    let mut rig = leg(true);
    let report = drag(&mut rig, 3, DVec3::new(0.0, 0.35, 0.55), 0);
    assert!(bend(&rig) >= -1e-6, "the hinged knee bent backwards: {} rad", bend(&rig));
    assert!(report.error < 1e-3, "the hinged leg reaches the goal: {report:?}");
}

#[test]
fn a_hinged_knee_turns_about_its_axis_only_and_stops_at_its_max() {
    let mut rig = leg(true);
    // The ankle pulled up to the hip and sideways: the shin stays in the thigh's bend plane.
    drag(&mut rig, 3, DVec3::new(0.3, 0.95, 0.0), 0);
    let r = rig.bone_rotations_f64();
    let relative = r[1].inverse() * r[2];
    let (axis, angle) = relative.to_axis_angle();
    assert!(angle < 1e-9 || axis.cross(DVec3::X).length() < 1e-9, "turned about {axis}");
    assert!(bend(&rig) <= 0.19933 + 2.4 + 1e-6, "bent {} rad", bend(&rig));
}

#[test]
fn the_step_knows_the_hinge_so_reachable_targets_converge_in_a_few_iterations() {
    // Targets made by the hinge itself (the thigh swung, the knee bent about its axis within the
    // range), solved from rest. The step turns a hinged bone only about its axis; with a 3-DoF
    // step projected onto the hinge after it (the solver before), some of these targets were
    // not reached within 400 iterations (this test failed on it).
    let mut worst = 0;
    for k in 0..24 {
        let t = f64::from(k);
        let swing = DQuat::from_axis_angle(DVec3::new((0.7 * t).sin(), 0.3, (1.3 * t).cos()).normalize(), 0.1 + 0.6 * (0.37 * t).sin().abs());
        let bent = 0.3 + 1.8 * (0.53 * t).cos().abs();
        let (hip, knee, ankle) = (DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 0.5, 0.05), DVec3::ZERO);
        let knee_at = hip + swing * (knee - hip);
        let shin = swing * DQuat::from_axis_angle(DVec3::X, bent - 0.19933) * (ankle - knee);
        let target = knee_at + shin;
        let mut rig = leg(true);
        rig.set_goal(Goal::reach(3, target)).unwrap();
        let report = rig.solve(SolveOptions { max_steps: Some(400), ..SolveOptions::until(1e-3) }).unwrap();
        assert!(report.error < 1e-3, "target {k} ({bent:.2} rad) not reached: {report:?}");
        assert!((-1e-6..=2.4 + 0.19933 + 1e-6).contains(&bend(&rig)));
        worst = worst.max(report.steps);
    }
    assert!(worst <= 12, "the slowest target took {worst} iterations");
}

#[test]
fn a_hinge_means_the_same_with_the_root_on_the_far_side() {
    // The ankle is the root: the hip dragged forward (+z) with only the thigh free to turn, which
    // bends a free knee backwards.
    let target = DVec3::new(0.0, 0.9, 0.5);
    let mut free = leg(false);
    free.set_root(3).unwrap();
    drag(&mut free, 1, target, 1);
    assert!(bend(&free) < -0.5, "the free knee bent {} rad: the test would prove nothing", bend(&free));
    let mut rig = leg(true);
    rig.set_root(3).unwrap();
    drag(&mut rig, 1, target, 1);
    let b = bend(&rig);
    assert!((-1e-6..0.01).contains(&b), "the hinged knee bent {b} rad");
}

#[test]
fn hinge_documents_are_checked() {
    let err = |limit: &str, bones: &str| {
        Rig::from_json(&format!(
            r#"{{"joints":[{{"name":"a","position":[0,0,0]}},{{"name":"b","position":[0,1,0],"limit":{limit}}},{{"name":"c","position":[0,2,0]}}],"bones":{bones}}}"#
        ))
        .unwrap_err()
        .to_string()
    };
    let chain = r#"[["a","b"],["b","c"]]"#;
    assert_eq!(err(r#"{"hinge":{"axis":[0,0,0],"min":0,"max":1}}"#, chain), "joint 'b' has an invalid limit: hinge axis must be a non-zero direction [x, y, z]");
    assert_eq!(err(r#"{"hinge":{"axis":[1,0,0],"min":1,"max":0}}"#, chain), "joint 'b' has an invalid limit: hinge needs -π ≤ min ≤ max ≤ π radians, got min 1 and max 0");
    assert_eq!(err(r#"{"hinge":{"axis":[1,0,0],"min":0,"max":4}}"#, chain), "joint 'b' has an invalid limit: hinge needs -π ≤ min ≤ max ≤ π radians, got min 0 and max 4");
    assert!(err(r#"{"cone":1,"hinge":{"axis":[1,0,0],"min":0,"max":1}}"#, chain).contains("either a \"hinge\" or \"cone\"/\"twist\""));
    assert!(err(r#"{"hinge":{"axis":[1,0,0],"min":0}}"#, chain).contains("missing field `max`"));
    assert!(err(r#"{"hinge":{"axis":[1,0,0],"min":0,"max":1,"pole":2}}"#, chain).contains("unknown field `pole`"));
    assert_eq!(
        err(r#"{"hinge":{"axis":[1,0,0],"min":0,"max":1}}"#, r#"[["b","a"],["b","c"]]"#),
        "joint 'b' has a hinge, so exactly one bone must end at it ([parent, 'b']: the bone its axis turns with); 0 do"
    );
    assert_eq!(
        err(r#"{"hinge":{"axis":[1,0,0],"min":0,"max":1}}"#, r#"[["a","b"],["c","b"]]"#),
        "joint 'b' has a hinge, so exactly one bone must end at it ([parent, 'b']: the bone its axis turns with); 2 do"
    );
    let ok = Rig::from_json(r#"{"joints":[{"name":"a","position":[0,0,0]},{"name":"b","position":[0,1,0],"limit":{"hinge":{"axis":[0,0,2],"min":-0.5,"max":1}}},{"name":"c","position":[0,2,0]}],"bones":[["a","b"],["b","c"]]}"#).unwrap();
    let h = ok.skeleton().limit(1).unwrap().hinge_limit().unwrap();
    assert_eq!((h.axis(), h.range()), (DVec3::Z, (-0.5, 1.0)));
    assert_eq!(ok.skeleton().hinge_parent(1), 0);
}

#[test]
fn a_leg_held_straight_by_its_hinge_bends_again_when_the_goal_comes_back() {
    // Pulled out of reach, the leg goes straight: the knee sits on its bound with both bones in
    // line, where no small turn shortens the leg. Dragged back in front, it must bend again (before
    // the fold at a straight bound it stayed straight, 198 mm short of this target).
    let mut rig = leg(true);
    drag(&mut rig, 3, DVec3::new(0.0, -1.0, 0.0), 0);
    assert!(bend(&rig).abs() < 0.01, "the leg is straight: {} rad", bend(&rig));
    for target in [DVec3::new(0.0, 0.4, 0.1), DVec3::new(0.0, 0.35, 0.0), DVec3::new(0.05, 0.5, -0.05)] {
        let mut r = rig.clone();
        let report = drag(&mut r, 3, target, 0);
        assert!(report.error < 1e-3, "{target}: {report:?}");
        assert!((-1e-6..=2.4 + 0.19933 + 1e-6).contains(&bend(&r)), "{target}: bent {} rad", bend(&r));
    }
}
