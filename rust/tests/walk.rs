//! The walk on the real character files: the seed's step, exact at step boundaries, rails
//! kept, no drift, rapid presses, turning.

use glam::DVec3;
use skeg::character::Character;
use skeg::gait::Phase;
use std::f64::consts::PI;

const PENGUIN: &str = include_str!("../../public/characters/penguin.json");
const BARBAPAPA: &str = include_str!("../../public/characters/barbapapa.json");
const NOSEGUY: &str = include_str!("../../public/characters/noseguy.json");

fn bone_lengths(c: &Character) -> Vec<f64> {
    let p = c.rig.joint_positions();
    c.rig.bones().chunks(2).map(|b| p[b[0] as usize].distance(p[b[1] as usize])).collect()
}

fn steps(c: &mut Character, n: usize) {
    for _ in 0..n {
        let gait = c.gait.as_mut().unwrap();
        gait.walk(&mut c.rig).unwrap();
        gait.finish(&mut c.rig).unwrap();
    }
}

fn head(c: &Character) -> DVec3 {
    c.gait.as_ref().unwrap().state(&c.rig).head
}

fn max_rail_error(c: &Character) -> f64 {
    let g = c.gait.as_ref().unwrap();
    g.rail_error(&c.rig, 0).max(g.rail_error(&c.rig, 1))
}

#[test]
fn each_step_advances_the_head_half_a_stride() {
    for file in [PENGUIN, BARBAPAPA, NOSEGUY] {
        let mut c = Character::from_json(file).unwrap();
        let stride = c.gait.as_ref().unwrap().stride();
        let h0 = head(&c);
        for n in 1..=8 {
            steps(&mut c, 1);
            let advanced = head(&c).z - h0.z;
            assert!((advanced - n as f64 * stride / 2.0).abs() < 1e-3, "{}: after {n} steps the head advanced {advanced}", c.name);
            assert!(max_rail_error(&c) < 1e-4, "{}: a foot is {} m off its rail", c.name, max_rail_error(&c));
        }
    }
}

#[test]
fn keeps_bone_lengths_and_the_head_from_dipping() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    let rest = bone_lengths(&c);
    let gait = c.gait.as_mut().unwrap();
    gait.walk(&mut c.rig).unwrap();
    for _ in 0..200 {
        c.gait.as_mut().unwrap().tick(&mut c.rig, 1.0 / 60.0).unwrap();
        for (a, b) in bone_lengths(&c).iter().zip(&rest) {
            assert!((a - b).abs() <= 1e-9 * b.max(1.0));
        }
    }
    let s = c.gait.as_ref().unwrap().state(&c.rig);
    assert_eq!(s.phase, Phase::Standing);
    assert_eq!(s.steps, 1);
    assert!(s.max_dip < 2e-4, "the head dipped by {} m", s.max_dip);
}

#[test]
fn ten_thousand_steps_without_drift_or_nan() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    let stride = c.gait.as_ref().unwrap().stride();
    let rest = bone_lengths(&c);
    let h0 = head(&c);
    c.gait.as_mut().unwrap().set_step_seconds(0.1).unwrap();
    steps(&mut c, 10_000);
    assert!(c.rig.joint_positions().iter().all(|p| p.is_finite()));
    let advanced = head(&c).z - h0.z;
    assert!((advanced - 5_000.0 * stride).abs() < 1e-3, "advanced {advanced}");
    assert!((head(&c).x - h0.x).abs() < 1e-3 && (head(&c).y - h0.y).abs() < 1e-2);
    assert!(max_rail_error(&c) < 1e-4);
    for (a, b) in bone_lengths(&c).iter().zip(&rest) {
        assert!((a - b).abs() <= 1e-5 * b);
    }
}

#[test]
fn a_hundred_presses_in_one_second_end_standing_on_both_rails() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    for frame in 0..60 {
        // 100 presses spread over 60 frames of one second.
        let presses = (frame + 1) * 100 / 60 - frame * 100 / 60;
        for _ in 0..presses {
            c.gait.as_mut().unwrap().walk(&mut c.rig).unwrap();
        }
        c.tick(1.0 / 60.0).unwrap();
    }
    for _ in 0..600 {
        c.tick(1.0 / 60.0).unwrap();
    }
    let s = c.gait.as_ref().unwrap().state(&c.rig);
    assert_eq!(s.phase, Phase::Standing);
    assert_eq!(s.pending, 0);
    assert!(s.steps >= 2 && s.steps <= 3, "{} steps", s.steps);
    assert!(s.dropped > 90);
    assert!(max_rail_error(&c) < 1e-4);
    // Both feet are on the ground.
    let g = c.gait.as_ref().unwrap();
    let (l, r, _) = g.joints();
    let p = c.rig.joint_positions();
    assert!(p[l].y.abs() < 1e-4 && p[r].y.abs() < 1e-4);
}

