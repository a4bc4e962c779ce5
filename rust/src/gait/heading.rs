//! Headings and the walk's easing. A heading θ (radians) is measured from +z towards +x:
//! direction d = (sin θ, 0, cos θ), lateral l = (cos θ, 0, −sin θ).

use glam::DVec3;
use std::f64::consts::PI;

/// The walking direction of heading `heading` (horizontal, unit).
pub fn direction(heading: f64) -> DVec3 {
    DVec3::new(heading.sin(), 0.0, heading.cos())
}

/// The lateral axis of heading `heading` (horizontal, unit, to the walker's left).
pub fn lateral(heading: f64) -> DVec3 {
    DVec3::new(heading.cos(), 0.0, -heading.sin())
}

/// Eases progress `t` (clamped to [0, 1]) so that goals start and stop without a jolt.
pub fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}
