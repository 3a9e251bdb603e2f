//! Angles on the circle: the shorter-way difference of two angles, and an
//! angle wrapped into one turn. On nothing else of the crate, so that the
//! scene (which validates angles) and the kinematics (which turns them into
//! arms) can both use them.

/// The smallest signed difference `b − a` of two angles, in `(−π, π]`.
pub fn angle_difference(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (b - a).rem_euclid(tau);
    if d > std::f64::consts::PI { d - tau } else { d }
}

/// `x` wrapped into `[-π, π)`.
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if (-PI..PI).contains(&x) {
        x
    } else if (PI..3.0 * PI).contains(&x) {
        x - TAU
    } else if (-3.0 * PI..-PI).contains(&x) {
        x + TAU
    } else {
        (x + PI).rem_euclid(TAU) - PI
    }
}
