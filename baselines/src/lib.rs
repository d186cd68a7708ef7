//! Classical dynamic-grasping baselines for the move-and-grasp benchmark.
//!
//! `kinematics` is the Franka Panda's forward kinematics and Jacobian, built from the same
//! kinematic parameters as the MJCF scene (`jax_env/assets/scene.xml`) and tested against
//! MuJoCo's own tool-centre-point positions (`tests/fixtures/panda_fk.json`).

pub mod kinematics;
