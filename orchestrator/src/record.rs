//! `grasparl record`: one episode as a rerun recording (`.rrd`): the gripper's path, the
//! object's pose and bounding box, the plate's path and the grasp the method aims at, over the
//! `step` timeline. The episode runs here; `jax_env/record.py` writes the file with Python's
//! rerun-sdk. View it with `rerun FILE.rrd` (the viewer comes with the pinned rerun-sdk).

use std::path::Path;

use anyhow::{bail, Result};
use baselines::{Controller, Obs};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::backend::PyBackend;
use crate::bridge::py_error;

/// One control step of a recorded episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub tcp: [f64; 3],
    pub tcp_yaw: f64,
    pub jaw: f64,
    pub obj_pos: [f64; 3],
    /// w, x, y, z
    pub obj_quat: [f64; 4],
    pub half: [f64; 3],
    /// x, y (world), yaw
    pub plate: [f64; 3],
    /// The aimed-at grasp: TCP position and jaw yaw (baselines only).
    pub grasp: Option<([f64; 3], f64)>,
}

impl Frame {
    /// From a baseline observation row and a `poses()` row (plate x y yaw, quat wxyz, half xyz).
    fn new(o: &Obs, pose: &[f64], grasp: Option<([f64; 3], f64)>) -> Result<Self> {
        if pose.len() != 10 {
            bail!("pose rows have 10 numbers, got {}", pose.len());
        }
        Ok(Frame {
            tcp: o.tcp,
            tcp_yaw: o.tcp_yaw,
            jaw: o.jaw,
            obj_pos: o.obj_pos,
            obj_quat: [pose[3], pose[4], pose[5], pose[6]],
            half: [pose[7], pose[8], pose[9]],
            plate: [pose[0], pose[1], pose[2]],
            grasp,
        })
    }
}

/// A baseline's first episode in slot 0 (object, pattern id, speed interval).
pub fn baseline_episode<C: Controller>(
    b: &PyBackend<'_>,
    mut ctrl: C,
    slot: (usize, usize, f64, f64),
    seed: u64,
) -> Result<(Vec<Frame>, bool)> {
    let (o, p, lo, hi) = slot;
    let mut obs = b.reset(seed, &[o], &[p], &[lo], &[hi])?;
    let mut frames = vec![Frame::new(&obs[0], &b.poses()?[0], None)?];
    for _ in 0..b.info.max_steps {
        let a = ctrl.act(&obs[0]);
        let grasp = ctrl.grasp_target();
        let r = b.step(&[a])?;
        // the step that ends the episode returns the next episode's reset state: not recorded
        if r.done[0] {
            return Ok((frames, r.success[0]));
        }
        frames.push(Frame::new(&r.obs[0], &b.poses()?[0], grasp)?);
        obs = r.obs;
    }
    Ok((frames, false))
}

/// An RL policy's first episode (the Python side steps it and returns the trace).
pub fn policy_episode(
    b: &PyBackend<'_>,
    file: &Path,
    slot: (usize, usize, f64, f64),
    seed: u64,
) -> Result<(Vec<Frame>, bool)> {
    let (map, learner, env) = crate::eval::load_policy(file)?;
    let (rows, success) = b.policy_trace(&learner, &map, &env, slot, seed)?;
    let mut frames = Vec::with_capacity(rows.len());
    for r in &rows {
        let (obs, pose) = r.split_at(baselines::OBS_DIM);
        frames.push(Frame::new(&Obs::from_row(obs).map_err(|e| anyhow::anyhow!("{e}"))?, pose, None)?);
    }
    Ok((frames, success))
}

/// The frames as the plain arrays `jax_env.record.write_rrd` takes (one row per step; `grasp`
/// is NaN where the method aims at none).
fn frame_arrays(frames: &[Frame]) -> Vec<(&'static str, Vec<Vec<f64>>)> {
    let col = |f: &dyn Fn(&Frame) -> Vec<f64>| frames.iter().map(f).collect::<Vec<_>>();
    vec![
        ("tcp", col(&|f| f.tcp.to_vec())),
        ("jaw", col(&|f| vec![f.jaw])),
        ("obj_pos", col(&|f| f.obj_pos.to_vec())),
        ("obj_quat", col(&|f| f.obj_quat.to_vec())),
        ("half", col(&|f| f.half.to_vec())),
        ("plate", col(&|f| f.plate.to_vec())),
        ("grasp", col(&|f| f.grasp.map_or(vec![f64::NAN; 4], |(g, yaw)| vec![g[0], g[1], g[2], yaw]))),
    ]
}

/// Writes the frames as a rerun recording through Python's rerun-sdk (`jax_env/record.py`,
/// atomically, with `jax_env.files.write_atomic`). The SDK's prebuilt wheel replaced the Rust
/// `rerun` crate, whose dependency tree was most of the extension's build time.
pub fn write_rrd(py: Python<'_>, path: &Path, title: &str, frames: &[Frame]) -> Result<()> {
    let arrays = PyDict::new(py);
    for (name, rows) in frame_arrays(frames) {
        arrays.set_item(name, rows).map_err(|e| py_error(py, e, "record frames"))?;
    }
    py.import("jax_env.record")
        .and_then(|m| m.getattr("write_rrd"))
        .and_then(|f| f.call1((path.to_path_buf(), title, arrays)))
        .map_err(|e| py_error(py, e, &format!("writing {}", path.display())))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_become_one_row_per_step_with_nan_for_no_grasp() {
        let f = |i: f64, grasp| Frame {
            tcp: [0.4, 0.0, 0.4 - 0.01 * i],
            tcp_yaw: 0.0,
            jaw: 0.08,
            obj_pos: [0.4, 0.1 * i, 0.07],
            obj_quat: [1.0, 0.0, 0.0, 0.0],
            half: [0.03, 0.03, 0.03],
            plate: [0.4, 0.1 * i, 0.5],
            grasp,
        };
        let frames = [f(0.0, None), f(1.0, Some(([0.4, 0.1, 0.07], 0.3)))];
        let a = frame_arrays(&frames);
        let names: Vec<_> = a.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["tcp", "jaw", "obj_pos", "obj_quat", "half", "plate", "grasp"]);
        for (name, rows) in &a {
            assert_eq!(rows.len(), 2, "{name}");
        }
        assert_eq!(a[0].1[1], vec![0.4, 0.0, 0.39]);
        assert_eq!(a[1].1[0], vec![0.08]);
        assert_eq!(a[5].1[1], vec![0.4, 0.1, 0.5]);
        assert!(a[6].1[0].iter().all(|x| x.is_nan()));
        assert_eq!(a[6].1[1], vec![0.4, 0.1, 0.07, 0.3]);
    }
}
