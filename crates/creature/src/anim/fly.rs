//! Flying by the numbers: wingbeat frequency from size, cruise speed from wing loading, the
//! stroke sized so that the flyer cruises at a Strouhal number `St = f·A/U` of 0.3 (Taylor,
//! Nudds & Thomas 2003: flying and swimming animals cruise at 0.2–0.4), banking into turns
//! and pitching with climb.
//!
//! - Wingbeat frequency (Pennycuick 1996, J. Exp. Biol. 199: 1613–1618, fitted to 32 bird
//!   species in cruising flight): `f = m^{3/8} g^{1/2} b^{−23/24} S^{−1/3} ρ^{−3/8}`, with
//!   mass `m` (kg), span `b` (m), wing area `S` (m²), air density `ρ` = 1.23 kg/m³.
//! - Cruise speed from wing loading (the lift equation, as in Tennekes' *The Simple Science
//!   of Flight*, whose "great flight diagram" fits `W/S ≈ 0.38 V²`): `U = √(2mg / (ρ S C_L))`
//!   with a cruising lift coefficient `C_L` = 0.6.
//! - Stroke: the wing tip's peak-to-peak vertical excursion is `A = 2 r sin θ` for a flap of
//!   `±θ` about the shoulder, `r` the tip's reach out from it. `θ` is chosen for St 0.3 at
//!   cruise (`sin θ = 0.3 U / (2 r f)`), kept within 15°–60°; where the bound binds, the
//!   frequency gives way instead (`f = 0.3 U / A`), so St holds; and `θ·f` stays under
//!   [`MAX_AMP_FREQ`] so that no tick turns the wing more than 27°.
//! - Mass: a creature's mesh is a cartoon body (its volume at a bird's density would load the
//!   wings at 300–500 N/m², beyond any flying bird), so it weighs what a bird of its wing area
//!   would: [`isometric_mass`].
//! - Slow flight: below cruise (`u = U/U_c < 1`) the stroke grows by up to 40% and sweeps
//!   forward on the down-stroke (a more vertical stroke plane, the body pitched nose up by up
//!   to 20°), as birds' strokes do when they slow down.
//! - Banking: the coordinated turn's roll `tan φ = v·ω / g` (speed `v`, turn rate `ω`).
//! - Pitch with climb: the flight path angle `atan(v_y / v)`.
//! - Buzzing wings beat at [`BUZZ_HZ`], a sixth of the 60 Hz tick rate and a third of the
//!   baked clips' 30 keys a second: a real insect's 100–600 Hz beat sampled at 60 Hz aliases
//!   into a slow, wrong wobble (any beat above half the sample rate folds back below it), so
//!   the beat shown is the fastest that every sample rate in use still shows as a beat.

use std::f32::consts::TAU;

use super::swim::G;

/// Air density at sea level, kg/m³.
pub const AIR_DENSITY: f32 = 1.23;

/// Lift coefficient in cruising flight.
pub const CRUISE_LIFT: f32 = 0.6;

/// Strouhal number the stroke is sized for at cruise.
pub const CRUISE_STROUHAL: f32 = 0.3;

/// Buzzing wings' beat, Hz: a sixth of a 60 Hz tick.
pub const BUZZ_HZ: f32 = 10.0;

/// Pennycuick's (1996) wingbeat frequency, Hz, for mass `m` (kg), span `b` (m) and wing
/// area `s` (m²) in air of density `rho`.
#[must_use]
pub fn pennycuick_frequency(m: f32, b: f32, s: f32, rho: f32) -> f32 {
    m.powf(3.0 / 8.0) * G.sqrt() * b.powf(-23.0 / 24.0) * s.powf(-1.0 / 3.0) * rho.powf(-3.0 / 8.0)
}

/// Cruise speed from wing loading, m/s: `√(2mg / (ρ S C_L))`.
#[must_use]
pub fn cruise_speed(m: f32, s: f32) -> f32 {
    (2.0 * m * G / (AIR_DENSITY * s * CRUISE_LIFT)).sqrt()
}

