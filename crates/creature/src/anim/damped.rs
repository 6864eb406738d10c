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
    Follow::with_factor(factor, max_lag).step(state, target)
}

/// `cos Ω` of the half-angle (3°) under which [`Follow::step`] interpolates linearly.
const NLERP_COS: f32 = 0.998_63;

/// One damped bone's fixed step: its follow factor and lag cap, with the one cosine that
/// tells, from a dot product, whether the cap holds it this step (so that the usual step is a
/// single slerp).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Follow {
    /// Fraction of the way to the target moved each step.
    pub factor: f32,
    /// The most the bone trails, radians.
    pub max_lag: f32,
    /// `cos Ω` of the half-angle `Ω` apart beyond which a step of `factor` leaves more than
    /// `max_lag` (the lag after a slerp is `2·(1 − factor)·Ω`); -1 where it never does.
    cos_cap: f32,
}

impl Follow {
    /// A step of `dt` seconds with time constant `tau`, at most `max_lag` radians behind.
    #[must_use]
    pub fn new(dt: f32, tau: f32, max_lag: f32) -> Follow {
        Follow::with_factor(follow_factor(dt, tau), max_lag)
    }

    /// A step moving `factor` of the way, at most `max_lag` radians behind.
    #[must_use]
    pub fn with_factor(factor: f32, max_lag: f32) -> Follow {
        let max_lag = max_lag.max(0.0);
        let beyond = if factor < 1.0 { 0.5 * max_lag / (1.0 - factor) } else { f32::INFINITY };
        let cos_cap = if beyond < std::f32::consts::FRAC_PI_2 { beyond.cos() } else { -1.0 };
        Follow { factor, max_lag, cos_cap }
    }

    /// The bone's world rotation `state` moved towards `target` (the rotation it would have
    /// if it were rigid): a slerp of `factor` of the way, then, where that leaves it more
    /// than `max_lag` behind, pulled up to `max_lag` behind.
    #[must_use]
    pub fn step(&self, state: Quat, target: Quat) -> Quat {
        let mut s = state;
        let mut d = s.dot(target);
        if d < 0.0 {
            s = -s;
            d = -d;
        }
        if d >= self.cos_cap {
            // Under 6° apart a normalised lerp is the slerp to within 1e-5 rad (the step's
            // angle differs by about f·(1 − f)·Ω³/3), with no trigonometry.
            if d > NLERP_COS {
                return (s + (target - s) * self.factor).normalize();
            }
            return s.slerp(target, self.factor).normalize();
        }
        // Held by the cap: `max_lag / 2` of the half-angle `Ω` is left, so the result is
        // slerp(s, target, 1 − left/Ω) = (sin(left)·s + sin(Ω − left)·target) / sin Ω.
        let left = 0.5 * self.max_lag;
        let sin_omega = (1.0 - d * d).sqrt();
        let (sl, cl) = left.sin_cos();
        (s * sl + target * (sin_omega * cl - d * sl)).normalize()
    }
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

    /// The reference: a slerp, then pulled back to `max_lag` behind the target.
    fn reference(state: Quat, target: Quat, factor: f32, max_lag: f32) -> Quat {
        let s = if state.dot(target) < 0.0 { -state } else { state };
        let next = s.slerp(target, factor).normalize();
        let lag = next.angle_between(target);
        if lag > max_lag { target.slerp(next, max_lag / lag).normalize() } else { next }
    }

    #[test]
    fn matches_a_slerp_pulled_back_to_the_lag() {
        let mut worst = 0.0f32;
        for k in 0..2000 {
            let x = k as f32;
            let axis = Vec3::new((0.37 * x).sin(), (0.71 * x).cos(), (1.3 * x).sin() + 0.2).normalize();
            let state = Quat::from_axis_angle(axis, 3.0 * (0.13 * x).sin());
            let apart = [1e-4, 0.01, 0.1, 0.5, 1.0, 2.5, 3.1][k % 7];
            let target = Quat::from_axis_angle(Vec3::new(0.3, 1.0, -0.2).normalize(), apart) * state;
            let target = if k % 3 == 0 { -target } else { target };
            let (factor, max_lag) = ([0.02, 0.1, 0.5, 0.9][k % 4], [0.05, 0.5, 0.6, 10.0][(k / 4) % 4]);
            let a = follow_by(state, target, factor, max_lag);
            let b = reference(state, target, factor, max_lag);
            assert!(a.is_normalized());
            // Component-wise (an angle from an arc cosine is too coarse near zero).
            let d = (a - b).length().min((a + b).length());
            worst = worst.max(d);
        }
        assert!(worst < 1e-5, "{worst}");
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
