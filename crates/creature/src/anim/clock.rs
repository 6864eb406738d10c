//! The gait clock, one phase of the tick: from the smoothed speed and turn rate it picks the
//! gait (Froude number, with hysteresis), blends the beats on a change, eases the frequency
//! and advances the phase. Input: the creature's [`GaitSet`], speed, turn, step. Output: the
//! phase and the beats the feet follow.

use super::gait::{self, Beat, Cycle, GaitSet};

/// The gait clock's state. Allocates only when made.
#[derive(Clone, Debug)]
pub struct Clock {
    /// Phase in `[0, 1)`.
    pub phase: f32,
    /// The current gait, an index into the set.
    pub gait: usize,
    /// Froude number of the last tick's speed.
    pub froude: f32,
    /// Cycles per second (eased towards the gait's).
    pub frequency: f32,
    /// How far the blend into the current gait has come, `[0, 1]`.
    blend: f32,
    /// Beats when the blend began, the current gait's at this speed, and their blend.
    from: Vec<Beat>,
    want: Vec<Beat>,
    beats: Vec<Beat>,
    /// The last cycle computed, for which gait, speed and turn.
    cache: Option<((usize, f32, f32), Cycle)>,
    /// Whether `beats` are the blend's end, `want` itself as the blend gives it: so while the
    /// cycle stays cached they stay as they are, and a steady tick skips the blend.
    settled: bool,
}

impl Clock {
    /// A clock at phase 0 in the set's first gait, standing.
    #[must_use]
    pub fn new(set: &GaitSet) -> Clock {
        let mut want = vec![Beat { phase: 0.0, duty: 0.5 }; set.feet.len()];
        set.beats(0, set.duty(0, 0.0), &mut want);
        Clock {
            phase: 0.0,
            gait: 0,
            froude: 0.0,
            frequency: 0.0,
            blend: 1.0,
            from: want.clone(),
            beats: want.clone(),
            want,
            cache: None,
            settled: false,
        }
    }

    /// Back to phase 0 in the first gait.
    pub fn reset(&mut self, set: &GaitSet) {
        set.beats(0, set.duty(0, 0.0), &mut self.want);
        self.from.copy_from_slice(&self.want);
        self.beats.copy_from_slice(&self.want);
        self.phase = 0.0;
        self.gait = 0;
        self.blend = 1.0;
        self.froude = 0.0;
        self.frequency = 0.0;
        self.cache = None;
        self.settled = false;
    }

    /// The beats (per leg foot) the feet follow now, blends included.
    #[must_use]
    pub fn beats(&self) -> &[Beat] {
        &self.beats
    }

    /// Whether a blend into the current gait is under way.
    #[must_use]
    pub fn blending(&self) -> bool {
        self.blend < 1.0
    }

    /// One tick of `dt` seconds at `speed` (m/s) and `turn` (rad/s); `follow` is the
    /// frequency's easing factor for this step. A change of gait blends phases and duties
    /// over two cycles (smoothstep).
    pub fn advance(&mut self, set: &GaitSet, speed: f32, turn: f32, dt: f32, follow: f32) {
        if set.is_empty() {
            return;
        }
        let fr = gait::froude(speed, set.hip_height);
        let g = set.pick(self.gait, fr);
        if g != self.gait {
            self.from.copy_from_slice(&self.beats);
            self.blend = 0.0;
            self.gait = g;
        }
        // The cycle is a few powers and logarithms: recomputed only when the gait, speed or
        // turn changed since the last tick.
        let key = (g, speed, turn);
        let (cycle, cached) = match self.cache {
            Some((k, c)) if k == key => (c, true),
            _ => {
                let c = set.cycle_in(g, speed, turn);
                self.cache = Some((key, c));
                (c, false)
            }
        };
        self.blend = (self.blend + 0.5 * cycle.frequency * dt).min(1.0);
        let b = self.blend * self.blend * (3.0 - 2.0 * self.blend);
        // The same gait and cycle (so the same `want`, and `from` unchanged) blended all the
        // way again would give the same beats.
        if !(cached && self.settled && b == 1.0) {
            set.beats(g, cycle.duty, &mut self.want);
            gait::blend(&self.from, &self.want, b, &mut self.beats);
            self.settled = b == 1.0;
        }
        // The frequency eases to the gait's (a change of gait changes it by a step).
        if self.frequency == 0.0 {
            self.frequency = cycle.frequency;
        }
        self.frequency += (cycle.frequency - self.frequency) * follow;
        self.phase = gait::fract(self.phase + self.frequency * dt);
        self.froude = fr;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::gait::{GaitChoice, GaitName, LegLayout, wrap};
    use glam::{Vec2, Vec3};

    fn quadruped() -> GaitSet {
        let legs: Vec<LegLayout> = (0..4)
            .map(|i| LegLayout {
                pair: i / 2,
                left: i % 2 == 0,
                step: 0.3,
                length: 0.55,
                hip_to_foot: Vec3::new(0.0, -0.5, 0.0),
                drop: 0.0,
                foot: Vec2::new(if i % 2 == 0 { 0.2 } else { -0.2 }, if i < 2 { 0.4 } else { -0.4 }),
                hip_height: 0.5,
                reach: (0.0, 0.0),
                width: 0.0,
                inward: f32::INFINITY,
            })
            .collect();
        GaitSet::for_legs(&legs, GaitChoice { hop: 0.9, bound: 0.2, lead: 0.2 })
    }

    #[test]
    fn speeding_up_walks_then_trots_with_beats_that_never_jump() {
        let set = quadruped();
        let mut clock = Clock::new(&set);
        let dt = 1.0 / 60.0;
        let mut last = clock.beats().to_vec();
        let mut seen = Vec::new();
        let mut speed = 0.0f32;
        for _ in 0..600 {
            speed = (speed + 0.005).min(2.0);
            clock.advance(&set, speed, 0.0, dt, 0.2);
            assert!((0.0..1.0).contains(&clock.phase));
            for (b, l) in clock.beats().iter().zip(&last) {
                assert!(wrap(b.phase - l.phase).abs() < 0.02, "a phase jumped");
                assert!((b.duty - l.duty).abs() < 0.02, "a duty jumped");
            }
            last = clock.beats().to_vec();
            let name = set.gaits[clock.gait].name;
            if seen.last() != Some(&name) {
                seen.push(name);
            }
        }
        assert_eq!(seen, [GaitName::LateralWalk, GaitName::Trot]);
        assert!(!clock.blending(), "the blend ends");
        let trot = &set.gaits[1].phases;
        for (b, p) in clock.beats().iter().zip(trot) {
            assert!(wrap(b.phase - p).abs() < 1e-4, "settled on the trot's phases");
        }
        // Reset: back to the walk at phase 0.
        clock.reset(&set);
        assert_eq!((clock.phase, clock.gait), (0.0, 0));
    }
}
