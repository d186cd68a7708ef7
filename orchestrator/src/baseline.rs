//! `grasparl baseline`: runs a classical controller over a batch of episodes of the game.
//!
//! One controller per environment; each control step the batch's observations come from the
//! Python backend, the actions are computed in parallel (rayon, `baselines::act_batch`), and
//! handed back to the batched environment step. Each slot's first episode is recorded.

use std::path::Path;

use anyhow::{bail, Context, Result};
use std::sync::Arc;

use baselines::dgrma::{Dgrma, DgrmaConfig, Planning, PredictorKind};
use baselines::grasp_db::{GraspDatabase, Shape};
use baselines::lstm::Lstm;
use baselines::reachability::{Grid, ReachabilityMap};
use baselines::ukf_cp::{UkfCp, UkfCpConfig};
use baselines::{act_batch, write_atomic, Controller, GraspSpec};
use serde::{Deserialize, Serialize};

use crate::backend::PyBackend;
use crate::eval::Slots;

/// `configs/baselines.toml`: gains of each baseline (unknown keys are errors).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BaselinesConfig {
    pub ukf_cp: UkfCpConfig,
    pub dgrma: DgrmaConfig,
}

impl BaselinesConfig {
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
    }
}

/// Outcome of each recorded episode.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Episodes {
    pub object: Vec<usize>,
    pub success: Vec<bool>,
    pub length: Vec<u32>,
    pub fell: Vec<bool>,
    pub collided: Vec<bool>,
    /// The controller's phase when the episode ended (where failures got stuck).
    pub final_phase: Vec<&'static str>,
}

/// Success rate and average episode length (a failure counts the episode limit), SPEC §6.
pub fn sr_ael(success: &[bool], length: &[u32], max_steps: u32) -> (f64, f64) {
    let n = success.len().max(1) as f64;
    let sr = success.iter().filter(|s| **s).count() as f64 / n;
    let ael = success.iter().zip(length).map(|(s, l)| if *s { *l as f64 } else { max_steps as f64 }).sum::<f64>() / n;
    (sr, ael)
}

/// The first episode of every slot (object, pattern, speed interval), one controller each.
pub fn run<C: Controller>(b: &PyBackend<'_>, mut ctrls: Vec<C>, slots: &Slots, seed: u64) -> Result<Episodes> {
    let n = slots.len();
    if ctrls.len() != n {
        bail!("{} controllers for {n} environments", ctrls.len());
    }
    let mut obs = b.reset(seed, &slots.objects, &slots.patterns, &slots.lo, &slots.hi)?;
    let mut ep = Episodes {
        object: slots.objects.clone(),
        success: vec![false; n],
        length: vec![b.info.max_steps; n],
        fell: vec![false; n],
        collided: vec![false; n],
        final_phase: vec![""; n],
    };
    let mut finished = vec![false; n];
    // GRASPARL_TRACE=i prints slot i's observations and actions (debugging a controller)
    let trace: Option<usize> = std::env::var("GRASPARL_TRACE").ok().and_then(|v| v.parse().ok());
    for _ in 0..b.info.max_steps {
        let actions = act_batch(&mut ctrls, &obs);
        if let Some(i) = trace.filter(|&i| i < n && !finished[i]) {
            let o = &obs[i];
            eprintln!(
                "trace {i} step {} phase {} tcp {:.3?} yaw {:.2} obj {:.3?} yaw {:.2} action {:.2?}",
                o.step,
                ctrls[i].phase_name(),
                o.tcp,
                o.tcp_yaw,
                o.obj_pos,
                o.obj_yaw,
                actions[i]
            );
        }
        let phases: Vec<&'static str> = ctrls.iter().map(|c| c.phase_name()).collect();
        let r = b.step(&actions)?;
        for (i, fin) in finished.iter_mut().enumerate() {
            if *fin {
                continue;
            }
            ep.collided[i] |= r.collided[i];
            if r.done[i] {
                *fin = true;
                ep.success[i] = r.success[i];
                ep.length[i] = r.length[i];
                ep.fell[i] = r.fell[i];
                ep.final_phase[i] = phases[i];
            }
        }
        obs = r.obs;
        if finished.iter().all(|f| *f) {
            break;
        }
    }
    for (i, fin) in finished.iter().enumerate() {
        if !fin {
            ep.final_phase[i] = ctrls[i].phase_name();
        }
        if trace.is_some() && !ep.success[i] {
            eprintln!("slot {i} failed in phase {}", ep.final_phase[i]);
        }
    }
    Ok(ep)
}

