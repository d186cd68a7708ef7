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
    /// The physics settings the backend steps with, defaults included (`jax_env.config.
    /// EnvConfig.physics`), e.g. `substeps=10 ...`: evaluation units record it.
    #[serde(default)]
    pub physics: String,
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
        let obj = crate::bridge::import(py, "jax_env.backend")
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

    /// The first episode of each slot with an RL robot policy, from the same reset as
    /// `reset(seed, ...)` (so every method meets the same episodes), its actions read with the
    /// action keys of `env_json` (the policy's `env` metadata).
    pub fn evaluate_policy(
        &self,
        learner_json: &str,
        policy: &crate::checkpoint::TensorMap,
        env_json: &str,
        slots: &crate::eval::Slots,
        seed: u64,
    ) -> Result<crate::baseline::Episodes> {
        #[derive(Deserialize)]
        struct Out {
            success: Vec<bool>,
            length: Vec<u32>,
            collided: Vec<bool>,
            fell: Vec<bool>,
        }
        let m = crate::trainer::py_map(self.py, policy)?;
        let args = (
            learner_json,
            m,
            seed,
            slots.objects.clone(),
            slots.patterns.clone(),
            slots.lo.clone(),
            slots.hi.clone(),
            env_json,
        );
        let text: String = self
            .obj
            .call_method1("evaluate_policy", args)
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Backend.evaluate_policy"))?;
        let o: Out = serde_json::from_str(&text)?;
        let n = slots.len();
        if o.success.len() != n {
            return Err(anyhow!("evaluate_policy returned {} outcomes for {n} slots", o.success.len()));
        }
        Ok(crate::baseline::Episodes {
            object: slots.objects.clone(),
            success: o.success,
            length: o.length,
            fell: o.fell,
            collided: o.collided,
            final_phase: vec!["policy"; n],
        })
    }

    /// Per slot: plate x, y, yaw, the object's quaternion (w, x, y, z) and half extents.
    pub fn poses(&self) -> Result<Vec<Vec<f64>>> {
        self.obj.call_method0("poses").and_then(|x| x.extract()).map_err(|e| py_error(self.py, e, "Backend.poses"))
    }

    /// One episode of an RL policy in a single slot: per step an observation row followed by a
    /// `poses()` row, and whether it succeeded.
    pub fn policy_trace(
        &self,
        learner_json: &str,
        policy: &crate::checkpoint::TensorMap,
        env_json: &str,
        slot: (usize, usize, f64, f64),
        seed: u64,
    ) -> Result<(Vec<Vec<f64>>, bool)> {
        let m = crate::trainer::py_map(self.py, policy)?;
        self.obj
            .call_method1("policy_trace", (learner_json, m, seed, slot.0, slot.1, slot.2, slot.3, env_json))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Backend.policy_trace"))
    }
}
