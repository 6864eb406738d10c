//! Swimming by the numbers: a travelling body wave from head to tail, its frequency and
//! amplitude set from speed and size so that the creature cruises at a Strouhal number
//! `St = f·A/U` of 0.2–0.4 (Taylor, Nudds & Thomas 2003, Nature 425: 707–711).
//!
//! The wave is the lateral displacement `y(s, t) = a·E(s/L)·sin 2π(φ(t) − s/λ)` of the body
//! line, `s` the distance from the head, `L` the body length, `a` half the tail tip's
//! peak-to-peak excursion, `E` an envelope that is 1 at the tail, `λ` the wavelength and
//! `φ` the stroke phase (cycles, integrated from the frequency so that a change of speed
//! does not jump). Each spine bone points along the wave's slope at its middle; the head's
//! joint moves sideways by the wave at the head. Three modes, picked from the body's shape
//! by [`SwimRig::mode_for`]:
//!
//! | mode | envelope `E(x)` | `λ` | bodies |
//! |---|---|---|---|
//! | anguilliform | `e^{x − 1}` (most of the body undulates) | 0.8 L | the slenderest |
//! | carangiform | `(0.02 − 0.0825x + 0.1625x²) / 0.1` (the rear third; Videler & Hess 1984, mackerel, as fitted by Borazjani & Sotiropoulos 2008) | 0.95 L | the deepest, or fan-tailed |
//! | thunniform | `0.05 + 0.95x⁴` (the tail) | 1.0 L | stiff: a forked tail, neither deep nor slender |
//!
//! At cruise the tail tip swings `A = 0.2 L` peak to peak (fish: about 0.2 L, Bainbridge
//! 1958). The slip `U/V` (swimming speed over wave speed `V = f·λ`) of 0.7 then fixes the
//! cruise Strouhal number, `St = A/(slip·λ)`: 0.36, 0.30 and 0.27 for the three modes, and
//! the cruise frequency `f = St·U/A`. Away from cruise (`u = U/U_c`) the frequency follows
//! speed, `f = f_c·(0.35 + 0.65u)` (faster swimming beats faster, as in Bainbridge's
//! `U/L ≈ (3f − 4)/4`), and the amplitude `A = A_c·u/(0.35 + 0.65u)` (at most 1.15 `A_c`)
//! keeps St near its cruise value. Hovering keeps a slow wave of 12% of the cruise amplitude
//! at 35% of the cruise frequency while the pectoral fins scull. A jump in the asked speed
//! (a fast start) raises frequency and amplitude for as long as the speed lags it. Turning
//! bends the body into a C (constant curvature, the path's own curvature `ω/U` over the body,
//! at most 1 radian end to end) that eases in and out; the body banks into the turn by a third
//! of the coordinated bank `atan(U·ω/g)`.

use std::f32::consts::TAU;

/// Standard gravity, m/s².
pub const G: f32 = 9.81;

/// Slip `U/V` at cruise: swimming speed over body-wave speed.
pub const SLIP: f32 = 0.7;

/// Tail tip's peak-to-peak excursion at cruise, in body lengths.
pub const TAIL_AMPLITUDE: f32 = 0.2;

/// How the body undulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwimMode {
    /// Most of the body undulates (eels): long, thin bodies.
    Anguilliform,
    /// The rear third undulates (mackerel): deep bodies.
    Carangiform,
    /// Only the tail undulates (tuna): stiff bodies.
    Thunniform,
}

impl SwimMode {
    /// The envelope `E(x)` at `x = s/L` (1 at the tail) and its derivative `dE/dx`.
    #[must_use]
    pub fn envelope(self, x: f32) -> (f32, f32) {
        match self {
            SwimMode::Anguilliform => {
                let e = (x - 1.0).exp();
                (e, e)
            }
            SwimMode::Carangiform => ((0.02 - 0.0825 * x + 0.1625 * x * x) / 0.1, (-0.0825 + 0.325 * x) / 0.1),
            SwimMode::Thunniform => (0.05 + 0.95 * x.powi(4), 3.8 * x.powi(3)),
        }
    }

    /// Wavelength of the body wave, body lengths.
    #[must_use]
    pub fn wavelength(self) -> f32 {
        match self {
            SwimMode::Anguilliform => 0.8,
            SwimMode::Carangiform => 0.95,
            SwimMode::Thunniform => 1.0,
        }
    }

