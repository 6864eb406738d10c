//! Motion figures measured from an exported `.glb`, read back as an engine would
//! ([`crate::read`]): every clip's keys composed into world transforms, then the swimmers' Strouhal
//! number, tail-tip amplitude and body-wave phase, the flyers' Strouhal number and bank, the
//! fastest joint turn and the seam. The creature supplies only rest geometry (which joints are
//! fins, where a wing's tip sits beyond its last joint, the body's cross-sections).

use std::f32::consts::TAU;

use creature::{Creature, Kind, LimbKind};
use glam::{Mat4, Quat, Vec3};

/// Standard gravity, m/s².
const G: f32 = 9.81;

/// What one clip shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClipFigures {
    /// The clip's name.
    pub name: String,
    /// Duration, seconds.
    pub duration: f32,
    /// Mean horizontal speed of the root, m/s.
    pub speed: f32,
    /// Mean turn rate of the root, rad/s (positive left).
    pub turn: f32,
    /// Frequency of the tail's (swimmers) or wing tip's (flappers) motion: the strongest
    /// whole number of cycles over the clip, Hz.
    pub freq: f32,
    /// Peak-to-peak excursion of the tail tip sideways off the line of travel (swimmers; in
    /// clips that turn, off the line from the first key's root to the last's) or the wing tip up and down
    /// relative to the shoulder (flyers), metres.
    pub amplitude: f32,
    /// `freq · amplitude / speed` (infinite at no speed).
    pub strouhal: f32,
    /// Swimmers: whether the body wave's phase lags more at each spine joint, head to tail.
    pub phase_monotonic: bool,
    /// Mean bank (roll about the heading) over the clip, radians, positive left side up.
    pub bank: f32,
    /// The coordinated bank `atan(v·ω/g)` for the clip's speed and turn rate, signed as
    /// `bank`.
    pub coordinated_bank: f32,
    /// Largest rotation of any joint but the root (buzzing wings aside) between neighbouring
    /// keys, per 60 Hz tick, degrees.
    pub max_tick_turn_deg: f32,
    /// The clip's seam before closing (its `seam_deg` extra), degrees.
    pub seam_deg: f32,
    /// Keys at which a fin or wing joint lies inside the body's cross-section at its bone.
    pub through_body: usize,
}

/// One clip's keys: local rotations and translations per node.
struct Keys {
    name: String,
    times: Vec<f32>,
    world: Vec<Vec<Mat4>>,
    local_rot: Vec<Vec<Quat>>,
    seam: f32,
}

fn read(bytes: &[u8]) -> Result<(Vec<String>, Vec<Keys>), String> {
    let g = crate::read::read_glb(bytes)?;
    let names = g.nodes.iter().map(|n| n.name.clone()).collect();
    let clips = g
        .clips
        .iter()
        .enumerate()
        .map(|(ci, k)| Keys {
            name: k.name.clone(),
            times: k.times.clone(),
            world: (0..k.times.len()).map(|i| g.world(Some(ci), i)).collect(),
            local_rot: (0..k.times.len()).map(|i| g.local_rotations(Some(ci), i)).collect(),
            seam: k.extras["seam_deg"].as_f64().unwrap_or(0.0) as f32,
        })
        .collect();
    Ok((names, clips))
}

/// Amplitude and phase of `x` at `k` cycles over its samples (the last sample repeats the
/// first and is left out).
fn fourier(x: &[f32], k: usize) -> (f32, f32) {
    let n = x.len().saturating_sub(1).max(1);
    let (mut re, mut im) = (0.0f32, 0.0f32);
    for (i, v) in x.iter().take(n).enumerate() {
        let th = TAU * (k * i) as f32 / n as f32;
        re += v * th.cos();
        im += v * th.sin();
    }
    (2.0 * (re * re + im * im).sqrt() / n as f32, im.atan2(re))
}

/// The whole number of cycles (1 to a third of the samples) at which `x` is strongest.
fn strongest(x: &[f32]) -> usize {
    let top = (x.len() / 3).max(1);
    (1..=top).max_by(|&a, &b| fourier(x, a).0.total_cmp(&fourier(x, b).0)).unwrap_or(1)
}

