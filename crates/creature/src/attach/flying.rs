//! Wing and hanging-leg placement for flyers (thesis 4.2.1).
//!
//! Buzzing wings sit on the top socket of a front-half bone, flapping wings on the side
//! sockets of the middle bone. Hanging legs (1–8 pairs, smaller the more there are) are packed
//! from a front-half bone, each next pair on the first bone that keeps clear of the others, or
//! spread evenly along the body; a pair that does not fit is left out.

use glam::Vec3;

use super::{Station, overlaps, pick};
use crate::anim::ik;
use crate::limb_genes::{FlyGenes, Knee, WingStyle};

/// Span of a buzzing wing, per body length, before its genome scale.
pub const BUZZ_SPAN: f32 = 0.5;
/// Span of a flapping wing, per body length, before its genome scale.
pub const BIRD_SPAN: f32 = 0.75;

/// A planned hanging leg pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HangingPair {
    /// Index into the stations.
    pub station: usize,
    /// Full leg length.
    pub length: f32,
    /// Upper bone length.
    pub upper: f32,
    /// Hip radius.
    pub radius: f32,
    /// Rest foot offset from the hip (left side; mirror `x` for the right).
    pub foot: Vec3,
    /// Knee direction (left side).
    pub pole: Vec3,
    /// Range of `z` the leg occupies at rest.
    pub z_range: (f32, f32),
}

/// The outcome of placement.
#[derive(Clone, Debug, PartialEq)]
pub struct FlyPlan {
    /// Station whose sockets carry the wings (top for buzzing, sides for flapping).
    pub wing_station: usize,
    /// Leg pairs, front to back.
    pub legs: Vec<HangingPair>,
}

/// Knee direction for the left side.
#[must_use]
pub fn pole(knee: Knee) -> Vec3 {
    match knee {
        Knee::Forward => Vec3::new(0.0, 0.2, 1.0).normalize(),
        Knee::Backward => Vec3::new(0.0, 0.2, -1.0).normalize(),
        Knee::Sideways => Vec3::new(1.0, 0.3, 0.0).normalize(),
    }
}

/// Wing chord, per body length, before its genome scale.
#[must_use]
pub fn chord(style: WingStyle) -> f32 {
    match style {
        WingStyle::Butterfly => 0.35,
        WingStyle::Fly => 0.2,
        WingStyle::Bird => 0.3,
    }
}