    /// The Strouhal number at cruise: `A / (slip · λ)`.
    #[must_use]
    pub fn cruise_strouhal(self) -> f32 {
        TAIL_AMPLITUDE * self.tail_scale() / (SLIP * self.wavelength())
    }

    /// Thunniform swimmers swing their tail a little less (0.18 L).
    fn tail_scale(self) -> f32 {
        if self == SwimMode::Thunniform { 0.9 } else { 1.0 }
    }
}

/// One spine bone's share of the wave, computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Middle of the bone, distance from the head over the body length.
    pub mid: f32,
    /// Envelope and its slope (per body length) at the middle.
    pub env: f32,
    /// `dE/dx` at the middle.
    pub env_slope: f32,
    /// The spine's length from its first joint to the bone's middle, over the spine's
    /// length (for the C bend).
    pub along: f32,
    /// The wave's phase lag at the middle, radians: `2π·s/λ`.
    pub lag: f32,
}

/// What a swimmer's tick needs, computed once from the creature by [`SwimRig::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct SwimRig {
    /// The body's wave mode.
    pub mode: SwimMode,
    /// Body length `L`, metres.
    pub length: f32,
    /// Cruise speed `U_c`, m/s.
    pub cruise_speed: f32,
    /// Cruise frequency `f_c = St·U_c/A_c`, Hz.
    pub cruise_freq: f32,
    /// Tail tip's peak-to-peak excursion at cruise, metres.
    pub cruise_amp: f32,
    /// Wavelength, metres.
    pub wavelength: f32,
    /// The head joint's place (distance from the head over `L`) and its envelope.
    pub head: (f32, f32),
    /// Spine bones, head to tail.
    pub segments: Vec<Segment>,
    /// Scales the wave so that the tail's end, carried by the chain of rigid bones, swings
    /// the amplitude asked (the bones' chords fall a little short of the smooth wave).
    pub gain: f32,
}

impl SwimRig {
    /// The mode for a body of `length` over `depth` (its fineness ratio; the generator's
    /// bodies span 1.5–4.7, median 2.3, stubbier than real fish: eels 15 and more, tuna
    /// about 4, deep-bodied fish 2–3): the slenderest (above 3, about a tenth of them)
    /// undulate like eels; the deepest (below 2) are carangiform; between, a forked tail
    /// makes a stiff thunniform swimmer and a fan a carangiform one.
    #[must_use]
    pub fn mode_for(length: f32, depth: f32, forked_tail: bool) -> SwimMode {
        if length > 3.0 * depth {
            SwimMode::Anguilliform
        } else if forked_tail && length >= 2.0 * depth {
            SwimMode::Thunniform
        } else {
            SwimMode::Carangiform
        }
    }

    /// A rig for a body of `length` L swimming at `cruise_speed`, whose spine joints (head to
    /// tail, then the end of the last bone) lie at `stations` metres from the head.
    ///
    /// # Panics
    /// If fewer than two stations are given.
    #[must_use]
    pub fn new(mode: SwimMode, length: f32, cruise_speed: f32, stations: &[f32]) -> SwimRig {
        assert!(stations.len() >= 2, "a spine has at least one bone");
        let length = length.max(1e-4);
        let cruise_amp = TAIL_AMPLITUDE * mode.tail_scale() * length;
        let cruise_speed = cruise_speed.max(1e-3);
        let cruise_freq = mode.cruise_strouhal() * cruise_speed / cruise_amp;
        let span = (stations[stations.len() - 1] - stations[0]).max(1e-6);
        let segments = stations
            .windows(2)
            .map(|w| {
                let mid = 0.5 * (w[0] + w[1]) / length;
                let (env, env_slope) = mode.envelope(mid);
                let along = (0.5 * (w[0] + w[1]) - stations[0]) / span;
                let lag = TAU * mid / mode.wavelength();
                Segment { mid, env, env_slope, along, lag }
            })
            .collect();
        let x0 = stations[0] / length;
        let mut rig = SwimRig {
            mode,
            length,
            cruise_speed,
            cruise_freq,
            cruise_amp,
            wavelength: mode.wavelength() * length,
            head: (x0, mode.envelope(x0).0),
            segments,
            gain: 1.0,
        };
        // Two rounds of fitting the gain to the tail end's swing at cruise, over one stroke.
        let bones: Vec<f32> = stations.windows(2).map(|w| w[1] - w[0]).collect();
        let beyond = (length - stations[stations.len() - 1]).max(0.0);
        let mut angles = vec![0.0; bones.len()];
        for _ in 0..2 {
            let mut state = SwimState::default();
            let samples = 48;
            let dt = 1.0 / (cruise_freq * samples as f32);
            let (mut lo, mut hi) = (f32::MAX, f32::MIN);
            for _ in 0..samples {
                let out = tick(&rig, &mut state, cruise_speed, cruise_speed, 0.0, dt, &mut angles, &mut []);
                let (mut x, mut yaw) = (out.head_offset, 0.0f32);
                for (l, a) in bones.iter().zip(&angles) {
                    yaw += a;
                    x -= l * yaw.sin();
                }
                x -= beyond * yaw.sin();
                (lo, hi) = (lo.min(x), hi.max(x));
            }
            if hi > lo {
                rig.gain *= (cruise_amp / (hi - lo)).clamp(0.5, 2.0);
            }
        }
        rig
    }

