use super::*;
use crate::ik::{Axes, GoalKind};

/// A straight chain of `bones` bones along +y, total length 1 m, joint 0 at the origin.
fn chain(bones: usize) -> Rig {
    let n = bones + 1;
    let joints: Vec<String> =
        (0..n).map(|i| format!(r#"{{"name":"j{i}","position":[0,{},0]}}"#, i as f64 / bones as f64)).collect();
    let links: Vec<String> = (0..bones).map(|i| format!(r#"["j{i}","j{}"]"#, i + 1)).collect();
    Rig::from_json(&format!(r#"{{"joints":[{}],"bones":[{}]}}"#, joints.join(","), links.join(","))).unwrap()
}

/// A small body: hip with a spine (neck, head) and two legs (knee, foot), and arms on the neck.
const BODY: &str = r#"{
  "joints": [
    {"name": "hip", "position": [0, 1, 0]},
    {"name": "neck", "position": [0, 1.5, 0]},
    {"name": "head", "position": [0, 1.7, 0]},
    {"name": "lknee", "position": [0.15, 0.5, 0]},
    {"name": "lfoot", "position": [0.15, 0, 0]},
    {"name": "rknee", "position": [-0.15, 0.5, 0]},
    {"name": "rfoot", "position": [-0.15, 0, 0]},
    {"name": "lhand", "position": [0.5, 1.4, 0]},
    {"name": "rhand", "position": [-0.5, 1.4, 0]}
  ],
  "bones": [["hip","neck"],["neck","head"],["hip","lknee"],["lknee","lfoot"],["hip","rknee"],["rknee","rfoot"],["neck","lhand"],["neck","rhand"]]
}"#;

fn body() -> Rig {
    Rig::from_json(BODY).unwrap()
}

fn idx(rig: &Rig, name: &str) -> usize {
    rig.skeleton().joint_index(name).unwrap()
}

fn p(rig: &Rig, j: usize) -> DVec3 {
    rig.joint_positions()[j]
}

fn assert_rigid(rig: &Rig) {
    let s = rig.skeleton();
    for b in 0..s.bone_count() {
        let [a, c] = s.bone(b);
        let v = p(rig, c) - p(rig, a);
        let rest = s.rest_positions_f64()[c] - s.rest_positions_f64()[a];
        assert!((v.length() - s.bone_length(b)).abs() <= 1e-9 * s.bone_length(b), "bone {b} length {}", v.length());
        // The rest-relative rotation explains the bone's direction (what the body relies on).
        assert!((rig.bone_rotations_f64()[b] * rest).distance(v) < 1e-9, "bone {b} rotation disagrees with positions");
    }
}

#[test]
fn a_small_step_is_first_order_exact() {
    // Validates J Jᵀ and Jᵀ y against the true motion: a 0.1 mm request is met to 1 %.
    let mut rig = body();
    rig.set_settings(SolverSettings { rest_gain: 0.0, damping_min: 1e-9, damping_gain: 0.0, ..rig.settings() }).unwrap();
    let head = idx(&rig, "head");
    let hand = idx(&rig, "lhand");
    // Bend first so that no Jacobian is singular.
    rig.set_goal(Goal::reach(head, DVec3::new(0.2, 1.6, 0.1))).unwrap();
    rig.set_goal(Goal::reach(hand, DVec3::new(0.4, 1.2, 0.3))).unwrap();
    rig.solve(SolveOptions::until(1e-9)).unwrap();
    let h0 = p(&rig, head);
    let l0 = p(&rig, hand);
    let dh = DVec3::new(1e-4, -0.5e-4, 0.3e-4);
    let dl = DVec3::new(-0.2e-4, 0.7e-4, 0.4e-4);
    rig.set_goal(Goal::reach(head, h0 + dh)).unwrap();
    rig.set_goal(Goal::reach(hand, l0 + dl)).unwrap();
    rig.step();
    assert!((p(&rig, head) - h0).distance(dh) < 0.01 * dh.length(), "{:?}", p(&rig, head) - h0);
    assert!((p(&rig, hand) - l0).distance(dl) < 0.01 * dl.length(), "{:?}", p(&rig, hand) - l0);
}

#[test]
fn converges_to_a_reachable_target_and_keeps_bone_lengths() {
    let mut rig = chain(8);
    rig.set_goal(Goal::reach(8, DVec3::new(0.3, 0.5, -0.4))).unwrap();
    let report = rig.solve(SolveOptions { max_steps: Some(100), ..SolveOptions::default() }).unwrap();
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    assert!(report.error <= 1e-3 && report.steps < 30, "{report:?}");
    assert!(p(&rig, 8).distance(DVec3::new(0.3, 0.5, -0.4)) <= 1e-3);
    assert_eq!(p(&rig, 0), DVec3::ZERO);
    assert_rigid(&rig);
}

#[test]
fn default_solve_takes_at_most_ten_steps() {
    let mut rig = chain(20);
    rig.set_goal(Goal::reach(20, DVec3::new(-0.6, -0.2, 0.3))).unwrap();
    let report = rig.solve(SolveOptions { tolerance: 1e-12, ..SolveOptions::default() }).unwrap();
    assert_eq!(report.status, SolveStatus::MaxSteps);
    assert_eq!(report.steps, 10);
}

#[test]
fn an_unreachable_goal_settles_stretched_towards_it() {
    let mut rig = chain(8);
    let target = DVec3::new(2.0, 1.0, 0.0);
    rig.set_goal(Goal::reach(8, target)).unwrap();
    let report = rig.solve(SolveOptions::until(1e-4)).unwrap();
    assert_eq!(report.status, SolveStatus::Unreachable, "{report:?}");
    let best = target.length() - 1.0;
    assert!((report.error - best).abs() < 1e-3, "{report:?} vs {best}");
    assert!(p(&rig, 8).normalize().distance(target.normalize()) < 1e-2);
    // Elementary steps from there do not oscillate: the tip stays put.
    let tip = p(&rig, 8);
    for _ in 0..200 {
        let r = rig.step();
        assert!(r.error.is_finite());
        assert!(p(&rig, 8).distance(tip) < 2e-3, "{:?}", p(&rig, 8));
    }
    assert_rigid(&rig);
}

#[test]
fn conflicting_goals_stall_between_their_targets() {
    let mut rig = chain(4);
    rig.set_goal(Goal::reach(4, DVec3::new(0.3, 0.6, 0.0))).unwrap();
    rig.set_goal(Goal::reach(4, DVec3::new(-0.3, 0.6, 0.0)).with_kind(GoalKind::Equality)).unwrap();
    // Same joint and kind: the second replaced the first.
    assert_eq!(rig.goals().count(), 1);
    let mut rig = chain(4);
    rig.set_goal(Goal::reach(4, DVec3::new(0.3, 0.6, 0.0))).unwrap();
    rig.set_goal(Goal::reach(3, DVec3::new(0.1, 0.6, 0.0))).unwrap();
    let report = rig.solve(SolveOptions::until(1e-4)).unwrap();
    assert_eq!(report.status, SolveStatus::Stalled, "{report:?}");
    assert!(report.error.is_finite() && report.error > 0.01);
}

#[test]
fn step_turns_no_joint_more_than_the_step_angle() {
    let mut rig = body();
    let head = idx(&rig, "head");
    let foot = idx(&rig, "lfoot");
    rig.set_goal(Goal::reach(head, DVec3::new(1.0, 0.0, 1.0))).unwrap();
    rig.set_goal(Goal::reach(foot, DVec3::new(-1.0, 2.0, 0.0))).unwrap();
    for _ in 0..50 {
        let before: Vec<DQuat> = rig.bone_rotations_f64().to_vec();
        let r = rig.step();
        assert!(r.max_rotation <= 0.1 + 1e-12 && r.error.is_finite());
        let s = rig.skeleton();
        for &j in &s.order()[1..] {
            let b = s.parent_bones()[j as usize] as usize;
            let pb = s.parent_bones()[s.parents()[j as usize] as usize];
            let rel = |rot: &[DQuat]| if pb == Skeleton::NONE { rot[b] } else { rot[pb as usize].inverse() * rot[b] };
            let change = (rel(rig.bone_rotations_f64()) * rel(&before).inverse()).to_axis_angle().1;
            let change = change.min(2.0 * std::f64::consts::PI - change);
            assert!(change <= 0.1 + 1e-9, "joint {j} turned {change} rad");
        }
    }
    assert_rigid(&rig);
}

#[test]
fn axis_masked_goal_constrains_only_its_axes() {
    let mut rig = chain(6);
    let before = p(&rig, 6);
    rig.set_goal(Goal::reach(6, DVec3::new(9.0, 9.0, 0.4)).with_axes(Axes::Z)).unwrap();
    let report = rig.solve(SolveOptions::until(1e-5)).unwrap();
    assert_eq!(report.status, SolveStatus::Converged);
    assert!((p(&rig, 6).z - 0.4).abs() <= 1e-5);
    // Least squares: x barely moves (it was never asked to), y drops as the chain bends.
    assert!((p(&rig, 6).x - before.x).abs() < 1e-6, "{:?}", p(&rig, 6));
    let xy = Goal::reach(6, DVec3::new(0.2, 0.8, 5.0)).with_axes(Axes::parse("xy").unwrap());
    assert_eq!(xy.error_at(DVec3::new(0.2, 0.8, -3.0)), 0.0);
}

#[test]
fn inequality_is_met_to_1e4_and_inactive_when_satisfied() {
    // The seed's wish: the head advances along z without dipping. Without the inequality the
    // head dips; with "head.y ≥ h" it stays at h or above.
    let advance = |floor: Option<f64>| {
        let mut rig = body();
        let head = idx(&rig, "head");
        rig.set_root(idx(&rig, "lfoot")).unwrap();
        rig.set_goal(Goal::reach(head, DVec3::new(0.0, 0.0, 0.4)).with_axes(Axes::Z)).unwrap();
        if let Some(h) = floor {
            rig.set_goal(Goal::at_least(head, 1, h)).unwrap();
        }
        let report = rig.solve(SolveOptions::until(1e-4)).unwrap();
        assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
        assert!((p(&rig, head).z - 0.4).abs() <= 1e-4);
        p(&rig, head).y
    };
    // Highest possible: the straight chain from the foot (1.7 m) leaning forward by 0.4 m.
    let mut probe = body();
    probe.set_root(idx(&probe, "lfoot")).unwrap();
    let reach = probe.skeleton().reach(idx(&probe, "head"));
    let highest = (reach * reach - 0.4 * 0.4 - 0.15 * 0.15).sqrt();
    let dipped = advance(None);
    assert!(dipped < highest - 0.01, "{dipped} vs {highest}");
    let floor = 0.5 * (dipped + highest);
    let held = advance(Some(floor));
    assert!(held >= floor - 1e-4, "{held} < {floor}");
    let head = 2;

    // A satisfied inequality alone moves nothing.
    let mut still = body();
    still.set_goal(Goal::at_most(head, 1, 5.0)).unwrap();
    let before = still.joint_positions().to_vec();
    for _ in 0..10 {
        still.step();
    }
    assert_eq!(still.joint_positions(), &before[..]);
}

#[test]
fn several_goals_are_solved_together() {
    // Targets from a known pose, so that they are reachable together.
    let mut posed = body();
    let q = |x: f64, y: f64, z: f64| DQuat::from_scaled_axis(DVec3::new(x, y, z)).as_quat().to_array();
    let pose: Vec<f32> = [q(0.3, 0.1, -0.2), q(0.5, 0.0, 0.4), q(-0.4, 0.2, 0.3), q(-0.9, 0.0, 0.2), q(0.1, 0.0, -0.3), q(0.2, 0.1, 0.0), q(0.0, 0.6, 0.9), q(0.4, -0.3, -0.6)]
        .concat();
    posed.set_pose(&pose, DVec3::new(0.0, 1.0, 0.0)).unwrap();
    let mut rig = body();
    let names = ["head", "lhand", "rhand", "lfoot"];
    for name in names {
        rig.set_goal(Goal::reach(idx(&rig, name), p(&posed, idx(&posed, name)))).unwrap();
    }
    let report = rig.solve(SolveOptions { max_steps: Some(100), ..SolveOptions::default() }).unwrap();
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    for name in names {
        assert!(p(&rig, idx(&rig, name)).distance(p(&posed, idx(&posed, name))) <= 1e-3, "{name}");
    }
    assert_eq!(p(&rig, 0), DVec3::new(0.0, 1.0, 0.0));
    assert_rigid(&rig);
}

#[test]
fn rerooting_keeps_the_pose_and_pins_the_new_root() {
    let mut rig = body();
    let lfoot = idx(&rig, "lfoot");
    let rfoot = idx(&rig, "rfoot");
    rig.set_goal(Goal::reach(idx(&rig, "head"), DVec3::new(0.2, 1.5, 0.3))).unwrap();
    rig.solve(SolveOptions::until(1e-6)).unwrap();
    let pose = rig.joint_positions().to_vec();
    let rotations = rig.bone_rotations().to_vec();
    rig.set_root(lfoot).unwrap();
    assert_eq!(rig.joint_positions(), &pose[..]);
    assert_eq!(rig.bones(), Skeleton::from_json(BODY).unwrap().bones());
    rig.clear_goals();
    rig.set_goal(Goal::reach(rfoot, pose[rfoot] + DVec3::new(0.0, 0.05, 0.3))).unwrap();
    let report = rig.solve(SolveOptions::until(1e-5)).unwrap();
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    assert_eq!(p(&rig, lfoot), pose[lfoot]);
    assert_ne!(rig.bone_rotations(), &rotations[..]);
    assert_rigid(&rig);
}

#[test]
fn cone_limit_holds() {
    let json = r#"{"joints":[{"name":"a","position":[0,0,0]},{"name":"b","position":[0,0.5,0],"limit":{"cone":0.3}},{"name":"c","position":[0,1,0]}],"bones":[["a","b"],["b","c"]]}"#;
    let mut rig = Rig::from_json(json).unwrap();
    rig.set_goal(Goal::reach(2, DVec3::new(0.6, 0.2, 0.0))).unwrap();
    for _ in 0..300 {
        rig.step();
        let (a, b, c) = (p(&rig, 0), p(&rig, 1), p(&rig, 2));
        let angle = (b - a).normalize().dot((c - b).normalize()).clamp(-1.0, 1.0).acos();
        assert!(angle <= 0.3 + 1e-9, "bend {angle}");
    }
    // It still gets as close as the limit allows: the bend is at the limit.
    let (a, b, c) = (p(&rig, 0), p(&rig, 1), p(&rig, 2));
    assert!((b - a).normalize().dot((c - b).normalize()).acos() > 0.29);
    assert_rigid(&rig);
}

#[test]
fn twist_limit_holds_while_an_off_axis_child_is_dragged() {
    // An L-shaped limb: reaching with the foot twists the shin about itself unless limited.
    let json = r#"{"joints":[{"name":"hip","position":[0,1,0],"limit":{"twist":0.2}},{"name":"knee","position":[0,0.5,0]},{"name":"toe","position":[0,0.5,0.3]}],"bones":[["hip","knee"],["knee","toe"]]}"#;
    let run = |json: &str| {
        let mut rig = Rig::from_json(json).unwrap();
        rig.set_settings(SolverSettings { rest_gain: 0.0, ..rig.settings() }).unwrap();
        rig.set_goal(Goal::reach(2, DVec3::new(0.35, 0.55, 0.0))).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..300 {
            rig.step();
            worst = worst.max(pose::twist_angle(rig.bone_rotations_f64()[0], DVec3::NEG_Y));
        }
        assert_rigid(&rig);
        (worst, rig.error())
    };
    let (limited, _) = run(json);
    assert!(limited <= 0.2 + 1e-9, "twist {limited}");
    let (free, error) = run(&json.replace(r#","limit":{"twist":0.2}"#, ""));
    assert!(free > 0.3 && error < 1e-3, "without the limit the shin twists ({free}) and the toe arrives ({error})");
}

#[test]
fn rest_pull_keeps_a_redundant_chain_near_rest() {
    let bend = |rig: &Rig| -> f64 {
        rig.bone_rotations_f64().windows(2).map(|w| (w[0].inverse() * w[1]).to_axis_angle().1.abs()).sum()
    };
    let run = |rest_gain: f64| {
        let mut rig = chain(10);
        rig.set_settings(SolverSettings { rest_gain, ..rig.settings() }).unwrap();
        // Drag the tip around a loop, then hold it still: without the pull the chain keeps
        // whatever shape the loop left; with it, it relaxes in the goal's null space.
        for k in 0..300 {
            let t = k as f64 * 0.05;
            rig.set_goal(Goal::reach(10, DVec3::new(0.4 * t.sin(), 0.7, 0.4 * (1.3 * t).cos()))).unwrap();
            rig.step();
        }
        rig.set_goal(Goal::reach(10, DVec3::new(0.0, 0.9, 0.2))).unwrap();
        for _ in 0..400 {
            rig.step();
        }
        assert!(rig.error() < 1e-3, "{}", rig.error());
        let held = bend(&rig);
        rig.clear_goals();
        for _ in 0..400 {
            rig.step();
        }
        (held, bend(&rig))
    };
    let (with, released) = run(0.1);
    let (without, still) = run(0.0);
    assert!(with < 0.9 * without, "total bend with pull {with}, without {without}");
    assert!(released < 0.01, "released: {released}");
    assert!((still - without).abs() < 1e-12, "without pull nothing moves once released");
}

#[test]
fn same_inputs_give_bit_identical_outputs() {
    let run = || {
        let mut rig = body();
        rig.set_goal(Goal::reach(idx(&rig, "head"), DVec3::new(0.3, 1.2, 0.4))).unwrap();
        rig.set_goal(Goal::at_least(idx(&rig, "lhand"), 1, 1.6)).unwrap();
        rig.solve(SolveOptions::until(1e-6)).unwrap();
        for _ in 0..7 {
            rig.step();
        }
        (rig.positions().to_vec(), rig.bone_rotations().to_vec())
    };
    let (a, b) = (run(), run());
    assert_eq!(a.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    assert_eq!(a.1.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.1.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
}

#[test]
fn bad_goals_and_options_are_refused_and_change_nothing() {
    let mut rig = chain(3);
    let id = rig.set_goal(Goal::reach(3, DVec3::new(0.1, 0.9, 0.0))).unwrap();
    assert_eq!(rig.set_goal(Goal::reach(9, DVec3::ZERO)), Err(IkError::JointIndex { index: 9, count: 4 }));
    assert_eq!(rig.set_goal(Goal::reach(3, DVec3::new(f64::NAN, 0.0, 0.0))), Err(IkError::BadTarget));
    assert_eq!(rig.set_goal(Goal::reach(3, DVec3::new(f64::INFINITY, 0.0, 0.0))), Err(IkError::BadTarget));
    assert_eq!(rig.set_goal(Goal::reach(3, DVec3::ZERO).with_weight(0.0)), Err(IkError::BadWeight(0.0)));
    assert_eq!(rig.set_goal_target(GoalId(77), DVec3::ZERO), Err(IkError::UnknownGoal(77)));
    assert_eq!(rig.goals().next(), Some((id, &Goal::reach(3, DVec3::new(0.1, 0.9, 0.0)))));
    let e = rig.solve(SolveOptions { tolerance: f64::NAN, ..SolveOptions::default() }).unwrap_err();
    assert!(e.to_string().starts_with("tolerance must be a finite number"), "{e}");
    assert!(rig.set_settings(SolverSettings { step_angle: -1.0, ..rig.settings() }).is_err());
    assert_eq!(rig.settings().step_angle, 0.1);
    assert!(rig.translate(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert!(rig.set_pose(&[0.0; 12], DVec3::ZERO).is_err());
    assert!(rig.set_root(4).is_err());
    assert_eq!(rig.joint_positions(), Rig::new(rig.skeleton().clone()).joint_positions());
    rig.remove_goal(id).unwrap();
    assert_eq!(rig.remove_goal(id), Err(IkError::UnknownGoal(id.0)));
}

#[test]
fn a_goal_on_the_root_or_at_the_root_gives_no_nan() {
    let mut rig = chain(5);
    rig.set_goal(Goal::reach(0, DVec3::new(1.0, 1.0, 1.0))).unwrap();
    rig.set_goal(Goal::reach(5, DVec3::ZERO)).unwrap();
    for _ in 0..100 {
        let r = rig.step();
        assert!(r.error.is_finite());
    }
    assert!(rig.positions().iter().all(|v| v.is_finite()));
    assert_eq!(p(&rig, 0), DVec3::ZERO);
    let report = rig.solve(SolveOptions::until(1e-3)).unwrap();
    assert_eq!(report.status, SolveStatus::Unreachable, "{report:?}");
}

#[test]
fn pose_round_trips_through_set_pose_and_translate() {
    let mut rig = body();
    rig.set_goal(Goal::reach(idx(&rig, "rhand"), DVec3::new(-0.3, 1.8, 0.2))).unwrap();
    rig.solve(SolveOptions::until(1e-6)).unwrap();
    let rotations = rig.bone_rotations().to_vec();
    let pose = rig.positions().to_vec();
    let mut other = body();
    other.set_pose(&rotations, DVec3::new(0.0, 1.0, 0.0)).unwrap();
    for (a, b) in other.positions().iter().zip(&pose) {
        assert!((a - b).abs() < 1e-6);
    }
    other.translate(DVec3::new(0.0, 0.0, 2.0)).unwrap();
    assert!((other.positions()[2] - pose[2] - 2.0).abs() < 1e-6);
    other.reset_pose();
    assert!((other.positions()[3 * 2 + 1] - 1.7).abs() < 1e-6 && (other.positions()[3 * 2 + 2] - 2.0).abs() < 1e-6);
}

#[test]
fn a_pose_read_back_is_set_bit_for_bit() {
    let mut rig = body();
    let mut other = body();
    for i in 0..12 {
        let t = i as f64;
        let hand = if i % 2 == 0 { "rhand" } else { "lhand" };
        rig.set_goal(Goal::reach(idx(&rig, hand), DVec3::new(0.4 * t.sin(), 1.5 + 0.3 * (1.3 * t).cos(), 0.3 * (0.7 * t).sin()))).unwrap();
        rig.solve(SolveOptions::until(1e-6)).unwrap();
        rig.clear_goals();
        let rotations = rig.bone_rotations().to_vec();
        other.set_pose(&rotations, DVec3::new(0.0, 1.0, 0.0)).unwrap();
        assert_eq!(other.bone_rotations(), &rotations[..], "pose {i}");
    }
}

#[test]
fn out_of_range_numbers_are_named_with_a_readable_range() {
    let mut rig = chain(3);
    let solve = |rig: &mut Rig, tolerance: f64, step_angle: f64| rig.solve(SolveOptions { tolerance, step_angle, ..SolveOptions::default() }).unwrap_err().to_string();
    assert_eq!(solve(&mut rig, f64::NAN, 0.5), "tolerance must be a finite number in [1e-12, 1e6], got NaN");
    assert_eq!(solve(&mut rig, 0.0, 0.5), "tolerance must be a finite number in [1e-12, 1e6], got 0");
    assert_eq!(solve(&mut rig, 1e300, 0.5), "tolerance must be a finite number in [1e-12, 1e6], got 1e300");
    assert_eq!(solve(&mut rig, 1e-3, 2.0), "step_angle must be a finite number in [1e-6, 1], got 2");
    assert!(rig.solve(SolveOptions { tolerance: SolveOptions::MIN_TOLERANCE, max_steps: Some(1), ..SolveOptions::default() }).is_ok());
    let e = rig.set_settings(SolverSettings { damping_min: 0.0, ..rig.settings() }).unwrap_err();
    assert_eq!(e.to_string(), "damping_min must be a finite number in [1e-9, 1000], got 0");
    let e = rig.set_goal(Goal::reach(3, DVec3::ZERO).with_weight(-1e200)).unwrap_err();
    assert_eq!(e.to_string(), "goal weight must be a finite number in (0, 1e6], got -1e200");
}
