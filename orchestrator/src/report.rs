//! Result records of the environment commands and how they are printed.

use serde::{Deserialize, Serialize};

/// One oracle episode of `grasparl env-check`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct OracleRow {
    pub object: String,
    pub pattern: String,
    pub speed_ratio: f64,
    pub success: bool,
    pub steps: u32,
    pub fell: bool,
}

/// Figures of `grasparl bench env` for one batch size.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct EnvBench {
    pub backend: String,
    pub device: String,
    pub batch: usize,
    pub steps: usize,
    pub substeps: usize,
    pub seconds: f64,
    pub control_steps_per_s: f64,
    pub physics_steps_per_s: f64,
    pub compile_s: f64,
    /// MuJoCo's solver iterations and line-search iterations the model stepped with (absent in
    /// records written before session 12, which ran at the setting of their day: 3 / 5 in
    /// sessions 4-11).
    #[serde(default)]
    pub solver: Option<[u32; 2]>,
    /// MJX's contact cap (`env.max_contacts`, 0: every slot; absent before session 36: 0).
    #[serde(default)]
    pub max_contacts: Option<u32>,
    #[serde(default)]
    pub reference_physics_steps_per_s: Option<f64>,
    #[serde(default)]
    pub ratio_to_reference: Option<f64>,
}

pub fn oracle_table(rows: &[OracleRow]) -> String {
    let mut s = format!("{:<18} {:<8} {:>6} {:>8} {:>6}\n", "object", "pattern", "ratio", "success", "steps");
    for r in rows {
        s += &format!(
            "{:<18} {:<8} {:>6.2} {:>8} {:>6}{}\n",
            r.object,
            r.pattern,
            r.speed_ratio,
            if r.success { "yes" } else { "NO" },
            r.steps,
            if r.fell { "  (fell off)" } else { "" }
        );
    }
    let ok = rows.iter().filter(|r| r.success).count();
    s += &format!("{ok}/{} oracle grasps succeeded\n", rows.len());
    s
}

pub fn bench_table(rows: &[EnvBench]) -> String {
    let mut s = format!(
        "{:<8} {:<28} {:>6} {:>8} {:>6} {:>16} {:>16} {:>10}\n",
        "backend", "device", "solver", "contacts", "batch", "control steps/s", "physics steps/s", "vs native"
    );
    for r in rows {
        let ratio = r.ratio_to_reference.map(|x| format!("{x:.2}")).unwrap_or_else(|| "-".into());
        let solver = r.solver.map(|[i, l]| format!("{i}/{l}")).unwrap_or_else(|| "-".into());
        let contacts = match r.max_contacts {
            Some(n) if n > 0 => n.to_string(),
            _ => "all".into(),
        };
        s += &format!(
            "{:<8} {:<28} {:>6} {:>8} {:>6} {:>16.0} {:>16.0} {:>10}\n",
            r.backend, r.device, solver, contacts, r.batch, r.control_steps_per_s, r.physics_steps_per_s, ratio
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oracle_table_counts_failures() {
        let rows = vec![
            OracleRow {
                object: "sugar_box".into(),
                pattern: "still".into(),
                speed_ratio: 0.0,
                success: true,
                steps: 50,
                fell: false,
            },
            OracleRow {
                object: "power_drill".into(),
                pattern: "line".into(),
                speed_ratio: 0.2,
                success: false,
                steps: 300,
                fell: true,
            },
        ];
        let t = oracle_table(&rows);
        assert!(t.contains("1/2 oracle grasps succeeded"));
        assert!(t.contains("NO") && t.contains("(fell off)"));
    }

    #[test]
    fn bench_record_round_trips() {
        let json = r#"{"backend":"mjx","device":"NVIDIA H100","batch":8192,"steps":100,"substeps":10,
            "seconds":5.0,"control_steps_per_s":163840.0,"physics_steps_per_s":1638400.0,"compile_s":30.0}"#;
        let b: EnvBench = serde_json::from_str(json).unwrap();
        assert_eq!(b.batch, 8192);
        assert!(b.ratio_to_reference.is_none() && b.solver.is_none());
        assert!(bench_table(&[b]).contains("163840"));
        let b: EnvBench = serde_json::from_str(&json.replace("}", r#","solver":[6,8]}"#)).unwrap();
        assert_eq!(b.solver, Some([6, 8]));
        assert!(b.max_contacts.is_none());
        let t = bench_table(&[b]);
        assert!(t.contains(" 6/8 ") && t.contains(" all "));
        let b: EnvBench = serde_json::from_str(&json.replace("}", r#","max_contacts":16}"#)).unwrap();
        assert_eq!(b.max_contacts, Some(16));
        assert!(bench_table(&[b]).contains(" 16 "));
    }
}
