//! The `grasparl` command. Argument parsing and top-level control are Rust (clap); the batched
//! MJX game runs in the Python package `jax_env`, reached through one bridge (`bridge.rs`).
//!
//! Built by maturin as the abi3 extension module `jax_env._grasparl`; the console script
//! `grasparl` (see `jax_env/cli.py`) hands `sys.argv` to [`run`].

pub mod backend;
pub mod baseline;
pub mod bench;
pub mod bridge;
pub mod checkpoint;
pub mod cli;
pub mod eval;
pub mod figures;
pub mod pool;
pub mod record;
pub mod report;
pub mod train;
pub mod train_config;
pub mod trainer;

use pyo3::prelude::*;

/// Runs the command line `argv` (argv[0] is the program name); returns the exit code.
#[pyfunction]
fn run(py: Python<'_>, argv: Vec<String>) -> i32 {
    cli::main(py, argv)
}

#[pymodule]
fn _grasparl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