fn peak_to_peak(x: &[f32]) -> f32 {
    let (lo, hi) = x.iter().fold((f32::MAX, f32::MIN), |(l, h), &v| (l.min(v), h.max(v)));
    hi - lo
}

/// Every clip's figures, from the file's bytes and the creature it was made from.
///
/// # Errors
/// If the bytes are not a glTF file with animations over the creature's joints.
pub fn clip_figures(c: &Creature, glb: &[u8]) -> Result<Vec<ClipFigures>, String> {
    let (names, clips) = read(glb)?;
    let node = |name: &str| names.iter().position(|n| n == name).ok_or_else(|| format!("no node `{name}`"));
    let joint_node: Vec<usize> = c.skeleton.names.iter().map(|n| node(n)).collect::<Result<_, _>>()?;
    let root = joint_node[0];
    let rest = c.skeleton.rest_model();
    let buzz: Vec<usize> = if c.motion.buzzing {
        c.limbs
            .iter()
            .filter(|l| l.kind == LimbKind::Wing)
            .flat_map(|l| l.joints.iter().map(|&j| joint_node[j]))
            .collect()
    } else {
        Vec::new()
    };
    // Fins and wings: each joint past the root, with its parent spine joint and the body's
    // half-width and half-height (and centre height) around that bone, in its rest frame.
    let body = c.body_part();
    let mut probes: Vec<(usize, usize, [f32; 4])> = Vec::new();
    for l in c.limbs.iter().filter(|l| matches!(l.kind, LimbKind::Wing | LimbKind::DorsalFin | LimbKind::PectoralFin)) {
        let Some(spine) = c.spine.get(l.spine_index).copied() else { continue };
        let Some(b) = body else { continue };
        let inv = rest[spine].inverse();
        let bone = c.body_length / c.spine.len() as f32;
        let local: Vec<Vec3> = c.mesh.positions[b.vertices.clone()]
            .iter()
            .map(|p| inv.transform_point3(*p))
            .filter(|p| p.z.abs() < 0.5 * bone)
            .collect();
        if local.is_empty() {
            continue;
        }
        let (lo, hi) = local.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
        let (hw, hh, cy) = (0.5 * (hi.x - lo.x), 0.5 * (hi.y - lo.y), 0.5 * (hi.y + lo.y));
        for &j in l.joints.iter().skip(1) {
            let p = inv.transform_point3(Vec3::from(rest[j].translation));
            // Only joints that lie outside the section at rest can be checked.
            if (p.x / hw).powi(2) + ((p.y - cy) / hh).powi(2) > 1.0 {
                probes.push((joint_node[j], joint_node[spine], [hw, hh, cy, bone]));
            }
        }
    }
    let tail_tip = c.limbs.iter().find(|l| l.kind == LimbKind::TailFin).map(|l| joint_node[l.joints[0]]);
    let spine_nodes: Vec<usize> = c.spine.iter().map(|&j| joint_node[j]).collect();
    let wing = c.limbs.iter().find(|l| l.kind == LimbKind::Wing && l.side == Some(creature::Side::Left)).map(|l| {
        let last = *l.joints.last().expect("wings have joints");
        (joint_node[l.joints[0]], joint_node[last], rest[last].inverse().transform_point3(l.tip))
    });

    let mut out = Vec::new();
    for k in &clips {
        let n = k.times.len();
        if n < 3 {
            continue;
        }
        let duration = k.times[n - 1] - k.times[0];
        let root_at = |i: usize| k.world[i][root];
        // Root motion: speed over the ground and heading change.
        let pos: Vec<Vec3> = (0..n).map(|i| root_at(i).w_axis.truncate()).collect();
        let travel: f32 = pos.windows(2).map(|w| (w[1] - w[0]).with_y(0.0).length()).sum();
        let heading = |i: usize| {
            let f = root_at(i).z_axis.truncate();
            f.x.atan2(f.z)
        };
        let mut turned = 0.0;
        for i in 1..n {
            let mut d = heading(i) - heading(i - 1);
            d = (d + std::f32::consts::PI).rem_euclid(TAU) - std::f32::consts::PI;
            turned += d;
        }
        let speed = travel / duration.max(1e-6);
        let turn = turned / duration.max(1e-6);
        let bank = (0..n - 1).map(|i| root_at(i).x_axis.truncate().normalize().y.asin()).sum::<f32>() / (n - 1) as f32;
        let coordinated_bank = -(speed * turn / G).atan();
        // Sideways off the clip's straight line of travel (the root itself sways with a
        // swimmer's body wave).
        let along = (pos[n - 1] - pos[0]).with_y(0.0);
        let dir = if along.length() > 1e-6 {
            along.normalize()
        } else {
            root_at(0).z_axis.truncate().with_y(0.0).normalize_or(Vec3::Z)
        };
        let side = Vec3::new(dir.z, 0.0, -dir.x);
        // In the root's frame.
        let in_root = |i: usize, p: Vec3| root_at(i).inverse().transform_point3(p);
        let (mut freq, mut amplitude, mut phase_monotonic) = (0.0, 0.0, false);
        match c.kind() {
            Kind::Swimming => {
                if let Some(t) = tail_tip {
                    let x: Vec<f32> = (0..n).map(|i| k.world[i][t].w_axis.truncate().dot(side)).collect();
                    let cycles = strongest(&x);
                    freq = cycles as f32 / duration.max(1e-6);
                    amplitude = peak_to_peak(&x);
                    // The wave's phase at each spine joint and the tail tip, unwrapped: each
                    // lags the one before it.
                    let mut last = f32::MIN;
                    phase_monotonic = true;
                    for &j in spine_nodes.iter().chain([t].iter()) {
                        let xs: Vec<f32> = (0..n).map(|i| k.world[i][j].w_axis.truncate().dot(side)).collect();
                        let (a, mut ph) = fourier(&xs, cycles);
                        if a < 1e-3 * amplitude {
                            continue;
                        }
                        // For x = sin(θ − δ) the phase is π/2 + δ: it grows with the lag δ.
                        if last > f32::MIN {
                            while ph < last - 0.5 * std::f32::consts::PI {
                                ph += TAU;
                            }
                            if ph <= last {
                                phase_monotonic = false;
                            }
                        }
                        last = ph;
                    }
                }
            }
            Kind::Flying => {
                if let Some((shoulder, last, off)) = wing {
                    let y: Vec<f32> = (0..n)
                        .map(|i| {
                            let tip = k.world[i][last].transform_point3(off);
                            in_root(i, tip).y - in_root(i, k.world[i][shoulder].w_axis.truncate()).y
                        })
                        .collect();
                    freq = strongest(&y) as f32 / duration.max(1e-6);
                    amplitude = peak_to_peak(&y);
                }
            }
            Kind::Walking => {}
        }
        let ticks_per_key = (k.times[1] - k.times[0]) * 60.0;
        let mut max_turn = 0.0f32;
        for i in 1..n {
            for (j, (a, b)) in k.local_rot[i - 1].iter().zip(&k.local_rot[i]).enumerate() {
                if j != root && !buzz.contains(&j) {
                    max_turn = max_turn.max(a.angle_between(*b));
                }
            }
        }
        let mut through_body = 0;
        for i in 0..n {
            let inside = probes.iter().any(|&(j, s, [hw, hh, cy, bone])| {
                let p = k.world[i][s].inverse().transform_point3(k.world[i][j].w_axis.truncate());
                p.z.abs() < bone && (p.x / hw).powi(2) + ((p.y - cy) / hh).powi(2) < 0.8
            });
            through_body += usize::from(inside);
        }
        out.push(ClipFigures {
            name: k.name.clone(),
            duration,
            speed,
            turn,
            freq,
            amplitude,
            strouhal: if speed > 1e-6 { freq * amplitude / speed } else { f32::INFINITY },
            phase_monotonic,
            bank,
            coordinated_bank,
            max_tick_turn_deg: max_turn.to_degrees() / ticks_per_key.max(1e-6),
            seam_deg: k.seam,
            through_body,
        });
    }
    Ok(out)
}
