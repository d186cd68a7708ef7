//! UKF+CP: an unscented Kalman filter predicts the object's motion; a PID controller tracks the
//! predicted grasp point at a height offset, aligns the jaw, descends for a top-down grasp with
//! the object's predefined grasp pose, closes and lifts.

use serde::{Deserialize, Serialize};

use crate::ukf::{Ukf, UkfConfig};
use crate::{Action, Controller, GraspSpec, Limits, Obs, Phase};

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct UkfCpConfig {
    /// PID gains on the TCP position error (1/s, 1/s^2, 1).
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Proportional gain on the jaw's yaw error (1/s).
    pub k_yaw: f64,
    /// Height of the tracking pose above the grasp (m).
    pub hover: f64,
    /// Lift after closing (m).
    pub lift: f64,
    /// Control steps the gripper takes to close.
    pub close_steps: u32,
    /// Alignment needed before descending: horizontal error (m) and yaw error (rad).
    pub align_xy: f64,
    pub align_yaw: f64,
    /// Distance to the grasp pose at which the gripper closes (m).
    pub grasp_tol: f64,
    /// Longest prediction horizon (s) while tracking from afar.
    pub horizon: f64,
    pub ukf: UkfConfig,
}

impl Default for UkfCpConfig {
    fn default() -> Self {
        UkfCpConfig {
            kp: 4.0,
            ki: 0.0,
            kd: 0.05,
            k_yaw: 4.0,
            hover: 0.08,
            lift: 0.12,
            close_steps: 8,
            align_xy: 0.01,
            align_yaw: 0.05,
            grasp_tol: 0.006,
            horizon: 1.0,
            ukf: UkfConfig::default(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct UkfCp {
    cfg: UkfCpConfig,
    limits: Limits,
    grasps: Vec<GraspSpec>,
    ukf: Ukf,
    phase: Phase,
    timer: u32,
    integral: [f64; 3],
    last_err: Option<[f64; 3]>,
    jaw: crate::Jaw,
    stall: crate::Stall,
    target: Option<([f64; 3], f64)>,
}

impl UkfCp {
    pub fn new(cfg: UkfCpConfig, limits: Limits, grasps: Vec<GraspSpec>) -> Self {
        let ukf = Ukf::new(cfg.ukf.clone());
        UkfCp {
            cfg,
            limits,
            grasps,
            ukf,
            phase: Phase::Track,
            timer: 0,
            integral: [0.0; 3],
            last_err: None,
            jaw: crate::Jaw::default(),
            stall: crate::Stall::default(),
            target: None,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    fn start_episode(&mut self) {
        self.ukf.reset();
        self.phase = Phase::Track;
        self.timer = 0;
        self.integral = [0.0; 3];
        self.last_err = None;
        self.jaw = crate::Jaw::default();
        self.stall = crate::Stall::default();
    }
}

impl Controller for UkfCp {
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
        let Some(grasp) = self.grasps.get(o.obj_id).copied() else {
            return [0.0, 0.0, 0.0, 0.0, 1.0]; // unknown object: hold still (the runner checks ids)
        };
        self.ukf.predict(dt);
        self.ukf.update([o.obj_pos[0], o.obj_pos[1], o.obj_yaw]);

        // lead: the time to get there while tracking from afar, two control steps once close
        let dxy = ((o.tcp[0] - o.obj_pos[0]).powi(2) + (o.tcp[1] - o.obj_pos[1]).powi(2)).sqrt();
        let tau = match self.phase {
            Phase::Track => (dxy / self.limits.robot_speed).clamp(2.0 * dt, self.cfg.horizon),
            _ => 2.0 * dt,
        };
        let p = self.ukf.predict_ahead(tau);
        let (c, s) = (p.yaw.cos(), p.yaw.sin());
        let gp = [
            p.x + c * grasp.pos[0] - s * grasp.pos[1],
            p.y + s * grasp.pos[0] + c * grasp.pos[1],
            o.obj_pos[2] + grasp.pos[2],
        ];
        let yaw_err = self.jaw.error(o, p.yaw + grasp.yaw, &self.limits);
        self.target = Some((gp, p.yaw + grasp.yaw));
        let target = match self.phase {
            Phase::Track => [gp[0], gp[1], gp[2] + self.cfg.hover],
            Phase::Approach | Phase::Close => gp,
            Phase::Lift => [gp[0], gp[1], gp[2].max(o.obj_z0 + grasp.pos[2]) + self.cfg.lift],
        };
        let target = [target[0], target[1], target[2].max(self.limits.area_low[2])];
        let err = [target[0] - o.tcp[0], target[1] - o.tcp[1], target[2] - o.tcp[2]];
        let norm = |e: &[f64; 3]| (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        self.phase = match self.phase {
            Phase::Track
                if (err[0] * err[0] + err[1] * err[1]).sqrt() < self.cfg.align_xy
                    && err[2].abs() < 0.02
                    && yaw_err.abs() < self.cfg.align_yaw =>
            {
                Phase::Approach
            }
            Phase::Approach if norm(&err) < self.cfg.grasp_tol || self.stall.stalled(norm(&err)) => Phase::Close,
            Phase::Close if self.timer >= self.cfg.close_steps => Phase::Lift,
            ph => ph,
        };
        self.timer = if self.phase == Phase::Close { self.timer + 1 } else { 0 };

        // PID with the predicted object velocity as feed-forward (none once lifted)
        let de = match self.last_err {
            Some(l) => [(err[0] - l[0]) / dt, (err[1] - l[1]) / dt, (err[2] - l[2]) / dt],
            None => [0.0; 3],
        };
        self.last_err = Some(err);
        let ff = if self.phase == Phase::Lift { [0.0; 3] } else { [p.vx, p.vy, 0.0] };
        let mut v = [0.0; 3];
        for k in 0..3 {
            self.integral[k] = (self.integral[k] + err[k] * dt).clamp(-0.05, 0.05);
            v[k] = ff[k] + self.cfg.kp * err[k] + self.cfg.ki * self.integral[k] + self.cfg.kd * de[k];
        }
        let w = self.jaw.rate(yaw_err, p.yaw_rate, self.cfg.k_yaw, &self.limits);
        let open = matches!(self.phase, Phase::Track | Phase::Approach);
        self.limits.action(v, w, o.obj_yaw, open)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ukf::wrap;

    /// A point-mass robot that follows the action exactly, and an object on a line.
    #[test]
    fn closes_on_a_moving_object_and_lifts() {
        let limits = Limits::default();
        let grasp = GraspSpec { pos: [0.0, 0.0, 0.0], yaw: 0.0, width: 0.05 };
        let mut c = UkfCp::new(UkfCpConfig::default(), limits, vec![grasp]);
        let mut tcp = [0.4, 0.0, 0.25];
        let mut yaw = 0.0;
        let mut phases = vec![];
        for k in 0..300u32 {
            let t = k as f64 * 0.05;
            let obj = [0.35 + 0.03 * t, -0.2 + 0.02 * t, 0.06];
            let o = Obs {
                step: k,
                tcp,
                tcp_yaw: yaw,
                jaw: 0.08,
                obj_pos: obj,
                obj_yaw: 0.3 + 0.1 * t,
                obj_id: 0,
                obj_z0: 0.06,
                q: [0.0; 7],
            };
            let a = c.act(&o);
            let (cy, sy) = (o.obj_yaw.cos(), o.obj_yaw.sin());
            let v = [cy * a[0] - sy * a[1], sy * a[0] + cy * a[1], a[2]];
            for i in 0..3 {
                tcp[i] += v[i] * limits.robot_speed * 0.05;
            }
            yaw += a[3] * limits.robot_yaw_rate * 0.05;
            phases.push(c.phase());
            if c.phase() == Phase::Close {
                let d = ((tcp[0] - obj[0]).powi(2) + (tcp[1] - obj[1]).powi(2) + (tcp[2] - obj[2]).powi(2)).sqrt();
                assert!(d < 0.015, "closing {d} m from the object");
                assert!(a[4] < 0.0);
                assert!(wrap(2.0 * (yaw - o.obj_yaw)).abs() < 0.2);
            }
        }
        assert!(phases.contains(&Phase::Close) && phases.last() == Some(&Phase::Lift), "{:?}", phases.last());
    }
}
