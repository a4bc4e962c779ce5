//! Natural posing in the solver: a goal's chain length (how many bones up it may turn) and
//! per-bone mobility (a weighted damped least squares), on a plain chain and on the penguin.

use glam::{DQuat, DVec3};
use skeg::ik::{Goal, Rig, SolveOptions};

const PENGUIN: &str = include_str!("../../public/characters/penguin.json");

/// A straight chain of `n` bones of 0.1 m up the y axis, rooted at its base.
fn chain(n: usize) -> Rig {
    let joints: Vec<String> = (0..=n).map(|i| format!(r#"{{"name": "j{i}", "position": [0, {}, 0]}}"#, 0.1 * i as f64)).collect();
    let bones: Vec<String> = (0..n).map(|i| format!(r#"["j{i}", "j{}"]"#, i + 1)).collect();
    Rig::from_json(&format!(r#"{{"joints": [{}], "bones": [{}]}}"#, joints.join(","), bones.join(","))).unwrap()
}

fn solve(rig: &mut Rig) {
    rig.solve(SolveOptions { max_steps: Some(200), tolerance: 1e-5, step_angle: 0.5 }).unwrap();
}

fn angle(q: DQuat) -> f64 {
    2.0 * q.w.abs().min(1.0).acos()
}

#[test]
fn a_chain_length_turns_only_that_many_bones() {
    let mut rig = chain(6);
    let tip = rig.skeleton().joint_index("j6").unwrap();
    rig.set_goal(Goal::reach(tip, DVec3::new(0.15, 0.5, 0.0)).with_chain(2)).unwrap();
    solve(&mut rig);
    let turned: Vec<bool> = rig.bone_rotations_f64().iter().map(|q| angle(*q) > 1e-12).collect();
    assert_eq!(turned, [false, false, false, false, true, true], "only the last two bones turn");
    // Two bones of 0.1 m from j4 (at y = 0.4) reach (0.15, 0.5): within 0.2 m, so it converges.
    assert!(rig.error() < 1e-5, "error {}", rig.error());
}

#[test]
fn a_stiff_bone_turns_less_than_the_same_bone_at_mobility_one() {
    let target = DVec3::new(0.2, 0.45, 0.0);
    let mut free = chain(5);
    let tip = free.skeleton().joint_index("j5").unwrap();
    free.set_goal(Goal::reach(tip, target)).unwrap();
    solve(&mut free);
    let mut stiff = chain(5);
    stiff.set_mobility(&[0.05, 1.0, 1.0, 1.0, 1.0]).unwrap();
    stiff.set_goal(Goal::reach(tip, target)).unwrap();
    solve(&mut stiff);
    let (a_free, a_stiff) = (angle(free.bone_rotations_f64()[0]), angle(stiff.bone_rotations_f64()[0]));
    assert!(stiff.error() < 1e-5 && free.error() < 1e-5);
    assert!(a_stiff < 0.5 * a_free, "base bone turned {a_stiff} rad when stiff, {a_free} rad when free");
    assert!(stiff.set_mobility(&[1.0; 4]).unwrap_err().to_string().contains("mobility needs one value per bone (5), got 4"));
    assert!(stiff.set_mobility(&[1.0, 0.0, 1.0, 1.0, 1.0]).unwrap_err().to_string().contains("mobility must be a finite number in [1e-6, 1e6], got 0"));
}

/// Hip and head displacement (m) and the goal's error after dragging the penguin's left flipper
/// 6 cm out, 6 cm up and 3 cm forward (9 cm), one elementary move per frame for 60 frames.
fn flipper_drag(natural: bool, chain: usize) -> (f64, f64, f64) {
    let doc: serde_json::Value = serde_json::from_str(PENGUIN).unwrap();
    let mut rig = Rig::from_json(&doc["skeleton"].to_string()).unwrap();
    if natural {
        let m = rig.natural_mobility();
        rig.set_mobility(&m).unwrap();
    }
    let s = rig.skeleton();
    let (flipper, hip, head) = (s.joint_index("flipperL").unwrap(), s.joint_index("hip").unwrap(), s.joint_index("head").unwrap());
    let start = rig.joint_positions()[flipper];
    let (hip0, head0) = (rig.joint_positions()[hip], rig.joint_positions()[head]);
    rig.set_goal(Goal::reach(flipper, start + DVec3::new(0.06, 0.06, 0.03)).with_chain(chain)).unwrap();
    for _ in 0..60 {
        rig.step();
    }
    let p = rig.joint_positions();
    (p[hip].distance(hip0), p[head].distance(head0), rig.error())
}

#[test]
fn a_dragged_flipper_no_longer_tips_the_penguin_over() {
    let (hip_uniform, head_uniform, _) = flipper_drag(false, 0);
    let (hip_natural, head_natural, e_natural) = flipper_drag(true, 0);
    let (hip_chain, head_chain, e_chain) = flipper_drag(true, 2);
    println!(
        "flipper dragged 9 cm: hip {:.1} mm, head {:.1} mm (uniform, no chain); {:.1} mm, {:.1} mm (natural mobility); {:.1} mm, {:.1} mm (natural, chain 2); errors {:.2} / {:.2} mm",
        1e3 * hip_uniform, 1e3 * head_uniform, 1e3 * hip_natural, 1e3 * head_natural, 1e3 * hip_chain, 1e3 * head_chain, 1e3 * e_natural, 1e3 * e_chain
    );
    assert!(e_natural < 5e-3 && e_chain < 5e-3, "the flipper reaches its target");
    assert!(hip_natural < 0.6 * hip_uniform, "natural mobility keeps the hips: {hip_natural} vs {hip_uniform}");
    assert!(hip_chain < 1e-9, "a chain of 2 bones (flipper, shoulder) leaves the hip where it was: {hip_chain}");
    assert!(head_chain < 0.5 * head_uniform, "and the head: {head_chain} vs {head_uniform}");
}

#[test]
fn natural_mobility_is_the_inverse_of_the_joints_each_bone_carries() {
    let rig = chain(4);
    assert_eq!(rig.natural_mobility(), vec![0.25, 1.0 / 3.0, 0.5, 1.0]);
}
