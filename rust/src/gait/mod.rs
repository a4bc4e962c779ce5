//! The walk: the seed's `walk_step` as a small state machine of IK moves, advanced by
//! `tick(dt)` from the frame loop so that motion is visible and frame-rate independent.
//!
//! One step, as in the original:
//! 1. the support foot becomes the rig's root;
//! 2. *swing*: the other foot moves one stride along the walking direction (on an arc of
//!    height `lift`), while the head must not dip (an inequality goal);
//! 3. *shift*: the head moves forward (half a stride on average: it goes above the midpoint of
//!    the feet) while the moving foot stays pinned where it landed on its rail.
//!
//! Each phase ends with a solve to tolerance, so positions are exact at step boundaries
//! whatever the frame rate. Rails are two lines parallel to the heading, one per foot, at the
//! feet's rest spacing; a turn rotates them about the support foot. Presses during a step are
//! queued (at most one pending); a step is never interrupted, so the feet never leave the
//! rails and the walker never hangs by one foot.
//!
//! Heading θ (radians) is measured from +z towards +x: direction d = (sin θ, 0, cos θ),
//! lateral l = (cos θ, 0, −sin θ). Units: metres, seconds.
//!
//! This file is the state machine; its parts: `document` ([`GaitDoc`]), `error`
//! ([`GaitError`]), `state` ([`Phase`], [`GaitState`]), `heading` (directions, easing) and
//! `plan` (one step's targets and the goals that lead to them).

mod document;
mod error;
mod heading;
mod plan;
mod state;

pub use document::GaitDoc;
pub use error::GaitError;
pub use state::{GaitState, Phase};

use crate::ik::{GoalKind, Rig, SolveOptions, SolveStatus};
use glam::DVec3;
use error::check;
use heading::{direction, lateral, smoothstep, wrap_angle};
use plan::{Movers, StepPlan};
use std::f64::consts::PI;

const LEFT: usize = 0;
const RIGHT: usize = 1;

/// Accuracy of the solves that end each phase (metres).
const PHASE_TOLERANCE: f64 = 2e-5;
/// Iteration budget of a phase's final solve (it converges in a few dozen).
const PHASE_FINAL_STEPS: u32 = 400;
/// Longest sub-tick, seconds (a frame of 60 Hz).
const SUB_TICK: f64 = 1.0 / 60.0;
/// The longest time one `tick` advances (seconds): a frame at 2 fps moves the walk its whole
/// interval, in at most `MAX_TICK / SUB_TICK` = 30 sub-ticks; a longer gap (a tab in the
/// background) advances this much.
pub const MAX_TICK: f64 = 0.5;
/// Iterations per sub-tick while a phase is under way.
const TICK_STEPS: u32 = 6;
/// Largest joint rotation per iteration during the walk (smooth motion).
const TICK_STEP_ANGLE: f64 = 0.1;
/// The most joints below one foot that get goals (a foot of several toes and their ends).
const MAX_TOES: usize = 8;

/// The walk of a biped character over a rig. See the module documentation.
#[derive(Debug, Clone)]
pub struct Gait {
    feet: [usize; 2],
    head: usize,
    front: Option<usize>,
    stride: f64,
    lift: f64,
    step_seconds: f64,
    max_turn_per_step: f64,
    /// Lateral offset of each foot's rail from the centre line (metres, signed along l).
    rail_offset: [f64; 2],
    /// The head's rest offset from the feet's midpoint, along d and along l.
    head_offset: (f64, f64),
    /// The front joint's rest offset from the head in the horizontal plane, along d and l.
    front_offset: (f64, f64),
    /// Ground height of each foot (its rest y).
    ground: [f64; 2],
    /// The joints below each foot (toes, a toe's end) with their rest offsets from it along d,
    /// up and along l: the moving foot's get goals that keep the whole foot in its rest shape,
    /// flat on the ground when it lands (an ankle's goal alone lets the toe bones turn with the
    /// leg and sink). At most [`MAX_TOES`] a foot; none for a foot that ends the leg.
    toes: [Vec<(usize, DVec3)>; 2],

    phase: Phase,
    elapsed: f64,
    support: usize,
    heading: f64,
    /// A point on the centre line and the heading that define the rails.
    origin: DVec3,
    steps: u64,
    pending: u32,
    dropped: u64,
    walking: bool,
    pending_turn: f64,
    max_dip: f64,
    max_rail_error: f64,
    /// Where each foot was planned to stand (its landing point): the frame of the next step is
    /// built from these, not from the solved positions, so solver tolerance never accumulates.
    planted: [DVec3; 2],

    /// The plan of the current step.
    plan: StepPlan,
}