/// Places wings and hanging legs. `centre` is the station index of the middle bone.
#[must_use]
pub fn plan(stations: &[Station], centre: usize, body_length: f32, g: &FlyGenes) -> FlyPlan {
    let n = stations.len();
    let front_half: Vec<usize> = (0..=centre.min(n.saturating_sub(1))).collect();
    let wing_station = if g.wing.buzzing() { pick(&front_half, g.wing_bone).unwrap_or(0) } else { centre };

    // Flapping wings fill their chord behind the middle bone's side sockets: no legs there.
    let blocked = |i: usize| {
        if g.wing.buzzing() {
            return false;
        }
        let z0 = stations[centre].z;
        let c = chord(g.wing) * g.wing_scale[0] * body_length;
        let z = stations[i].z;
        z <= z0 + 0.15 * c && z >= z0 - 1.05 * c
    };

    let pairs = usize::from(g.leg_pairs.clamp(1, 8));
    let crowd = (pairs - 1) as f32 / 7.0;
    let length = body_length * (0.42 + (0.16 - 0.42) * crowd) * (0.75 + 0.5 * g.leg_scale);
    let hang = |i: usize| {
        let s = &stations[i];
        // The knee stays between hip and foot along the leg: never folded back through itself.
        let share =
            super::unfolded_share(g.legs.upper, g.legs.reach, super::MIN_KNEE_ALONG, 1.0 - super::MIN_KNEE_ALONG);
        let upper = share * length;
        // No thicker than leaves the left and right leg of the pair apart (they hang
        // straight down from hips `hip_x` either side of the middle).
        let radius =
            (g.legs.thickness * 0.06 * length).min(0.3 * s.width).max(0.003 * body_length).min(0.9 * s.hip_x.abs());
        let dir = Vec3::new(g.legs.splay, -0.85, -0.4).normalize();
        let foot = dir * (g.legs.reach * length);
        let p = pole(g.legs.knee);
        let (knee, _) = ik::solve(Vec3::ZERO, foot, upper, length - upper, p);
        let zs = [s.z, s.z + knee.z, s.z + foot.z];
        let pad = radius * 1.5;
        let lo = zs.iter().copied().fold(f32::MAX, f32::min) - pad;
        let hi = zs.iter().copied().fold(f32::MIN, f32::max) + pad;
        HangingPair { station: i, length, upper, radius, foot, pole: p, z_range: (lo, hi) }
    };
    let free = |i: usize, legs: &[HangingPair]| {
        !blocked(i)
            && stations[i].width > 0.0
            && legs.iter().all(|l| l.station != i && !overlaps(l.z_range, hang(i).z_range))
    };

    let mut legs: Vec<HangingPair> = Vec::new();
    let wanted: Vec<usize> = if g.packed {
        // From the chosen bone towards the tail, then, if room ran out, towards the head.
        let start = pick(&front_half, g.packed_bone).unwrap_or(0);
        (start..n).chain((0..start).rev()).collect()
    } else if pairs == 1 {
        vec![centre.min(n - 1)]
    } else {
        (0..pairs).map(|p| ((p * (n - 1)) as f32 / (pairs - 1) as f32).round() as usize).collect()
    };
    for i in wanted {
        if legs.len() < pairs && free(i, &legs) {
            legs.push(hang(i));
        }
    }
    if legs.is_empty() {
        // Every flyer keeps at least one pair: the free bone nearest the middle.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| (i.abs_diff(centre), i));
        if let Some(i) = order.into_iter().find(|&i| free(i, &legs)) {
            legs.push(hang(i));
        }
    }
    legs.sort_by_key(|l| l.station);
    FlyPlan { wing_station, legs }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limb_genes::LegGenes;

    fn genes(pairs: u8, packed: bool, wing: WingStyle) -> FlyGenes {
        FlyGenes {
            wing,
            wing_scale: [1.0; 3],
            wing_bone: 0.5,
            leg_pairs: pairs,
            packed,
            packed_bone: 0.3,
            leg_scale: 0.5,
            legs: LegGenes {
                knee: Knee::Forward,
                reach: 0.8,
                upper: 0.5,
                thickness: 1.0,
                foot: 1.0,
                splay: 0.2,
                digitigrade: 0.0,
            },
        }
    }

    fn stations() -> Vec<Station> {
        (0..11)
            .map(|i| Station { spine_index: i + 1, z: 0.5 - 0.1 * i as f32, width: 0.2, height: 1.0, hip_x: 0.1 })
            .collect()
    }

    #[test]
    fn legs_never_overlap_and_shrink_with_count() {
        let st = stations();
        let few = plan(&st, 5, 1.0, &genes(1, true, WingStyle::Fly));
        let many = plan(&st, 5, 1.0, &genes(8, true, WingStyle::Fly));
        assert_eq!(few.legs.len(), 1);
        assert!(many.legs.len() > 1);
        assert!(many.legs[0].length < few.legs[0].length);
        for p in [&few, &many] {
            for (a, l) in p.legs.iter().enumerate() {
                for m in &p.legs[a + 1..] {
                    assert!(!overlaps(l.z_range, m.z_range));
                }
            }
        }
        assert!(few.wing_station <= 5, "buzzing wings on the front half");
    }

    #[test]
    fn flapping_wings_sit_on_the_middle_bone_and_keep_legs_out_of_their_chord() {
        let st = stations();
        let p = plan(&st, 5, 1.0, &genes(8, false, WingStyle::Bird));
        assert_eq!(p.wing_station, 5);
        assert!(p.legs.iter().all(|l| l.station != 5 && l.station != 6));
    }
}
