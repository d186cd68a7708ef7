//! DGRMA's grasp database: top-down parallel-jaw grasps generated from each object's collision
//! primitives, each with a pre-grasp pose backed off along the approach.
//!
//! The action interface keeps the tool pointing down (SPEC §1), so only top-down grasps are
//! executable: candidates vary the jaw's closing axis and where along the face the fingers
//! close. A candidate is kept only if the jaw (8 cm) spans the face with clearance and the pads
//! stay clear of the plate; the object's predefined grasp (the oracle's, proven in the
//! simulator) is always candidate 0.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use serde::{Deserialize, Serialize};

use crate::GraspSpec;

/// Longest jaw opening of the Panda (m) and the clearance kept on each side when closing.
pub const JAW_OPENING: f64 = 0.08;
const CLEARANCE: f64 = 0.005;
/// Half height of the finger pads (m); the pads must stay this far above the object's bottom.
const PAD_HALF: f64 = 0.0125;
/// The hand's underside is 4.5 cm above the TCP: no part of the object may rise above
/// `grasp z + HAND_CLEARANCE`, or the hand would hit it on the way down.
const HAND_CLEARANCE: f64 = 0.04;
/// Smallest sideways tolerance of a kept grasp (m).
const MIN_SLOT: f64 = 0.004;

/// A collision primitive of an object in the object's frame (box half extents, or for an
/// upright capsule: radius, radius, half height with the caps).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Shape {
    pub kind: String,
    pub pos: [f64; 3],
    pub half: [f64; 3],
}

/// One grasp in the object frame.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
pub struct Grasp {
    /// TCP position (m).
    pub pos: [f64; 3],
    /// Jaw yaw (rad); the fingers close along (sin yaw, -cos yaw).
    pub yaw: f64,
    /// Object width between the fingers (m).
    pub width: f64,
    /// Pre-grasp TCP position, backed off along the (vertical) approach.
    pub pregrasp: [f64; 3],
    /// Extent of the grasped face along the jaw's slot, on each side of the TCP (m): how far
    /// the object may slip sideways between the pads and still be held.
    pub slot_tolerance: f64,
}

impl Grasp {
    /// The grasp's closing axis in the object frame.
    pub fn closing_axis(&self) -> [f64; 2] {
        [self.yaw.sin(), -self.yaw.cos()]
    }
}

/// Candidate grasps of one object; `backoff` is the pre-grasp distance (m).
pub fn generate(shapes: &[Shape], predefined: &GraspSpec, backoff: f64) -> Vec<Grasp> {
    let bottom = shapes.iter().map(|s| s.pos[2] - s.half[2]).fold(f64::INFINITY, f64::min);
    let top_all = shapes.iter().map(|s| s.pos[2] + s.half[2]).fold(f64::NEG_INFINITY, f64::max);
    let mk = |pos: [f64; 3], yaw: f64, width: f64, slot: f64| Grasp {
        pos,
        yaw,
        width,
        pregrasp: [pos[0], pos[1], pos[2] + backoff],
        slot_tolerance: slot,
    };
    let mut out = vec![mk(predefined.pos, predefined.yaw, predefined.width, 0.01)];
    // Without DGRMA's simulated robustness filter (±1 cm / ±20° trials), candidates come from
    // the primitive that carries the predefined grasp: a handle or a body, never a cap or a
    // spout that would tip the object over.
    let carries = |s: &&Shape| (0..2).all(|a| (predefined.pos[a] - s.pos[a]).abs() <= s.half[a] + 1e-9);
    let chosen: Vec<&Shape> = if shapes.iter().any(|s| carries(&s)) {
        shapes.iter().filter(carries).collect()
    } else {
        shapes.iter().collect()
    };
    for s in chosen {
        let top = s.pos[2] + s.half[2];
        let depth = (2.0 * s.half[2] - 0.01).clamp(0.0, 0.03);
        let z = top - depth;
        if z - PAD_HALF < bottom + 0.005 || top_all > z + HAND_CLEARANCE {
            continue; // the pads would touch the plate, or the hand the object's top
        }
        if s.kind == "capsule" {
            let width = 2.0 * s.half[0];
            if width <= JAW_OPENING - 2.0 * CLEARANCE {
                for k in 0..4 {
                    out.push(mk([s.pos[0], s.pos[1], z], k as f64 * FRAC_PI_4, width, 0.2 * s.half[0]));
                }
            }
            continue;
        }
        // closing along the box's y axis (yaw 0) or its x axis (yaw pi/2)
        for (yaw, close, slide) in [(0.0, 1usize, 0usize), (FRAC_PI_2, 0, 1)] {
            let width = 2.0 * s.half[close];
            if !(0.01..=JAW_OPENING - 2.0 * CLEARANCE).contains(&width) {
                continue;
            }
            let reach = (s.half[slide] - 0.015).max(0.0);
            let n = ((reach / 0.015).floor() as i32).min(3);
            for i in -n..=n {
                let off = i as f64 * 0.015;
                let mut p = [s.pos[0], s.pos[1], z];
                p[slide] += off;
                let slot = (s.half[slide] - off.abs() - 0.0095).max(0.0);
                if slot >= MIN_SLOT {
                    out.push(mk(p, yaw, width, slot));
                }
            }
        }
    }
    out
}

