//! Analytic two-bone IK by the law of cosines, with a pole (hint) direction that holds the
//! knee on its chosen side. Bone lengths are kept exactly; an unreachable target straightens
//! the chain towards it rather than popping.

use glam::{Vec3, Vec3A};

/// Solves a two-bone chain from `root` towards `target` with bone lengths `upper` and `lower`;
/// the knee bends towards `pole`. Returns `(knee, tip)`: `|knee - root| = upper` and
/// `|tip - knee| = lower` always; `tip = target` whenever the target is reachable.
#[must_use]
pub fn solve(root: Vec3, target: Vec3, upper: f32, lower: f32, pole: Vec3) -> (Vec3, Vec3) {
    let to = target - root;
    solve_to(root, to, to.length(), upper, lower, pole)
}

/// [`solve`] with the target given as `to = target − root` and `dist = |to|`. Worked in
/// `Vec3A` lanes: the same operations in the same order as on `Vec3` (sums of products left
/// to right, a division and a square root per length), so the same results, with fewer
/// instructions.
#[inline]
fn solve_to(root: Vec3, to: Vec3, dist: f32, upper: f32, lower: f32, pole: Vec3) -> (Vec3, Vec3) {
    let (root, to, pole) = (Vec3A::from(root), Vec3A::from(to), Vec3A::from(pole));
    let dir = if dist > 1e-9 { to / dist } else { Vec3A::NEG_Y };
    // A bend direction perpendicular to the chain, on the pole's side.
    let mut bend = pole - dir * pole.dot(dir);
    if bend.length_squared() < 1e-12 {
        bend = dir.any_orthonormal_vector();
    }
    // (`Vec3::normalize`'s product by the reciprocal length, not `Vec3A`'s quotient.)
    let bend = bend * bend.length_recip();
    let max = upper + lower;
    let min = (upper - lower).abs();
    if dist >= max {
        let knee = root + dir * upper;
        return (knee.into(), (knee + dir * lower).into());
    }
    let d = dist.max(min + 1e-6 * max).max(1e-9);
    let cos_a = ((upper * upper + d * d - lower * lower) / (2.0 * upper * d)).clamp(-1.0, 1.0);
    let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
    let knee = root + dir * (upper * cos_a) + bend * (upper * sin_a);
    let tip_dir = (root + dir * d - knee).normalize_or(dir);
    (knee.into(), (knee + tip_dir * lower).into())
}

/// [`solve`] with a soft limit: targets farther than `soft` of the chain's full length are
/// pulled in along an exponential, so the chain straightens only in the limit and the knee
/// never swings fast near full stretch (the singularity of two-bone IK). Targets within
/// `soft · (upper + lower)` are reached exactly.
#[must_use]
#[inline]
pub fn solve_soft(root: Vec3, target: Vec3, upper: f32, lower: f32, pole: Vec3, soft: f32) -> (Vec3, Vec3) {
    let max = upper + lower;
    let ds = soft.clamp(0.5, 1.0) * max;
    let to = target - root;
    let d = to.length();
    if d <= ds || max - ds < 1e-9 {
        // `solve`'s own `to` and length, found once.
        return solve_to(root, to, d, upper, lower, pole);
    }
    let band = max - ds;
    let d2 = ds + band * (1.0 - (-(d - ds) / band).exp());
    solve(root, root + to * (d2 / d), upper, lower, pole)
}

