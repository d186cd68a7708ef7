//! Typed handle on the Python training backend (`jax_env.trainer.Trainer`): batched self-play
//! and learner updates on the device, one call per iteration. Parameters cross as flat maps of
//! `(name, dtype, shape, bytes)`, one per seed.

use std::collections::BTreeMap;

use anyhow::{anyhow, Result};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList, PyTuple};
use serde::Deserialize;

use crate::bridge::py_error;
use crate::checkpoint::{Dtype, Tensor, TensorMap};

#[derive(Clone, Debug, Deserialize)]
pub struct TrainerInfo {
    pub device: String,
    pub seeds: u32,
    pub batch: u32,
    pub unroll: u32,
    pub env_steps_per_iteration: u64,
    pub robot_parameters: u64,
    pub mover_parameters: u64,
    pub max_steps: u32,
    pub patterns: Vec<String>,
    /// The `[env]` action keys in force (every one, defaults included): a policy file records
    /// them so that it is read the same way after a default changes.
    #[serde(default)]
    pub action_reading: serde_json::Map<String, serde_json::Value>,
    /// Processes of a several-host run (`jax.distributed`; 1 for one host).
    #[serde(default = "one")]
    pub processes: u32,
    /// The physics settings in force, defaults included (`jax_env.config.EnvConfig.physics`): a
    /// run records them, so that `--resume` after a default changed does not switch physics.
    #[serde(default)]
    pub physics: String,
}

fn one() -> u32 {
    1
}

/// One iteration's metrics: each named value per seed (NaN where it was not finite).
#[derive(Clone, Debug)]
pub struct IterMetrics {
    pub finite: Vec<bool>,
    pub seconds: f64,
    pub values: BTreeMap<String, Vec<f64>>,
}

/// JSON has no NaN: the Python side sends non-finite values as null.
#[derive(Deserialize)]
struct RawMetrics {
    finite: Vec<bool>,
    seconds: f64,
    #[serde(flatten)]
    values: BTreeMap<String, Vec<Option<f64>>>,
}

impl From<RawMetrics> for IterMetrics {
    fn from(r: RawMetrics) -> Self {
        let values =
            r.values.into_iter().map(|(k, v)| (k, v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())).collect();
        IterMetrics { finite: r.finite, seconds: r.seconds, values }
    }
}

/// Per seed and slot outcomes of the first episode of each evaluation slot.
#[derive(Clone, Debug, Deserialize)]
pub struct EvalOutcome {
    pub success: Vec<Vec<bool>>,
    pub length: Vec<Vec<u32>>,
    pub collided: Vec<Vec<bool>>,
    pub fell: Vec<Vec<bool>>,
}

pub use crate::eval::Slots;

pub struct PyTrainer<'py> {
    py: Python<'py>,
    obj: Bound<'py, PyAny>,
    pub info: TrainerInfo,
}

type PyMap<'py> = Vec<(String, String, Vec<usize>, Bound<'py, PyBytes>)>;

impl<'py> PyTrainer<'py> {
    pub fn new(py: Python<'py>, config_json: &str) -> Result<Self> {
        let obj = crate::bridge::import(py, "jax_env.trainer")
            .and_then(|m| m.getattr("Trainer"))
            .and_then(|c| c.call1((config_json,)))
            .map_err(|e| py_error(py, e, "creating jax_env.trainer.Trainer"))?;
        let text: String =
            obj.call_method0("info").and_then(|x| x.extract()).map_err(|e| py_error(py, e, "Trainer.info"))?;
        let info = serde_json::from_str(&text)?;
        Ok(PyTrainer { py, obj, info })
    }

