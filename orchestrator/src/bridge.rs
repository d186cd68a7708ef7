//! The boundary to Python: calls a function of `jax_env.commands` with keyword arguments made of
//! plain numbers, strings and lists, and reads back its JSON answer with serde.

use anyhow::{anyhow, Result};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyModule};
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

/// A Python exception as a readable error (type, message and the Python traceback's last line).
pub fn py_error(py: Python<'_>, err: PyErr, what: &str) -> anyhow::Error {
    let kind = err.get_type(py).name().map(|n| n.to_string()).unwrap_or_else(|_| "Exception".into());
    anyhow!("{what}: {kind}: {}", err.value(py))
}

fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    let json = py.import("json")?;
    json.call_method1("loads", (v.to_string(),))
}

/// Imports a `jax_env` module for the commands. `mujoco.mjx` is imported first, with Python's
/// stdout sent to stderr: it prints the failed import of its optional Warp backend to stdout,
/// which would corrupt a command's JSON output. Every import of Python by the CLI comes through
/// here, so `jax_env` itself stays light: `grasparl --help` and the argument errors found in Rust
/// answer before jax is loaded (about 5 s on 2 cores).
pub fn import<'py>(py: Python<'py>, module: &str) -> PyResult<Bound<'py, PyModule>> {
    let sys = py.import("sys")?;
    let quiet = py.import("contextlib")?.call_method1("redirect_stdout", (sys.getattr("stderr")?,))?;
    quiet.call_method0("__enter__")?;
    let imported = py.import("mujoco.mjx").and_then(|_| py.import(module));
    let none = py.None();
    quiet.call_method1("__exit__", (&none, &none, &none))?;
    imported
}

/// `jax_env.commands.<name>(**kwargs)`, whose return value is a JSON string.
pub fn call<T: DeserializeOwned>(py: Python<'_>, name: &str, kwargs: Map<String, Value>) -> Result<T> {
    let what = format!("jax_env.commands.{name}");
    let module = import(py, "jax_env.commands").map_err(|e| py_error(py, e, "importing jax_env.commands"))?;
    let kw = PyDict::new(py);
    for (k, v) in &kwargs {
        kw.set_item(k, to_py(py, v).map_err(|e| py_error(py, e, &what))?).map_err(|e| py_error(py, e, &what))?;
    }
    let out = module.getattr(name).and_then(|f| f.call((), Some(&kw))).map_err(|e| py_error(py, e, &what))?;
    let text: String = out.extract().map_err(|e| py_error(py, e, &what))?;
    serde_json::from_str(&text).map_err(|e| anyhow!("{what} returned malformed JSON: {e}"))
}
