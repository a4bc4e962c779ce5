//! Property tests of the IK rig over random trees (up to 200 joints) and random goals,
//! reachable or not: no NaN, rigid bones, a fixed root, bounded steps, honest convergence.

use glam::{DQuat, DVec3};
use proptest::prelude::*;
use skeg::ik::{Axes, Goal, GoalKind, Rig, SolveOptions, SolveStatus};
use skeg::skeleton::Skeleton;

/// A random tree: joint i > 0 hangs from an earlier joint (often the previous one, so that
/// long chains appear), with a bone of random direction and length 5–30 cm.
#[derive(Debug, Clone)]
struct Tree {
    parents: Vec<usize>,
    offsets: Vec<[f64; 3]>,
    cones: Vec<Option<f64>>,
    twists: Vec<Option<f64>>,
}

fn tree(max_joints: usize, with_limits: bool) -> impl Strategy<Value = Tree> {
    (2..=max_joints).prop_flat_map(move |n| {
        let parents = (1..n).map(|i| prop_oneof![3 => Just(i - 1), 1 => 0..i]).collect::<Vec<_>>();
        let offsets = prop::collection::vec(
            (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, 0.05..0.3f64).prop_filter_map("zero", |(x, y, z, l)| {
                let v = DVec3::new(x, y, z);
                (v.length() > 0.1).then(|| (v.normalize() * l).to_array())
            }),
            n - 1,
        );
        let cones = prop::collection::vec(prop_oneof![3 => Just(None), 1 => (0.2..1.5f64).prop_map(Some)], n);
        let twists = prop::collection::vec(prop_oneof![3 => Just(None), 1 => (0.0..1.0f64).prop_map(Some)], n);
        (parents, offsets, cones, twists).prop_map(move |(parents, offsets, cones, twists)| Tree {
            parents,
            offsets,
            cones: if with_limits { cones } else { vec![None; n] },
            twists: if with_limits { twists } else { vec![None; n] },
        })
    })
}

