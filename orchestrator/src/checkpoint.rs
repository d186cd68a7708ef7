//! Parameter maps and their files: a flat name -> tensor map (what the Python trainer hands
//! over) stored as one `safetensors` file, and JSON records written atomically (serde).
//!
//! No pickle anywhere: a map is `(name, dtype, shape, little-endian bytes)` on both sides.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use safetensors::tensor::{Dtype as StDtype, SafeTensors, TensorView};
use serde::de::DeserializeOwned;
use serde::Serialize;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum CheckpointError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: not a valid safetensors file: {msg}")]
    Format { path: String, msg: String },
    #[error("{path}: tensor {name} has unsupported dtype {dtype:?} (F32 and I32 only)")]
    Dtype { path: String, name: String, dtype: StDtype },
    #[error("{path}: malformed JSON: {source}")]
    Json { path: String, source: serde_json::Error },
    #[error("tensor {name}: {len} bytes for shape {shape:?} of {dtype}")]
    Size { name: String, len: usize, shape: Vec<usize>, dtype: String },
}

type Result<T> = std::result::Result<T, CheckpointError>;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dtype {
    F32,
    I32,
}

impl Dtype {
    pub fn name(self) -> &'static str {
        match self {
            Dtype::F32 => "F32",
            Dtype::I32 => "I32",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "F32" => Some(Dtype::F32),
            "I32" => Some(Dtype::I32),
            _ => None,
        }
    }
    fn st(self) -> StDtype {
        match self {
            Dtype::F32 => StDtype::F32,
            Dtype::I32 => StDtype::I32,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Tensor {
    pub dtype: Dtype,
    pub shape: Vec<usize>,
    /// Little-endian element bytes, row major.
    pub data: Vec<u8>,
}

impl Tensor {
    pub fn new(
        name: &str,
        dtype: Dtype,
        shape: Vec<usize>,
        data: Vec<u8>,
    ) -> std::result::Result<Self, CheckpointError> {
        let n: usize = shape.iter().product();
        if data.len() != 4 * n {
            return Err(CheckpointError::Size {
                name: name.into(),
                len: data.len(),
                shape,
                dtype: dtype.name().into(),
            });
        }
        Ok(Tensor { dtype, shape, data })
    }

    /// Float values (F32 tensors; I32 converted).
    pub fn values(&self) -> Vec<f32> {
        self.data
            .chunks_exact(4)
            .map(|c| {
                let b = [c[0], c[1], c[2], c[3]];
                match self.dtype {
                    Dtype::F32 => f32::from_le_bytes(b),
                    Dtype::I32 => i32::from_le_bytes(b) as f32,
                }
            })
            .collect()
    }

    pub fn all_finite(&self) -> bool {
        self.dtype == Dtype::I32 || self.values().iter().all(|v| v.is_finite())
    }
}

/// A flat name -> tensor map, ordered by name so files are reproducible.
pub type TensorMap = BTreeMap<String, Tensor>;

/// Writes `map` as a safetensors file (atomically: a temporary file renamed into place).
pub fn save_map(path: &Path, map: &TensorMap, metadata: &HashMap<String, String>) -> Result<()> {
    let views: Vec<(String, TensorView<'_>)> = map
        .iter()
        .map(|(k, t)| {
            let v = TensorView::new(t.dtype.st(), t.shape.clone(), &t.data)
                .map_err(|e| CheckpointError::Format { path: path.display().to_string(), msg: format!("{k}: {e}") })?;
            Ok((k.clone(), v))
        })
        .collect::<Result<_>>()?;
    let meta = if metadata.is_empty() { None } else { Some(metadata.clone()) };
    let bytes = safetensors::serialize(views, meta)
        .map_err(|e| CheckpointError::Format { path: path.display().to_string(), msg: e.to_string() })?;
    write_atomic(path, &bytes)
}

pub fn load_map(path: &Path) -> Result<TensorMap> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: p.clone(), source })?;
    let st = SafeTensors::deserialize(&bytes)
        .map_err(|e| CheckpointError::Format { path: p.clone(), msg: e.to_string() })?;
    let mut out = TensorMap::new();
    for (name, view) in st.tensors() {
        let dtype = match view.dtype() {
            StDtype::F32 => Dtype::F32,
            StDtype::I32 => Dtype::I32,
            other => return Err(CheckpointError::Dtype { path: p, name, dtype: other }),
        };
        out.insert(name, Tensor { dtype, shape: view.shape().to_vec(), data: view.data().to_vec() });
    }
    Ok(out)
}

/// The string metadata of a safetensors file (a policy's learner and env config).
pub fn load_metadata(path: &Path) -> Result<HashMap<String, String>> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: p.clone(), source })?;
    let (_, meta) =
        SafeTensors::read_metadata(&bytes).map_err(|e| CheckpointError::Format { path: p, msg: e.to_string() })?;
    Ok(meta.metadata().clone().unwrap_or_default())
}

pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    baselines::write_atomic(path, bytes)
        .map_err(|source| CheckpointError::Io { path: path.display().to_string(), source })
}

pub fn save_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|source| CheckpointError::Json { path: path.display().to_string(), source })?;
    write_atomic(path, text.as_bytes())
}

pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CheckpointError::Io { path: p.clone(), source })?;
    serde_json::from_str(&text).map_err(|source| CheckpointError::Json { path: p, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f32s(v: &[f32]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }

    #[test]
    fn maps_round_trip_through_safetensors() {
        let dir = std::env::temp_dir().join(format!("grasparl-ckpt-{}", std::process::id()));
        let mut m = TensorMap::new();
        m.insert(
            "params/pi_0/kernel".into(),
            Tensor::new("a", Dtype::F32, vec![2, 2], f32s(&[1.0, -2.0, 3.5, 0.0])).unwrap(),
        );
        m.insert("step".into(), Tensor::new("s", Dtype::I32, vec![], 7i32.to_le_bytes().to_vec()).unwrap());
        let path = dir.join("x.safetensors");
        let meta = HashMap::from([("agent".to_string(), "robot".to_string())]);
        save_map(&path, &m, &meta).unwrap();
        let back = load_map(&path).unwrap();
        assert_eq!(back, m);
        assert_eq!(back["step"].values(), vec![7.0]);
        assert!(back["params/pi_0/kernel"].all_finite());
        std::fs::write(dir.join("bad.safetensors"), b"not a file").unwrap();
        let err = load_map(&dir.join("bad.safetensors")).unwrap_err().to_string();
        assert!(err.contains("bad.safetensors"), "{err}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn sizes_must_match_shapes() {
        assert!(Tensor::new("w", Dtype::F32, vec![3], vec![0; 8]).is_err());
        let t = Tensor::new("w", Dtype::F32, vec![1], f32s(&[f32::NAN])).unwrap();
        assert!(!t.all_finite());
    }
}