#[test]
fn four_quarter_turns_return_to_the_start_heading() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    for quarter in 1..=4 {
        c.gait.as_mut().unwrap().turn(&mut c.rig, PI / 2.0).unwrap();
        c.gait.as_mut().unwrap().finish(&mut c.rig).unwrap();
        let h = c.gait.as_ref().unwrap().state(&c.rig).heading;
        let expected = (quarter as f64 * PI / 2.0 + PI).rem_euclid(2.0 * PI) - PI;
        let diff = (h - expected + PI).rem_euclid(2.0 * PI) - PI;
        assert!(diff.abs() < 1e-9, "after {quarter} quarter turns the heading is {h}");
        assert!(max_rail_error(&c) < 1e-4);
    }
    // Walking after a quarter turn advances along +x.
    let mut c = Character::from_json(PENGUIN).unwrap();
    c.gait.as_mut().unwrap().turn(&mut c.rig, PI / 2.0).unwrap();
    c.gait.as_mut().unwrap().finish(&mut c.rig).unwrap();
    let h0 = head(&c);
    steps(&mut c, 4);
    let moved = head(&c) - h0;
    let stride = c.gait.as_ref().unwrap().stride();
    assert!((moved.x - 2.0 * stride).abs() < 1e-3 && moved.z.abs() < 1e-3, "moved {moved:?}");
}

#[test]
fn continuous_walking_keeps_stepping_until_released() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    c.gait.as_mut().unwrap().set_walking(&mut c.rig, true).unwrap();
    for _ in 0..120 {
        c.tick(1.0 / 60.0).unwrap();
    }
    let walking = c.gait.as_ref().unwrap().state(&c.rig).steps;
    assert!(walking >= 2, "{walking} steps in 2 s");
    c.gait.as_mut().unwrap().set_walking(&mut c.rig, false).unwrap();
    for _ in 0..120 {
        c.tick(1.0 / 60.0).unwrap();
    }
    let s = c.gait.as_ref().unwrap().state(&c.rig);
    assert_eq!(s.phase, Phase::Standing);
    assert!(s.steps <= walking + 1);
}

#[test]
fn rejects_bad_gait_settings_and_files() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    let g = c.gait.as_mut().unwrap();
    assert!(g.set_stride(f64::NAN).unwrap_err().to_string().contains("stride"));
    assert!(g.turn(&mut c.rig, f64::INFINITY).is_err());
    let bad = PENGUIN.replace("\"head\": \"head\"", "\"head\": \"noggin\"");
    let e = Character::from_json(&bad).unwrap_err().to_string();
    assert!(e.contains("'noggin'"), "{e}");
    let e = Character::from_json(&PENGUIN[..PENGUIN.len() / 2]).unwrap_err().to_string();
    assert!(e.contains("character file"), "{e}");
}

/// Connected pieces of a set of triangles (through shared vertices), by union-find.
fn islands(vertex_count: usize, triangles: &[[u32; 3]]) -> usize {
    let mut parent: Vec<usize> = (0..vertex_count).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for t in triangles {
        for k in 1..3 {
            let (a, b) = (find(&mut parent, t[0] as usize), find(&mut parent, t[k] as usize));
            parent[a] = b;
        }
    }
    let mut roots: Vec<usize> = triangles.iter().map(|t| find(&mut parent, t[0] as usize)).collect();
    roots.sort_unstable();
    roots.dedup();
    roots.len()
}

/// Connected components of the whole body mesh.
fn components(c: &Character) -> usize {
    let all: Vec<[u32; 3]> = c.mesh.triangles().collect();
    islands(c.mesh.vertex_count(), &all)
}

#[test]
fn the_penguins_feet_stay_two_components_while_walking() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    // The whole body is one surface (each foot joins it through its own leg), and near the
    // ground it is two separate soles: the feet never fuse, even when they pass each other.
    let stats = c.polygonize().unwrap();
    assert!(stats.triangles > 1000 && !stats.overflow, "{stats:?}");
    assert_eq!(components(&c), 1, "the penguin is one body");
    c.gait.as_mut().unwrap().walk(&mut c.rig).unwrap();
    let (l, r, _) = c.gait.as_ref().unwrap().joints();
    let mut min_gap = f64::INFINITY;
    for _ in 0..90 {
        c.tick(1.0 / 60.0).unwrap();
        c.polygonize().unwrap();
        let p = c.rig.joint_positions();
        min_gap = min_gap.min(p[l].distance(p[r]));
        // Vertices near the ground (below the ankles) form exactly two islands: two feet.
        assert_eq!(ground_islands(&c, 0.035), 2);
    }
    assert!(min_gap < 0.25);
}

/// Connected pieces of the part of the mesh below height `h` (triangles with all vertices
/// below h): the soles of the feet.
fn ground_islands(c: &Character, h: f32) -> usize {
    let low: Vec<[u32; 3]> = c.mesh.triangles().filter(|t| t.iter().all(|&v| c.mesh.position(v as usize)[1] < h)).collect();
    islands(c.mesh.vertex_count(), &low)
}

#[test]
fn slow_frames_walk_the_same_without_dipping() {
    // 10 fps frames are cut into 60 Hz sub-ticks: same steps, the head still does not dip.
    let mut c = Character::from_json(PENGUIN).unwrap();
    let stride = c.gait.as_ref().unwrap().stride();
    let h0 = head(&c);
    c.gait.as_mut().unwrap().set_walking(&mut c.rig, true).unwrap();
    for _ in 0..60 {
        c.tick(0.1).unwrap();
    }
    c.gait.as_mut().unwrap().set_walking(&mut c.rig, false).unwrap();
    for _ in 0..30 {
        c.tick(0.1).unwrap();
    }
    let s = c.gait.as_ref().unwrap().state(&c.rig);
    assert_eq!(s.phase, Phase::Standing);
    assert!(s.steps >= 8, "{} steps in 6 s", s.steps);
    assert!(s.max_dip < 2e-4, "the head dipped by {} m", s.max_dip);
    assert!((head(&c).z - h0.z - s.steps as f64 * stride / 2.0).abs() < 1e-3);
}