impl Gait {
    /// Builds the walk of `rig` from a gait document; the rig must be standing in its rest
    /// pose (feet on the ground, facing the document's `heading`: +z by default). Sets the left
    /// foot as the rig's root.
    ///
    /// # Errors
    /// [`GaitError`] for unknown or repeated joints, or numbers out of range.
    pub fn new(rig: &mut Rig, doc: &GaitDoc) -> Result<Gait, GaitError> {
        let skeleton = rig.skeleton();
        let find = |role: &'static str, name: &str| {
            skeleton.joint_index(name).ok_or_else(|| GaitError::UnknownJoint { role, name: name.to_string() })
        };
        let left = find("left foot", &doc.left_foot)?;
        let right = find("right foot", &doc.right_foot)?;
        let head = find("head", &doc.head)?;
        let front = doc.front.as_deref().map(|f| find("front", f)).transpose()?;
        let mut roles = vec![(left, &doc.left_foot), (right, &doc.right_foot), (head, &doc.head)];
        if let (Some(f), Some(name)) = (front, doc.front.as_ref()) {
            roles.push((f, name));
        }
        for (i, (a, name)) in roles.iter().enumerate() {
            if roles[..i].iter().any(|(b, _)| b == a) {
                return Err(GaitError::SameJoint((*name).clone()));
            }
        }
        let stride = check("stride", doc.stride.unwrap_or(0.2), 0.0, 100.0)?;
        let lift = check("lift", doc.lift.unwrap_or(0.05), 0.0, 100.0)?;
        let step_seconds = check("stepSeconds", doc.step_seconds.unwrap_or(0.7), 0.05, 60.0)?;
        let facing = wrap_angle(check("heading", doc.heading.unwrap_or(0.0), -4.0 * PI, 4.0 * PI)?);

