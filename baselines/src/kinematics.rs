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

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize)]
    struct Case {
        q: [f64; 7],
        pos: [f64; 3],
        rot: [[f64; 3]; 3],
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
    fn limits_are_checked() {
        let mut q = [0.0, 0.25, 0.0, -2.3, 0.0, 2.55, 0.78];
        assert!(check_limits(&q).is_ok());
        q[3] = 0.5;
        assert!(matches!(check_limits(&q), Err(KinematicsError::OutOfLimits { joint: 3, .. })));
        q[3] = f64::NAN;
        assert_eq!(check_limits(&q), Err(KinematicsError::NotFinite { joint: 3 }));
    }
}