    /// Problems in the `env`, `robot`, `mover` tables (checked by the Python side).
    pub fn check_config(py: Python<'_>, tables_json: &str) -> Result<Vec<crate::train_config::Problem>> {
        let text: String = crate::bridge::import(py, "jax_env.trainer")
            .and_then(|m| m.getattr("check_config"))
            .and_then(|f| f.call1((tables_json,)))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(py, e, "jax_env.trainer.check_config"))?;
        Ok(serde_json::from_str(&text)?)
    }

    pub fn start(&self, phase: &str, reset_seed: u64) -> Result<()> {
        self.obj.call_method1("start", (phase, reset_seed)).map_err(|e| py_error(self.py, e, "Trainer.start"))?;
        Ok(())
    }

    pub fn iterate(&self, iteration: u64, attempt: u32, gamma: (f64, f64), lr: (f64, f64)) -> Result<IterMetrics> {
        let text: String = self
            .obj
            .call_method1("iterate", (iteration, gamma.0, gamma.1, lr.0, lr.1, attempt))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Trainer.iterate"))?;
        let raw: RawMetrics = serde_json::from_str(&text)?;
        Ok(raw.into())
    }

    pub fn get_state(&self, agent: &str, part: &str) -> Result<Vec<TensorMap>> {
        let maps: Vec<PyMap<'py>> = self
            .obj
            .call_method1("get_state", (agent, part))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Trainer.get_state"))?;
        maps.into_iter()
            .map(|m| {
                m.into_iter()
                    .map(|(name, dt, shape, data)| {
                        let dtype = Dtype::parse(&dt).ok_or_else(|| anyhow!("tensor {name}: dtype {dt}"))?;
                        let t = Tensor::new(&name, dtype, shape, data.as_bytes().to_vec())?;
                        Ok((name, t))
                    })
                    .collect::<Result<TensorMap>>()
            })
            .collect()
    }

    fn py_maps(&self, maps: &[TensorMap]) -> Result<Bound<'py, PyList>> {
        let outer = PyList::empty(self.py);
        for m in maps {
            outer.append(py_map(self.py, m)?)?;
        }
        Ok(outer)
    }

    pub fn set_state(&self, agent: &str, maps: &[TensorMap], part: &str) -> Result<()> {
        let m = self.py_maps(maps)?;
        self.obj.call_method1("set_state", (agent, m, part)).map_err(|e| py_error(self.py, e, "Trainer.set_state"))?;
        Ok(())
    }

    pub fn set_opponents(&self, maps: &[TensorMap]) -> Result<()> {
        let m = self.py_maps(maps)?;
        self.obj.call_method1("set_opponents", (m,)).map_err(|e| py_error(self.py, e, "Trainer.set_opponents"))?;
        Ok(())
    }

    /// Process 0's value of a decision made by the clock, on every process of a several-host
    /// run (their collectives must match); the flag itself on one host.
    pub fn agree(&self, flag: bool) -> Result<bool> {
        if self.info.processes <= 1 {
            return Ok(flag);
        }
        self.obj
            .call_method1("agree", (flag,))
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Trainer.agree"))
    }

    pub fn inject_nan(&self) -> Result<()> {
        self.obj.call_method0("inject_nan").map_err(|e| py_error(self.py, e, "Trainer.inject_nan"))?;
        Ok(())
    }

    /// Robot policies per seed (None: the current robots) on the given slots.
    pub fn evaluate(&self, maps: Option<&[TensorMap]>, slots: &Slots, seed: u64) -> Result<EvalOutcome> {
        let m = match maps {
            Some(m) => self.py_maps(m)?.into_any(),
            None => self.py.None().into_bound(self.py),
        };
        let args = (m, slots.objects.clone(), slots.patterns.clone(), slots.lo.clone(), slots.hi.clone(), seed);
        let text: String = self
            .obj
            .call_method1("evaluate", args)
            .and_then(|x| x.extract())
            .map_err(|e| py_error(self.py, e, "Trainer.evaluate"))?;
        Ok(serde_json::from_str(&text)?)
    }
}

/// A tensor map as the Python side's `[(name, dtype, shape, bytes), ...]`.
pub fn py_map<'py>(py: Python<'py>, m: &TensorMap) -> Result<Bound<'py, PyList>> {
    let inner = PyList::empty(py);
    for (name, t) in m {
        let tup = PyTuple::new(
            py,
            [
                name.clone().into_pyobject(py)?.into_any(),
                t.dtype.name().into_pyobject(py)?.into_any(),
                t.shape.clone().into_pyobject(py)?.into_any(),
                PyBytes::new(py, &t.data).into_any(),
            ],
        )?;
        inner.append(tup)?;
    }
    Ok(inner)
}