/// What a flyer's tick needs, computed once by [`FlyRig::flapping`] or [`FlyRig::buzzing`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlyRig {
    /// Wings buzz (fast, rigid, hovering) rather than flap.
    pub buzzing: bool,
    /// Mass, kg.
    pub mass: f32,
    /// Span, metres.
    pub span: f32,
    /// Wing area (both wings), m².
    pub area: f32,
    /// Wing tip's sideways reach from the shoulder, metres.
    pub reach: f32,
    /// Cruise speed, m/s.
    pub cruise_speed: f32,
    /// Wingbeat frequency, Hz.
    pub freq: f32,
    /// Flap amplitude at cruise, radians (half the stroke angle).
    pub amp: f32,
    /// Body length, metres (for the bob).
    pub length: f32,
    /// Folded wings' sweep (about the vertical, negative back) and flap (about the long axis,
    /// positive up), radians: [`FOLD_SWEEP`] and [`FOLD_FLAP`], or the first of the
    /// build's other folds where those would put a wing through the body or the other wing.
    pub fold: (f32, f32),
    /// How far the left wing may turn down and up from its rest pose while beating,
    /// radians, clear of the body and the hanging legs as it sweeps low (below) and of the
    /// other wing over the back, the head and the back itself (above): the stroke is raised
    /// or lowered to fit, and narrowed where it cannot ([`FlyRig::lift`]).
    pub room: (f32, f32),
}

/// Flappers up to this mass (kg) hover, as kestrels and hummingbirds do: in slow flight
/// their stroke sweeps wider (±0.6 rad against ±0.35), its plane turning towards the
/// horizontal. (The body pitches up no more than a larger flyer's 20°: a steeper pitch swung
/// long tails into the ground in the motion audit.)
pub const HOVER_MASS: f32 = 1.0;
/// Flappers from this mass (kg) flap-glide above their cruise speed, as large birds do:
/// bouts of [`GLIDE_BEATS`] beats, then as long a glide on outstretched wings, the glide's
/// share growing to half at 1.5 times cruise.
pub const GLIDE_MASS: f32 = 4.0;
/// Beats in a flap-gliding bout's flapping half.
pub const GLIDE_BEATS: f32 = 3.0;
/// Wings held in a glide: raised by this much, radians (a slight dihedral).
pub const GLIDE_DIHEDRAL: f32 = 0.08;

/// Points of a wing beat either side of its lowest or its highest, where a slow stroke's
/// sweep carries the wing forward or back past a hanging leg below or the head above: the
/// cosine and the sine of the beat's phase from its centre (`tick`'s sweep and flap), at 15°,
/// 45° and 75° either side. (At 30° and 60° alone, flyer 377's wing swept forward met its
/// front leg.) The build tests them as well as the lowest and the highest
/// (`build::motion`'s wing room, `anim::rig`'s neck bend).
pub(crate) const STROKE_SIDES: [(f32, f32); 6] =
    [(0.259, 0.966), (-0.259, 0.966), (0.707, 0.707), (-0.707, 0.707), (0.966, 0.259), (-0.966, 0.259)];

/// The [`STROKE_SIDES`] that are distinct turns for a stroke that sweeps `sweep`: all of
/// them, or without a sweep one of each pair (the points either side are then the same turn).
pub(crate) fn stroke_sides(sweep: f32) -> impl Iterator<Item = (f32, f32)> {
    STROKE_SIDES.into_iter().filter(move |&(cos, _)| sweep > 0.0 || cos > 0.0)
}

/// The largest flap amplitude (radians) times frequency (Hz): a stroke of `±θ` at `f` turns
/// the wing's root by up to `2πfθ·dt` a tick, which stays under 27° at 60 Hz.
pub const MAX_AMP_FREQ: f32 = 4.5;

