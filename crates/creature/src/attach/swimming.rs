//! Fin placement for swimmers (thesis 4.2.2): dorsal fins on the top sockets and pectoral
//! pairs on the side sockets of free bones, no two of a sort overlapping along the body; the
//! tail fin on the tail tip.

use super::{Station, overlaps, pick};
use crate::limb_genes::{DorsalStyle, PectoralStyle, SwimGenes};

/// A planned fin: its station and the range of `z` its chord covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedFin {
    /// Which fin of the genome's list.
    pub gene: usize,
    /// Index into the stations.
    pub station: usize,
    /// Chord length.
    pub chord: f32,
    /// Span (height or reach) length.
    pub span: f32,
    /// Range of `z` it covers.
    pub z_range: (f32, f32),
}

/// The outcome of placement.
#[derive(Clone, Debug, PartialEq)]
pub struct SwimPlan {
    /// Dorsal fins placed.
    pub dorsal: Vec<PlannedFin>,
    /// Pectoral pairs placed.
    pub pectoral: Vec<PlannedFin>,
}

/// Dorsal fin `(span, chord)` per body length, before the genome scale.
#[must_use]
pub fn dorsal_size(style: DorsalStyle) -> (f32, f32) {
    match style {
        DorsalStyle::Shark => (0.2, 0.22),
        DorsalStyle::Sail => (0.11, 0.38),
    }
}

/// Pectoral fin `(span, chord)` per body length, before the genome scale.
#[must_use]
pub fn pectoral_size(style: PectoralStyle) -> (f32, f32) {
    match style {
        PectoralStyle::Blade => (0.24, 0.12),
        PectoralStyle::Paddle => (0.18, 0.16),
    }
}

fn place<S: Copy>(
    stations: &[Station],
    fins: &[crate::limb_genes::Fin<S>],
    size: impl Fn(S) -> (f32, f32),
    body_length: f32,
    front: f32,
    gap: f32,
) -> Vec<PlannedFin> {
    let mut out: Vec<PlannedFin> = Vec::new();
    for (gi, f) in fins.iter().enumerate() {
        let (span, chord) = size(f.style);
        let span = span * f.scale[0] * body_length;
        let chord = chord * f.scale[2] * body_length;
        // The chord runs from half ahead of the socket to a bit more than half behind it.
        let range = |i: usize| (stations[i].z - 0.65 * chord, stations[i].z + 0.5 * chord);
        let free: Vec<usize> = (0..stations.len())
            .filter(|&i| {
                stations[i].width > 0.0
                    && range(i).1 <= front
                    && out.iter().all(|o| !overlaps((o.z_range.0 - gap, o.z_range.1 + gap), range(i)))
            })
            .collect();
        if let Some(i) = pick(&free, f.bone) {
            out.push(PlannedFin { gene: gi, station: i, chord, span, z_range: range(i) });
        }
    }
    out
}

/// How far behind the nose a dorsal fin's leading edge stays, per body length: a fin reaching
/// over the head (a shallow one above all) would hang over the eyes.
pub const DORSAL_BEHIND_NOSE: f32 = 0.12;

/// The least gap between two pectoral fins' chords along the body, per body length: the body
/// wave bends the body between them and brings them closer than at rest (the gap a fin's
/// chord range keeps is shortened by the bend's projection).
pub const PECTORAL_GAP: f32 = 0.1;

/// Places dorsal and pectoral fins on a body whose nose is at `nose_z`.
#[must_use]
pub fn plan(stations: &[Station], body_length: f32, nose_z: f32, g: &SwimGenes) -> SwimPlan {
    let front = nose_z - DORSAL_BEHIND_NOSE * body_length;
    SwimPlan {
        dorsal: place(stations, &g.dorsal, dorsal_size, body_length, front, 0.0),
        pectoral: place(stations, &g.pectoral, pectoral_size, body_length, f32::INFINITY, PECTORAL_GAP * body_length),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limb_genes::{Fin, TailStyle};

    #[test]
    fn fins_of_a_sort_never_overlap() {
        let st: Vec<Station> = (0..9)
            .map(|i| Station { spine_index: i + 1, z: 0.45 - 0.1 * i as f32, width: 0.1, height: 1.0, hip_x: 0.05 })
            .collect();
        let fin = |b: f32| Fin { style: DorsalStyle::Sail, bone: b, scale: [1.0, 1.0, 1.5] };
        let g = SwimGenes {
            dorsal: vec![fin(0.0), fin(0.0), fin(0.0)],
            pectoral: vec![Fin { style: PectoralStyle::Blade, bone: 0.9, scale: [1.0; 3] }],
            tail: Fin { style: TailStyle::Fan, bone: 0.0, scale: [1.0; 3] },
        };
        let p = plan(&st, 1.0, 1.0, &g);
        assert!(!p.dorsal.is_empty() && p.dorsal.len() < 3, "long sails cannot all fit: {p:?}");
        for (a, f) in p.dorsal.iter().enumerate() {
            for h in &p.dorsal[a + 1..] {
                assert!(!overlaps(f.z_range, h.z_range));
            }
        }
        assert_eq!(p.pectoral.len(), 1);
    }

    #[test]
    fn dorsal_fins_keep_behind_the_head() {
        let st: Vec<Station> = (0..9)
            .map(|i| Station { spine_index: i + 1, z: 0.45 - 0.1 * i as f32, width: 0.1, height: 1.0, hip_x: 0.05 })
            .collect();
        let g = SwimGenes {
            dorsal: vec![Fin { style: DorsalStyle::Shark, bone: 0.0, scale: [1.0; 3] }],
            pectoral: vec![Fin { style: PectoralStyle::Blade, bone: 0.0, scale: [1.0; 3] }],
            tail: Fin { style: TailStyle::Fan, bone: 0.0, scale: [1.0; 3] },
        };
        // The front-most station takes the fin when the nose is far ahead, never when the
        // fin would reach over the head; pectoral fins may sit anywhere.
        let far = plan(&st, 1.0, 2.0, &g);
        assert_eq!(far.dorsal[0].station, 0);
        let near = plan(&st, 1.0, 0.55, &g);
        assert!(near.dorsal[0].station > 0);
        assert!(near.dorsal[0].z_range.1 <= 0.55 - DORSAL_BEHIND_NOSE + 1e-6);
        assert_eq!(near.pectoral[0].station, 0);
    }

    #[test]
    fn pectoral_pairs_keep_a_gap_the_wave_cannot_close() {
        let st: Vec<Station> = (0..12)
            .map(|i| Station { spine_index: i + 1, z: 0.5 - 0.08 * i as f32, width: 0.1, height: 1.0, hip_x: 0.05 })
            .collect();
        let fin = |b: f32| Fin { style: PectoralStyle::Paddle, bone: b, scale: [1.0; 3] };
        let g = SwimGenes {
            dorsal: Vec::new(),
            pectoral: vec![fin(0.0), fin(0.3), fin(0.6), fin(0.9)],
            tail: Fin { style: TailStyle::Fan, bone: 0.0, scale: [1.0; 3] },
        };
        let p = plan(&st, 1.0, 1.0, &g);
        assert!(p.pectoral.len() >= 2, "{p:?}");
        for (a, f) in p.pectoral.iter().enumerate() {
            for h in &p.pectoral[a + 1..] {
                let gap = (f.z_range.0 - h.z_range.1).max(h.z_range.0 - f.z_range.1);
                assert!(gap >= PECTORAL_GAP - 1e-6, "{gap} between {f:?} and {h:?}");
            }
        }
    }
}
