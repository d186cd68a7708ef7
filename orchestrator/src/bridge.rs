//! The boundary to Python: calls a function of `jax_env.commands` with keyword arguments made of
//! plain numbers, strings and lists, and reads back its JSON answer with serde.

use anyhow::{anyhow, Result};
use pyo3::prelude::*;
use pyo3::types::PyDict;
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

/// `jax_env.commands.<name>(**kwargs)`, whose return value is a JSON string.
pub fn call<T: DeserializeOwned>(py: Python<'_>, name: &str, kwargs: Map<String, Value>) -> Result<T> {
    let what = format!("jax_env.commands.{name}");
    let module = py.import("jax_env.commands").map_err(|e| py_error(py, e, "importing jax_env.commands"))?;
    let kw = PyDict::new(py);
    for (k, v) in &kwargs {
        kw.set_item(k, to_py(py, v).map_err(|e| py_error(py, e, &what))?).map_err(|e| py_error(py, e, &what))?;
    }
    let out = module.getattr(name).and_then(|f| f.call((), Some(&kw))).map_err(|e| py_error(py, e, &what))?;
    let text: String = out.extract().map_err(|e| py_error(py, e, &what))?;
    serde_json::from_str(&text).map_err(|e| anyhow!("{what} returned malformed JSON: {e}"))
}
