//! DGRMA (Akinola et al. 2021), adapted to this environment: a grasp database, reachability-
//! and motion-aware grasp selection, a motion predictor (the Kalman filter, DGRMA's default),
//! and adaptive motion generation that solves a small conic program (Clarabel) every step.
//!
//! The per-step program chooses the TCP displacement `d` toward the predicted target `g`:
//!
//! ```text
//! minimise   ½ w_track |p + d - g|² + ½ w_smooth |d - d_prev|² + w_slack t
//! subject to |d| <= v_max dt                         (second-order cone: the speed limit)
//!            low <= p + d <= high                    (the robot's workspace box)
//!            |(p + d - g)_xy| <= (p_z + d_z - g_z + t) / κ,  t >= 0   (approach cone, soft)
//! ```
//!
//! The approach cone keeps the closing-in from above the grasp; the slack keeps the program
//! feasible when the gripper starts outside it.

use std::sync::Arc;
use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus, SupportedConeT,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::grasp_db::{GraspDatabase, JAW_OPENING};
use crate::kinematics::ik_top_down;
use crate::lstm::Lstm;
use crate::reachability::ReachabilityMap;
use crate::ukf::{wrap, Prediction, Ukf, UkfConfig};
use crate::{Action, Controller, Limits, Obs, Phase};

#[derive(Debug, Error, PartialEq)]
pub enum PlanError {
    #[error("conic program not solved: {0}")]
    NotSolved(String),
    #[error("conic program could not be set up: {0}")]
    Setup(String),
}

/// One step's motion program.
#[derive(Clone, Debug, PartialEq)]
pub struct StepProblem {
    pub p: [f64; 3],
    pub goal: [f64; 3],
    pub d_prev: [f64; 3],
    pub max_step: f64,
    pub low: [f64; 3],
    pub high: [f64; 3],
    /// Approach-cone slope κ (None: no cone).
    pub cone: Option<f64>,
    pub w_track: f64,
    pub w_smooth: f64,
    pub w_slack: f64,
}

/// The step program's data: P, q, A, b and the cones (A and the cones depend only on whether
/// the approach cone is on, so a solver built once per structure is re-solved with new q, b).
/// `(P, q, A, b, cones)` of Clarabel's form: min ½xᵀPx + qᵀx s.t. Ax + s = b, s ∈ cones.
type Program = (CscMatrix<f64>, Vec<f64>, CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>);

fn program(pr: &StepProblem) -> Program {
    let a = pr.w_track + pr.w_smooth;
    let p_mat = CscMatrix::from(&[[a, 0., 0., 0.], [0., a, 0., 0.], [0., 0., a, 0.], [0., 0., 0., 0.]]);
    let mut q: Vec<f64> = (0..3).map(|k| pr.w_track * (pr.p[k] - pr.goal[k]) - pr.w_smooth * pr.d_prev[k]).collect();
    q.push(pr.w_slack);
    let mut rows: Vec<[f64; 4]> = Vec::with_capacity(14);
    let mut b = Vec::with_capacity(14);
    for k in 0..3 {
        let mut r = [0.0; 4];
        r[k] = 1.0;
        rows.push(r);
        b.push((pr.high[k] - pr.p[k]).max(0.0));
    }
    for k in 0..3 {
        let mut r = [0.0; 4];
        r[k] = -1.0;
        rows.push(r);
        b.push((pr.p[k] - pr.low[k]).max(0.0));
    }
    rows.push([0.0, 0.0, 0.0, -1.0]);
    b.push(0.0);
    rows.extend([[0.0; 4], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0]]);
    b.extend([pr.max_step, 0.0, 0.0, 0.0]);
    let mut cones: Vec<SupportedConeT<f64>> = vec![NonnegativeConeT(7), SecondOrderConeT(4)];
    if let Some(k) = pr.cone {
        rows.extend([[0.0, 0.0, -1.0 / k, -1.0 / k], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0]]);
        b.extend([(pr.p[2] - pr.goal[2]) / k, pr.p[0] - pr.goal[0], pr.p[1] - pr.goal[1]]);
        cones.push(SecondOrderConeT(3));
    }
    (p_mat, q, CscMatrix::from(&rows[..]), b, cones)
}