/// Turns a solved chain's knee about the root-to-tip axis, by the least angle within `turns`
/// (lowest, highest; radians, signed), until it is no lower than `floor` (bone lengths and the
/// tip stay as they are); a knee already there, or a chain too straight to turn, is returned as it is. Returns
/// the knee and the signed turn. A non-zero `prefer` takes the way of its sign (pass the last
/// tick's turn, so that a knee never flips from one side to the other; 0 for the least turn).
/// Where `turns` caps that turn short of the floor, the knee takes the highest turn within
/// `turns` on the preferred side (0 included) instead, where it is higher than the cap's end.
/// For legs whose foot swings far behind a forward knee (or ahead
/// of a backward one): the knee swings out to the side rather than dropping under its foot.
#[must_use]
pub fn knee_above(root: Vec3, knee: Vec3, tip: Vec3, floor: f32, turns: (f32, f32), prefer: f32) -> (Vec3, f32) {
    if knee.y >= floor {
        return (knee, 0.0);
    }
    let Some((centre, e1, e2, r)) = knee_circle(root, knee, tip) else {
        return (knee, 0.0);
    };
    // The knee's height on its circle: centre.y + r·(cos θ·e1.y + sin θ·e2.y)
    // = centre.y + r·amp·cos(θ − phi).
    let amp = (e1.y * e1.y + e2.y * e2.y).sqrt();
    let need = (floor - centre.y) / r;
    if amp < 1e-9 {
        return (knee, 0.0);
    }
    let phi = e2.y.atan2(e1.y);
    // The two angles where the height is exactly `floor` (the highest point where it is out
    // of reach); the nearer to 0 (wrapped).
    let half = (need / amp).clamp(-1.0, 1.0).acos();
    let wrap = |a: f32| (a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
    let (a, b) = (wrap(phi - half), wrap(phi + half));
    let least = if a.abs() <= b.abs() { a } else { b };
    let other = if a.abs() <= b.abs() { b } else { a };
    let want = if prefer != 0.0 && least.signum() != prefer.signum() { other } else { least };
    let mut theta = want.max(turns.0).min(turns.1);
    let (mut s, mut c) = theta.sin_cos();
    if theta != want && c * e1.y + s * e2.y < need {
        // Capped short of the floor the way asked: the highest turn within `turns` instead,
        // where that is higher (the way asked can lie past the cap the far way round, and
        // capping it there drops the knee for a tick), but never past 0 to the other side of
        // a preferred turn (a knee flipping sides drops as its chain follows).
        let (lo, hi) = match prefer {
            p if p > 0.0 => (turns.0.max(0.0), turns.1),
            p if p < 0.0 => (turns.0, turns.1.min(0.0)),
            _ => turns,
        };
        let mid = 0.5 * (lo + hi);
        let peak = (mid + wrap(phi - mid)).max(lo).min(hi);
        let (ps, pc) = peak.sin_cos();
        if pc * e1.y + ps * e2.y > c * e1.y + s * e2.y {
            (theta, s, c) = (peak, ps, pc);
        }
    }
    (centre + (e1 * c + e2 * s) * r, theta)
}

/// How high over `target` the knee of a chain from `root` can stand (solved as
/// [`solve_soft`] with `soft`, then turned about the root-to-tip axis by at most `max_turn`
/// radians either way, as [`knee_above`] may turn it), metres; negative where even the best
/// turn leaves it below.
#[must_use]
pub fn knee_clearance(root: Vec3, target: Vec3, upper: f32, lower: f32, pole: Vec3, soft: f32, max_turn: f32) -> f32 {
    let (knee, tip) = solve_soft(root, target, upper, lower, pole, soft);
    let Some((centre, e1, e2, r)) = knee_circle(root, knee, tip) else {
        return knee.y - tip.y;
    };
    // The height on the circle is centre.y + r·amp·cos(θ − phi): its highest within the turn.
    let phi = e2.y.atan2(e1.y);
    let best = if phi.abs() <= max_turn {
        (e1.y * e1.y + e2.y * e2.y).sqrt()
    } else {
        let (s, c) = max_turn.sin_cos();
        c * e1.y + s * e2.y.abs()
    };
    centre.y + r * best - tip.y
}

/// Turns a solved chain's knee by `theta` radians about the root-to-tip axis (the sign as
/// [`knee_above`]'s turn), bone lengths and the tip staying as they are; a chain too straight
/// or too short to turn is returned as it is.
#[must_use]
pub fn turn_knee(root: Vec3, knee: Vec3, tip: Vec3, theta: f32) -> Vec3 {
    if theta == 0.0 {
        return knee;
    }
    let Some((centre, e1, e2, r)) = knee_circle(root, knee, tip) else {
        return knee;
    };
    let (s, c) = theta.sin_cos();
    centre + (e1 * c + e2 * s) * r
}

/// The circle a chain's knee can turn on about the root-to-tip axis, bone lengths kept: its
/// centre, the unit vector from it to the knee, the unit vector a quarter turn on, and its
/// radius; `None` for a chain too short or too straight to turn.
fn knee_circle(root: Vec3, knee: Vec3, tip: Vec3) -> Option<(Vec3, Vec3, Vec3, f32)> {
    let axis = tip - root;
    let len2 = axis.length_squared();
    if len2 < 1e-12 {
        return None;
    }
    let dir = axis / len2.sqrt();
    let centre = root + dir * (knee - root).dot(dir);
    let off = knee - centre;
    let r = off.length();
    if r < 1e-9 {
        return None;
    }
    let e1 = off / r;
    Some((centre, e1, dir.cross(e1), r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reaches_reachable_targets_with_exact_lengths_and_knee_on_pole_side() {
        let root = Vec3::new(0.0, 1.0, 0.0);
        for (t, pole) in [
            (Vec3::new(0.0, 0.0, 0.3), Vec3::Z),
            (Vec3::new(0.2, 0.2, -0.1), Vec3::NEG_Z),
            (Vec3::new(0.5, 0.4, 0.0), Vec3::X),
        ] {
            let (k, tip) = solve(root, t, 0.6, 0.5, pole);
            assert!((k.distance(root) - 0.6).abs() < 1e-5);
            assert!((tip.distance(k) - 0.5).abs() < 1e-5);
            assert!(tip.distance(t) < 1e-4, "{tip} vs {t}");
            let dir = (t - root).normalize();
            let side = (k - root - dir * (k - root).dot(dir)).dot(pole);
            assert!(side > 0.0, "knee on the pole's side");
        }
    }

    #[test]
    fn soft_limit_keeps_the_knee_moving_slowly_near_full_stretch() {
        let pole = Vec3::Z;
        let (k, t) = solve_soft(Vec3::ZERO, Vec3::new(0.0, -1.5, 0.0), 1.0, 1.0, pole, 0.96);
        assert!(t.distance(Vec3::new(0.0, -1.5, 0.0)) < 1e-4 && (k.length() - 1.0).abs() < 1e-5, "near targets exact");
        // Pulling the target out from 1.9 to 2.1 moves the knee little per step.
        let mut last = solve_soft(Vec3::ZERO, Vec3::new(0.0, -1.9, 0.0), 1.0, 1.0, pole, 0.96).0;
        for i in 1..=40 {
            let d = 1.9 + 0.005 * i as f32;
            let (k, _) = solve_soft(Vec3::ZERO, Vec3::new(0.0, -d, 0.0), 1.0, 1.0, pole, 0.96);
            assert!(k.distance(last) < 0.03, "at {d}: the knee jumped {}", k.distance(last));
            last = k;
        }
    }

    #[test]
    fn turn_knee_turns_as_knee_above_does_and_keeps_the_chain() {
        let root = Vec3::new(0.0, 0.6, 0.0);
        let (k, tip) = solve(root, Vec3::new(0.05, 0.45, -0.5), 0.4, 0.4, Vec3::Z);
        let (turned, theta) = knee_above(root, k, tip, tip.y, (-std::f32::consts::PI, std::f32::consts::PI), 0.0);
        assert!(theta != 0.0);
        // The same turn from the knee's plane puts it where knee_above did.
        assert!(turn_knee(root, k, tip, theta).distance(turned) < 1e-5);
        for a in [-1.0f32, -0.3, 0.2, 0.8] {
            let p = turn_knee(root, k, tip, a);
            assert!((p.distance(root) - 0.4).abs() < 1e-5 && (p.distance(tip) - 0.4).abs() < 1e-5, "lengths kept");
            // And back again.
            let back = turn_knee(root, p, tip, -a);
            assert!(back.distance(k) < 1e-5, "{a}: {back} vs {k}");
        }
        assert_eq!(turn_knee(root, k, tip, 0.0), k);
    }

    #[test]
    fn knees_turn_out_to_stay_above_their_floor() {
        // A hip over a foot far behind it, the knee bent forward: IK puts the knee low.
        let root = Vec3::new(0.0, 0.6, 0.0);
        let target = Vec3::new(0.05, 0.45, -0.5);
        let (k, tip) = solve(root, target, 0.4, 0.4, Vec3::Z);
        assert!(k.y < tip.y, "the case needs a knee under its foot: {k} vs {tip}");
        let (k2, turn) = knee_above(root, k, tip, tip.y, (-std::f32::consts::PI, std::f32::consts::PI), 0.0);
        assert!((k2.distance(root) - 0.4).abs() < 1e-5 && (k2.distance(tip) - 0.4).abs() < 1e-5, "lengths kept");
        assert!(k2.y >= tip.y - 1e-5, "knee {k2} above the tip {tip}");
        // The least turn: any other point of the circle at that height or above is farther.
        let dir = (tip - root).normalize();
        let centre = root + dir * (k - root).dot(dir);
        let (e1, r) = ((k - centre).normalize(), (k - centre).length());
        let e2 = dir.cross(e1);
        for i in 0..360 {
            let a = (i as f32).to_radians();
            let p = centre + (e1 * a.cos() + e2 * a.sin()) * r;
            if p.y >= tip.y + 1e-4 {
                assert!(p.distance(k) >= k2.distance(k) - 1e-4);
            }
        }
        // Asked to keep the other way, it turns that way, to the floor as well.
        let (k4, turn4) = knee_above(root, k, tip, tip.y, (-std::f32::consts::PI, std::f32::consts::PI), -turn);
        assert!(turn4.signum() == -turn.signum() && (k4.y - tip.y).abs() < 1e-4, "{turn} then {turn4}: {k4}");
        // Knees already above are left alone, bit for bit.
        let (k, tip) = solve(root, Vec3::new(0.0, 0.0, 0.1), 0.4, 0.4, Vec3::Z);
        assert_eq!(knee_above(root, k, tip, tip.y, (-std::f32::consts::PI, std::f32::consts::PI), 0.0), (k, 0.0));
        // A capped turn goes part of the way, lengths kept.
        let (k, tip) = solve(root, target, 0.4, 0.4, Vec3::Z);
        let (k3, _) = knee_above(root, k, tip, tip.y, (-0.1, 0.1), 0.0);
        assert!(k3.y > k.y && k3.y < k2.y && (k3.distance(root) - 0.4).abs() < 1e-5);
        let dir = (tip - root).normalize();
        let c = root + dir * (k - root).dot(dir);
        assert!(((k - c).angle_between(k3 - c) - 0.1).abs() < 1e-3);
    }

    #[test]
    fn a_capped_turn_short_of_the_floor_is_the_highest_on_its_side() {
        // Chains bent every way under feet all round, with windows of ±40° about a last turn
        // of either sign: where the knee cannot reach its floor within its window, no turn
        // within the window's part on the last turn's side stands it higher.
        let mut u = crate::test_stream(0x2545_f491_4f6c_dd1d);
        let root = Vec3::new(0.0, 1.0, 0.0);
        let mut capped = 0;
        for _ in 0..4000 {
            let target = Vec3::new(u() - 0.5, 0.2 + 0.6 * u(), 2.0 * u() - 1.0);
            let pole = Vec3::new(u() - 0.5, u() - 0.5, u() - 0.5).normalize_or(Vec3::Z);
            let (k, tip) = solve(root, target, 0.6, 0.5, pole);
            let prefer = 1.4 * (u() - 0.5);
            let turns = ((prefer - 0.7).max(-0.8), (prefer + 0.7).min(0.8));
            let floor = tip.y + 0.01;
            let (k2, theta) = knee_above(root, k, tip, floor, turns, prefer);
            assert!((theta >= turns.0 - 1e-6 && theta <= turns.1 + 1e-6) || theta == 0.0);
            if k2.y >= floor - 1e-5 || k.y >= floor {
                continue;
            }
            capped += 1;
            let (lo, hi) = if prefer > 0.0 {
                (turns.0.max(0.0), turns.1)
            } else if prefer < 0.0 {
                (turns.0, turns.1.min(0.0))
            } else {
                turns
            };
            for i in 0..=40 {
                let a = lo + (hi - lo) * i as f32 / 40.0;
                let other = turn_knee(root, k, tip, a);
                assert!(other.y <= k2.y + 1e-4, "turn {a} stands the knee at {} over {theta}'s {}", other.y, k2.y);
            }
        }
        assert!(capped > 100, "the cases need capped turns: {capped}");
    }

    #[test]
    fn knee_clearance_is_the_highest_turn_within_its_limit() {
        // Chains bent every way to feet all round: the clearance is the highest the knee
        // stands over the tip turned anywhere within ±max_turn (sampled every half degree).
        let mut u = crate::test_stream(0x9e37_79b9_7f4a_7c15);
        let root = Vec3::new(0.0, 1.0, 0.0);
        for _ in 0..500 {
            let target = Vec3::new(u() - 0.5, 0.2 + 0.7 * u(), 1.6 * u() - 0.8);
            let pole = Vec3::new(u() - 0.5, u() - 0.5, u() - 0.5).normalize_or(Vec3::Z);
            let max_turn = 0.8 * u();
            let got = knee_clearance(root, target, 0.6, 0.45, pole, 0.97, max_turn);
            let (k, tip) = solve_soft(root, target, 0.6, 0.45, pole, 0.97);
            let steps = (max_turn.to_degrees() * 2.0).ceil().max(1.0) as i32;
            let best = (-steps..=steps)
                .map(|i| turn_knee(root, k, tip, max_turn * i as f32 / steps as f32).y - tip.y)
                .fold(f32::MIN, f32::max);
            assert!(got >= best - 1e-4 && got <= best + 2e-3, "{got} vs {best} within {max_turn}");
        }
    }

    #[test]
    fn unreachable_targets_straighten_towards_them() {
        let (k, tip) = solve(Vec3::ZERO, Vec3::new(0.0, -5.0, 0.0), 1.0, 1.0, Vec3::Z);
        assert!((k - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-6);
        assert!((tip - Vec3::new(0.0, -2.0, 0.0)).length() < 1e-6);
        // Just inside and just outside reach give nearly the same pose: no pop.
        let (_, a) = solve(Vec3::ZERO, Vec3::new(0.0, -1.9999, 0.0), 1.0, 1.0, Vec3::Z);
        assert!(a.distance(tip) < 1e-2);
        // Too close: lengths still hold.
        let (k, tip) = solve(Vec3::ZERO, Vec3::new(0.0, -0.01, 0.0), 1.0, 0.5, Vec3::Z);
        assert!((k.length() - 1.0).abs() < 1e-5 && (tip.distance(k) - 0.5).abs() < 1e-5);
    }
}
