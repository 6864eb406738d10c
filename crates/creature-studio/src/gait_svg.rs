//! `creature gait`: a footfall (Hildebrand) diagram of a walker's gait, measured from the live
//! animator: one row per foot, its stance as bars over two gait cycles, with the gait's name,
//! Froude number, frequency, and each foot's measured duty factor and touch-down phase.

use creature::{Animator, Control, Creature, Flat, LimbKind, Pose};

/// A measured footfall pattern.
pub struct Footfall {
    /// Foot names, one row each: left feet front to back, then right feet front to back.
    pub names: Vec<String>,
    /// Whether each foot is planted at each tick, over two cycles.
    pub stance: Vec<Vec<bool>>,
    /// Share of the ticks each foot is planted.
    pub duty: Vec<f32>,
    /// Each foot's first touch-down, as a phase of the cycle after the first row's.
    pub phase: Vec<f32>,
    /// The gait's name.
    pub gait: String,
    /// Froude number, gait cycles per second and speed (m/s).
    pub froude: f32,
    /// See `froude`.
    pub frequency: f32,
    /// See `froude`.
    pub speed: f32,
}

/// Runs `c` at `speed` on flat ground for four seconds, then records two gait cycles.
pub fn measure(c: &Creature, speed: f32) -> Result<Footfall, String> {
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(format!("--speed must be a number of metres per second, 0 or more (got {speed})"));
    }
    let mut legs: Vec<usize> = (0..c.limbs.len()).filter(|&i| c.limbs[i].kind == LimbKind::Leg).collect();
    if legs.is_empty() {
        return Err(format!("this {} creature has no walking legs, so no gait (legless walkers slither)", c.kind()));
    }
    legs.sort_by_key(|&i| (c.limbs[i].side != Some(creature::Side::Left), c.limbs[i].pair));
    let ground = Flat::default();
    let mut anim = Animator::new(c, &ground);
    let mut pose = Pose::rest(c);
    let control = Control { forward: speed, turn: 0.0 };
    for _ in 0..240 {
        anim.tick(c, &ground, control, &mut pose);
    }
    let f = anim.frequency().max(1e-3);
    let per_cycle = (1.0 / (f * anim.step)).round().max(2.0) as usize;
    let mut stance = vec![Vec::with_capacity(2 * per_cycle); legs.len()];
    for _ in 0..2 * per_cycle {
        anim.tick(c, &ground, control, &mut pose);
        for (row, &i) in stance.iter_mut().zip(&legs) {
            row.push(!anim.foot_stepping(c, i).unwrap_or(false));
        }
    }
    let duty = stance.iter().map(|r| r.iter().filter(|&&p| p).count() as f32 / r.len() as f32).collect();
    let touch = |r: &[bool]| (1..r.len()).find(|&k| r[k] && !r[k - 1]);
    let first = touch(&stance[0]).unwrap_or(0);
    let phase = stance
        .iter()
        .map(|r| touch(r).map_or(0.0, |k| ((k as f32 - first as f32) / per_cycle as f32).rem_euclid(1.0)))
        .collect();
    Ok(Footfall {
        names: legs.iter().map(|&i| c.limbs[i].name.clone()).collect(),
        stance,
        duty,
        phase,
        gait: anim.gait_name(c).map_or("none", |g| g.name()).to_owned(),
        froude: anim.froude(),
        frequency: f,
        speed,
    })
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The diagram as an SVG document.
#[must_use]
pub fn svg(f: &Footfall, title: &str) -> String {
    let (left, width, row, top) = (96.0, 600.0, 22.0, 40.0);
    let rows = f.names.len() as f32;
    let caption_lines = f.names.len().div_ceil(2) + 1;
    let height = top + rows * row + 20.0 + 18.0 * caption_lines as f32 + 10.0;
    let mut s = String::new();
    s.push_str(&format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{height}\" viewBox=\"0 0 {w} {height}\" font-family=\"sans-serif\" font-size=\"13\">\n",
        w = left + width + 20.0
    ));
    s.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    s.push_str(&format!(
        "<text x=\"{left}\" y=\"22\" font-size=\"15\" font-weight=\"bold\">{}</text>\n",
        escape(title)
    ));
    // Cycle boundaries.
    for k in 0..=2 {
        let x = left + width * k as f32 / 2.0;
        s.push_str(&format!(
            "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#999\" stroke-dasharray=\"3,3\"/>\n",
            top - 4.0,
            top + rows * row
        ));
    }
    for (r, (name, st)) in f.names.iter().zip(&f.stance).enumerate() {
        let y = top + r as f32 * row;
        s.push_str(&format!("<text x=\"8\" y=\"{}\">{}</text>\n", y + 15.0, escape(name)));
        let n = st.len() as f32;
        let mut k = 0;
        while k < st.len() {
            if st[k] {
                let start = k;
                while k < st.len() && st[k] {
                    k += 1;
                }
                let x = left + width * start as f32 / n;
                let w = width * (k - start) as f32 / n;
                s.push_str(&format!(
                    "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"{w:.1}\" height=\"{:.1}\" fill=\"#335\"/>\n",
                    y + 4.0,
                    row - 8.0
                ));
            } else {
                k += 1;
            }
        }
    }
    let mut y = top + rows * row + 22.0;
    s.push_str(&format!(
        "<text x=\"8\" y=\"{y}\">{}: Froude number {:.2}, {:.2} cycles/s, {:.2} m/s; bars: stance over two cycles</text>\n",
        escape(&f.gait),
        f.froude,
        f.frequency,
        f.speed
    ));
    for pair in f.names.iter().zip(f.duty.iter().zip(&f.phase)).collect::<Vec<_>>().chunks(2) {
        y += 18.0;
        let text: Vec<String> =
            pair.iter().map(|(n, (d, p))| format!("{}: duty {d:.2}, phase {p:.2}", escape(n))).collect();
        s.push_str(&format!("<text x=\"8\" y=\"{y}\">{}</text>\n", text.join("    ")));
    }
    s.push_str("</svg>\n");
    s
}
