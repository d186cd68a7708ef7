//! `grasparl bench baselines`: controller time per environment-step, on synthetic episodes.
//!
//! Each environment's object moves on a line at 3-7 cm/s and a point-mass gripper follows the
//! actions exactly, so the controllers run through all their phases (selection, tracking,
//! closing in, lifting) without the physics in the loop; the figures are the controllers' own
//! cost. Times are per environment-step: batch time / batch size.

use std::sync::Arc;
use std::time::Instant;

use baselines::dgrma::{Dgrma, DgrmaConfig, Planning};
use baselines::grasp_db::{GraspDatabase, Shape};
use baselines::kinematics::Q_HOME;
use baselines::reachability::{Grid, ReachabilityMap};
use baselines::ukf_cp::{UkfCp, UkfCpConfig};
use baselines::{act_batch, Action, Controller, GraspSpec, Limits, Obs};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct BaselineBench {
    pub method: String,
    pub batch: usize,
    pub threads: usize,
    pub steps: usize,
    pub median_us_per_env_step: f64,
    pub p99_us_per_env_step: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clarabel_median_us: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clarabel_p99_us: Option<f64>,
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[((v.len() - 1) as f64 * p).round() as usize]
}

struct Sim {
    tcp: [f64; 3],
    yaw: f64,
    start: [f64; 2],
    vel: [f64; 2],
}

fn obs(s: &Sim, k: u32, dt: f64) -> Obs {
    let t = k as f64 * dt;
    Obs {
        step: k,
        tcp: s.tcp,
        tcp_yaw: s.yaw,
        jaw: 0.08,
        obj_pos: [s.start[0] + s.vel[0] * t, s.start[1] + s.vel[1] * t, 0.0605],
        obj_yaw: 0.2 + 0.1 * t,
        obj_id: 0,
        obj_z0: 0.0605,
        q: Q_HOME,
    }
}

fn integrate(s: &mut Sim, a: &Action, o: &Obs, l: &Limits) {
    let (c, sn) = (o.obj_yaw.cos(), o.obj_yaw.sin());
    let v = [c * a[0] - sn * a[1], sn * a[0] + c * a[1], a[2]];
    for (i, (p, vi)) in s.tcp.iter_mut().zip(v).enumerate() {
        *p = (*p + vi * l.robot_speed * l.control_dt).clamp(l.area_low[i], l.area_high[i]);
    }
    s.yaw += a[3] * l.robot_yaw_rate * l.control_dt;
}

fn time_batch<C: Controller>(mut ctrls: Vec<C>, steps: usize, l: &Limits) -> (Vec<f64>, Vec<C>) {
    let n = ctrls.len();
    let mut sims: Vec<Sim> = (0..n)
        .map(|i| {
            let h = i as f64 * 0.7;
            let sp = 0.03 + 0.04 * ((i * 37) % 100) as f64 / 100.0;
            Sim {
                tcp: [0.4, 0.0, 0.25],
                yaw: 0.0,
                start: [0.4 - 0.1 * h.cos(), -0.1 * h.sin()],
                vel: [sp * h.cos() * 0.3, sp * h.sin()],
            }
        })
        .collect();
    let mut per = Vec::with_capacity(steps);
    for k in 0..steps as u32 {
        let o: Vec<Obs> = sims.iter().map(|s| obs(s, k, l.control_dt)).collect();
        let t0 = Instant::now();
        let a = act_batch(&mut ctrls, &o);
        per.push(t0.elapsed().as_secs_f64() * 1e6 / n as f64);
        for ((s, a), o) in sims.iter_mut().zip(&a).zip(&o) {
            integrate(s, a, o, l);
        }
    }
    (per, ctrls)
}

/// One result row: per-env-step times and, for DGRMA, the solve times.
fn row(method: &str, batch: usize, steps: usize, per: &mut [f64], solves: Option<&mut [f64]>) -> BaselineBench {
    let (clarabel_median_us, clarabel_p99_us) = match solves {
        Some(s) => (Some(percentile(s, 0.5)), Some(percentile(s, 0.99))),
        None => (None, None),
    };
    BaselineBench {
        method: method.into(),
        batch,
        threads: rayon::current_num_threads(),
        steps,
        median_us_per_env_step: percentile(per, 0.5),
        p99_us_per_env_step: percentile(per, 0.99),
        clarabel_median_us,
        clarabel_p99_us,
    }
}

pub fn run(batches: &[usize], steps: usize) -> Vec<BaselineBench> {
    let l = Limits::default();
    let shapes = vec![vec![Shape { kind: "box".into(), pos: [0.0; 3], half: [0.0485, 0.025, 0.041] }]];
    let grasps = vec![GraspSpec { pos: [0.0, 0.0, 0.02], yaw: 0.0, width: 0.05 }];
    let plan = Arc::new(Planning {
        grasps: GraspDatabase::build(&shapes, &grasps, 0.06),
        reach: ReachabilityMap::compute(Grid::default()),
        lstm: None,
    });
    let mut out = Vec::new();
    for &n in batches {
        let ukf: Vec<UkfCp> = (0..n).map(|_| UkfCp::new(UkfCpConfig::default(), l, grasps.clone())).collect();
        let (mut per, _) = time_batch(ukf, steps, &l);
        out.push(row("ukf_cp", n, steps, &mut per, None));
        let dg: Vec<Dgrma> = (0..n).map(|_| Dgrma::new(DgrmaConfig::default(), l, Arc::clone(&plan))).collect();
        let (mut per, ctrls) = time_batch(dg, steps, &l);
        // each controller's mean solve time over its run
        let mut solves: Vec<f64> = ctrls.iter().map(|c| c.solve_s_total * 1e6 / c.solves.max(1) as f64).collect();
        out.push(row("dgrma", n, steps, &mut per, Some(&mut solves)));
    }
    out
}
