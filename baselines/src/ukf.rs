//! Unscented Kalman filter over the object's planar motion (constant turn rate and velocity).
//!
//! State `[x, y, v, heading, turn_rate, yaw, yaw_rate]`: the object's position moves at speed
//! `v` along `heading`, which turns at `turn_rate`; the object's own yaw turns independently at
//! `yaw_rate` (the plate rotates while it moves). Measurements are the object's `[x, y, yaw]`
//! (from its 6D pose). Sigma points are the scaled set of van der Merwe; angles are averaged on
//! the circle and residuals wrapped.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

pub const N: usize = 7;
const M: usize = 3;
const NSIG: usize = 2 * N + 1;
type State = SVector<f64, N>;
type Cov = SMatrix<f64, N, N>;
type Meas = SVector<f64, M>;

/// Noise settings (standard deviations).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct UkfConfig {
    /// Acceleration noise (m/s^2).
    pub accel: f64,
    /// Turn-rate change noise (rad/s^2).
    pub turn_accel: f64,
    /// Yaw-rate change noise (rad/s^2).
    pub yaw_accel: f64,
    /// Position measurement noise (m).
    pub meas_pos: f64,
    /// Yaw measurement noise (rad).
    pub meas_yaw: f64,
}

impl Default for UkfConfig {
    fn default() -> Self {
        UkfConfig { accel: 0.2, turn_accel: 2.0, yaw_accel: 1.0, meas_pos: 0.002, meas_yaw: 0.01 }
    }
}

pub fn wrap(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI
}

/// A pose predicted by the filter: position, yaw, and the velocity there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
    pub vx: f64,
    pub vy: f64,
    pub yaw_rate: f64,
}

#[derive(Clone, Debug)]
pub struct Ukf {
    cfg: UkfConfig,
    x: State,
    p: Cov,
    initialised: bool,
    wm: [f64; NSIG],
    wc: [f64; NSIG],
    lambda: f64,
}

/// Constant-turn-rate motion over `dt`.
fn propagate(s: &State, dt: f64) -> State {
    let (px, py, v, h, w, yaw, wy) = (s[0], s[1], s[2], s[3], s[4], s[5], s[6]);
    let (nx, ny) = if w.abs() > 1e-4 {
        (px + v / w * ((h + w * dt).sin() - h.sin()), py + v / w * (h.cos() - (h + w * dt).cos()))
    } else {
        (px + v * dt * h.cos(), py + v * dt * h.sin())
    };
    State::from([nx, ny, v, wrap(h + w * dt), w, wrap(yaw + wy * dt), wy])
}

impl Ukf {
    pub fn new(cfg: UkfConfig) -> Self {
        let (alpha, beta, kappa) = (0.5_f64, 2.0_f64, 0.0_f64);
        let n = N as f64;
        let lambda = alpha * alpha * (n + kappa) - n;
        let mut wm = [1.0 / (2.0 * (n + lambda)); NSIG];
        let mut wc = wm;
        wm[0] = lambda / (n + lambda);
        wc[0] = wm[0] + 1.0 - alpha * alpha + beta;
        Ukf { cfg, x: State::zeros(), p: Cov::identity(), initialised: false, wm, wc, lambda }
    }

    pub fn is_initialised(&self) -> bool {
        self.initialised
    }

    pub fn state(&self) -> &State {
        &self.x
    }

    pub fn reset(&mut self) {
        self.initialised = false;
    }

    fn sigma_points(&self) -> [State; NSIG] {
        let scaled = self.p * (N as f64 + self.lambda);
        let sym = (scaled + scaled.transpose()) * 0.5;
        // jitter keeps the factorisation alive when the covariance collapses in some direction
        let l = sym
            .cholesky()
            .or_else(|| (sym + Cov::identity() * 1e-9).cholesky())
            .map(|c| c.l())
            .unwrap_or_else(|| Cov::identity() * 1e-4);
        let mut pts = [self.x; NSIG];
        for i in 0..N {
            let col = l.column(i).into_owned();
            pts[1 + i] = self.x + col;
            pts[1 + N + i] = self.x - col;
        }
        pts
    }

    fn mean(&self, pts: &[State; NSIG]) -> State {
        let mut m = State::zeros();
        for (w, p) in self.wm.iter().zip(pts) {
            m += p * *w;
        }
        for k in [3usize, 5] {
            let (s, c) =
                pts.iter().zip(&self.wm).fold((0.0, 0.0), |(s, c), (p, w)| (s + w * p[k].sin(), c + w * p[k].cos()));
            m[k] = s.atan2(c);
        }
        m
    }

    fn residual(a: &State, b: &State) -> State {
        let mut d = a - b;
        d[3] = wrap(d[3]);
        d[5] = wrap(d[5]);
        d
    }

    /// Advances the estimate by `dt` seconds.
    pub fn predict(&mut self, dt: f64) {
        if !self.initialised {
            return;
        }
        let pts = self.sigma_points().map(|s| propagate(&s, dt));
        let mean = self.mean(&pts);
        let mut p = Cov::zeros();
        for (w, s) in self.wc.iter().zip(&pts) {
            let d = Self::residual(s, &mean);
            p += d * d.transpose() * *w;
        }
        let (qa, qt, qy) = (self.cfg.accel * dt, self.cfg.turn_accel * dt, self.cfg.yaw_accel * dt);
        let pos = 0.5 * self.cfg.accel * dt * dt;
        let q = Cov::from_diagonal(&State::from([pos * pos, pos * pos, qa * qa, 1e-6, qt * qt, 1e-8, qy * qy]));
        self.x = mean;
        self.p = p + q;
    }

