//! Classical dynamic-grasping baselines for the move-and-grasp benchmark.
//!
//! Every baseline is a [`Controller`]: each control step it reads an [`Obs`] (the ground-truth
//! state the RL policies see in state mode, as plain numbers) and returns the same robot action
//! `[x, y, z, θ, g]` as a learned policy, under the same velocity limits, so comparisons are
//! fair. [`act_batch`] runs one controller per environment in parallel with rayon.
//!
//! - `kinematics`: the Panda's forward kinematics and Jacobian (same parameters as the scene).
//! - `ukf`: the unscented Kalman filter over the object's planar motion.
//! - `ukf_cp`: UKF+CP, prediction plus a PID tracker and a top-down grasp.

pub mod dgrma;
pub mod grasp_db;
pub mod kinematics;
pub mod lstm;
pub mod reachability;
pub mod ukf;
pub mod ukf_cp;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Length of one observation row handed over by the environment.
pub const OBS_DIM: usize = 19;

#[derive(Debug, Error, PartialEq)]
pub enum ObsError {
    #[error("observation row has {got} numbers, expected {OBS_DIM}")]
    Length { got: usize },
    #[error("observation row holds a non-finite number at column {0}")]
    NotFinite(usize),
    #[error("object id {id} has no grasp (the table has {n} objects)")]
    Object { id: usize, n: usize },
}

/// One environment's state at a control step, world frame (robot base at the origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obs {
    /// Control steps since the episode began (0 on the first step of an episode).
    pub step: u32,
    pub tcp: [f64; 3],
    pub tcp_yaw: f64,
    /// Jaw opening (m, sum of both fingers).
    pub jaw: f64,
    pub obj_pos: [f64; 3],
    pub obj_yaw: f64,
    pub obj_id: usize,
    /// Object height at the episode's start (success means lifting it above this).
    pub obj_z0: f64,
    /// Arm joint angles (rad).
    pub q: [f64; 7],
}

impl Obs {
    /// Parses `[step, tcp x y z, tcp yaw, jaw, obj x y z, obj yaw, obj id, obj z0, q1..q7]`.
    pub fn from_row(r: &[f64]) -> Result<Obs, ObsError> {
        if r.len() != OBS_DIM {
            return Err(ObsError::Length { got: r.len() });
        }
        if let Some(i) = r.iter().position(|x| !x.is_finite()) {
            return Err(ObsError::NotFinite(i));
        }
        Ok(Obs {
            step: r[0].max(0.0) as u32,
            tcp: [r[1], r[2], r[3]],
            tcp_yaw: r[4],
            jaw: r[5],
            obj_pos: [r[6], r[7], r[8]],
            obj_yaw: r[9],
            obj_id: r[10].max(0.0) as usize,
            obj_z0: r[11],
            q: [r[12], r[13], r[14], r[15], r[16], r[17], r[18]],
        })
    }
}

/// The robot action `[x, y, z, θ, g]` in [-1, 1]: TCP velocity in the object's yaw frame over
/// the speed limit, yaw rate over its limit, and the gripper (> 0 open).
pub type Action = [f64; 5];

/// The action interface's limits, as configured in the environment.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    pub control_dt: f64,
    pub robot_speed: f64,
    pub robot_yaw_rate: f64,
    pub area_low: [f64; 3],
    pub area_high: [f64; 3],
    /// The environment keeps the commanded jaw yaw within ±this (rad).
    pub jaw_yaw_limit: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            control_dt: 0.05,
            robot_speed: 0.15,
            robot_yaw_rate: 0.75,
            area_low: [0.2, -0.5, 0.055],
            area_high: [0.6, 0.5, 0.3],
            jaw_yaw_limit: 2.6,
        }
    }
}

impl Limits {
    /// The jaw yaw to aim for: of the two equivalent yaws of a parallel jaw (`desired` and
    /// `desired + pi`), the one nearer `current` that stays inside the jaw's yaw range.
    pub fn jaw_target(&self, current: f64, desired: f64) -> f64 {
        let near = current + ukf::wrap(2.0 * (desired - current)) / 2.0;
        let other = near - std::f64::consts::PI * (near - current).signum();
        let lim = self.jaw_yaw_limit - 0.1;
        if near.abs() <= lim || other.abs() > lim {
            near
        } else {
            other
        }
    }

    /// Turns a world-frame TCP velocity and yaw rate into a normalised action.
    pub fn action(&self, v_world: [f64; 3], yaw_rate: f64, obj_yaw: f64, open: bool) -> Action {
        let (c, s) = (obj_yaw.cos(), obj_yaw.sin());
        // the action is expressed in the object's yaw frame: rotate by -yaw
        let mut a = [
            (c * v_world[0] + s * v_world[1]) / self.robot_speed,
            (-s * v_world[0] + c * v_world[1]) / self.robot_speed,
            v_world[2] / self.robot_speed,
        ];
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if n > 1.0 {
            a.iter_mut().for_each(|x| *x /= n);
        }
        [a[0], a[1], a[2], (yaw_rate / self.robot_yaw_rate).clamp(-1.0, 1.0), if open { 1.0 } else { -1.0 }]
    }
}