pub fn ukf_cp_controllers(b: &PyBackend<'_>, cfg: &BaselinesConfig, n: usize) -> Vec<UkfCp> {
    (0..n).map(|_| UkfCp::new(cfg.ukf_cp.clone(), b.info.limits, b.info.grasps.clone())).collect()
}

/// The grasp database as cached: with the inputs it was built from, so a changed object or
/// back-off rebuilds it.
#[derive(Deserialize, Serialize, PartialEq)]
struct CachedGrasps {
    shapes: Vec<Vec<Shape>>,
    predefined: Vec<GraspSpec>,
    db: GraspDatabase,
}

/// Grasp database and reachability map, loaded from `cache` or computed once and cached there.
pub fn planning(b: &PyBackend<'_>, cfg: &DgrmaConfig, cache: &Path) -> Result<Arc<Planning>> {
    let gpath = cache.join("grasp_db.json");
    let fresh = || CachedGrasps {
        shapes: b.info.shapes.clone(),
        predefined: b.info.grasps.clone(),
        db: GraspDatabase::build(&b.info.shapes, &b.info.grasps, cfg.backoff),
    };
    let cached: Option<CachedGrasps> = std::fs::read_to_string(&gpath).ok().and_then(|t| serde_json::from_str(&t).ok());
    let grasps = match cached {
        Some(c)
            if c.db.version == baselines::grasp_db::VERSION
                && c.shapes == b.info.shapes
                && c.predefined == b.info.grasps
                && c.db.backoff == cfg.backoff =>
        {
            c.db
        }
        _ => {
            let c = fresh();
            write_atomic(&gpath, serde_json::to_string_pretty(&c)?.as_bytes())
                .with_context(|| format!("writing {}", gpath.display()))?;
            c.db
        }
    };
    let l = b.info.limits;
    let grid = Grid { low: l.area_low, high: l.area_high, ..Grid::default() };
    let reach = ReachabilityMap::cached(&cache.join("reachability.json"), grid)?;
    let lstm = match cfg.predictor {
        PredictorKind::Lstm => Some(Lstm::load(&cfg.predictor_dir)?),
        PredictorKind::Kalman => None,
    };
    Ok(Arc::new(Planning { grasps, reach, lstm }))
}

pub fn dgrma_controllers(b: &PyBackend<'_>, cfg: &BaselinesConfig, plan: &Arc<Planning>, n: usize) -> Vec<Dgrma> {
    (0..n).map(|_| Dgrma::new(cfg.dgrma.clone(), b.info.limits, Arc::clone(plan))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sr_and_ael_count_failures_at_the_limit() {
        let (sr, ael) = sr_ael(&[true, false, true, false], &[50, 20, 70, 300], 300);
        assert_eq!(sr, 0.5);
        assert_eq!(ael, (50.0 + 300.0 + 70.0 + 300.0) / 4.0);
    }

    #[test]
    fn shipped_config_is_the_default() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/baselines.toml");
        assert_eq!(BaselinesConfig::load(&path).unwrap(), BaselinesConfig::default());
    }

    #[test]
    fn config_rejects_unknown_keys_with_the_line() {
        let err = toml::from_str::<BaselinesConfig>("[ukf_cp]\nkp = 3.0\nkq = 1.0\n").unwrap_err().to_string();
        assert!(err.contains("kq") && err.contains("line 3"), "{err}");
        let ok: BaselinesConfig = toml::from_str("[ukf_cp]\nkp = 3.0\n").unwrap();
        assert_eq!(ok.ukf_cp.kp, 3.0);
    }
}