        let p = rig.joint_positions();
        let (pl, pr, ph) = (p[left], p[right], p[head]);
        let mid = (pl + pr) * 0.5;
        let origin = DVec3::new(mid.x, 0.0, mid.z);
        let (d, l) = (direction(facing), lateral(facing));
        let head_rel = ph - origin;
        let front_offset = front.map_or((0.0, 0.0), |f| {
            let r = p[f] - ph;
            (r.dot(d), r.dot(l))
        });
        let toes = plan::toes_below(skeleton, head, [left, right], p, facing, MAX_TOES)?;
        let mut gait = Gait {
            feet: [left, right],
            head,
            front,
            stride,
            lift,
            step_seconds,
            max_turn_per_step: PI / 6.0,
            rail_offset: [(pl - origin).dot(l), (pr - origin).dot(l)],
            head_offset: (head_rel.dot(d), head_rel.dot(l)),
            front_offset,
            ground: [pl.y, pr.y],
            toes,
            phase: Phase::Standing,
            elapsed: 0.0,
            support: LEFT,
            heading: facing,
            origin,
            steps: 0,
            pending: 0,
            dropped: 0,
            walking: false,
            pending_turn: 0.0,
            max_dip: 0.0,
            max_rail_error: 0.0,
            planted: [pl, pr],
            plan: StepPlan::still(pl, ph),
        };
        rig.set_root(gait.feet[gait.support])?;
        // Foot rail offsets are measured along the feet's lateral axis; they must differ or
        // the two rails would coincide.
        if (gait.rail_offset[0] - gait.rail_offset[1]).abs() < 1e-6 {
            gait.rail_offset = [-0.05, 0.05];
        }
        Ok(gait)
    }

    /// Asks for one step: starts it when standing, otherwise queues it (at most one step
    /// waits; further presses during a step are dropped and counted).
    pub fn walk(&mut self, rig: &mut Rig) -> Result<(), GaitError> {
        if self.phase == Phase::Standing {
            self.start_step(rig, self.stride)
        } else {
            if self.pending == 0 {
                self.pending = 1;
            } else {
                self.dropped += 1;
            }
            Ok(())
        }
    }

    /// Continuous walking on or off (a step under way always finishes).
    pub fn set_walking(&mut self, rig: &mut Rig, on: bool) -> Result<(), GaitError> {
        self.walking = on;
        if on && self.phase == Phase::Standing {
            self.start_step(rig, self.stride)?;
        }
        Ok(())
    }

    /// Turns the heading by `angle` radians (positive: towards +x from +z, i.e. to the
    /// walker's left). Applied over the next steps, at most 30° per step; when standing, the
    /// walker turns on the spot.
    ///
    /// # Errors
    /// [`GaitError::Setting`] for a non-finite or absurd angle (|angle| > 4π).
    pub fn turn(&mut self, rig: &mut Rig, angle: f64) -> Result<(), GaitError> {
        check("turn angle", angle, -4.0 * PI, 4.0 * PI)?;
        self.pending_turn += angle;
        if self.phase == Phase::Standing {
            self.start_step(rig, 0.0)?;
        }
        Ok(())
    }

    /// Sets the stride in metres (from the next step on).
    ///
    /// # Errors
    /// [`GaitError::Setting`] outside [0, 100].
    pub fn set_stride(&mut self, stride: f64) -> Result<(), GaitError> {
        self.stride = check("stride", stride, 0.0, 100.0)?;
        Ok(())
    }

    /// Sets the duration of one step in seconds (the walking speed).
    ///
    /// # Errors
    /// [`GaitError::Setting`] outside [0.05, 60].
    pub fn set_step_seconds(&mut self, seconds: f64) -> Result<(), GaitError> {
        self.step_seconds = check("stepSeconds", seconds, 0.05, 60.0)?;
        Ok(())
    }

    /// The stride in metres.
    pub fn stride(&self) -> f64 {
        self.stride
    }

    /// A snapshot of the walk.
    pub fn state(&self, rig: &Rig) -> GaitState {
        let half = 0.5 * self.step_seconds;
        GaitState {
            phase: self.phase,
            phase_progress: if self.phase == Phase::Standing { 0.0 } else { (self.elapsed / half).min(1.0) },
            heading: self.heading,
            steps: self.steps,
            pending: self.pending,
            dropped: self.dropped,
            walking: self.walking,
            support: self.support as u32,
            head: rig.joint_positions()[self.head],
            max_dip: self.max_dip,
            max_rail_error: self.max_rail_error,
        }
    }

    /// The joint indices of the left foot, right foot and head.
    pub fn joints(&self) -> (usize, usize, usize) {
        (self.feet[LEFT], self.feet[RIGHT], self.head)
    }

    /// Where a foot's rail is: a point on it and the rail's direction (horizontal, unit).
    pub fn rail(&self, foot: usize) -> (DVec3, DVec3) {
        let point = self.origin + self.rail_offset[foot] * lateral(self.heading) + DVec3::Y * self.ground[foot];
        (point, direction(self.heading))
    }

    /// Distance of a foot from its rail (metres): lateral and vertical offsets combined.
    pub fn rail_error(&self, rig: &Rig, foot: usize) -> f64 {
        let (point, dir) = self.rail(foot);
        let r = rig.joint_positions()[self.feet[foot]] - point;
        (r - dir * r.dot(dir)).length()
    }

    /// Advances the walk by `dt` seconds (clamped to [0, MAX_TICK]; NaN counts as 0): moves the
    /// goals along the current phase and takes a few IK iterations; at a phase's end, solves
    /// to tolerance and moves on. Long frames are cut into sub-ticks of at most 1/60 s, so the
    /// motion (and how well the no-dip inequality is tracked) does not depend on the frame rate.
    pub fn tick(&mut self, rig: &mut Rig, dt: f64) -> Result<(), GaitError> {
        let mut remaining = if dt.is_finite() { dt.clamp(0.0, MAX_TICK) } else { 0.0 };
        loop {
            let sub = remaining.min(SUB_TICK);
            self.sub_tick(rig, sub)?;
            remaining -= sub;
            if remaining <= 1e-9 {
                return Ok(());
            }
        }
    }

    fn sub_tick(&mut self, rig: &mut Rig, dt: f64) -> Result<(), GaitError> {
        if self.phase == Phase::Standing {
            return Ok(());
        }
        let half = 0.5 * self.step_seconds;
        self.elapsed += dt;
        let done = self.elapsed >= half;
        self.aim(rig, smoothstep(self.elapsed / half))?;
        if done {
            // The soft front goal may conflict with the exact ones (joint limits): the end of
            // a phase is exact for the feet and the head, so it is dropped for the final solve.
            if let Some(f) = self.front {
                let id = rig.goals().find(|(_, g)| g.joint == f).map(|(id, _)| id);
                if let Some(id) = id {
                    rig.remove_goal(id)?;
                }
            }
            let exact = SolveOptions { max_steps: Some(PHASE_FINAL_STEPS), tolerance: PHASE_TOLERANCE, step_angle: 0.5 };
            let report = rig.solve(exact)?;
            if report.status != SolveStatus::Converged {
                // The feet must land; the no-dip wish gives way when both cannot hold (a sharp
                // turn). The dip is measured and reported, never hidden.
                let id = rig.goals().find(|(_, g)| g.joint == self.head && g.kind == GoalKind::AtLeast).map(|(id, _)| id);
                if let Some(id) = id {
                    rig.remove_goal(id)?;
                    rig.solve(exact)?;
                }
            }
        } else {
            rig.solve(SolveOptions { max_steps: Some(TICK_STEPS), tolerance: PHASE_TOLERANCE, step_angle: TICK_STEP_ANGLE })?;
        }
        self.record_dip(rig);
        if done {
            self.elapsed = 0.0;
            match self.phase {
                Phase::Swing => {
                    self.phase = Phase::Shift;
                    self.aim(rig, 0.0)?;
                }
                Phase::Shift => self.finish_step(rig)?,
                Phase::Standing => {}
            }
        }
        Ok(())
    }

    /// Runs the current step (and any queued ones) to the end at once, as if time passed.
    pub fn finish(&mut self, rig: &mut Rig) -> Result<(), GaitError> {
        let walking = self.walking;
        self.walking = false;
        let mut guard = 0;
        while self.phase != Phase::Standing && guard < 100_000 {
            self.tick(rig, 0.1)?;
            guard += 1;
        }
        self.walking = walking;
        Ok(())
    }

    fn record_dip(&mut self, rig: &Rig) {
        let y = rig.joint_positions()[self.head].y;
        self.max_dip = self.max_dip.max(self.plan.head_floor - y);
    }

    /// Plans a step: frame, landing point, head and front targets; installs the goals.
    fn start_step(&mut self, rig: &mut Rig, stride: f64) -> Result<(), GaitError> {
        // A walking step moves the foot that is behind (the seed's shuffle: back foot to level,
        // level foot to one stride ahead). After a turn on the spot the alternation can be off
        // by one; then the other foot supports, or the feet would stride apart.
        let d_old = direction(self.heading);
        if stride > 0.0 && (self.planted[1 - self.support] - self.planted[self.support]).dot(d_old) > 1e-9 {
            self.support = 1 - self.support;
        }
        let p = rig.joint_positions();
        let moving = 1 - self.support;
        let support_pos = self.planted[self.support];
        let moving_pos = p[self.feet[moving]];
        // Along-coordinate of the moving foot in the old frame, relative to the support foot.
        let moving_along = (self.planted[moving] - support_pos).dot(d_old);

        let turn = self.pending_turn.clamp(-self.max_turn_per_step, self.max_turn_per_step);
        let heading = self.heading + turn;
        let (d, l) = (direction(heading), lateral(heading));
        // The new frame pivots about the support foot, which stays exactly on its rail.
        let origin = DVec3::new(support_pos.x, 0.0, support_pos.z) - self.rail_offset[self.support] * l;
        let moving_end_along = moving_along + stride;
        let foot_end = origin + moving_end_along * d + self.rail_offset[moving] * l + DVec3::Y * self.ground[moving];
        let feet_mid_along = 0.5 * moving_end_along;
        let head_pos = p[self.head];
        let head_end_h = origin + (feet_mid_along + self.head_offset.0) * d + self.head_offset.1 * l;
        let head_end = DVec3::new(head_end_h.x, head_pos.y, head_end_h.z);
        let front_start = self.front.map_or(head_pos, |f| p[f]);
        let front_end = head_end + self.front_offset.0 * d + self.front_offset.1 * l;

        rig.set_root(self.feet[self.support])?;
        self.pending_turn -= turn;
        self.heading = wrap_angle(heading);
        self.origin = origin;
        self.plan = StepPlan { foot_start: moving_pos, foot_end, head_start: head_pos, head_end, head_floor: head_pos.y, front_start, front_end };
        self.phase = Phase::Swing;
        self.elapsed = 0.0;
        rig.clear_goals();
        self.aim(rig, 0.0)
    }

    /// Sets the goals of the current phase for progress `s` (0 to 1, eased).
    fn aim(&mut self, rig: &mut Rig, s: f64) -> Result<(), GaitError> {
        let moving = 1 - self.support;
        let movers = Movers { foot: self.feet[moving], head: self.head, front: self.front };
        let toes = plan::Toes { joints: &self.toes[moving], heading: self.heading };
        Ok(self.plan.aim(rig, self.phase, s, movers, toes, self.lift)?)
    }

    fn finish_step(&mut self, rig: &mut Rig) -> Result<(), GaitError> {
        for foot in [LEFT, RIGHT] {
            self.max_rail_error = self.max_rail_error.max(self.rail_error(rig, foot));
        }
        self.steps += 1;
        // Plan from where the foot was meant to land (no accumulation of solver tolerance),
        // unless it did not get there: then from where it is, so no later step builds on a
        // position the rig does not have.
        let moving = 1 - self.support;
        let actual = rig.joint_positions()[self.feet[moving]];
        self.planted[moving] = if actual.distance(self.plan.foot_end) <= 10.0 * PHASE_TOLERANCE { self.plan.foot_end } else { actual };
        self.support = 1 - self.support;
        rig.clear_goals();
        rig.set_root(self.feet[self.support])?;
        self.phase = Phase::Standing;
        if self.pending > 0 {
            self.pending -= 1;
            self.start_step(rig, self.stride)
        } else if self.walking {
            self.start_step(rig, self.stride)
        } else if self.pending_turn.abs() > 1e-12 {
            self.start_step(rig, 0.0)
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests;
