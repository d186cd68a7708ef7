//! `grasparl record`: one episode as a rerun recording (`.rrd`): the gripper's path, the
//! object's pose and bounding box, the plate's path and the grasp the method aims at, over the
//! `step` timeline. View it with `rerun FILE.rrd` (the viewer: `pip install rerun-sdk`).

use std::path::Path;

use anyhow::{bail, Context, Result};
use baselines::{Controller, Obs};

use crate::backend::PyBackend;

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

/// Writes the frames as a rerun recording (atomically: a temporary file renamed into place).
pub fn write_rrd(path: &Path, title: &str, frames: &[Frame]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("rrd.tmp");
    {
        let rec = rerun::RecordingStreamBuilder::new("grasparl").save(&tmp).context("opening the recording")?;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        rec.log_static("title", &rerun::TextDocument::new(title))?;
        let f32s = |v: [f64; 3]| [v[0] as f32, v[1] as f32, v[2] as f32];
        let mut tcp_path: Vec<[f32; 3]> = Vec::new();
        let mut plate_path: Vec<[f32; 3]> = Vec::new();
        for (i, f) in frames.iter().enumerate() {
            rec.set_time_sequence("step", i as i64);
            tcp_path.push(f32s(f.tcp));
            plate_path.push([f.plate[0] as f32, f.plate[1] as f32, 0.0]);
            rec.log(
                "world/gripper",
                &rerun::Points3D::new([f32s(f.tcp)]).with_radii([0.01]).with_labels([format!("jaw {:.3} m", f.jaw)]),
            )?;
            rec.log("world/gripper/path", &rerun::LineStrips3D::new([tcp_path.clone()]))?;
            let q = f.obj_quat;
            rec.log(
                "world/object",
                &rerun::Boxes3D::from_centers_and_half_sizes([f32s(f.obj_pos)], [f32s(f.half)]).with_quaternions([
                    rerun::Quaternion::from_wxyz([q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32]),
                ]),
            )?;
            rec.log("world/plate/path", &rerun::LineStrips3D::new([plate_path.clone()]))?;
            if let Some((g, yaw)) = f.grasp {
                let d = [0.05 * yaw.cos() as f32, 0.05 * yaw.sin() as f32, 0.0];
                rec.log("world/grasp", &rerun::Arrows3D::from_vectors([d]).with_origins([f32s(g)]))?;
            }
            rec.log("plot/tcp_z", &rerun::Scalars::new([f.tcp[2]]))?;
            rec.log("plot/object_z", &rerun::Scalars::new([f.obj_pos[2]]))?;
        }
        rec.flush_blocking().context("writing the recording")?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recording_is_an_rrd_file_written_atomically() {
        let f = |i: f64| Frame {
            tcp: [0.4, 0.0, 0.4 - 0.01 * i],
            tcp_yaw: 0.0,
            jaw: 0.08,
            obj_pos: [0.4, 0.1 * i, 0.07],
            obj_quat: [1.0, 0.0, 0.0, 0.0],
            half: [0.03, 0.03, 0.03],
            plate: [0.4, 0.1 * i, 0.0],
            grasp: Some(([0.4, 0.1 * i, 0.07], 0.0)),
        };
        let dir = std::env::temp_dir().join(format!("grasparl_rrd_{}", std::process::id()));
        let path = dir.join("sub").join("ep.rrd");
        write_rrd(&path, "test", &(0..5).map(|i| f(i as f64)).collect::<Vec<_>>()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..4], b"RRF2", "rerun's file magic");
        assert!(bytes.len() > 1000);
        assert!(!path.with_extension("rrd.tmp").exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
