//! `RawGait`: the walk for JavaScript (web/src/gait.ts wraps it). It drives a `RawRig` passed
//! to each call, so the rig stays one object with one API whether it walks or is dragged.
//! The walk's state is published into a reused f64 buffer read through a view.

use super::error::{to_js, InputError};
use super::layout::{gait_joints, gait_phase, gait_state as at, gait_support};
use super::rig::RawRig;
use crate::gait::{Gait, GaitDoc, GaitError, Phase};
use wasm_bindgen::prelude::*;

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
            return Err(to_js(InputError::OtherRig { expected: self.joint_count, got: n }));
        }
        Ok(())
    }

    fn then_publish(&mut self, rig: &RawRig, result: Result<(), GaitError>) -> Result<(), JsError> {
        self.publish(rig);
        result.map_err(to_js)
    }

    /// Writes the walk's state into the buffer JS reads, laid out as [`super::layout::gait_state`].
    fn publish(&mut self, rig: &RawRig) {
        let s = self.inner.state(&rig.inner);
        let phase = match s.phase {
            Phase::Standing => gait_phase::STANDING,
            Phase::Swing => gait_phase::SWING,
            Phase::Shift => gait_phase::SHIFT,
        };
        let support = if s.support == 0 { gait_support::LEFT } else { gait_support::RIGHT };
        let (l, _) = self.inner.rail(0);
        let (r, d) = self.inner.rail(1);
        let st = &mut self.state;
        st[at::PHASE] = f64::from(phase);
        st[at::PROGRESS] = s.phase_progress;
        st[at::HEADING] = s.heading;
        st[at::STEPS] = s.steps as f64;
        st[at::PENDING] = s.pending as f64;
        st[at::DROPPED] = s.dropped as f64;
        st[at::WALKING] = if s.walking { 1.0 } else { 0.0 };
        st[at::SUPPORT] = f64::from(support);
        st[at::MAX_DIP] = s.max_dip;
        st[at::MAX_RAIL_ERROR] = s.max_rail_error;
        for (offset, v) in [(at::HEAD, s.head), (at::RAIL_LEFT, l), (at::RAIL_RIGHT, r), (at::RAIL_DIRECTION, d)] {
            st[offset..offset + 3].copy_from_slice(&v.to_array());
        }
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
        let doc = GaitDoc::from_json(doc_json).map_err(to_js)?;
        let inner = Gait::new(&mut rig.inner, &doc).map_err(to_js)?;
        let mut gait = RawGait { inner, joint_count: rig.inner.skeleton().joint_count(), state: vec![0.0; at::LEN] };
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
        self.inner.set_stride(stride).map_err(to_js)
    }

    #[wasm_bindgen(getter)]
    pub fn stride(&self) -> f64 {
        self.inner.stride()
    }

    /// Duration of one step in seconds.
    #[wasm_bindgen(js_name = setStepSeconds)]
    pub fn set_step_seconds(&mut self, seconds: f64) -> Result<(), JsError> {
        self.inner.set_step_seconds(seconds).map_err(to_js)
    }

    /// The walk's joint indices, laid out as [`gait_joints`] (left foot, right foot, head).
    pub fn joints(&self) -> Vec<u32> {
        let (l, r, h) = self.inner.joints();
        let mut out = vec![0; gait_joints::LEN];
        out[gait_joints::LEFT_FOOT] = l as u32;
        out[gait_joints::RIGHT_FOOT] = r as u32;
        out[gait_joints::HEAD] = h as u32;
        out
    }
}

buffer_views!(RawGait {
    "Address of the state buffer (f64, laid out as `layout::gait_state`), refreshed by every call that moves the walk."
        => statePtr / stateLen: f64 = |s| s.state;
});
