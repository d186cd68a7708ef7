//! Inference of DGRMA's LSTM motion predictor (trained in JAX: `grasparl train predictor`).
//!
//! Weights come from a safetensors file with a JSON index beside it (`predictor.json`); the
//! cell is flax's `LSTMCell` (gates i, f, g, o; input kernels without bias, hidden kernels with
//! bias), followed by a dense head giving the displacement (dx, dy, dyaw) 1 s and 2 s ahead.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::Deserialize;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum LstmError {
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: {msg}")]
    Format { path: String, msg: String },
}

/// `predictor.json`.
#[derive(Clone, Debug, Deserialize)]
pub struct PredictorIndex {
    pub format: String,
    pub history: usize,
    pub sample_dt: f64,
    pub horizons: Vec<f64>,
    pub pos_scale: f64,
    pub units: usize,
}

pub struct Lstm {
    pub index: PredictorIndex,
    wx: Vec<DMatrix<f64>>, // per gate [H, in] (transposed from flax's [in, H])
    wh: Vec<DMatrix<f64>>, // per gate [H, H]
    b: Vec<DVector<f64>>,
    head_w: DMatrix<f64>, // [out, H]
    head_b: DVector<f64>,
}

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Lstm {
    /// Loads `<dir>/predictor.json` and `<dir>/predictor.safetensors`.
    pub fn load(dir: &Path) -> Result<Self, LstmError> {
        let ipath = dir.join("predictor.json");
        let wpath = dir.join("predictor.safetensors");
        let iname = ipath.display().to_string();
        let wname = wpath.display().to_string();
        let text = std::fs::read_to_string(&ipath).map_err(|source| LstmError::Io { path: iname.clone(), source })?;
        let index: PredictorIndex =
            serde_json::from_str(&text).map_err(|e| LstmError::Format { path: iname.clone(), msg: e.to_string() })?;
        if index.format != "grasparl-lstm-predictor/1" {
            return Err(LstmError::Format { path: iname, msg: format!("unknown format {:?}", index.format) });
        }
        let bytes = std::fs::read(&wpath).map_err(|source| LstmError::Io { path: wname.clone(), source })?;
        let st = safetensors::SafeTensors::deserialize(&bytes)
            .map_err(|e| LstmError::Format { path: wname.clone(), msg: e.to_string() })?;
        let get = |name: &str| -> Result<(Vec<usize>, Vec<f64>), LstmError> {
            let t =
                st.tensor(name).map_err(|e| LstmError::Format { path: wname.clone(), msg: format!("{name}: {e}") })?;
            if t.dtype() != safetensors::Dtype::F32 {
                return Err(LstmError::Format { path: wname.clone(), msg: format!("{name}: expected f32") });
            }
            let v = t.data().chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64).collect();
            Ok((t.shape().to_vec(), v))
        };
        // flax kernels are [in, out] row-major; store transposed [out, in] for z = W x
        let mat = |name: &str| -> Result<DMatrix<f64>, LstmError> {
            let (s, v) = get(name)?;
            if s.len() != 2 {
                return Err(LstmError::Format { path: wname.clone(), msg: format!("{name}: not a matrix") });
            }
            Ok(DMatrix::from_row_slice(s[0], s[1], &v).transpose())
        };
        let vec = |name: &str| -> Result<DVector<f64>, LstmError> { Ok(DVector::from_vec(get(name)?.1)) };
        let mut wx = Vec::new();
        let mut wh = Vec::new();
        let mut b = Vec::new();
        for g in ["i", "f", "g", "o"] {
            wx.push(mat(&format!("cell/i{g}/kernel"))?);
            wh.push(mat(&format!("cell/h{g}/kernel"))?);
            b.push(vec(&format!("cell/h{g}/bias"))?);
        }
        let head_w = mat("head/kernel")?;
        let head_b = vec("head/bias")?;
        if head_w.nrows() != 3 * index.horizons.len() || wh[0].nrows() != index.units {
            return Err(LstmError::Format { path: wname, msg: "tensor shapes do not match the index".into() });
        }
        Ok(Lstm { index, wx, wh, b, head_w, head_b })
    }

    /// The network's raw output for scaled inputs `x` (one row per time step).
    pub fn forward(&self, x: &[[f64; 3]]) -> Vec<f64> {
        let n = self.index.units;
        let (mut h, mut c) = (DVector::<f64>::zeros(n), DVector::<f64>::zeros(n));
        for xt in x {
            let xv = DVector::from_column_slice(xt);
            let z: Vec<DVector<f64>> = (0..4).map(|k| &self.wx[k] * &xv + &self.wh[k] * &h + &self.b[k]).collect();
            let ig = z[0].zip_map(&z[2], |i, g| sigmoid(i) * g.tanh());
            c = c.zip_zip_map(&z[1], &ig, |c, f, ig| sigmoid(f) * c + ig);
            h = c.zip_map(&z[3], |c, o| sigmoid(o) * c.tanh());
        }
        (&self.head_w * h + &self.head_b).iter().copied().collect()
    }

    /// Predicted displacement (dx, dy, dyaw) of the newest pose `horizon` seconds ahead, from
    /// poses (x, y, yaw) sampled every `sample_dt`, oldest first; None for another horizon.
    pub fn predict(&self, poses: &[[f64; 3]], horizon: f64) -> Option<[f64; 3]> {
        let k = self.index.horizons.iter().position(|h| (h - horizon).abs() < 1e-6)?;
        if poses.len() != self.index.history {
            return None;
        }
        let last = poses[poses.len() - 1];
        let s = self.index.pos_scale;
        let x: Vec<[f64; 3]> = poses
            .iter()
            .map(|p| [(p[0] - last[0]) * s, (p[1] - last[1]) * s, crate::ukf::wrap(p[2] - last[2])])
            .collect();
        let y = self.forward(&x);
        Some([y[3 * k] / s, y[3 * k + 1] / s, y[3 * k + 2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Case {
        x: Vec<[f64; 3]>,
        y: Vec<f64>,
    }

    fn models() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
    }

    #[test]
    fn forward_matches_the_jax_model() {
        let lstm = Lstm::load(&models()).expect("shipped predictor");
        let text =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/lstm_cases.json"))
                .unwrap();
        let cases: Vec<Case> = serde_json::from_str(&text).unwrap();
        assert!(cases.len() >= 5);
        for c in &cases {
            let y = lstm.forward(&c.x);
            for (a, b) in y.iter().zip(&c.y) {
                assert!((a - b).abs() < 1e-4, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn predicts_a_straight_line_ahead() {
        let lstm = Lstm::load(&models()).unwrap();
        let v = [0.03, -0.02];
        let poses: Vec<[f64; 3]> =
            (0..5).map(|k| [0.4 + v[0] * 0.2 * k as f64, 0.1 + v[1] * 0.2 * k as f64, 0.0]).collect();
        let d = lstm.predict(&poses, 1.0).unwrap();
        assert!((d[0] - v[0]).abs() < 0.01 && (d[1] - v[1]).abs() < 0.01, "{d:?}");
        assert!(lstm.predict(&poses, 0.5).is_none());
    }

    #[test]
    fn missing_files_are_clear_errors() {
        let err = Lstm::load(Path::new("/nonexistent")).err().unwrap().to_string();
        assert!(err.contains("/nonexistent/predictor.json"), "{err}");
    }
}