fn solution(solver: &DefaultSolver<f64>) -> Result<[f64; 3], PlanError> {
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = &solver.solution.x;
            Ok([x[0], x[1], x[2]])
        }
        s => Err(PlanError::NotSolved(format!("{s:?}"))),
    }
}

fn new_solver(pr: &StepProblem) -> Result<DefaultSolver<f64>, PlanError> {
    let (p_mat, q, a_mat, b, cones) = program(pr);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(60)
        .presolve_enable(false) // data updates need the problem as given
        .build()
        .map_err(|e| PlanError::Setup(format!("{e:?}")))?;
    DefaultSolver::new(&p_mat, &q, &a_mat, &b, &cones, settings).map_err(|e| PlanError::Setup(format!("{e:?}")))
}

/// Solves the step program once; returns the displacement.
pub fn solve_step(pr: &StepProblem) -> Result<[f64; 3], PlanError> {
    let mut solver = new_solver(pr)?;
    solver.solve();
    solution(&solver)
}

/// A step-program solver kept across control steps: the factorisation's structure is set up
/// once per program structure (approach cone on or off, weights), then every step only the
/// problem vectors q and b are replaced and the program re-solved.
#[derive(Default)]
pub struct MotionSolver {
    solver: Option<(Option<u64>, [u64; 3], DefaultSolver<f64>)>,
    pub setups: u32,
}

impl MotionSolver {
    pub fn solve(&mut self, pr: &StepProblem) -> Result<[f64; 3], PlanError> {
        let key = (pr.cone.map(f64::to_bits), [pr.w_track.to_bits(), pr.w_smooth.to_bits(), pr.w_slack.to_bits()]);
        match &mut self.solver {
            Some((c, w, solver)) if (*c, *w) == key => {
                let (_, q, _, b, _) = program(pr);
                solver.update_q(&q).map_err(|e| PlanError::Setup(e.to_string()))?;
                solver.update_b(&b).map_err(|e| PlanError::Setup(e.to_string()))?;
                solver.solve();
                solution(solver)
            }
            _ => {
                let mut solver = new_solver(pr)?;
                self.setups += 1;
                solver.solve();
                let out = solution(&solver);
                self.solver = Some((key.0, key.1, solver));
                out
            }
        }
    }
}

/// Which motion predictor DGRMA uses: the Kalman filter (its public code's default) or the LSTM.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum PredictorKind {
    #[default]
    Kalman,
    Lstm,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DgrmaConfig {
    pub predictor: PredictorKind,
    /// Folder of the LSTM's `predictor.json` and `predictor.safetensors`.
    pub predictor_dir: std::path::PathBuf,
    /// Pre-grasp back-off along the approach (m).
    pub backoff: f64,
    /// Candidates checked with IK: the best `top_k` by reachability and by motion quality.
    pub top_k: usize,
    /// Control steps between grasp re-selections while tracking.
    pub reselect_every: u32,
    /// Close in when within this multiple of the back-off and `align_yaw` of the grasp.
    pub approach_factor: f64,
    pub align_yaw: f64,
    /// Horizontal alignment (m) needed to start closing in.
    pub align_xy: f64,
    /// Distance to the grasp pose at which the gripper closes (m).
    pub grasp_tol: f64,
    pub close_steps: u32,
    pub lift: f64,
    pub k_yaw: f64,
    /// Motion program weights and the approach-cone slope.
    pub w_track: f64,
    pub w_smooth: f64,
    pub w_slack: f64,
    pub cone_slope: f64,
    pub ukf: UkfConfig,
}