    /// Frequency (Hz) and tail tip amplitude (peak to peak, metres) at `speed`, without the
    /// fast start.
    #[must_use]
    pub fn stroke(&self, speed: f32) -> (f32, f32) {
        let u = (speed / self.cruise_speed).max(0.0);
        let k = 0.35 + 0.65 * u;
        (self.cruise_freq * k, self.cruise_amp * (u / k).clamp(0.12, 1.15))
    }
}

/// A swimmer's state between ticks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwimState {
    /// Stroke phase, cycles in `[0, 1)`.
    pub phase: f32,
    /// The C bend, radians end to end (positive bends the tail to the left).
    pub bend: f32,
    /// The fast start's strength, 0 to 1.
    pub burst: f32,
    /// Bank, radians (positive rolls the left side up).
    pub bank: f32,
    /// The time step the follow factors were computed for, and the factors: the fast
    /// start's rise and fall, the C bend, the bank.
    pub factors: (f32, [f32; 4]),
}

/// One tick's swimming motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwimOut {
    /// Sideways offset of the head joint, metres (`+x`, left).
    pub head_offset: f32,
    /// Pectoral sculling: flap (about the body's long axis) and feather (about the vertical),
    /// radians, for the left fin; the right mirrors it. Both swing to one side of the rest
    /// pose only, outward and forward: fins at rest lie close to the flank, and sculling about
    /// the rest swung them into it (2% of swimmers' `idle` clips).
    pub scull: (f32, f32),
    /// Bank about the heading, radians (positive rolls the left side up).
    pub bank: f32,
    /// Pitch, radians (positive nose down).
    pub pitch: f32,
    /// The stroke's period, seconds: the motion repeats after it under a steady control.
    pub period: f32,
    /// Frequency, Hz.
    pub freq: f32,
    /// Tail tip amplitude, peak to peak, metres.
    pub amp: f32,
}

/// `atan(x)`: a degree-9 odd polynomial within 2e-5 radians for `|x| ≤ 1` (Abramowitz &
/// Stegun 4.4.49's form; the body wave's slopes stay under 1), the library's beyond.
#[inline]
fn atan(x: f32) -> f32 {
    if x.abs() > 1.0 {
        return x.atan();
    }
    let x2 = x * x;
    x * (0.999_866 + x2 * (-0.330_299_5 + x2 * (0.180_141 + x2 * (-0.085_133 + x2 * 0.020_835_1))))
}

/// Follow factor of a first-order lag of `tau` seconds over `dt`.
fn follow(dt: f32, tau: f32) -> f32 {
    1.0 - (-dt / tau).exp()
}

