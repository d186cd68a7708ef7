//! Typed handle on the Python backend object (`jax_env.backend.Backend`): the batched game on
//! the device. Every call carries plain numbers and lists across, once per step.

use anyhow::{anyhow, Result};
use baselines::grasp_db::Shape;
use baselines::{GraspSpec, Limits, Obs, OBS_DIM};
use pyo3::prelude::*;
use serde::Deserialize;

use crate::bridge::py_error;

/// What the backend reports about itself once.
#[derive(Clone, Debug, Deserialize)]
pub struct BackendInfo {
    pub backend: String,
    pub device: String,
    pub objects: Vec<String>,
    pub patterns: Vec<String>,
    pub max_steps: u32,
    pub limits: Limits,
    pub grasps: Vec<GraspSpec>,
    /// Each object's collision primitives (for the grasp database).
    pub shapes: Vec<Vec<Shape>>,
}

/// One environment step's outcome for the batch.
pub struct StepResult {
    pub obs: Vec<Obs>,
    pub done: Vec<bool>,
    pub success: Vec<bool>,
    pub length: Vec<u32>,
    pub fell: Vec<bool>,
    pub collided: Vec<bool>,
}

pub struct PyBackend<'py> {
    py: Python<'py>,
    obj: Bound<'py, PyAny>,
    pub info: BackendInfo,
}

fn parse_rows(rows: Vec<Vec<f64>>) -> Result<Vec<Obs>> {
    rows.iter().enumerate().map(|(i, r)| Obs::from_row(r).map_err(|e| anyhow!("environment {i}: {e}"))).collect()
}

impl<'py> PyBackend<'py> {
    /// `config_json`: `{"backend": "auto|mjx|native", "env": {...}, "trajectories": [...]}`.
    pub fn new(py: Python<'py>, config_json: &str) -> Result<Self> {
        let what = "creating jax_env.backend.Backend";
        let obj = py
            .import("jax_env.backend")
            .and_then(|m| m.getattr("Backend"))
            .and_then(|c| c.call1((config_json,)))
            .map_err(|e| py_error(py, e, what))?;
        let text: String =
            obj.call_method0("info").and_then(|x| x.extract()).map_err(|e| py_error(py, e, "Backend.info"))?;
        let info: BackendInfo = serde_json::from_str(&text)?;
        Ok(PyBackend { py, obj, info })
    }

    pub fn object_id(&self, name: &str) -> Result<usize> {
        self.info
            .objects
            .iter()
            .position(|o| o == name)
            .ok_or_else(|| anyhow!("unknown object {name:?}; choose from {} or all", self.info.objects.join(", ")))
    }

    pub fn pattern_id(&self, name: &str) -> Result<usize> {
        self.info
            .patterns
            .iter()
            .position(|p| p == name)
            .ok_or_else(|| anyhow!("unknown pattern {name:?}; choose still or from {}", self.info.patterns.join(", ")))
    }

    pub fn reset(&self, seed: u64, objects: &[usize], patterns: &[usize], lo: &[f64], hi: &[f64]) -> Result<Vec<Obs>> {
        let rows: Vec<Vec<f64>> = self
            .obj
            .call_method1("reset", (seed, objects.to_vec(), patterns.to_vec(), lo.to_vec(), hi.to_vec()))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Backend.reset"))?;
        parse_rows(rows)
    }

    pub fn step(&self, actions: &[[f64; 5]]) -> Result<StepResult> {
        let a: Vec<Vec<f64>> = actions.iter().map(|a| a.to_vec()).collect();
        type Out = (Vec<Vec<f64>>, Vec<bool>, Vec<bool>, Vec<u32>, Vec<bool>, Vec<bool>);
        let (rows, done, success, length, fell, collided): Out = self
            .obj
            .call_method1("step", (a,))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Backend.step"))?;
        if rows.first().is_some_and(|r| r.len() != OBS_DIM) {
            return Err(anyhow!("backend returned rows of {} numbers", rows[0].len()));
        }
        Ok(StepResult { obs: parse_rows(rows)?, done, success, length, fell, collided })
    }
}