impl Default for DgrmaConfig {
    fn default() -> Self {
        DgrmaConfig {
            predictor: PredictorKind::Kalman,
            predictor_dir: "baselines/models".into(),
            backoff: 0.06,
            top_k: 5,
            reselect_every: 10,
            approach_factor: 1.1,
            align_yaw: 20f64.to_radians(),
            align_xy: 0.012,
            grasp_tol: 0.006,
            close_steps: 8,
            lift: 0.12,
            k_yaw: 4.0,
            w_track: 1.0,
            w_smooth: 0.05,
            w_slack: 10.0,
            cone_slope: 1.0,
            ukf: UkfConfig::default(),
        }
    }
}

/// Prediction horizon by distance to the pre-grasp (DGRMA's schedule).
pub fn horizon(dist: f64) -> f64 {
    if dist > 0.3 {
        2.0
    } else if dist > 0.1 {
        1.0
    } else {
        0.0
    }
}

/// Shared, read-only planning data: the grasp database and the reachability map.
pub struct Planning {
    pub grasps: GraspDatabase,
    pub reach: ReachabilityMap,
    /// The LSTM predictor, when the configuration asks for it.
    pub lstm: Option<Lstm>,
}

/// Control steps of pose history the LSTM needs (5 samples at 5 Hz, control at 20 Hz).
const HISTORY_STEPS: usize = 17;

pub struct Dgrma {
    cfg: DgrmaConfig,
    limits: Limits,
    plan: Arc<Planning>,
    ukf: Ukf,
    phase: Phase,
    chosen: Option<usize>,
    since_select: u32,
    timer: u32,
    d_prev: [f64; 3],
    jaw: crate::Jaw,
    history: std::collections::VecDeque<[f64; 3]>,
    motion: MotionSolver,
    /// Time of the last conic solve and of all of them (s), and their count, for the benchmark.
    pub last_solve_s: f64,
    pub solve_s_total: f64,
    pub solves: u32,
    pub solve_failures: u32,
    stall: crate::Stall,
    target: Option<([f64; 3], f64)>,
}

fn world(o: &Obs, yaw: f64, p: [f64; 3], local: [f64; 3]) -> [f64; 3] {
    let (c, s) = (yaw.cos(), yaw.sin());
    [p[0] + c * local[0] - s * local[1], p[1] + s * local[0] + c * local[1], o.obj_pos[2] + local[2]]
}