/// Mass of a bird with wing area `s` (m²), kg: a pigeon (0.4 kg, 0.063 m²; Pennycuick 2008,
/// *Modelling the Flying Bird*) scaled isometrically (`m ∝ S^{3/2}`).
#[must_use]
pub fn isometric_mass(s: f32) -> f32 {
    0.4 * (s / 0.063).max(0.0).powf(1.5)
}

impl FlyRig {
    /// A flapping flyer's rig from mass, span, wing area and the wing tip's reach.
    #[must_use]
    pub fn flapping(mass: f32, span: f32, area: f32, reach: f32, length: f32) -> FlyRig {
        let (mass, span, area, reach) = (mass.max(1e-6), span.max(1e-4), area.max(1e-6), reach.max(1e-4));
        let cruise = cruise_speed(mass, area);
        let f = pennycuick_frequency(mass, span, area, AIR_DENSITY);
        let want = CRUISE_STROUHAL * cruise / (2.0 * reach * f);
        let amp = want.clamp(15f32.to_radians().sin(), 60f32.to_radians().sin()).asin();
        let mut freq = CRUISE_STROUHAL * cruise / (2.0 * reach * amp.sin());
        // A wide stroke at a high frequency would turn the wing faster than a tick allows:
        // narrower then, and St gives way.
        let amp = amp.min(MAX_AMP_FREQ / freq);
        freq = freq.min(MAX_AMP_FREQ / amp);
        FlyRig {
            buzzing: false,
            mass,
            span,
            area,
            reach,
            cruise_speed: cruise,
            freq,
            amp,
            length,
            fold: (FOLD_SWEEP, FOLD_FLAP),
            room: (f32::INFINITY, f32::INFINITY),
        }
    }

    /// A buzzing flyer's rig: wings beat at [`BUZZ_HZ`], `±0.6` radians, and it cruises at
    /// `speed`.
    #[must_use]
    pub fn buzzing(mass: f32, span: f32, area: f32, reach: f32, speed: f32, length: f32) -> FlyRig {
        FlyRig {
            buzzing: true,
            mass,
            span,
            area,
            reach,
            cruise_speed: speed.max(1e-3),
            freq: BUZZ_HZ,
            amp: 0.6,
            length,
            fold: (FOLD_SWEEP, FOLD_FLAP),
            room: (f32::INFINITY, f32::INFINITY),
        }
    }

    /// Wingbeat frequency (Hz) and flap amplitude (radians) at `speed`: the cruise stroke,
    /// up to 40% wider in slow flight (at most 75°), beating slower where the wider stroke
    /// would pass [`MAX_AMP_FREQ`].
    #[must_use]
    pub fn stroke(&self, speed: f32) -> (f32, f32) {
        let fit = 0.5 * (self.room.0 + self.room.1);
        if self.buzzing {
            return (self.freq, self.amp.min(fit));
        }
        let u = (speed / self.cruise_speed).clamp(0.0, 1.0);
        let amp = (self.amp * (1.0 + 0.4 * (1.0 - u))).min(1.3).max(self.amp).min(fit);
        (self.freq.min(MAX_AMP_FREQ / amp.max(1e-3)), amp)
    }

    /// Sets the wing's [`FlyRig::room`]: where the cruise stroke does not fit it, a
    /// flapper's stroke narrows to fit and beats faster, so that the wing tip's excursion (a
    /// raised or lowered stroke's a little less) keeps the cruise Strouhal number; where
    /// [`MAX_AMP_FREQ`] would cap that frequency, narrower still (to half the room at least).
    pub fn fit(&mut self, room: (f32, f32)) {
        self.room = room;
        let widest = 0.5 * (room.0 + room.1);
        if self.buzzing || self.amp <= widest {
            return;
        }
        // Narrower still where the frequency cap would keep St short: a raised stroke's tip
        // travels less than a level one's, so a smaller amplitude beating faster can reach it.
        let mut amp = widest.max(1e-3);
        loop {
            let lift = self.lift(amp);
            let excursion = self.reach * ((lift + amp).sin() - (lift - amp).sin());
            let freq = CRUISE_STROUHAL * self.cruise_speed / excursion.max(1e-6);
            if freq <= MAX_AMP_FREQ / amp || amp < 0.5 * widest {
                (self.amp, self.freq) = (amp, freq.min(MAX_AMP_FREQ / amp));
                return;
            }
            amp *= 0.95;
        }
    }