    /// Fuses a measurement `[x, y, yaw]`.
    pub fn update(&mut self, z: [f64; 3]) {
        if !self.initialised {
            self.x = State::from([z[0], z[1], 0.0, 0.0, 0.0, z[2], 0.0]);
            self.p = Cov::from_diagonal(&State::from([1e-6, 1e-6, 0.01, 3.0, 1.0, 1e-4, 0.5]));
            self.initialised = true;
            return;
        }
        let pts = self.sigma_points();
        let zs: Vec<Meas> = pts.iter().map(|s| Meas::new(s[0], s[1], s[5])).collect();
        let mut zm = Meas::zeros();
        for (w, zi) in self.wm.iter().zip(&zs) {
            zm += zi * *w;
        }
        let (s, c) =
            zs.iter().zip(&self.wm).fold((0.0, 0.0), |(s, c), (zi, w)| (s + w * zi[2].sin(), c + w * zi[2].cos()));
        zm[2] = s.atan2(c);
        let r = SMatrix::<f64, M, M>::from_diagonal(&Meas::new(
            self.cfg.meas_pos.powi(2),
            self.cfg.meas_pos.powi(2),
            self.cfg.meas_yaw.powi(2),
        ));
        let mut szz = r;
        let mut pxz = SMatrix::<f64, N, M>::zeros();
        for ((w, zi), si) in self.wc.iter().zip(&zs).zip(&pts) {
            let mut dz = zi - zm;
            dz[2] = wrap(dz[2]);
            let dx = Self::residual(si, &self.x);
            szz += dz * dz.transpose() * *w;
            pxz += dx * dz.transpose() * *w;
        }
        let Some(sinv) = szz.try_inverse() else { return };
        let k = pxz * sinv;
        let mut innov = Meas::new(z[0], z[1], z[2]) - zm;
        innov[2] = wrap(innov[2]);
        self.x += k * innov;
        if self.x[2] < 0.0 {
            // (-v, h) and (v, h + pi) are the same motion; keep the speed non-negative
            self.x[2] = -self.x[2];
            self.x[3] += std::f64::consts::PI;
            for j in (0..N).filter(|&j| j != 2) {
                self.p[(2, j)] = -self.p[(2, j)];
                self.p[(j, 2)] = -self.p[(j, 2)];
            }
        }
        self.x[3] = wrap(self.x[3]);
        self.x[5] = wrap(self.x[5]);
        self.p -= k * szz * k.transpose();
        self.p = (self.p + self.p.transpose()) * 0.5;
    }

    /// The pose `tau` seconds ahead of the current estimate (propagated in small steps).
    pub fn predict_ahead(&self, tau: f64) -> Prediction {
        let steps = (tau / 0.05).ceil().max(1.0) as usize;
        let dt = tau / steps as f64;
        let mut s = self.x;
        if tau > 0.0 {
            for _ in 0..steps {
                s = propagate(&s, dt);
            }
        }
        Prediction { x: s[0], y: s[1], yaw: s[5], vx: s[2] * s[3].cos(), vy: s[2] * s[3].sin(), yaw_rate: s[6] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(traj: impl Fn(f64) -> (f64, f64, f64), steps: usize, dt: f64) -> Ukf {
        let mut f = Ukf::new(UkfConfig::default());
        for k in 0..steps {
            let (x, y, yaw) = traj(k as f64 * dt);
            f.predict(dt);
            f.update([x, y, yaw]);
        }
        f
    }

    #[test]
    fn converges_on_a_straight_line() {
        let (v, h, dt) = (0.06, 0.7_f64, 0.05);
        let line = |t: f64| (0.3 + v * t * h.cos(), -0.2 + v * t * h.sin(), 0.3 + 0.2 * t);
        let steps = 60;
        let f = run(line, steps, dt);
        let s = f.state();
        assert!((s[2] - v).abs() < 3e-3, "speed {}", s[2]);
        assert!(wrap(s[3] - h).abs() < 0.05, "heading {}", s[3]);
        assert!((s[6] - 0.2).abs() < 0.02, "yaw rate {}", s[6]);
        let t_now = (steps - 1) as f64 * dt;
        let p = f.predict_ahead(1.0);
        let (x, y, yaw) = line(t_now + 1.0);
        assert!(((p.x - x).powi(2) + (p.y - y).powi(2)).sqrt() < 5e-3, "1 s prediction off");
        assert!(wrap(p.yaw - yaw).abs() < 0.03);
    }

    #[test]
    fn converges_on_a_circle() {
        let (r, w, dt) = (0.1, 0.6, 0.05);
        let circle = |t: f64| (0.4 + r * (w * t).cos(), r * (w * t).sin(), -0.1 * t);
        let steps = 120;
        let f = run(circle, steps, dt);
        let s = f.state();
        assert!((s[4] - w).abs() < 0.05, "turn rate {}", s[4]);
        assert!((s[2] - r * w).abs() < 3e-3, "speed {}", s[2]);
        let t_now = (steps - 1) as f64 * dt;
        let p = f.predict_ahead(1.0);
        let (x, y, _) = circle(t_now + 1.0);
        assert!(
            ((p.x - x).powi(2) + (p.y - y).powi(2)).sqrt() < 5e-3,
            "1 s prediction off by {}",
            ((p.x - x).powi(2) + (p.y - y).powi(2)).sqrt()
        );
    }

    #[test]
    fn still_object_predicts_in_place() {
        let f = run(|_| (0.4, 0.1, 1.0), 30, 0.05);
        let p = f.predict_ahead(2.0);
        assert!((p.x - 0.4).abs() < 2e-3 && (p.y - 0.1).abs() < 2e-3 && wrap(p.yaw - 1.0).abs() < 0.01);
    }
}
