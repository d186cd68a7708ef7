//! Franka Panda forward kinematics and geometric Jacobian (nalgebra).
//!
//! The chain is the scene's: link1..hand, each a fixed offset (position, rotation) followed by a
//! rotation about the local z axis by its joint; the tool centre point (TCP) sits 0.1034 m along
//! the hand's z axis, between the finger pads.

use nalgebra::{Matrix3, SMatrix, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

/// Joint limits of the seven arm joints (rad), as in the scene.
pub const Q_LOW: [f64; 7] = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973];
pub const Q_HIGH: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];

/// TCP offset in the hand frame (m).
pub const TCP: [f64; 3] = [0.0, 0.0, 0.1034];

/// Fixed body offsets (position, MuJoCo quaternion w x y z, unnormalised) of link1..hand.
const OFFSETS: [([f64; 3], [f64; 4]); 8] = [
    ([0.0, 0.0, 0.333], [1.0, 0.0, 0.0, 0.0]),
    ([0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0]),
    ([0.0, -0.316, 0.0], [1.0, 1.0, 0.0, 0.0]),
    ([0.0825, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]),
    ([-0.0825, 0.384, 0.0], [1.0, -1.0, 0.0, 0.0]),
    ([0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]),
    ([0.088, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]),
    ([0.0, 0.0, 0.107], [0.9238795, 0.0, 0.0, -0.3826834]),
];

#[derive(Debug, Error, PartialEq)]
pub enum KinematicsError {
    #[error("joint {joint} is {value} rad, outside its limits [{low}, {high}]")]
    OutOfLimits { joint: usize, value: f64, low: f64, high: f64 },
    #[error("joint {joint} is not finite")]
    NotFinite { joint: usize },
}

/// A TCP pose: position (m) and rotation in the robot base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub pos: Vector3<f64>,
    pub rot: Matrix3<f64>,
}

/// The 6x7 geometric Jacobian (linear rows 0..3, angular rows 3..6) of the TCP.
pub type Jacobian = SMatrix<f64, 6, 7>;

fn fixed(k: usize) -> (Translation3<f64>, UnitQuaternion<f64>) {
    let (p, q) = OFFSETS[k];
    let quat = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
    (Translation3::new(p[0], p[1], p[2]), UnitQuaternion::from_quaternion(quat))
}

/// Checks that every joint is finite and inside its limits.
pub fn check_limits(q: &[f64; 7]) -> Result<(), KinematicsError> {
    for (joint, &value) in q.iter().enumerate() {
        if !value.is_finite() {
            return Err(KinematicsError::NotFinite { joint });
        }
        if value < Q_LOW[joint] - 1e-9 || value > Q_HIGH[joint] + 1e-9 {
            return Err(KinematicsError::OutOfLimits { joint, value, low: Q_LOW[joint], high: Q_HIGH[joint] });
        }
    }
    Ok(())
}

/// TCP pose and, per joint, the joint's origin and world z axis (for the Jacobian).
fn chain(q: &[f64; 7]) -> (Pose, [Vector3<f64>; 7], [Vector3<f64>; 7]) {
    let mut rot = UnitQuaternion::identity();
    let mut pos = Vector3::zeros();
    let mut origins = [Vector3::zeros(); 7];
    let mut axes = [Vector3::zeros(); 7];
    for k in 0..8 {
        let (t, r) = fixed(k);
        pos += rot * t.vector;
        rot *= r;
        if k < 7 {
            origins[k] = pos;
            axes[k] = rot * Vector3::z();
            rot *= UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[k]);
        }
    }
    let tcp = pos + rot * Vector3::from(TCP);
    (Pose { pos: tcp, rot: *rot.to_rotation_matrix().matrix() }, origins, axes)
}

/// Forward kinematics of the TCP for arm joints `q`.
pub fn fk(q: &[f64; 7]) -> Pose {
    chain(q).0
}

/// TCP pose and its geometric Jacobian (revolute joints: J_v = z x (p - o), J_w = z).
pub fn fk_jacobian(q: &[f64; 7]) -> (Pose, Jacobian) {
    let (pose, origins, axes) = chain(q);
    let mut jac = Jacobian::zeros();
    for k in 0..7 {
        let lin = axes[k].cross(&(pose.pos - origins[k]));
        jac.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
        jac.fixed_view_mut::<3, 1>(3, k).copy_from(&axes[k]);
    }
    (pose, jac)
}

/// The home posture (TCP above the middle of the mover area, pointing down).
pub const Q_HOME: [f64; 7] = [0.0, 0.25, 0.0, -2.3, 0.0, 2.55, std::f64::consts::FRAC_PI_4];

/// A top-down TCP orientation with jaw yaw `yaw`: Rz(yaw) * diag(1, -1, -1).
pub fn top_down(yaw: f64) -> Matrix3<f64> {
    let (c, s) = (yaw.cos(), yaw.sin());
    Matrix3::new(c, s, 0.0, s, -c, 0.0, 0.0, 0.0, -1.0)
}

/// Result of an inverse-kinematics solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    pub q: [f64; 7],
    /// Remaining position error (m) and orientation error (rad).
    pub pos_err: f64,
    pub rot_err: f64,
    /// Smallest distance of a joint to its limit, over the joint range (0..0.5).
    pub margin: f64,
}