impl Dgrma {
    pub fn new(cfg: DgrmaConfig, limits: Limits, plan: Arc<Planning>) -> Self {
        let ukf = Ukf::new(cfg.ukf.clone());
        Dgrma {
            cfg,
            limits,
            plan,
            ukf,
            phase: Phase::Track,
            chosen: None,
            since_select: 0,
            timer: 0,
            d_prev: [0.0; 3],
            jaw: crate::Jaw::default(),
            history: std::collections::VecDeque::with_capacity(HISTORY_STEPS),
            motion: MotionSolver::default(),
            last_solve_s: 0.0,
            solve_s_total: 0.0,
            solves: 0,
            solve_failures: 0,
            stall: crate::Stall::default(),
            target: None,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    pub fn chosen(&self) -> Option<usize> {
        self.chosen
    }

    /// Reachability- and motion-aware selection: the top candidates by each score are checked
    /// with IK; the feasible one closest in joint space to the current configuration wins.
    fn select(&self, o: &Obs, pos: [f64; 2], yaw: f64, vel: [f64; 2]) -> Option<usize> {
        let cands = self.plan.grasps.objects.get(o.obj_id)?;
        let speed = (vel[0] * vel[0] + vel[1] * vel[1]).sqrt();
        let m = if speed > 1e-9 { [vel[0] / speed, vel[1] / speed] } else { [0.0, 0.0] };
        let p3 = [pos[0], pos[1], o.obj_pos[2]];
        let scored: Vec<(usize, f64, f64)> = cands
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let pre = world(o, yaw, p3, g.pregrasp);
                let reach = self.plan.reach.lookup(pre, yaw + g.yaw);
                // tolerance to tracking error along the motion: the jaw's spare opening along
                // the closing axis, the face's extent along the slot
                let a = g.closing_axis();
                let (c, s) = (yaw.cos(), yaw.sin());
                let aw = [c * a[0] - s * a[1], s * a[0] + c * a[1]];
                let spare = (JAW_OPENING - g.width) / 2.0;
                let tol = if speed < 0.005 {
                    spare.min(g.slot_tolerance)
                } else {
                    let cos = (aw[0] * m[0] + aw[1] * m[1]).abs();
                    cos * spare + (1.0 - cos * cos).sqrt() * g.slot_tolerance
                };
                (i, reach, (tol / 0.02).min(1.0))
            })
            .collect();
        let mut by_reach = scored.clone();
        by_reach.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut by_motion = scored.clone();
        by_motion.sort_by(|a, b| b.2.total_cmp(&a.2));
        let mut check: Vec<usize> = by_reach.iter().take(self.cfg.top_k).map(|x| x.0).collect();
        if let Some(c) = self.chosen.filter(|c| !check.contains(c)) {
            check.push(c); // the current grasp is always re-checked
        }
        for x in by_motion.iter().take(self.cfg.top_k) {
            if !check.contains(&x.0) {
                check.push(x.0);
            }
        }
        let mut best: Option<(usize, f64)> = None;
        for i in check {
            if scored[i].1 <= 0.0 {
                continue;
            }
            let g = &cands[i];
            let gp = world(o, yaw, p3, g.pos);
            if gp[2] < self.limits.area_low[2] {
                continue; // the TCP may not go this low (robot area)
            }
            let sol = ik_top_down(&o.q, &Vector3::from(gp), yaw + g.yaw, 60);
            if sol.pos_err > 3e-3 || sol.rot_err > 3e-2 {
                continue;
            }
            let mut dq: f64 = sol.q.iter().zip(&o.q).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            if Some(i) == self.chosen {
                // hysteresis: switching grasps while closing in makes the jaw chase two targets
                dq *= 0.7;
            }
            if best.is_none_or(|(_, d)| dq < d) {
                best = Some((i, dq));
            }
        }
        best.map(|b| b.0)
    }

    /// The object's pose `tau` seconds ahead: the LSTM at its horizons once it has a full
    /// history, the Kalman filter otherwise (and always for the velocity).
    fn predict(&self, o: &Obs, tau: f64) -> Prediction {
        let kf = self.ukf.predict_ahead(tau);
        let Some(lstm) = self.plan.lstm.as_ref().filter(|_| self.cfg.predictor == PredictorKind::Lstm) else {
            return kf;
        };
        if self.history.len() < HISTORY_STEPS {
            return kf;
        }
        let poses: Vec<[f64; 3]> = (0..5).map(|k| self.history[4 * k]).collect();
        match lstm.predict(&poses, tau) {
            Some(d) => Prediction { x: o.obj_pos[0] + d[0], y: o.obj_pos[1] + d[1], yaw: wrap(o.obj_yaw + d[2]), ..kf },
            None => kf,
        }
    }

    fn start_episode(&mut self) {
        self.history.clear();
        self.ukf.reset();
        self.phase = Phase::Track;
        self.chosen = None;
        self.since_select = 0;
        self.timer = 0;
        self.d_prev = [0.0; 3];
        self.jaw = crate::Jaw::default();
        self.stall = crate::Stall::default();
    }
}

