//! `RawGait`: the walk for JavaScript (web/src/gait.ts wraps it). It drives a `RawRig` passed
//! to each call, so the rig stays one object with one API whether it walks or is dragged.
//! The walk's state is published into a reused f64 buffer read through a view.

use super::rig::RawRig;
use crate::gait::{Gait, GaitDoc, GaitError, Phase};
use wasm_bindgen::prelude::*;

fn js(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// Layout of the state buffer (f64 each), mirrored by web/src/gait.ts.
pub const STATE_LEN: usize = 22;

/// The walk of a biped over a rig.
#[wasm_bindgen]
pub struct RawGait {
    inner: Gait,
    joint_count: usize,
    state: Vec<f64>,
}

impl RawGait {
    fn check_rig(&self, rig: &RawRig) -> Result<(), JsError> {
        let n = rig.inner.skeleton().joint_count();
        if n != self.joint_count {
            return Err(js(format!("this gait was built for a rig of {} joints, not {n}", self.joint_count)));
        }
        Ok(())
    }

    fn then_publish(&mut self, rig: &RawRig, result: Result<(), GaitError>) -> Result<(), JsError> {
        self.publish(rig);
        result.map_err(js)
    }

    fn publish(&mut self, rig: &RawRig) {
        let s = self.inner.state(&rig.inner);
        let phase = match s.phase {
            Phase::Standing => 0.0,
            Phase::Swing => 1.0,
            Phase::Shift => 2.0,
        };
        let (l, _) = self.inner.rail(0);
        let (r, d) = self.inner.rail(1);
        let values = [
            phase, s.phase_progress, s.heading, s.steps as f64, s.pending as f64, s.dropped as f64,
            if s.walking { 1.0 } else { 0.0 }, s.support as f64, s.head.x, s.head.y, s.head.z,
            s.max_dip, s.max_rail_error, l.x, l.y, l.z, r.x, r.y, r.z, d.x, d.y, d.z,
        ];
        self.state.copy_from_slice(&values);
    }
}

#[wasm_bindgen]
impl RawGait {
    /// The walk of `rig` from the `gait` part of a character file (JSON); the rig must stand
    /// in its rest pose. Makes the left foot the rig's root.
    ///
    /// # Errors
    /// A message for bad JSON, unknown joints or numbers out of range.
    #[wasm_bindgen(constructor)]
    pub fn new(rig: &mut RawRig, doc_json: &str) -> Result<RawGait, JsError> {
        let doc = GaitDoc::from_json(doc_json).map_err(js)?;
        let inner = Gait::new(&mut rig.inner, &doc).map_err(js)?;
        let mut gait = RawGait { inner, joint_count: rig.inner.skeleton().joint_count(), state: vec![0.0; STATE_LEN] };
        gait.publish(rig);
        Ok(gait)
    }

    /// One step: starts now when standing, else queued (at most one waits).
    pub fn walk(&mut self, rig: &mut RawRig) -> Result<(), JsError> {
        self.check_rig(rig)?;
        let r = self.inner.walk(&mut rig.inner);
        self.then_publish(rig, r)
    }

    /// Continuous walking on or off.
    #[wasm_bindgen(js_name = setWalking)]
    pub fn set_walking(&mut self, rig: &mut RawRig, on: bool) -> Result<(), JsError> {
        self.check_rig(rig)?;
        let r = self.inner.set_walking(&mut rig.inner, on);
        self.then_publish(rig, r)
    }

    /// Turns the heading by `angle` radians (positive: to the walker's left).
    pub fn turn(&mut self, rig: &mut RawRig, angle: f64) -> Result<(), JsError> {
        self.check_rig(rig)?;
        let r = self.inner.turn(&mut rig.inner, angle);
        self.then_publish(rig, r)
    }

    /// Advances the walk by `dt` seconds and solves the rig (one call per frame).
    pub fn tick(&mut self, rig: &mut RawRig, dt: f64) -> Result<(), JsError> {
        self.check_rig(rig)?;
        let r = self.inner.tick(&mut rig.inner, dt);
        self.then_publish(rig, r)
    }

    /// Runs the current and queued steps to their end at once.
    pub fn finish(&mut self, rig: &mut RawRig) -> Result<(), JsError> {
        self.check_rig(rig)?;
        let r = self.inner.finish(&mut rig.inner);
        self.then_publish(rig, r)
    }

    /// Stride in metres (from the next step on).
    #[wasm_bindgen(js_name = setStride)]
    pub fn set_stride(&mut self, stride: f64) -> Result<(), JsError> {
        self.inner.set_stride(stride).map_err(js)
    }

    #[wasm_bindgen(getter)]
    pub fn stride(&self) -> f64 {
        self.inner.stride()
    }

    /// Duration of one step in seconds.
    #[wasm_bindgen(js_name = setStepSeconds)]
    pub fn set_step_seconds(&mut self, seconds: f64) -> Result<(), JsError> {
        self.inner.set_step_seconds(seconds).map_err(js)
    }

    /// Indices of the left foot, right foot and head joints.
    pub fn joints(&self) -> Vec<u32> {
        let (l, r, h) = self.inner.joints();
        vec![l as u32, r as u32, h as u32]
    }
}

buffer_views!(RawGait {
    "Address of the state buffer (f64 × [`STATE_LEN`]), refreshed by every call that moves the walk."
        => statePtr / stateLen: f64 = |s| s.state;
});
