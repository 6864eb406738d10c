//! Foot stepping for walkers (thesis 4.3.3): when a foot is farther than a threshold from its
//! rest point and the feet it waits on are planted, it steps to a point ahead of the body by
//! the step size. Step progress follows how close the body is to the new foot position while
//! it moves, and a steady per-tick increment while it stands, so no foot is left hanging; the
//! foot lifts on a sine arc.

use glam::Vec3;

/// Per-second progress of a step while the body stands still (a step takes 0.25 s).
pub const STATIONARY_RATE: f32 = 4.0;

/// One foot's stepping state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// Where the foot is planted (or was, when the step began).
    pub planted: Vec3,
    /// Where the current step goes.
    pub target: Vec3,
    /// Progress of the current step in `[0, 1]`.
    pub progress: f32,
    /// Whether the foot is in the air.
    pub stepping: bool,
    /// Body position (ground projection of the hip) when the step began.
    pub body_start: Vec3,
}

impl Foot {
    /// A foot planted at `at`.
    #[must_use]
    pub fn planted_at(at: Vec3) -> Foot {
        Foot { planted: at, target: at, progress: 0.0, stepping: false, body_start: at }
    }

    /// Where the foot is now: on the ground when planted, on a sine arc `lift` high while
    /// stepping.
    #[must_use]
    pub fn position(&self, lift: f32) -> Vec3 {
        if self.stepping {
            let t = self.progress;
            self.planted.lerp(self.target, t) + Vec3::Y * (lift * (std::f32::consts::PI * t).sin())
        } else {
            self.planted
        }
    }

    /// Begins a step to `target` with the body at `body`.
    pub fn start(&mut self, target: Vec3, body: Vec3) {
        self.target = target;
        self.progress = 0.0;
        self.stepping = true;
        self.body_start = body;
    }

    /// Advances a step by `dt`: by the body's approach to the target while `moving` (but at
    /// least `min_rate` per second, so a swing never outlasts the partner's stance), by
    /// [`STATIONARY_RATE`] while standing. Lands the foot when progress reaches 1.
    pub fn advance(&mut self, body: Vec3, moving: bool, min_rate: f32, dt: f32) {
        if !self.stepping {
            return;
        }
        let flat = |v: Vec3| v.with_y(0.0);
        let p = if moving {
            let total = flat(self.target - self.body_start).length().max(1e-6);
            let left = flat(self.target - body).length();
            (1.0 - left / total).max(self.progress + min_rate * dt)
        } else {
            self.progress + STATIONARY_RATE * dt
        };
        self.progress = p.clamp(self.progress, 1.0);
        if self.progress >= 1.0 {
            self.planted = self.target;
            self.stepping = false;
            self.progress = 0.0;
        }
    }
}

/// Which feet a foot waits on before it may step: its partner across the body always; for a
/// left foot behind another pair of similar size (scales within 80%), the left foot in front
/// instead of its partner's opposite — which turns a row of pairs into a diagonal gait.
#[must_use]
pub fn waits_on(pair: usize, left: bool, lengths: &[f32]) -> (usize, Option<usize>) {
    // Feet are indexed 2·pair (left) and 2·pair + 1 (right).
    let partner = if left { 2 * pair + 1 } else { 2 * pair };
    let diagonal = (left && pair > 0 && {
        let (a, b) = (lengths[pair], lengths[pair - 1]);
        a.min(b) >= 0.8 * a.max(b)
    })
    .then(|| 2 * (pair - 1));
    (partner, diagonal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_rule_and_diagonal_override() {
        assert_eq!(waits_on(0, true, &[1.0, 1.0]), (1, None));
        assert_eq!(waits_on(0, false, &[1.0, 1.0]), (0, None));
        // Similar sizes: the hind left waits on the fore left as well as on its partner.
        assert_eq!(waits_on(1, true, &[1.0, 0.9]), (3, Some(0)));
        // Very different sizes: no diagonal link.
        assert_eq!(waits_on(1, true, &[1.0, 0.5]), (3, None));
        assert_eq!(waits_on(1, false, &[1.0, 0.9]), (2, None));
    }

    #[test]
    fn stationary_steps_complete_and_moving_steps_follow_the_body() {
        let mut f = Foot::planted_at(Vec3::ZERO);
        f.start(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO);
        let mut ticks = 0;
        while f.stepping {
            f.advance(Vec3::ZERO, false, 0.0, 1.0 / 60.0);
            ticks += 1;
            assert!(ticks < 100, "a standing body's step must finish");
        }
        assert_eq!(f.planted, Vec3::new(0.0, 0.0, 1.0));

        let mut f = Foot::planted_at(Vec3::ZERO);
        f.start(Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -1.0));
        f.advance(Vec3::new(0.0, 0.0, 0.0), true, 0.0, 1.0 / 60.0);
        assert!((f.progress - 0.5).abs() < 1e-5, "halfway there: {}", f.progress);
        assert!(f.position(0.2).y > 0.19, "lifted at mid-step");
    }
}