fn build(t: &Tree) -> Rig {
    let n = t.parents.len() + 1;
    let mut pos = vec![DVec3::ZERO; n];
    for i in 1..n {
        pos[i] = pos[t.parents[i - 1]] + DVec3::from_array(t.offsets[i - 1]);
    }
    let joints: Vec<String> = (0..n)
        .map(|i| {
            let parts: Vec<String> = [t.cones[i].map(|c| format!(r#""cone":{c}"#)), t.twists[i].map(|w| format!(r#""twist":{w}"#))]
                .into_iter()
                .flatten()
                .collect();
            let limit = if parts.is_empty() { String::new() } else { format!(r#","limit":{{{}}}"#, parts.join(",")) };
            format!(r#"{{"name":"j{i}","position":[{},{},{}]{limit}}}"#, pos[i].x, pos[i].y, pos[i].z)
        })
        .collect();
    let bones: Vec<String> = (1..n).map(|i| format!(r#"["j{}","j{i}"]"#, t.parents[i - 1])).collect();
    Rig::from_json(&format!(r#"{{"joints":[{}],"bones":[{}]}}"#, joints.join(","), bones.join(","))).unwrap()
}

/// A goal request: joint (as a fraction of the joint count), target offset, axes, kind.
#[derive(Debug, Clone)]
struct GoalSpec {
    joint: f64,
    offset: [f64; 3],
    axes: u8,
    kind: u8,
    weight: f64,
}

fn goals() -> impl Strategy<Value = Vec<GoalSpec>> {
    prop::collection::vec(
        (0.0..1.0f64, prop::array::uniform3(-3.0..3.0f64), 1..8u8, 0..3u8, prop_oneof![Just(1.0), 0.1..10.0f64])
            .prop_map(|(joint, offset, axes, kind, weight)| GoalSpec { joint, offset, axes, kind, weight }),
        1..5,
    )
}

fn set_goals(rig: &mut Rig, specs: &[GoalSpec]) {
    let n = rig.skeleton().joint_count();
    for g in specs {
        let joint = ((g.joint * n as f64) as usize).min(n - 1);
        let target = rig.joint_positions()[joint] + DVec3::from_array(g.offset);
        let kind = [GoalKind::Equality, GoalKind::AtLeast, GoalKind::AtMost][g.kind as usize];
        let goal = Goal { joint, target, axes: Axes::from_bits(g.axes).unwrap(), weight: g.weight, kind, chain: 0 };
        rig.set_goal(goal).unwrap();
    }
}

fn check_rigid(rig: &Rig) -> Result<(), TestCaseError> {
    let s = rig.skeleton();
    let p = rig.joint_positions();
    for b in 0..s.bone_count() {
        let [a, c] = s.bone(b);
        let len = p[a].distance(p[c]);
        prop_assert!((len - s.bone_length(b)).abs() <= 1e-5 * s.bone_length(b), "bone {} length {} vs {}", b, len, s.bone_length(b));
        // The f32 buffer adds only rounding: half an ulp per coordinate of each end.
        let q = rig.positions();
        let d = |i: usize| DVec3::new(q[3 * i] as f64, q[3 * i + 1] as f64, q[3 * i + 2] as f64);
        let rounding = 2.0 * f32::EPSILON as f64 * (p[a].length() + p[c].length());
        let f32_len = d(a).distance(d(c));
        prop_assert!((f32_len - s.bone_length(b)).abs() <= 1e-5 * s.bone_length(b) + rounding, "f32 bone {} length {}", b, f32_len);
    }
    Ok(())
}

/// Each joint's rotation relative to the bone before it (what a step may change by ≤ the step angle).
fn relative(rig: &Rig) -> Vec<DQuat> {
    let s = rig.skeleton();
    let r = rig.bone_rotations_f64();
    let mut out = vec![DQuat::IDENTITY; s.bone_count()];
    for &j in &s.order()[1..] {
        let b = s.parent_bones()[j as usize] as usize;
        let pb = s.parent_bones()[s.parents()[j as usize] as usize];
        out[b] = if pb == Skeleton::NONE { r[b] } else { r[pb as usize].inverse() * r[b] };
    }
    out
}

proptest! {
    // A failing case is saved beside this file (tests/<name>.proptest-regressions: commit it)
    // and replayed first; the default place needs a lib.rs, which tests/ has not.
    #![proptest_config(ProptestConfig { cases: 32, max_shrink_iters: 200, failure_persistence: Some(Box::new(prop::test_runner::FileFailurePersistence::WithSource("proptest-regressions"))), .. ProptestConfig::default() })]

    #[test]
    fn a_thousand_steps_keep_the_skeleton_sound(t in tree(200, false), specs in goals(), root in 0.0..1.0f64) {
        let mut rig = build(&t);
        let n = rig.skeleton().joint_count();
        rig.set_root(((root * n as f64) as usize).min(n - 1)).unwrap();
        set_goals(&mut rig, &specs);
        let root = rig.skeleton().root();
        let root_pos = rig.joint_positions()[root];
        let step_angle = rig.settings().step_angle;
        let cost = |rig: &Rig| -> f64 { rig.goals().map(|(_, g)| { let e = g.error_at(rig.joint_positions()[g.joint]); g.weight * e * e }).sum() };
        let mut last_cost = cost(&rig);
        for k in 0..1000 {
            let before = if k % 50 == 0 { Some(relative(&rig)) } else { None };
            let r = rig.step();
            prop_assert!(r.error.is_finite() && r.max_rotation <= step_angle + 1e-12);
            // Steps never raise the total weighted squared error (no oscillation).
            let c = cost(&rig);
            prop_assert!(c <= last_cost, "cost rose from {} to {} at step {}", last_cost, c, k);
            last_cost = c;
            prop_assert_eq!(rig.joint_positions()[root], root_pos);
            if let Some(before) = before {
                for (b, (q0, q1)) in before.iter().zip(relative(&rig)).enumerate() {
                    let angle = (q1 * q0.inverse()).normalize().to_axis_angle().1;
                    let angle = angle.min(std::f64::consts::TAU - angle);
                    prop_assert!(angle <= step_angle + 1e-9, "bone {} turned {} rad in one step", b, angle);
                }
            }
        }
        prop_assert!(rig.positions().iter().chain(rig.bone_rotations()).all(|v| v.is_finite()));
        check_rigid(&rig)?;
    }

    #[test]
    fn reachable_goals_converge_within_tolerance(t in tree(120, false), picks in prop::collection::vec(0.0..1.0f64, 1..5), angles in prop::collection::vec(prop::array::uniform3(-0.8..0.8f64), 200)) {
        // Targets from a random pose of the same skeleton: reachable together by construction.
        let mut posed = build(&t);
        let m = posed.skeleton().bone_count();
        let pose: Vec<f32> = (0..m).flat_map(|b| DQuat::from_scaled_axis(DVec3::from_array(angles[b % angles.len()])).as_quat().to_array()).collect();
        posed.set_pose(&pose, DVec3::ZERO).unwrap();
        let mut rig = build(&t);
        let n = rig.skeleton().joint_count();
        for &pick in &picks {
            let j = ((pick * n as f64) as usize).min(n - 1);
            rig.set_goal(Goal::reach(j, posed.joint_positions()[j])).unwrap();
        }
        let tolerance = 1e-3;
        let report = rig.solve(SolveOptions { max_steps: Some(2000), ..SolveOptions::until(tolerance) }).unwrap();
        prop_assert!(report.error.is_finite());
        prop_assert!(report.status != SolveStatus::Unreachable, "{:?}", report);
        if report.status == SolveStatus::Converged {
            for (_, g) in rig.goals() {
                prop_assert!(g.error_at(rig.joint_positions()[g.joint]) <= tolerance);
            }
        }
        // One goal on a tree has no local minimum to stall in: it must converge.
        if picks.len() == 1 {
            prop_assert_eq!(report.status, SolveStatus::Converged, "{:?}", report);
        }
        check_rigid(&rig)?;
    }

    #[test]
    fn joint_limits_hold_through_steps_and_solves(t in tree(60, true), specs in goals()) {
        let mut rig = build(&t);
        set_goals(&mut rig, &specs);
        for k in 0..300 {
            if k % 100 == 99 {
                rig.solve(SolveOptions::default()).unwrap();
            } else {
                rig.step();
            }
            let s = rig.skeleton();
            let p = rig.joint_positions();
            let rest = s.rest_positions_f64();
            let rot = rig.bone_rotations_f64();
            for &j in &s.order()[1..] {
                let j = j as usize;
                let pj = s.parents()[j] as usize;
                let Some(limit) = s.limit(pj) else { continue };
                let b = s.parent_bones()[j] as usize;
                let pb = s.parent_bones()[pj];
                let offset = rest[j] - rest[pj];
                let reference = if pb == Skeleton::NONE { offset } else { rot[pb as usize] * offset };
                let angle = (p[j] - p[pj]).normalize().dot(reference.normalize()).clamp(-1.0, 1.0).acos();
                prop_assert!(angle <= limit.cone_angle() + 1e-6, "bone {} at {} rad, limit {}", b, angle, limit.cone_angle());
                if let Some(max) = limit.twist_angle() {
                    // Twist of the bone about its rest direction, relative to the bone before it.
                    let base = if pb == Skeleton::NONE { DQuat::IDENTITY } else { rot[pb as usize] };
                    let q = base.inverse() * rot[b];
                    let q = if q.w < 0.0 { -q } else { q };
                    let twist = 2.0 * DVec3::new(q.x, q.y, q.z).dot(offset.normalize()).abs().atan2(q.w);
                    prop_assert!(twist <= max + 1e-6, "bone {} twisted {} rad, limit {}", b, twist, max);
                }
            }
        }
        check_rigid(&rig)?;
    }
}