impl Controller for Dgrma {
    fn phase_name(&self) -> &'static str {
        self.phase.name()
    }

    fn grasp_target(&self) -> Option<([f64; 3], f64)> {
        self.target
    }

    fn act(&mut self, o: &Obs) -> Action {
        let dt = self.limits.control_dt;
        if o.step == 0 {
            self.start_episode();
        }
        self.ukf.predict(dt);
        self.ukf.update([o.obj_pos[0], o.obj_pos[1], o.obj_yaw]);
        if self.history.len() == HISTORY_STEPS {
            self.history.pop_front();
        }
        self.history.push_back([o.obj_pos[0], o.obj_pos[1], o.obj_yaw]);
        let Some(cands) = self.plan.grasps.objects.get(o.obj_id) else {
            return [0.0, 0.0, 0.0, 0.0, 1.0];
        };
        // horizon from the distance to the current pre-grasp (or the object before choosing)
        let now = self.ukf.predict_ahead(0.0);
        let ref_pt = match self.chosen {
            Some(i) => world(o, now.yaw, [now.x, now.y, 0.0], cands[i].pregrasp),
            None => o.obj_pos,
        };
        let dist =
            ((o.tcp[0] - ref_pt[0]).powi(2) + (o.tcp[1] - ref_pt[1]).powi(2) + (o.tcp[2] - ref_pt[2]).powi(2)).sqrt();
        let tau = if self.phase == Phase::Track { horizon(dist) } else { 2.0 * dt };
        let pr = self.predict(o, tau);
        if self.phase == Phase::Track && (self.chosen.is_none() || self.since_select >= self.cfg.reselect_every) {
            if let Some(i) = self.select(o, [pr.x, pr.y], pr.yaw, [pr.vx, pr.vy]) {
                self.chosen = Some(i);
            }
            self.chosen.get_or_insert(0);
            self.since_select = 0;
        }
        self.since_select += 1;
        let g = cands[self.chosen.unwrap_or(0)];
        let grasp_now = world(o, now.yaw, [now.x, now.y, 0.0], g.pos);
        let grasp_pred = world(o, pr.yaw, [pr.x, pr.y, 0.0], g.pos);
        let yaw_err = self.jaw.error(o, pr.yaw + g.yaw, &self.limits);
        self.target = Some((grasp_pred, pr.yaw + g.yaw));
        let to_grasp = [grasp_now[0] - o.tcp[0], grasp_now[1] - o.tcp[1], grasp_now[2] - o.tcp[2]];
        let d_grasp = (to_grasp[0].powi(2) + to_grasp[1].powi(2) + to_grasp[2].powi(2)).sqrt();
        let d_xy = (to_grasp[0].powi(2) + to_grasp[1].powi(2)).sqrt();
        self.phase = match self.phase {
            Phase::Track
                if d_grasp <= self.cfg.approach_factor * self.cfg.backoff
                    && d_xy <= self.cfg.align_xy
                    && yaw_err.abs() <= self.cfg.align_yaw =>
            {
                Phase::Approach
            }
            Phase::Approach if d_grasp < self.cfg.grasp_tol || self.stall.stalled(d_grasp) => Phase::Close,
            Phase::Close if self.timer >= self.cfg.close_steps => Phase::Lift,
            ph => ph,
        };
        self.timer = if self.phase == Phase::Close { self.timer + 1 } else { 0 };
        let lead = [pr.vx * dt, pr.vy * dt, 0.0];
        let (goal, cone) = match self.phase {
            Phase::Track => {
                let pre = world(o, pr.yaw, [pr.x, pr.y, 0.0], g.pregrasp);
                ([pre[0] + lead[0], pre[1] + lead[1], pre[2]], None)
            }
            Phase::Approach | Phase::Close => {
                ([grasp_pred[0] + lead[0], grasp_pred[1] + lead[1], grasp_pred[2]], Some(self.cfg.cone_slope))
            }
            Phase::Lift => ([o.tcp[0], o.tcp[1], (o.obj_z0 + g.pos[2]).max(grasp_now[2]) + self.cfg.lift], None),
        };
        let goal = [goal[0], goal[1], goal[2].max(self.limits.area_low[2])];
        let problem = StepProblem {
            p: o.tcp,
            goal,
            d_prev: self.d_prev,
            max_step: self.limits.robot_speed * dt,
            low: self.limits.area_low,
            high: self.limits.area_high,
            cone: if self.phase == Phase::Approach { cone } else { None },
            w_track: self.cfg.w_track,
            w_smooth: self.cfg.w_smooth,
            w_slack: self.cfg.w_slack,
        };
        let t0 = Instant::now();
        let d = match self.motion.solve(&problem) {
            Ok(d) => d,
            Err(_) => {
                self.solve_failures += 1;
                // fall back to a straight, speed-limited step
                let e = [goal[0] - o.tcp[0], goal[1] - o.tcp[1], goal[2] - o.tcp[2]];
                let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt().max(1e-9);
                let s = (problem.max_step / n).min(1.0);
                [e[0] * s, e[1] * s, e[2] * s]
            }
        };
        self.last_solve_s = t0.elapsed().as_secs_f64();
        self.solve_s_total += self.last_solve_s;
        self.solves += 1;
        self.d_prev = d;
        let v = [d[0] / dt, d[1] / dt, d[2] / dt];
        let w = self.jaw.rate(yaw_err, pr.yaw_rate, self.cfg.k_yaw, &self.limits);
        let open = matches!(self.phase, Phase::Track | Phase::Approach);
        self.limits.action(v, w, o.obj_yaw, open)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(p: [f64; 3], goal: [f64; 3]) -> StepProblem {
        StepProblem {
            p,
            goal,
            d_prev: [0.0; 3],
            max_step: 0.0075,
            low: [0.2, -0.5, 0.055],
            high: [0.6, 0.5, 0.3],
            cone: None,
            w_track: 1.0,
            w_smooth: 0.0,
            w_slack: 10.0,
        }
    }

    fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < tol)
    }

    #[test]
    fn goal_within_one_step_is_reached_exactly() {
        let d = solve_step(&problem([0.4, 0.0, 0.2], [0.403, -0.002, 0.199])).unwrap();
        assert!(close(d, [0.003, -0.002, -0.001], 1e-6), "{d:?}");
    }

    #[test]
    fn far_goal_gives_a_full_speed_step_toward_it() {
        let d = solve_step(&problem([0.4, 0.0, 0.2], [0.4, 0.3, 0.2 + 0.4])).unwrap();
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!((n - 0.0075).abs() < 1e-6, "step {n}");
        let dir = [0.0, 0.6, 0.8];
        assert!(close(d, [0.0, 0.0075 * dir[1], 0.0075 * dir[2]], 1e-5), "{d:?}");
    }

    #[test]
    fn workspace_box_clips_the_step() {
        let d = solve_step(&problem([0.598, 0.0, 0.2], [0.7, 0.0, 0.2])).unwrap();
        assert!(close(d, [0.002, 0.0, 0.0], 1e-6), "{d:?}");
    }

    #[test]
    fn approach_cone_descends_only_from_above() {
        // beside the grasp and level with it: the cone pushes the step upward/inward
        let mut pr = problem([0.4, 0.03, 0.1], [0.4, 0.0, 0.1]);
        pr.cone = Some(1.0);
        let d = solve_step(&pr).unwrap();
        assert!(d[1] < -1e-3, "moves toward the axis: {d:?}");
        // directly above: the cone is inactive and the step goes straight down
        let mut pr = problem([0.4, 0.0, 0.104], [0.4, 0.0, 0.1]);
        pr.cone = Some(1.0);
        let d = solve_step(&pr).unwrap();
        assert!(close(d, [0.0, 0.0, -0.004], 1e-4), "{d:?}");
    }

    #[test]
    fn re_solving_with_new_data_matches_a_fresh_solve() {
        let mut ms = MotionSolver::default();
        for k in 0..20 {
            let t = k as f64 * 0.05;
            let mut pr = problem([0.4 + 0.004 * t, 0.01 * t, 0.15], [0.45, 0.05 * t, 0.1]);
            pr.w_smooth = 0.05;
            pr.d_prev = [0.001, -0.002, 0.0];
            if k >= 10 {
                pr.cone = Some(1.0);
            }
            let a = ms.solve(&pr).unwrap();
            let b = solve_step(&pr).unwrap();
            assert!(close(a, b, 1e-7), "step {k}: {a:?} vs {b:?}");
        }
        assert_eq!(ms.setups, 2, "one set-up per program structure");
    }

    #[test]
    fn horizon_schedule() {
        assert_eq!((horizon(0.5), horizon(0.2), horizon(0.05)), (2.0, 1.0, 0.0));
    }
}
