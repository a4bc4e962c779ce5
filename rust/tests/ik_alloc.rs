//! The rig allocates nothing per step or solve once a goal set has been solved once
//! (a counting global allocator; this file is its own test binary, one test only).

use glam::DVec3;
use skeg::ik::{Goal, Rig, SolveOptions};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's own thread counts (the test harness allocates on its threads).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_and_solves_allocate_nothing_after_the_first_solve() {
    let json = r#"{"joints":[
        {"name":"hip","position":[0,1,0]},{"name":"neck","position":[0,1.5,0]},{"name":"head","position":[0,1.7,0]},
        {"name":"knee","position":[0.1,0.5,0]},{"name":"foot","position":[0.1,0,0]},{"name":"hand","position":[0.5,1.4,0]}],
        "bones":[["hip","neck"],["neck","head"],["hip","knee"],["knee","foot"],["neck","hand"]]}"#;
    let mut rig = Rig::from_json(json).unwrap();
    let head = rig.set_goal(Goal::reach(2, DVec3::new(0.2, 1.6, 0.2))).unwrap();
    rig.set_goal(Goal::at_least(5, 1, 1.5)).unwrap();
    rig.solve(SolveOptions::until(1e-4)).unwrap();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    for k in 0..200 {
        let t = k as f64 * 0.03;
        rig.set_goal_target(head, DVec3::new(0.2 * t.cos(), 1.6, 0.2 * t.sin())).unwrap();
        rig.step();
        rig.set_goal(Goal::at_least(5, 1, 1.5 + 0.001 * k as f64)).unwrap();
        rig.solve(SolveOptions::default()).unwrap();
    }
    rig.set_root(4).unwrap();
    rig.solve(SolveOptions::until(1e-4)).unwrap();
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed) - before, 0);
}
