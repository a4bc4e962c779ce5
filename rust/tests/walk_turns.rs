//! Regression tests for a gait bug found by the soak (tests/unit/soak.test.ts): a turn on the
//! spot flipped which foot moved next, so the following steps strode the feet apart, the final
//! solves stopped converging and the head sank step after step (0.84 m → 0.11 m in 40 turning
//! steps). Fixed in rust/src/gait.rs: a walking step always moves the foot that is behind, the
//! feet win over the no-dip wish when both cannot hold, and a foot that misses its landing point
//! is planned from where it is.

use skeg::character::Character;

const PENGUIN: &str = include_str!("../../public/characters/penguin.json");

fn head_y(c: &Character) -> f64 {
    c.gait.as_ref().unwrap().state(&c.rig).head.y
}

#[test]
fn turning_before_every_step_keeps_the_head_up() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    let start = head_y(&c);
    for _ in 0..40 {
        let g = c.gait.as_mut().unwrap();
        g.turn(&mut c.rig, std::f64::consts::PI / 12.0).unwrap();
        g.walk(&mut c.rig).unwrap();
        g.finish(&mut c.rig).unwrap();
    }
    let g = c.gait.as_ref().unwrap();
    let s = g.state(&c.rig);
    assert!(head_y(&c) > start - 0.01, "head at {} m after 40 turning steps, {} m at rest", head_y(&c), start);
    assert!(s.max_rail_error < 1e-3, "feet up to {} m off their rails", s.max_rail_error);
}

#[test]
fn turning_with_queued_presses_keeps_the_feet_on_their_rails() {
    let mut c = Character::from_json(PENGUIN).unwrap();
    let start = head_y(&c);
    let mut lowest = start;
    for n in 1..=2000 {
        let g = c.gait.as_mut().unwrap();
        g.walk(&mut c.rig).unwrap();
        if n % 7 == 0 {
            g.walk(&mut c.rig).unwrap();
        }
        if n % 52 < 12 {
            g.turn(&mut c.rig, std::f64::consts::PI / 12.0).unwrap();
        }
        g.finish(&mut c.rig).unwrap();
        lowest = lowest.min(head_y(&c));
    }
    let s = c.gait.as_ref().unwrap().state(&c.rig);
    assert!(lowest > start - 0.05, "the head went down to {lowest} m ({start} m at rest)");
    assert!(s.max_rail_error < 1e-3, "feet up to {} m off their rails", s.max_rail_error);
}