/// The jaw yaw a controller commands: integrated by the controller as the environment
/// integrates it (the same rate limit and range), turned toward a grasp yaw by P-control.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jaw {
    cmd: Option<f64>,
}

impl Jaw {
    /// The error (rad) from the commanded yaw to the grasp yaw `desired` (see [`Limits::jaw_target`]);
    /// the first call of an episode starts from the observed jaw yaw.
    pub fn error(&mut self, o: &Obs, desired: f64, l: &Limits) -> f64 {
        let cmd = *self.cmd.get_or_insert(o.tcp_yaw);
        ukf::wrap(l.jaw_target(cmd, desired) - cmd)
    }

    /// The yaw rate to command: `gain` times `error` plus a feed-forward rate, within the rate
    /// limit; advances the commanded yaw by it.
    pub fn rate(&mut self, error: f64, feed_forward: f64, gain: f64, l: &Limits) -> f64 {
        let w = (gain * error + feed_forward).clamp(-l.robot_yaw_rate, l.robot_yaw_rate);
        let cmd = self.cmd.unwrap_or(0.0);
        self.cmd = Some((cmd + w * l.control_dt).clamp(-l.jaw_yaw_limit, l.jaw_yaw_limit));
        w
    }
}

/// A predefined grasp of one object: TCP position in the object frame and yaw about its z axis.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    pub pos: [f64; 3],
    pub yaw: f64,
    pub width: f64,
}

/// Detects a descent that has stopped making progress close to the grasp (the fingers rest on
/// the object or the arm is at the bottom of its area): then the gripper closes where it is.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stall {
    best: Option<f64>,
    steps: u32,
}

impl Stall {
    /// Feed the distance to the grasp each step; true once it has not improved by 1 mm for six
    /// steps while within 2 cm.
    pub fn stalled(&mut self, dist: f64) -> bool {
        match self.best {
            Some(b) if dist > b - 1e-3 => self.steps += 1,
            _ => {
                self.best = Some(dist);
                self.steps = 0;
            }
        }
        dist < 0.02 && self.steps >= 6
    }
}

/// The phases both baselines go through: track the object from above, close in on the grasp,
/// close the gripper, lift.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Track,
    Approach,
    Close,
    Lift,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Track => "track",
            Phase::Approach => "approach",
            Phase::Close => "close",
            Phase::Lift => "lift",
        }
    }
}

/// A per-environment controller.
pub trait Controller: Send {
    /// Called at every control step; a step of 0 starts a new episode.
    fn act(&mut self, obs: &Obs) -> Action;
    /// The controller's current phase, for diagnostics.
    fn phase_name(&self) -> &'static str {
        ""
    }
    /// The grasp the controller aims at this step (world-frame TCP position, jaw yaw), for
    /// recordings.
    fn grasp_target(&self) -> Option<([f64; 3], f64)> {
        None
    }
}

/// Writes a file atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

/// One action per environment, computed in parallel.
pub fn act_batch<C: Controller>(ctrls: &mut [C], obs: &[Obs]) -> Vec<Action> {
    ctrls.par_iter_mut().zip(obs.par_iter()).map(|(c, o)| c.act(o)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obs_rows_are_validated() {
        assert_eq!(Obs::from_row(&[0.0; 5]), Err(ObsError::Length { got: 5 }));
        let mut r = [0.0; OBS_DIM];
        r[3] = f64::NAN;
        assert_eq!(Obs::from_row(&r), Err(ObsError::NotFinite(3)));
        r[3] = 0.2;
        r[10] = 4.0;
        assert_eq!(Obs::from_row(&r).unwrap().obj_id, 4);
    }

    #[test]
    fn stall_needs_no_progress_near_the_grasp() {
        let mut s = Stall::default();
        assert!(!(0..20).any(|k| s.stalled(0.05 - 0.002 * k as f64)), "steady progress is no stall");
        let mut s = Stall::default();
        assert!((0..10).any(|_| s.stalled(0.012)));
        let mut s = Stall::default();
        assert!(!(0..10).any(|_| s.stalled(0.05)), "far from the grasp is no stall");
    }

    #[test]
    fn jaw_target_picks_the_equivalent_yaw_inside_the_range() {
        let l = Limits::default();
        assert!((l.jaw_target(0.0, 0.3) - 0.3).abs() < 1e-12);
        assert!((l.jaw_target(0.0, 0.3 + std::f64::consts::PI) - 0.3).abs() < 1e-9);
        // near the range's end the other equivalent yaw is taken
        let t = l.jaw_target(2.4, 2.8);
        assert!((t - (2.8 - std::f64::consts::PI)).abs() < 1e-9, "{t}");
    }

    #[test]
    fn actions_are_in_the_object_frame_and_bounded() {
        let l = Limits::default();
        let yaw = std::f64::consts::FRAC_PI_2;
        let a = l.action([0.0, 0.15, 0.0], 0.0, yaw, true);
        assert!((a[0] - 1.0).abs() < 1e-12 && a[1].abs() < 1e-12, "{a:?}");
        let a = l.action([1.0, 1.0, 1.0], 5.0, 0.0, false);
        assert!(((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() - 1.0).abs() < 1e-12);
        assert_eq!((a[3], a[4]), (1.0, -1.0));
    }
}
