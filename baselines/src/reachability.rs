//! DGRMA's reachability map: a grid over the robot's workspace (position and jaw yaw of a
//! top-down tool) scored by sampled inverse kinematics from the home posture: 0 where IK
//! fails, otherwise the solution's joint-limit margin (0..0.5). Computed once in parallel
//! (rayon) and cached as JSON.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::Vector3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::kinematics::{ik_top_down, Q_HOME};

#[derive(Debug, Error)]
pub enum CacheError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: {source}")]
    Format { path: String, source: serde_json::Error },
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Grid {
    pub low: [f64; 3],
    pub high: [f64; 3],
    pub cells: [usize; 3],
    pub yaw_bins: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Grid { low: [0.2, -0.5, 0.05], high: [0.6, 0.5, 0.3], cells: [9, 21, 6], yaw_bins: 8 }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct ReachabilityMap {
    pub grid: Grid,
    /// Scores, x fastest, then y, z, yaw bin.
    pub score: Vec<f32>,
}

fn coord(g: &Grid, axis: usize, i: usize) -> f64 {
    g.low[axis] + (g.high[axis] - g.low[axis]) * i as f64 / (g.cells[axis] - 1).max(1) as f64
}

/// The jaw is symmetric under a half turn: yaw bins cover [-pi/2, pi/2).
fn yaw_of_bin(g: &Grid, b: usize) -> f64 {
    -PI / 2.0 + PI * b as f64 / g.yaw_bins as f64
}

impl ReachabilityMap {
    pub fn compute(grid: Grid) -> Self {
        let [nx, ny, nz] = grid.cells;
        let n = nx * ny * nz * grid.yaw_bins;
        let score = (0..n)
            .into_par_iter()
            .map(|k| {
                let (ix, iy, iz, b) = (k % nx, (k / nx) % ny, (k / (nx * ny)) % nz, k / (nx * ny * nz));
                let p = Vector3::new(coord(&grid, 0, ix), coord(&grid, 1, iy), coord(&grid, 2, iz));
                let s = ik_top_down(&Q_HOME, &p, yaw_of_bin(&grid, b), 150);
                if s.pos_err < 2e-3 && s.rot_err < 2e-2 {
                    s.margin as f32
                } else {
                    0.0
                }
            })
            .collect();
        ReachabilityMap { grid, score }
    }

    /// Loads the cached map if it was made for `grid`, else computes and caches it (atomically).
    pub fn cached(path: &Path, grid: Grid) -> Result<Self, CacheError> {
        let name = path.display().to_string();
        if let Ok(text) = std::fs::read_to_string(path) {
            if let Ok(m) = serde_json::from_str::<ReachabilityMap>(&text) {
                if m.grid == grid {
                    return Ok(m);
                }
            }
        }
        let m = Self::compute(grid);
        let text = serde_json::to_string(&m).map_err(|source| CacheError::Format { path: name.clone(), source })?;
        crate::write_atomic(path, text.as_bytes()).map_err(|source| CacheError::Io { path: name, source })?;
        Ok(m)
    }

    /// Score of the nearest grid cell (0 outside the grid).
    pub fn lookup(&self, p: [f64; 3], yaw: f64) -> f64 {
        let g = &self.grid;
        let mut idx = [0usize; 3];
        for a in 0..3 {
            if p[a] < g.low[a] - 1e-9 || p[a] > g.high[a] + 1e-9 {
                return 0.0;
            }
            let f = (p[a] - g.low[a]) / (g.high[a] - g.low[a]) * (g.cells[a] - 1) as f64;
            idx[a] = (f.round() as usize).min(g.cells[a] - 1);
        }
        let y = (yaw + PI / 2.0).rem_euclid(PI);
        let b = ((y / PI * g.yaw_bins as f64).round() as usize) % g.yaw_bins;
        let [nx, ny, nz] = g.cells;
        self.score[idx[0] + nx * (idx[1] + ny * (idx[2] + nz * b))] as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_scores_the_workspace_and_caches() {
        let grid = Grid { low: [0.3, -0.2, 0.1], high: [0.5, 0.2, 0.2], cells: [3, 3, 2], yaw_bins: 2 };
        let m = ReachabilityMap::compute(grid.clone());
        assert_eq!(m.score.len(), 36);
        assert!(m.lookup([0.4, 0.0, 0.15], 0.0) > 0.05, "the middle of the workspace is reachable");
        assert_eq!(m.lookup([1.2, 0.0, 0.15], 0.0), 0.0);
        let dir = std::env::temp_dir().join(format!("grasparl-reach-{}", std::process::id()));
        let path = dir.join("reach.json");
        let a = ReachabilityMap::cached(&path, grid.clone()).unwrap();
        let b = ReachabilityMap::cached(&path, grid).unwrap();
        assert_eq!(a, b);
        std::fs::remove_dir_all(dir).ok();
    }
}