    /// The stroke's centre above the rest pose, radians, for a stroke of `amp` (at most
    /// half of [`FlyRig::room`]'s total): none where it fits, else as little as keeps it in.
    #[must_use]
    pub fn lift(&self, amp: f32) -> f32 {
        let (down, up) = self.room;
        0.0f32.max(amp - down).min(up - amp)
    }

    /// How far a flapper's stroke sweeps forward and back at `speed`, radians: standing
    /// still ±0.6 for hoverers ([`HOVER_MASS`]) and ±0.35 for others, less in proportion as
    /// it speeds up, none from cruise on; buzzers do not sweep.
    #[must_use]
    pub fn sweep_amp(&self, speed: f32) -> f32 {
        if self.buzzing {
            return 0.0;
        }
        let slow = 1.0 - (speed / self.cruise_speed).clamp(0.0, 1.0);
        (if self.hovers() { 0.6 } else { 0.35 }) * slow
    }

    /// Whether it hovers in slow flight ([`HOVER_MASS`]).
    #[must_use]
    pub fn hovers(&self) -> bool {
        !self.buzzing && self.mass <= HOVER_MASS
    }

    /// Whether it flap-glides above cruise ([`GLIDE_MASS`]).
    #[must_use]
    pub fn glides(&self) -> bool {
        !self.buzzing && self.mass >= GLIDE_MASS
    }

    /// The glide's share of a flap-gliding bout at `speed`: 0 up to cruise, half from 1.5
    /// times cruise; 0 for flyers that do not glide.
    #[must_use]
    pub fn glide_share(&self, speed: f32) -> f32 {
        if self.glides() { (speed / self.cruise_speed - 1.0).clamp(0.0, 0.5) } else { 0.0 }
    }

    /// The Strouhal number at `speed` with the stroke of that speed.
    #[must_use]
    pub fn strouhal(&self, speed: f32) -> f32 {
        let (f, amp) = self.stroke(speed);
        f * 2.0 * self.reach * amp.sin() / speed.max(1e-3)
    }
}

/// Seconds a take-off takes, from standing to flying height (the wings open first, over
/// [`WING_OPEN_S`]).
pub const TAKE_OFF_S: f32 = 1.0;
/// Seconds a landing takes, from flying height to standing (the wings fold after, over
/// [`WING_OPEN_S`]).
pub const LAND_S: f32 = 1.4;
/// Seconds the wings take to open before a take-off and to fold after a landing.
pub const WING_OPEN_S: f32 = 0.3;
/// Folded wings: swept back (about the vertical) by this much, radians…
pub const FOLD_SWEEP: f32 = -1.35;
/// …and raised (about the body's long axis) by this much, so they lie along the back.
pub const FOLD_FLAP: f32 = 0.1;

/// A flyer's state between ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlyState {
    /// Wingbeat phase, cycles in `[0, 1)`.
    pub phase: f32,
    /// Slow phase of a buzzer's hover bob, cycles.
    pub bob_phase: f32,
    /// Bank, radians (positive rolls the left wing up).
    pub bank: f32,
    /// Pitch, radians (positive nose down).
    pub pitch: f32,
    /// Body height on the previous tick (for the climb rate), if any.
    pub last_y: Option<f32>,
    /// The time step the follow factors (bank, pitch) were computed for, and the factors.
    pub factors: (f32, [f32; 2]),
    /// How far between standing (0) and flying height (1) the flyer is.
    pub air: f32,
    /// How open its wings are: 0 folded, 1 beating.
    pub wings: f32,
    /// Whether it is asked to fly (`true`) or to land.
    pub aloft: bool,
    /// Phase of a flap-gliding bout, cycles in `[0, 1)`.
    pub bout: f32,
}

