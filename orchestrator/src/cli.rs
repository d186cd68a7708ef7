//! Command-line interface of `grasparl` and the top-level control of each command.

use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use pyo3::Python;
use serde_json::{json, Map, Value};

use crate::bridge;
use crate::report::{bench_table, oracle_table, EnvBench, OracleRow};

#[derive(Parser, Debug)]
#[command(name = "grasparl", version, about = "Dynamic grasping by adversarial RL in MJX")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Scripted oracle grasp of every object (exit code 1 if any fails).
    EnvCheck(EnvCheckArgs),
    /// Benchmarks.
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
    /// Figures for the docs.
    Figure {
        #[command(subcommand)]
        what: FigureCommand,
    },
    /// The main job on the embedded defaults (what `make demo` runs).
    Demo(DemoArgs),
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Full environment step: IK, physics, observations, rewards, auto-reset.
    Env(BenchEnvArgs),
}

#[derive(Subcommand, Debug)]
pub enum FigureCommand {
    /// Top view of each scripted motion pattern's plate trajectories.
    Patterns(PatternsArgs),
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum Backend {
    /// MJX on an accelerator, native MuJoCo on a CPU-only machine.
    Auto,
    Mjx,
    Native,
}

impl Backend {
    fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Mjx => "mjx",
            Backend::Native => "native",
        }
    }
}

#[derive(Args, Debug)]
pub struct EnvCheckArgs {
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Comma-separated object names, or `all`.
    #[arg(long, default_value = "all")]
    pub objects: String,
    /// Plate motions to grasp from: `still` and/or scripted patterns.
    #[arg(long, value_delimiter = ',', default_value = "still,line")]
    pub patterns: Vec<String>,
    /// Speed ratio of the moving plate.
    #[arg(long, default_value_t = 0.2)]
    pub speed_ratio: f64,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print the rows as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct BenchEnvArgs {
    /// Batch sizes (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1024,4096,8192")]
    pub batch: Vec<usize>,
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Timed control steps per batch size (after a warm-up).
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    /// Also time native MuJoCo (`mujoco.rollout`) stepping the same model, and report the ratio.
    #[arg(long)]
    pub reference: bool,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct PatternsArgs {
    #[arg(long, default_value = "docs/patterns.png")]
    pub out: String,
    /// Episodes drawn per pattern.
    #[arg(long, default_value_t = 6)]
    pub episodes: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

#[derive(Args, Debug)]
pub struct DemoArgs {
    #[arg(long, default_value = "runs/demo")]
    pub out: String,
}

/// Parses `argv` and runs the command; returns the process exit code.
pub fn main(py: Python<'_>, argv: Vec<String>) -> i32 {
    let cli = match Cli::try_parse_from(argv) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return e.exit_code();
        }
    };
    match dispatch(py, cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            2
        }
    }
}

fn kwargs(v: Value) -> Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

fn env_check(py: Python<'_>, a: &EnvCheckArgs) -> Result<i32> {
    if !(0.0..=1.0).contains(&a.speed_ratio) {
        bail!("--speed-ratio must lie in [0, 1], got {}", a.speed_ratio);
    }
    let rows: Vec<OracleRow> = bridge::call(
        py,
        "env_check",
        kwargs(json!({"backend": a.backend.name(), "objects": a.objects, "patterns": a.patterns,
                      "speed_ratio": a.speed_ratio, "seed": a.seed})),
    )?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", oracle_table(&rows));
    }
    Ok(if rows.iter().all(|r| r.success) { 0 } else { 1 })
}

fn bench_env(py: Python<'_>, a: &BenchEnvArgs) -> Result<i32> {
    if a.batch.is_empty() || a.batch.contains(&0) {
        bail!("--batch needs positive batch sizes");
    }
    if a.steps == 0 {
        bail!("--steps must be positive");
    }
    let mut rows = Vec::new();
    for &batch in &a.batch {
        let row: EnvBench = bridge::call(
            py,
            "bench_env",
            kwargs(json!({"backend": a.backend.name(), "batch": batch, "steps": a.steps,
                          "reference": a.reference})),
        )?;
        if !a.json {
            eprint!("{}", bench_table(std::slice::from_ref(&row)));
        }
        rows.push(row);
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", bench_table(&rows));
    }
    Ok(0)
}

fn figure_patterns(py: Python<'_>, a: &PatternsArgs) -> Result<i32> {
    if a.episodes == 0 {
        bail!("--episodes must be positive");
    }
    let out: Value = bridge::call(
        py,
        "figure_patterns",
        kwargs(json!({"out": a.out, "episodes": a.episodes, "seed": a.seed})),
    )?;
    println!("wrote {}", out["out"].as_str().unwrap_or(&a.out));
    Ok(0)
}

fn demo(py: Python<'_>, a: &DemoArgs) -> Result<i32> {
    println!("== oracle grasps (native MuJoCo CPU path) ==");
    let check = EnvCheckArgs {
        backend: Backend::Auto,
        objects: "all".into(),
        patterns: vec!["still".into(), "line".into()],
        speed_ratio: 0.2,
        seed: 0,
        json: false,
    };
    let code = env_check(py, &check)?;
    println!("== motion patterns ==");
    figure_patterns(py, &PatternsArgs { out: format!("{}/patterns.png", a.out), episodes: 6, seed: 0 })?;
    Ok(code)
}

fn dispatch(py: Python<'_>, command: Command) -> Result<i32> {
    match command {
        Command::EnvCheck(a) => env_check(py, &a),
        Command::Bench { what: BenchCommand::Env(a) } => bench_env(py, &a),
        Command::Figure { what: FigureCommand::Patterns(a) } => figure_patterns(py, &a),
        Command::Demo(a) => demo(py, &a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_bench_batches() {
        let cli = Cli::try_parse_from(["grasparl", "bench", "env", "--batch", "1024,4096", "--json"]).unwrap();
        match cli.command {
            Command::Bench { what: BenchCommand::Env(a) } => {
                assert_eq!(a.batch, vec![1024, 4096]);
                assert!(a.json);
                assert_eq!(a.backend, Backend::Auto);
            }
            _ => panic!("wrong command"),
        }
    }

    #[test]
    fn rejects_unknown_flags_and_backends() {
        assert!(Cli::try_parse_from(["grasparl", "env-check", "--bogus"]).is_err());
        assert!(Cli::try_parse_from(["grasparl", "env-check", "--backend", "gpu"]).is_err());
        assert!(Cli::try_parse_from(["grasparl", "bench", "env", "--batch", "x"]).is_err());
    }
}