/// One tick of `dt` seconds at `speed` (m/s, the smoothed speed), asked for `want` (m/s),
/// turning at `turn` rad/s: advances `state` and writes each spine joint's local yaw into
/// `angles` (one per segment; rotation about `+y`, positive turns the bone's tail end to the
/// right) and, into `headings` (where it has room), each bone's heading relative to the root
/// (the sum of the yaws up to it).
#[allow(clippy::too_many_arguments)]
pub fn tick(
    rig: &SwimRig,
    state: &mut SwimState,
    speed: f32,
    want: f32,
    turn: f32,
    dt: f32,
    angles: &mut [f32],
    headings: &mut [f32],
) -> SwimOut {
    let (f0, a0) = rig.stroke(speed);
    // A fast start: while the speed lags what is asked by more than a fifth of cruise, beat
    // up to 60% faster and 30% wider.
    if state.factors.0 != dt {
        state.factors = (dt, [follow(dt, 0.05), follow(dt, 0.3), follow(dt, 0.2), follow(dt, 0.25)]);
    }
    let [f_rise, f_fall, f_bend, f_bank] = state.factors.1;
    let lag = ((want - speed) / rig.cruise_speed - 0.2).clamp(0.0, 1.0);
    state.burst += (lag - state.burst) * if lag > state.burst { f_rise } else { f_fall };
    let freq = f0 * (1.0 + 0.6 * state.burst);
    let amp = (a0 * (1.0 + 0.3 * state.burst)).min(1.15 * rig.cruise_amp);
    state.phase = super::gait::fract(state.phase + freq * dt);
    // The C bend: the path's curvature over the body (speed at least a third of cruise), eased.
    let u = speed.max(rig.cruise_speed / 3.0);
    let want_bend = (turn * rig.length / u).clamp(-1.0, 1.0);
    state.bend += (want_bend - state.bend) * f_bend;
    let want_bank = if turn == 0.0 { 0.0 } else { -(speed * turn / G).atan() / 3.0 };
    state.bank += (want_bank - state.bank) * f_bank;

    let a = 0.5 * amp * rig.gain;
    let k = TAU / rig.wavelength;
    let theta0 = TAU * state.phase;
    let (a_s, a_c) = (a / rig.length, a * k);
    let mut prev = 0.0f32;
    for (i, (seg, out)) in rig.segments.iter().zip(angles.iter_mut()).enumerate() {
        let (s, c) = (theta0 - seg.lag).sin_cos();
        // dy/ds = a·(E'(x)/L·sin θ − E(x)·k·cos θ).
        let slope = a_s * seg.env_slope * s - a_c * seg.env * c;
        // World heading of the bone (relative to the root): along the wave, and around the C.
        let yaw = -atan(slope) - state.bend * seg.along;
        *out = yaw - prev;
        prev = yaw;
        if let Some(h) = headings.get_mut(i) {
            *h = yaw;
        }
    }
    let hover = (1.0 - speed / rig.cruise_speed).clamp(0.0, 1.0);
    let (ss, sc) = theta0.sin_cos();
    let scull_amp = 0.08 + 0.27 * hover;
    SwimOut {
        head_offset: a * rig.head.1 * (theta0 - k * rig.head.0 * rig.length).sin(),
        scull: (scull_amp * (1.0 + ss), scull_amp * (1.0 + sc)),
        bank: state.bank,
        pitch: 0.0,
        period: 1.0 / freq.max(1e-3),
        freq,
        amp,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rig(mode: SwimMode) -> SwimRig {
        let stations: Vec<f32> = (0..=8).map(|i| 0.05 + 0.9 * i as f32 / 8.0).collect();
        SwimRig::new(mode, 1.0, 1.5, &stations)
    }

    /// Lateral positions of the joints (and the last bone's end) from the angles, as the
    /// chain composes them: a small-step forward kinematics in the plane.
    fn chain(out: &SwimOut, angles: &[f32]) -> Vec<f32> {
        let mut x = out.head_offset;
        let mut yaw = 0.0f32;
        let mut xs = vec![x];
        for a in angles {
            yaw += a;
            x += -yaw.sin() * 0.9 / angles.len() as f32;
            xs.push(x);
        }
        xs
    }

    #[test]
    fn cruise_strouhal_slip_and_tail_amplitude_are_in_range() {
        for mode in [SwimMode::Anguilliform, SwimMode::Carangiform, SwimMode::Thunniform] {
            let r = rig(mode);
            let (f, a) = r.stroke(r.cruise_speed);
            let st = f * a / r.cruise_speed;
            assert!((0.2..=0.4).contains(&st), "{mode:?}: St {st}");
            assert!((0.15..=0.25).contains(&(a / r.length)), "{mode:?}: A/L {}", a / r.length);
            let slip = r.cruise_speed / (f * r.wavelength);
            assert!((0.6..=0.8).contains(&slip), "{mode:?}: slip {slip}");
            // Faster swimming beats faster.
            assert!(r.stroke(2.0 * r.cruise_speed).0 > 1.5 * f);
        }
    }

    #[test]
    fn the_wave_travels_head_to_tail_and_grows_towards_the_tail() {
        for mode in [SwimMode::Anguilliform, SwimMode::Carangiform, SwimMode::Thunniform] {
            let r = rig(mode);
            let mut st = SwimState::default();
            let mut angles = vec![0.0; r.segments.len()];
            let dt = 1.0 / 600.0;
            let (f, _) = r.stroke(r.cruise_speed);
            let n = (1.0 / (f * dt)).round() as usize;
            let mut samples: Vec<Vec<f32>> = Vec::new();
            for _ in 0..n {
                let out = tick(&r, &mut st, r.cruise_speed, r.cruise_speed, 0.0, dt, &mut angles, &mut []);
                samples.push(chain(&out, &angles));
            }
            // Fourier phase and amplitude of each point's sideways motion at the stroke
            // frequency.
            let joints = samples[0].len();
            let mut last_phase = f32::MIN;
            let mut amps = Vec::new();
            for j in 0..joints {
                let (mut re, mut im) = (0.0f32, 0.0f32);
                for (i, s) in samples.iter().enumerate() {
                    let th = TAU * i as f32 / n as f32;
                    re += s[j] * th.cos();
                    im += s[j] * th.sin();
                }
                let mut phase = im.atan2(re);
                while phase < last_phase - 0.5 {
                    phase += TAU;
                }
                if j > 0 {
                    assert!(phase > last_phase, "{mode:?}: joint {j} phase {phase} after {last_phase}");
                }
                last_phase = phase;
                amps.push((re * re + im * im).sqrt());
            }
            assert!(amps[joints - 1] > amps[joints / 2] && amps[joints / 2] > 0.0, "{mode:?}: {amps:?}");
        }
    }

    #[test]
    fn turning_bends_a_c_and_hovering_sculls() {
        let r = rig(SwimMode::Carangiform);
        let mut st = SwimState::default();
        let mut angles = vec![0.0; r.segments.len()];
        let mut sum = 0.0;
        for _ in 0..120 {
            tick(&r, &mut st, 0.5 * r.cruise_speed, 0.5 * r.cruise_speed, 0.9, 1.0 / 60.0, &mut angles, &mut []);
            sum += angles.iter().sum::<f32>();
        }
        // Turning left: the tail bends left (negative yaw about +y), on average over strokes.
        assert!(sum / 120.0 < -0.3, "mean bend {}", sum / 120.0);
        let mut still = SwimState::default();
        let out =
            (0..60).map(|_| tick(&r, &mut still, 0.0, 0.0, 0.0, 1.0 / 60.0, &mut angles, &mut [])).last().unwrap();
        let cruise =
            tick(&r, &mut SwimState::default(), r.cruise_speed, r.cruise_speed, 0.0, 1.0 / 60.0, &mut angles, &mut []);
        assert!(out.scull.0.hypot(out.scull.1) > 2.0 * cruise.scull.0.hypot(cruise.scull.1));
        assert!(out.freq < cruise.freq && out.amp < 0.2 * cruise.amp);
    }

    #[test]
    fn a_fast_start_beats_faster() {
        let r = rig(SwimMode::Thunniform);
        let mut st = SwimState::default();
        let mut angles = vec![0.0; r.segments.len()];
        let steady = tick(&r, &mut SwimState::default(), 0.2, 0.2, 0.0, 1.0 / 60.0, &mut angles, &mut []);
        let mut out = steady;
        for _ in 0..10 {
            out = tick(&r, &mut st, 0.2, 2.0 * r.cruise_speed, 0.0, 1.0 / 60.0, &mut angles, &mut []);
        }
        assert!(out.freq > 1.3 * steady.freq && out.amp > steady.amp);
    }

    #[test]
    fn the_fast_arc_tangent_is_within_two_hundred_thousandths_of_a_radian() {
        for i in -2000..=2000 {
            let x = i as f32 / 1000.0;
            assert!((atan(x) - x.atan()).abs() < 2e-5, "{x}: {} vs {}", atan(x), x.atan());
        }
    }

    #[test]
    fn modes_follow_the_body_shape() {
        assert_eq!(SwimRig::mode_for(1.0, 0.3, true), SwimMode::Anguilliform);
        assert_eq!(SwimRig::mode_for(1.0, 0.4, true), SwimMode::Thunniform);
        assert_eq!(SwimRig::mode_for(1.0, 0.4, false), SwimMode::Carangiform);
        assert_eq!(SwimRig::mode_for(1.0, 0.6, true), SwimMode::Carangiform);
        // Envelopes are 1 at the tail and grow towards it.
        for m in [SwimMode::Anguilliform, SwimMode::Carangiform, SwimMode::Thunniform] {
            assert!((m.envelope(1.0).0 - 1.0).abs() < 1e-5);
            assert!(m.envelope(0.9).0 > m.envelope(0.5).0);
        }
    }
}