impl Default for FlyState {
    /// Flying, wings beating.
    fn default() -> FlyState {
        FlyState {
            phase: 0.0,
            bob_phase: 0.0,
            bank: 0.0,
            pitch: 0.0,
            last_y: None,
            factors: (0.0, [0.0; 2]),
            air: 1.0,
            wings: 1.0,
            aloft: true,
            bout: 0.0,
        }
    }
}

impl FlyState {
    /// Standing, wings folded (and asked to stay so).
    #[must_use]
    pub fn landed() -> FlyState {
        FlyState { air: 0.0, wings: 0.0, aloft: false, ..FlyState::default() }
    }

    /// Moves towards flying or standing by one tick of `dt`: a take-off opens the wings, then
    /// rises over [`TAKE_OFF_S`]; a landing comes down over [`LAND_S`], then folds them.
    pub fn advance_flight(&mut self, dt: f32) {
        if self.aloft {
            if self.wings < 1.0 {
                self.wings = (self.wings + dt / WING_OPEN_S).min(1.0);
            } else {
                self.air = (self.air + dt / TAKE_OFF_S).min(1.0);
            }
        } else if self.air > 0.0 {
            self.air = (self.air - dt / LAND_S).max(0.0);
        } else {
            self.wings = (self.wings - dt / WING_OPEN_S).max(0.0);
        }
    }

    /// How far a body that stands `drop` below its flying height is lowered now: 0 in
    /// flight, `drop` standing.
    #[must_use]
    pub fn lowered(&self, drop: f32) -> f32 {
        if self.air < 1.0 { drop * (1.0 - self.height_share()) } else { 0.0 }
    }

    /// The share of flying height the body is at, eased (smoothstep of [`FlyState::air`]): 0
    /// standing, 1 flying.
    #[must_use]
    pub fn height_share(&self) -> f32 {
        let a = self.air.clamp(0.0, 1.0);
        a * a * (3.0 - 2.0 * a)
    }
}

/// One tick's flight motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlyOut {
    /// Left wing's flap about the body's long axis, radians (positive up); the right mirrors.
    pub flap: f32,
    /// Left wing's sweep about the vertical, radians (positive forward); the right mirrors.
    pub sweep: f32,
    /// Body rise, metres.
    pub bob: f32,
    /// Bank about the heading, radians (positive rolls the left side up).
    pub bank: f32,
    /// Pitch, radians (positive nose down).
    pub pitch: f32,
    /// The motion's period, seconds.
    pub period: f32,
}

fn follow(dt: f32, tau: f32) -> f32 {
    1.0 - (-dt / tau).exp()
}