/// Version of the generator: a cached database of another version is rebuilt.
pub const VERSION: u32 = 3;

/// Every object's candidates, in object-id order (serialised as the cache file).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
pub struct GraspDatabase {
    pub version: u32,
    pub backoff: f64,
    pub objects: Vec<Vec<Grasp>>,
}

impl GraspDatabase {
    pub fn build(shapes: &[Vec<Shape>], predefined: &[GraspSpec], backoff: f64) -> Self {
        let objects = shapes.iter().zip(predefined).map(|(s, g)| generate(s, g, backoff)).collect();
        GraspDatabase { version: VERSION, backoff, objects }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(half: [f64; 3]) -> Vec<Shape> {
        vec![Shape { kind: "box".into(), pos: [0.0; 3], half }]
    }

    #[test]
    fn grasps_lie_on_the_object_and_fit_the_jaw() {
        let shapes = boxed([0.0445, 0.019, 0.0875]); // the sugar box
        let pre = GraspSpec { pos: [0.0, 0.0, 0.06], yaw: 0.0, width: 0.038 };
        let g = generate(&shapes, &pre, 0.06);
        assert!(g.len() >= 4, "{}", g.len());
        for c in &g[1..] {
            assert!(c.width <= JAW_OPENING - 2.0 * CLEARANCE);
            assert!(c.pos[0].abs() <= 0.0445 && c.pos[1].abs() <= 0.019, "{c:?} off the face");
            assert!(c.pos[2] < 0.0875 && c.pos[2] > -0.0875 + PAD_HALF);
            assert!((c.pregrasp[2] - c.pos[2] - 0.06).abs() < 1e-12);
            // the 8.9 cm side does not fit between the fingers: only closing along y
            assert_eq!(c.yaw, 0.0);
            assert!((c.width - 0.038).abs() < 1e-12);
        }
    }

    #[test]
    fn grasps_low_on_a_body_under_a_neck_are_dropped() {
        // a bottle: body, shoulder, cap; the hand would hit the cap if grasping the body low
        let shapes = vec![
            Shape { kind: "box".into(), pos: [0.0, 0.0, -0.025], half: [0.0475, 0.029, 0.07] },
            Shape { kind: "box".into(), pos: [0.0, 0.0, 0.06], half: [0.03, 0.022, 0.015] },
            Shape { kind: "box".into(), pos: [0.0, 0.0, 0.085], half: [0.011, 0.011, 0.01] },
        ];
        let pre = GraspSpec { pos: [0.0, 0.0, 0.055], yaw: 0.0, width: 0.044 };
        let g = generate(&shapes, &pre, 0.06);
        assert!(g.len() > 1);
        assert!(g.iter().all(|c| c.pos[2] + HAND_CLEARANCE >= 0.095 - 1e-9), "{g:?}");
        assert!(g[1..].iter().all(|c| c.slot_tolerance >= MIN_SLOT));
    }

    #[test]
    fn a_wide_flat_box_has_no_generated_grasp_but_keeps_the_predefined_one() {
        let pre = GraspSpec { pos: [0.0, 0.0, 0.0], yaw: 0.0, width: 0.05 };
        let g = generate(&boxed([0.2, 0.2, 0.02]), &pre, 0.06);
        assert_eq!(g.len(), 1);
        assert_eq!(g[0].pos, pre.pos);
    }

    #[test]
    fn capsules_give_grasps_at_several_yaws() {
        let shapes = vec![Shape { kind: "capsule".into(), pos: [0.0; 3], half: [0.033, 0.033, 0.05] }];
        let pre = GraspSpec { pos: [0.0, 0.0, 0.008], yaw: 0.0, width: 0.066 };
        let g = generate(&shapes, &pre, 0.06);
        assert_eq!(g.len(), 5);
        let axis = g[2].closing_axis();
        assert!(((axis[0] * axis[0] + axis[1] * axis[1]) - 1.0).abs() < 1e-12);
    }
}