/// Damped least squares towards a top-down pose from `q0`, as the environment's IK does.
pub fn ik_top_down(q0: &[f64; 7], pos: &Vector3<f64>, yaw: f64, iters: usize) -> IkSolution {
    let r_des = top_down(yaw);
    let mut q = *q0;
    let lam2 = 0.02_f64 * 0.02;
    let (mut pe, mut re) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..iters {
        let (pose, j) = fk_jacobian(&q);
        let r = pose.rot;
        let e_rot = 0.5
            * (r.column(0).cross(&r_des.column(0))
                + r.column(1).cross(&r_des.column(1))
                + r.column(2).cross(&r_des.column(2)));
        let e_pos = pos - pose.pos;
        pe = e_pos.norm();
        re = e_rot.norm();
        if pe < 1e-4 && re < 1e-3 {
            break;
        }
        let e = nalgebra::Vector6::new(e_pos[0], e_pos[1], e_pos[2], e_rot[0], e_rot[1], e_rot[2]);
        let a = j * j.transpose() + nalgebra::Matrix6::identity() * lam2;
        let Some(ch) = a.cholesky() else { break };
        let dq = j.transpose() * ch.solve(&e);
        for k in 0..7 {
            q[k] = (q[k] + dq[k]).clamp(Q_LOW[k] + 0.02, Q_HIGH[k] - 0.02);
        }
    }
    let margin = (0..7)
        .map(|k| ((q[k] - Q_LOW[k]).min(Q_HIGH[k] - q[k])) / (Q_HIGH[k] - Q_LOW[k]))
        .fold(f64::INFINITY, f64::min);
    IkSolution { q, pos_err: pe, rot_err: re, margin }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize)]
    struct Case {
        q: [f64; 7],
        pos: [f64; 3],
        rot: [[f64; 3]; 3],
        jac: [[f64; 7]; 6],
    }

    fn cases() -> Vec<Case> {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/panda_fk.json");
        let text = std::fs::read_to_string(path).expect("fixture written by tests/test_scene.py");
        serde_json::from_str(&text).expect("fixture parses")
    }

    #[test]
    fn fk_matches_mujoco_sites() {
        let cases = cases();
        assert!(cases.len() >= 10);
        for c in &cases {
            let pose = fk(&c.q);
            for i in 0..3 {
                assert!((pose.pos[i] - c.pos[i]).abs() < 1e-6, "pos {i}: {} vs {}", pose.pos[i], c.pos[i]);
                for j in 0..3 {
                    assert!((pose.rot[(i, j)] - c.rot[i][j]).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn jacobian_matches_mujoco() {
        for c in &cases() {
            let (_, j) = fk_jacobian(&c.q);
            for r in 0..6 {
                for k in 0..7 {
                    assert!((j[(r, k)] - c.jac[r][k]).abs() < 1e-6, "row {r} col {k}");
                }
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let q = [0.1, 0.3, -0.2, -2.0, 0.1, 2.2, 0.7];
        let (pose, jac) = fk_jacobian(&q);
        let h = 1e-6;
        for k in 0..7 {
            let mut qp = q;
            qp[k] += h;
            let p2 = fk(&qp);
            let dv = (p2.pos - pose.pos) / h;
            for i in 0..3 {
                assert!((dv[i] - jac[(i, k)]).abs() < 1e-4, "joint {k} row {i}");
            }
            // angular velocity from R' R^T (skew part)
            let dr = (p2.rot - pose.rot) / h * pose.rot.transpose();
            let w = Vector3::new(dr[(2, 1)], dr[(0, 2)], dr[(1, 0)]);
            for i in 0..3 {
                assert!((w[i] - jac[(3 + i, k)]).abs() < 1e-4, "joint {k} ang {i}");
            }
        }
    }

    #[test]
    fn ik_reaches_top_down_poses_in_the_workspace() {
        for (x, y, z, yaw) in [(0.4, 0.0, 0.25, 0.0), (0.3, -0.3, 0.1, 1.0), (0.55, 0.35, 0.08, -0.7)] {
            let s = ik_top_down(&Q_HOME, &Vector3::new(x, y, z), yaw, 200);
            assert!(s.pos_err < 1e-3 && s.rot_err < 1e-2, "({x}, {y}, {z}, {yaw}): {s:?}");
            let p = fk(&s.q);
            assert!((p.pos - Vector3::new(x, y, z)).norm() < 1e-3);
            assert!((p.rot - top_down(yaw)).norm() < 2e-2);
        }
        // far outside the arm's reach: the solve reports its error rather than pretending
        let s = ik_top_down(&Q_HOME, &Vector3::new(1.5, 0.0, 0.1), 0.0, 100);
        assert!(s.pos_err > 0.3);
    }

    #[test]
    fn limits_are_checked() {
        let mut q = [0.0, 0.25, 0.0, -2.3, 0.0, 2.55, 0.78];
        assert!(check_limits(&q).is_ok());
        q[3] = 0.5;
        assert!(matches!(check_limits(&q), Err(KinematicsError::OutOfLimits { joint: 3, .. })));
        q[3] = f64::NAN;
        assert_eq!(check_limits(&q), Err(KinematicsError::NotFinite { joint: 3 }));
    }
}