/// One tick of `dt` seconds at `speed` (m/s), turning at `turn` (rad/s), the body at height
/// `y` (m): advances `state`, returns the wings', bob's and body's motion.
pub fn tick(rig: &FlyRig, state: &mut FlyState, speed: f32, turn: f32, y: f32, dt: f32) -> FlyOut {
    let (freq, amp) = rig.stroke(speed);
    state.advance_flight(dt);
    state.phase = super::gait::fract(state.phase + freq * dt);
    if state.factors.0 != dt {
        state.factors = (dt, [follow(dt, 0.2), follow(dt, 0.3)]);
    }
    let [f_bank, f_pitch] = state.factors.1;
    let u = (speed / rig.cruise_speed).clamp(0.0, 1.0);
    let slow = 1.0 - u;
    // Coordinated bank: tan φ = v·ω/g; positive turn (left) drops the left wing.
    let want_bank = -(speed * turn / G).atan();
    state.bank += (want_bank - state.bank) * f_bank;
    let climb = state.last_y.map_or(0.0, |l| (y - l) / dt);
    state.last_y = Some(y);
    let path = if climb == 0.0 { 0.0 } else { -climb.atan2(speed.max(0.3 * rig.cruise_speed)) };
    let want_pitch = path - if rig.buzzing { 0.0 } else { 0.35 * slow };
    state.pitch += (want_pitch - state.pitch) * f_pitch;
    let theta = TAU * state.phase;
    let (s, c) = theta.sin_cos();
    let (flap, sweep, bob, period) = if rig.buzzing {
        // Hovering buzzers bob on a thirteenth of the buzz (so a hover loops on thirteen
        // beats) and hold still when they move forward.
        let hover = 1.0 - speed.min(rig.cruise_speed) / rig.cruise_speed;
        let bob = if hover > 0.0 {
            state.bob_phase = super::gait::fract(state.bob_phase + rig.freq / 13.0 * dt);
            0.04 * rig.length * (TAU * state.bob_phase).sin() * hover
        } else {
            0.0
        };
        (amp * s + rig.lift(amp), 0.0, bob, if hover > 0.0 { 13.0 / rig.freq } else { 1.0 / rig.freq })
    } else {
        // The body rises on each down-stroke; hoverers sweep wider.
        let sweep = rig.sweep_amp(speed) * c;
        let glide = rig.glide_share(speed);
        if glide > 0.0 {
            // Flap-gliding: a bout of beats, then a glide as long; the beat fades out and back
            // in over a twelfth of a bout at each end of the glide.
            let bout = 2.0 * GLIDE_BEATS / freq;
            state.bout = super::gait::fract(state.bout + dt / bout);
            let b = state.bout;
            let edge = |x: f32| {
                let x = (x * 12.0).clamp(0.0, 1.0);
                x * x * (3.0 - 2.0 * x)
            };
            // 1 while flapping (the bout's first half), 0 gliding.
            let beat = if b < 0.5 { 1.0 } else { 1.0 - edge(b - 0.5) * edge(1.0 - b) };
            let e = 1.0 - 2.0 * glide * (1.0 - beat);
            let flap = GLIDE_DIHEDRAL + (amp * s + rig.lift(amp) - GLIDE_DIHEDRAL) * e;
            (flap, sweep * e, -0.035 * rig.length * c * e, bout)
        } else {
            (amp * s + rig.lift(amp), sweep, -0.035 * rig.length * c, 1.0 / freq)
        }
    };
    if state.wings >= 1.0 {
        return FlyOut { flap, sweep, bob, bank: state.bank, pitch: state.pitch, period };
    }
    // Opening or folding: the beat fades into the folded pose; standing, no bob, no bank.
    let w = state.wings * state.wings * (3.0 - 2.0 * state.wings);
    FlyOut {
        flap: rig.fold.1 + (flap - rig.fold.1) * w,
        sweep: rig.fold.0 + (sweep - rig.fold.0) * w,
        bob: bob * w,
        bank: state.bank * w,
        pitch: state.pitch * w,
        period,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pennycuick_and_wing_loading_give_a_pigeon_its_numbers() {
        // A pigeon: 0.4 kg, 0.67 m span, 0.063 m² (Pennycuick's tables: about 6–7 Hz; cruise
        // about 15 m/s).
        let f = pennycuick_frequency(0.4, 0.67, 0.063, AIR_DENSITY);
        assert!((5.5..8.5).contains(&f), "{f}");
        let v = cruise_speed(0.4, 0.063);
        assert!((11.0..17.0).contains(&v), "{v}");
        // Larger birds beat slower.
        assert!(pennycuick_frequency(4.0, 2.0, 0.5, AIR_DENSITY) < f);
    }

    #[test]
    fn cruise_strouhal_is_in_range_and_slow_flight_strokes_wider() {
        // The generator's flappers: wing area 0.07–0.8 m², span 1–3 m.
        for (b, s, r) in [(0.95, 0.07, 0.36), (1.9, 0.4, 0.85), (2.7, 0.8, 1.2), (1.2, 0.2, 0.5)] {
            let rig = FlyRig::flapping(isometric_mass(s), b, s, r, 0.3);
            let st = rig.strouhal(rig.cruise_speed);
            assert!((0.2..=0.4).contains(&st), "{s} m²: St {st}");
            let mut a = FlyState::default();
            let mut b = FlyState::default();
            let (mut slow, mut fast) = (0.0f32, 0.0f32);
            for _ in 0..120 {
                slow = slow.max(tick(&rig, &mut a, 0.3 * rig.cruise_speed, 0.0, 1.0, 1.0 / 60.0).flap);
                fast = fast.max(tick(&rig, &mut b, rig.cruise_speed, 0.0, 1.0, 1.0 / 60.0).flap);
            }
            assert!(slow > 1.1 * fast, "{slow} {fast}");
        }
    }

    #[test]
    fn small_flappers_hover_with_a_wide_sweep_and_large_ones_flap_glide_above_cruise() {
        let small = FlyRig::flapping(0.6, 0.9, 0.07, 0.36, 0.3);
        let large = FlyRig::flapping(8.0, 2.7, 0.8, 1.2, 1.0);
        assert!(small.hovers() && !small.glides() && large.glides() && !large.hovers());
        let hover_sweep = |rig: &FlyRig| {
            let mut st = FlyState::default();
            (0..240).map(|_| tick(rig, &mut st, 0.0, 0.0, 1.0, 1.0 / 60.0).sweep.abs()).fold(0.0f32, f32::max)
        };
        assert!(hover_sweep(&small) > 1.5 * hover_sweep(&large), "hoverers sweep wider");
        // At 1.5 × cruise a large flyer's wings hold still (a glide) for a while each bout,
        // and never jump between ticks.
        let mut st = FlyState::default();
        let (mut still, mut last, mut worst) = (0, None::<f32>, 0.0f32);
        for _ in 0..600 {
            let o = tick(&large, &mut st, 1.5 * large.cruise_speed, 0.0, 1.0, 1.0 / 60.0);
            if (o.flap - GLIDE_DIHEDRAL).abs() < 1e-3 {
                still += 1;
            }
            if let Some(l) = last {
                worst = worst.max((o.flap - l).abs());
            }
            last = Some(o.flap);
        }
        assert!(still > 150, "{still} ticks gliding of 600");
        assert!(worst < 27f32.to_radians(), "{worst}");
        // At cruise it only flaps.
        let mut st = FlyState::default();
        let glides = (0..600)
            .filter(|_| {
                (tick(&large, &mut st, large.cruise_speed, 0.0, 1.0, 1.0 / 60.0).flap - GLIDE_DIHEDRAL).abs() < 1e-3
            })
            .count();
        assert!(glides < 10, "{glides}");
    }

    #[test]
    fn banks_by_the_coordinated_turn_and_pitches_with_climb() {
        let rig = FlyRig::flapping(0.4, 0.67, 0.063, 0.3, 0.3);
        // A real pigeon beats too wide and fast for a 60 Hz tick: its stroke is narrowed.
        let (f, amp) = rig.stroke(0.0);
        assert!(amp * f <= MAX_AMP_FREQ + 1e-4);
        let mut st = FlyState::default();
        let (v, w) = (rig.cruise_speed, 0.9);
        let mut out = FlyOut::default();
        for i in 0..240 {
            out = tick(&rig, &mut st, v, w, 1.0 + 0.02 * i as f32, 1.0 / 60.0);
        }
        let want = (v * w / G).atan();
        assert!((out.bank + want).abs() < 0.01, "bank {} want {}", out.bank, -want);
        // Climbing at 1.2 m/s: nose up (negative pitch) by about atan(1.2 / v).
        assert!((out.pitch + (1.2f32 / v).atan()).abs() < 0.02, "pitch {}", out.pitch);
    }
}
