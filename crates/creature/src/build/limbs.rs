//! Stage 4, the limbs (thesis 4.2): takes the assembly, the body's rig and the sockets on the
//! bent skin, and the ride height; adds the legs, arms, wings and fins the genome's limb plan
//! asks for, and gives a walker's [`WalkPlan`]. The placement itself lives in
//! [`crate::attach`] (where on the body each limb goes, from the [`Station`]s: the inner spine
//! bones seen from the ground); [`crate::assemble`] turns what it places into parts (joints,
//! geometry, skin and a [`crate::Limb`] each). This stage builds the stations and hands them
//! over, and for walkers takes back the accessories a leg would strike and places the legs
//! again under what is left.

use super::accessories::struck_accessories;
use super::body::Body;
use crate::assemble::{self, Assembly, BodyInfo};
use crate::attach::Station;
use crate::attach::walking::{Fixes, WalkPlan};
use crate::genome::Genome;
use crate::limb_genes::Limbs;
use crate::rig::autorig::Socket;

/// Adds the limbs to `asm`, placed from the inner bones' `sockets` with the body `ride`
/// above the ground; `fixes` says which of the fixes to the thesis' placement apply.
pub(super) fn attach(
    asm: &mut Assembly,
    g: &Genome,
    body: &Body,
    sockets: &[Socket],
    ride: f32,
    fixes: Fixes,
) -> Option<WalkPlan> {
    let (kind, n, length) = (g.kind, body.bones, body.length);
    let centre_spine = if kind.centre_rooted() { n / 2 } else { (n - 1) / 2 };
    let stations: Vec<Station> = (1..n - 1)
        .map(|k| {
            let left = &sockets[(k - 1) * 3];
            Station {
                spine_index: k,
                z: left.position.z,
                width: body.hip_widths[k],
                height: left.position.y + ride,
                hip_x: left.position.x,
            }
        })
        .collect();
    let info = BodyInfo {
        centre_station: centre_spine - 1,
        stations,
        sockets,
        spine: &body.rig.spine,
        centre_spine,
        length,
        ride,
        tail_tip: asm.positions[body.tail_vertex],
    };
    match &g.limbs {
        Limbs::Walking(w) => {
            // Accessories a leg would strike come off, and the legs are placed again under
            // the centre of mass of what is left (after a second try, every accessory).
            let mut mark = asm.mark();
            let mut plan = assemble::walking(asm, &info, w, g.speed_factor, fixes);
            for round in 0..3 {
                let mut struck = struck_accessories(asm, length);
                if struck.is_empty() {
                    break;
                }
                if round == 2 {
                    struck = (0..asm.parts.len())
                        .filter(|&k| asm.parts[k].kind.is_accessory())
                        .map(|k| (k, vec![true; asm.parts[k].vertices.len()]))
                        .collect();
                }
                asm.truncate(&mark);
                for (k, gone) in struck.iter().rev() {
                    asm.remove_vertices(*k, gone);
                }
                // The legs of the next round go on what is left: a mark taken before the
                // accessories shrank would keep some of them when taken back.
                mark = asm.mark();
                plan = assemble::walking(asm, &info, w, g.speed_factor, fixes);
            }
            Some(plan)
        }
        Limbs::Flying(f) => {
            assemble::flying(asm, &info, f);
            None
        }
        Limbs::Swimming(sw) => {
            assemble::swimming(asm, &info, sw);
            None
        }
    }
}
