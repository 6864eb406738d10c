//! Damped chains, in the spirit of Unity Animation Rigging's Damped Transform: each bone's
//! world rotation follows the rotation its parent would give it, with exponential damping.
//! Bones keep their rest offsets from their parents, so a chain never stretches, however fast
//! it moves; the damping factor depends on the time step, so the motion is frame-rate
//! independent.

use glam::Quat;

/// Fraction of the way to the target to move in `dt` seconds with time constant `tau`:
/// `1 - e^(-dt/tau)`. Two steps of `dt` equal one step of `2·dt`.
#[must_use]
pub fn follow_factor(dt: f32, tau: f32) -> f32 {
    if tau <= 0.0 { 1.0 } else { 1.0 - (-dt / tau).exp() }
}

/// One damped bone's world rotation, moved towards `target` (the rotation it would have if
/// it were rigid), but never more than `max_lag` radians behind it.
#[must_use]
pub fn follow(state: Quat, target: Quat, dt: f32, tau: f32, max_lag: f32) -> Quat {
    follow_by(state, target, follow_factor(dt, tau), max_lag)
}

/// [`follow`] with the factor precomputed (`follow_factor(dt, tau)`), for fixed steps.
#[must_use]
pub fn follow_by(state: Quat, target: Quat, factor: f32, max_lag: f32) -> Quat {
    let mut s = state;
    if s.dot(target) < 0.0 {
        s = -s;
    }
    let next = s.slerp(target, factor).normalize();
    let lag = next.angle_between(target);
    if lag > max_lag && lag > 0.0 { target.slerp(next, max_lag / lag).normalize() } else { next }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn converges_to_the_target() {
        let target = Quat::from_rotation_y(1.0);
        let mut q = Quat::IDENTITY;
        for _ in 0..600 {
            q = follow(q, target, 1.0 / 60.0, 0.1, 10.0);
        }
        assert!(q.angle_between(target) < 1e-3);
    }

    #[test]
    fn frame_rate_independent() {
        let target = Quat::from_rotation_x(0.8);
        let mut a = Quat::IDENTITY;
        for _ in 0..30 {
            a = follow(a, target, 1.0 / 30.0, 0.2, 10.0);
        }
        let mut b = Quat::IDENTITY;
        for _ in 0..144 {
            b = follow(b, target, 1.0 / 144.0, 0.2, 10.0);
        }
        assert!(a.angle_between(b) < 2e-3, "{}", a.angle_between(b));
    }

    #[test]
    fn lag_is_bounded_and_lengths_are_kept() {
        let target = Quat::from_rotation_z(2.0);
        let q = follow(Quat::IDENTITY, target, 1.0 / 60.0, 5.0, 0.3);
        assert!(q.angle_between(target) <= 0.3 + 1e-4);
        // A bone's offset from its parent is rotated, never scaled.
        let offset = Vec3::new(0.0, 0.0, 0.4);
        assert!(((q * offset).length() - 0.4).abs() < 1e-6);
    }
}
