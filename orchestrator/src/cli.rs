//! Command-line interface of `grasparl` and the top-level control of each command.

use anyhow::{bail, Context, Result};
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
    /// Run a classical baseline controller over episodes and print SR and AEL.
    Baseline(BaselineArgs),
    /// Train DGRMA's LSTM motion predictor on the line, sine and circle movers (JAX).
    TrainPredictor(TrainPredictorArgs),
    /// The main job on the embedded defaults (what `make demo` runs).
    Demo(DemoArgs),
    /// Adversarial self-play training: train, select the best robot, finetune against the pool.
    Train(TrainCliArgs),
    /// The benchmark of SPEC §6: methods × patterns × speed intervals × objects × seeds × episodes.
    Eval(EvalArgs),
    /// One episode as a rerun recording (.rrd): gripper path, object pose and box, plate path, grasp.
    Record(RecordArgs),
    /// Inspect a run's model pool.
    Pool {
        #[command(subcommand)]
        what: PoolCommand,
    },
}

#[derive(Args, Debug)]
pub struct TrainCliArgs {
    /// Training config (configs/grasparl.toml, vanilla_rl.toml, no_adv.toml, ...).
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// Run folder (checkpoints, pool, metrics, policies).
    #[arg(long, default_value = "runs/grasparl")]
    pub out: std::path::PathBuf,
    /// Continue the run in --out from its last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Start the run in --out from this run's last checkpoint (its pools and candidates) with
    /// --config, which may change only what the finetuning reads: [finetune], [monitor],
    /// pool.sampling / half_life / win_rate_power / opponent_every / draw_seed,
    /// schedule.finetune_* (train_config::BRANCHABLE). For comparing finetunings of one training
    /// phase: stop it with --stop-after selection, branch, then resume it.
    #[arg(long, requires = "config", conflicts_with_all = ["resume", "coordinator"])]
    pub branch: Option<std::path::PathBuf>,
    /// Train N independent seeds together (vmapped on one device), each with its own pool.
    #[arg(long, conflicts_with = "population")]
    pub seeds: Option<u32>,
    /// Population-based finetuning: N robot seeds share one pool; the best is kept.
    #[arg(long)]
    pub population: Option<u32>,
    /// Stop cleanly (with a checkpoint) after this many minutes, between iterations or selection
    /// candidates; continue with --resume.
    #[arg(long)]
    pub max_minutes: Option<f64>,
    /// Stop cleanly (with a checkpoint) at the end of this phase, e.g. to inspect the pool
    /// before finetuning; continue with --resume.
    #[arg(long, value_enum)]
    pub stop_after: Option<crate::train::StopAfter>,
    /// No progress bar or log lines (the summary is still printed).
    #[arg(long)]
    pub quiet: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Several hosts (jax.distributed): process 0's HOST:PORT, the same on every process.
    #[arg(long, requires_all = ["processes", "process_id"])]
    pub coordinator: Option<String>,
    /// Several hosts: how many processes run this command (one per host).
    #[arg(long, requires_all = ["coordinator", "process_id"])]
    pub processes: Option<u32>,
    /// Several hosts: this process's index, 0 to --processes - 1 (0 keeps the run folder; the
    /// others keep their copies in its processK/).
    #[arg(long, requires_all = ["coordinator", "processes"])]
    pub process_id: Option<u32>,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Methods: ukf_cp, dgrma, or the name of an RL policy (`--policy NAME=FILE[,FILE...]`, else
    /// `policies/NAME/*.safetensors`, one file per seed).
    #[arg(long, value_delimiter = ',', default_value = "grasparl,vanilla_rl,ukf_cp,dgrma")]
    pub methods: Vec<String>,
    #[arg(long, value_delimiter = ',', default_value = "arc,oval,random_waypoint,random_action")]
    pub patterns: Vec<String>,
    /// Speed intervals: LO:HI (upper ends from LO to HI in steps of --speed-step; 0.1:1.0 is
    /// SPEC's ten intervals) or a list of upper ends (0.1,0.3,0.5).
    #[arg(long, default_value = "0.1:1.0")]
    pub speed_ratios: String,
    #[arg(long, default_value_t = 0.1)]
    pub speed_step: f64,
    /// Objects (names) or `all`.
    #[arg(long, default_value = "all")]
    pub objects: String,
    #[arg(long, default_value_t = 3)]
    pub seeds: u32,
    /// Episodes per seed, pattern, speed interval and object.
    #[arg(long, default_value_t = 50)]
    pub episodes: u32,
    /// Observation mode: `state` (ground truth); `visual` is not implemented yet.
    #[arg(long, default_value = "state")]
    pub obs: String,
    /// RL policy files of a method: NAME=FILE[,FILE...] (one per seed; repeatable).
    #[arg(long)]
    pub policy: Vec<String>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// An `[env]` setting of the physics every method meets, KEY=VALUE (a TOML value, e.g.
    /// `max_contacts=16`, `solver_iterations=10`; repeatable; part of the protocol).
    #[arg(long, value_name = "KEY=VALUE")]
    pub env: Vec<String>,
    #[command(flatten)]
    pub run: RunOpts,
    #[arg(long, default_value = "runs/eval/default")]
    pub out: std::path::PathBuf,
    /// Continue the evaluation in --out (its protocol.json wins over the command line).
    #[arg(long)]
    pub resume: bool,
    /// Evaluate again a unit found in --out/units whose policy file (or baselines config) has
    /// changed since, or whose rows are another protocol's, instead of stopping at it.
    #[arg(long)]
    pub redo_stale: bool,
    #[arg(long)]
    pub quiet: bool,
    #[arg(long)]
    pub json: bool,
}

/// Where episodes run and how the baselines are set up (shared by `eval` and `record`).
#[derive(Args, Debug, Clone)]
pub struct RunOpts {
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Gains of the baselines (TOML; unknown keys are errors).
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// Folder of cached planning data (DGRMA's grasp database and reachability map).
    #[arg(long, default_value = "runs/cache")]
    pub cache: std::path::PathBuf,
}

impl Default for RunOpts {
    fn default() -> Self {
        RunOpts { backend: Backend::Auto, config: None, cache: "runs/cache".into() }
    }
}

#[derive(Args, Debug)]
pub struct RecordArgs {
    /// ukf_cp, dgrma, or an RL policy's name (with --policy FILE).
    #[arg(long)]
    pub method: String,
    /// The policy file of an RL method.
    #[arg(long)]
    pub policy: Option<std::path::PathBuf>,
    #[arg(long, default_value = "arc")]
    pub pattern: String,
    /// A value R, or an interval LO:HI sampled uniformly in (LO, HI].
    #[arg(long, default_value = "0.3")]
    pub speed_ratio: String,
    #[arg(long, default_value = "rubiks_cube")]
    pub object: String,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub run: RunOpts,
    #[arg(long, default_value = "runs/record/episode.rrd")]
    pub out: std::path::PathBuf,
}

#[derive(Subcommand, Debug)]
pub enum PoolCommand {
    /// Members of each pool of a run: id, env steps, iteration, seed, win rate, games.
    List {
        /// The run folder.
        run: std::path::PathBuf,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum Method {
    /// Unscented Kalman filter prediction + PID tracking and a top-down grasp.
    UkfCp,
    /// Dynamic Grasping with Reachability and Motion Awareness (grasp database, reachability
    /// map, motion-aware selection, Clarabel motion generation).
    Dgrma,
}

#[derive(Args, Debug)]
pub struct BaselineArgs {
    #[arg(value_enum)]
    pub method: Method,
    /// Plate motion: `still` or a scripted pattern (line, sine, circle, arc, oval, ...).
    #[arg(long, default_value = "line")]
    pub pattern: String,
    /// Speed ratio: a value R, or an interval LO:HI sampled uniformly in (LO, HI].
    #[arg(long, default_value = "0.2")]
    pub speed_ratio: String,
    /// Object name, or `all` (then `--episodes` per object).
    #[arg(long, default_value = "all")]
    pub object: String,
    #[arg(long, default_value_t = 10)]
    pub episodes: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub run: RunOpts,
    #[arg(long)]
    pub json: bool,
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Full environment step: IK, physics, observations, rewards, auto-reset.
    Env(BenchEnvArgs),
    /// Classical controllers' time per environment-step (and Clarabel's solve time).
    Baselines(BenchBaselinesArgs),
    /// Training throughput: env steps/s of whole iterations (rollout of both agents + updates).
    Train(BenchTrainArgs),
}

#[derive(Args, Debug)]
pub struct BenchTrainArgs {
    #[arg(long, default_value = "configs/grasparl.toml")]
    pub config: std::path::PathBuf,
    /// Environments per seed (overrides the config's run.batch).
    #[arg(long, value_delimiter = ',')]
    pub batch: Vec<u32>,
    /// Timed iterations per batch size (after one compiling iteration).
    #[arg(long, default_value_t = 5)]
    pub iterations: u64,
    #[arg(long)]
    pub seeds: Option<u32>,
    /// Physics backends to time (overrides the config's run.backend), e.g. `mjx,native`.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub backend: Vec<crate::train_config::Physics>,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct BenchBaselinesArgs {
    #[arg(long, value_delimiter = ',', default_value = "1,64,1024")]
    pub batch: Vec<usize>,
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    #[arg(long)]
    pub json: bool,
}

#[derive(Subcommand, Debug)]
pub enum FigureCommand {
    /// Top view of each scripted motion pattern's plate trajectories.
    Patterns(PatternsArgs),
    /// Learning curves: test-pattern success rate against env steps of training runs.
    Curves(CurvesArgs),
}

#[derive(Args, Debug)]
pub struct CurvesArgs {
    /// A run as LABEL=FOLDER (repeat for several runs).
    #[arg(long = "run", required = true)]
    pub runs: Vec<String>,
    #[arg(long, default_value = "docs/learning_curve.png")]
    pub out: String,
    /// `test`: the monitor's test-pattern evaluations; `train`: the success rate of the
    /// training episodes themselves (runs without a monitor), over windows of 8 iterations.
    #[arg(long, value_enum, default_value = "test")]
    pub metric: CurveMetric,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum CurveMetric {
    Test,
    Train,
}

impl CurveMetric {
    fn name(self) -> &'static str {
        match self {
            CurveMetric::Test => "test",
            CurveMetric::Train => "train",
        }
    }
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
    /// Solver iterations and line-search iterations (`ITER,LS`, e.g. `3,5`; default: env.solver_iterations and
    /// env.ls_iterations of the config defaults), to time another setting in the same run.
    #[arg(long, value_delimiter = ',', value_name = "ITER,LS")]
    pub solver: Option<Vec<u32>>,
    /// MJX only: at most this many contacts per friction dimension enter the solver, the
    /// nearest first (0: every contact slot; default: env.max_contacts of the config defaults).
    #[arg(long, value_name = "N")]
    pub max_contacts: Option<u32>,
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
pub struct TrainPredictorArgs {
    /// Folder for predictor.json and predictor.safetensors.
    #[arg(long, default_value = "baselines/models")]
    pub out: String,
    #[arg(long, default_value_t = 3000)]
    pub steps: usize,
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
    if a.solver.as_ref().is_some_and(|v| v.len() != 2 || v.iter().any(|&n| !(1..=100).contains(&n))) {
        bail!("--solver ITER,LS: two numbers, each in [1, 100]");
    }
    let mut rows = Vec::new();
    for &batch in &a.batch {
        let row: EnvBench = bridge::call(
            py,
            "bench_env",
            kwargs(json!({"backend": a.backend.name(), "batch": batch, "steps": a.steps,
                          "reference": a.reference, "solver": a.solver,
                          "max_contacts": a.max_contacts})),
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
    let out: Value =
        bridge::call(py, "figure_patterns", kwargs(json!({"out": a.out, "episodes": a.episodes, "seed": a.seed})))?;
    println!("wrote {}", out["out"].as_str().unwrap_or(&a.out));
    Ok(0)
}

fn figure_curves(py: Python<'_>, a: &CurvesArgs) -> Result<i32> {
    let mut runs = Vec::new();
    for r in &a.runs {
        let Some((label, dir)) = r.split_once('=') else { bail!("--run {r}: expected LABEL=FOLDER") };
        runs.push(json!([label, dir]));
    }
    let out: Value =
        bridge::call(py, "figure_curves", kwargs(json!({"runs": runs, "out": a.out, "metric": a.metric.name()})))?;
    println!("wrote {}", out["out"].as_str().unwrap_or(&a.out));
    Ok(0)
}

fn eval_cmd(py: Python<'_>, a: &EvalArgs) -> Result<i32> {
    use crate::eval::{eval, table, PROTOCOL_FILE};

    // a resumed evaluation runs its own protocol, so the command line need not repeat it (nor can
    // its defaults, e.g. --seeds 3, refuse the run's policies); --resume on an empty --out starts one
    let p = if a.resume && a.out.join(PROTOCOL_FILE).is_file() { None } else { Some(eval_protocol(a)?) };
    let (summary, wall) = eval(py, p, &a.out, a.redo_stale, a.quiet)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", table(&summary));
        println!("{:.1} s; results in {}", wall, a.out.display());
    }
    Ok(0)
}

/// The evaluation protocol of the command line: methods with their policy files, checked.
fn eval_protocol(a: &EvalArgs) -> Result<crate::eval::Protocol> {
    use crate::eval::{parse_intervals, Method as EvalMethod, MethodKind, Protocol};

    if a.seeds == 0 || a.episodes == 0 {
        bail!("--seeds and --episodes must be positive");
    }
    let mut policies = std::collections::BTreeMap::new();
    for p in &a.policy {
        let Some((name, files)) = p.split_once('=') else { bail!("--policy {p}: expected NAME=FILE[,FILE...]") };
        let files: Vec<std::path::PathBuf> = files.split(',').map(std::path::PathBuf::from).collect();
        if let Some(f) = files.iter().find(|f| !f.is_file()) {
            bail!("--policy {name}: {} does not exist", f.display());
        }
        policies.insert(name.to_string(), files);
    }
    let mut methods = Vec::new();
    for m in &a.methods {
        let kind = match m.as_str() {
            "ukf_cp" => MethodKind::UkfCp,
            "dgrma" => MethodKind::Dgrma,
            name => {
                let files = match policies.remove(name) {
                    Some(f) => f,
                    None => {
                        let dir = std::path::Path::new("policies").join(name);
                        let mut f: Vec<std::path::PathBuf> = std::fs::read_dir(&dir)
                            .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
                            .unwrap_or_default();
                        f.retain(|p| p.extension().is_some_and(|e| e == "safetensors"));
                        f.sort();
                        if f.is_empty() {
                            bail!(
                                "method {name}: not a baseline (ukf_cp, dgrma) and no policy: pass --policy \
                                 {name}=FILE or put files in {}",
                                dir.display()
                            );
                        }
                        f
                    }
                };
                if (files.len() as u32) < a.seeds {
                    bail!("method {name}: {} policy file(s) for --seeds {}", files.len(), a.seeds);
                }
                MethodKind::Policy { files }
            }
        };
        methods.push(EvalMethod { name: m.clone(), kind });
    }
    if let Some(name) = policies.keys().next() {
        bail!("--policy {name}: not among --methods");
    }
    // `all` stays as it is and means the backend's objects
    let objects: Vec<String> = a.objects.split(',').map(|s| s.trim().to_string()).collect();
    let p = Protocol {
        methods,
        patterns: a.patterns.clone(),
        intervals: parse_intervals(&a.speed_ratios, a.speed_step)?,
        objects,
        seeds: a.seeds,
        episodes: a.episodes,
        seed: a.seed,
        obs: a.obs.clone(),
        backend: a.run.backend.name().into(),
        baselines_config: a.run.config.clone(),
        cache: a.run.cache.clone(),
        command: std::env::args().collect::<Vec<_>>().join(" "),
        env: crate::eval::parse_env(&a.env)?,
    };
    Ok(p)
}

fn record_cmd(py: Python<'_>, a: &RecordArgs) -> Result<i32> {
    use crate::backend::PyBackend;
    use crate::baseline::{dgrma_controllers, planning, ukf_cp_controllers, BaselinesConfig};
    use crate::record::{baseline_episode, policy_episode, write_rrd};

    let (lo, hi) = parse_speed(&a.speed_ratio)?;
    let cfg = match &a.run.config {
        Some(p) => BaselinesConfig::load(p)?,
        None => BaselinesConfig::default(),
    };
    let b = PyBackend::new(py, &json!({"backend": a.run.backend.name()}).to_string())?;
    let slot = (b.object_id(&a.object)?, b.pattern_id(&a.pattern)?, lo, hi);
    let (frames, success) = match (a.method.as_str(), &a.policy) {
        ("ukf_cp", _) => {
            let c = ukf_cp_controllers(&b, &cfg, 1).pop().context("no controller")?;
            baseline_episode(&b, c, slot, a.seed)?
        }
        ("dgrma", _) => {
            let plan = planning(&b, &cfg.dgrma, &a.run.cache)?;
            let c = dgrma_controllers(&b, &cfg, &plan, 1).pop().context("no controller")?;
            baseline_episode(&b, c, slot, a.seed)?
        }
        (_, Some(file)) => policy_episode(&b, file, slot, a.seed)?,
        (m, None) => bail!("--method {m}: not a baseline (ukf_cp, dgrma); an RL method needs --policy FILE"),
    };
    let title = format!(
        "{} on {} at speed ratio {lo}..{hi}, {} (seed {}): {} after {} steps",
        a.method,
        a.pattern,
        a.object,
        a.seed,
        if success { "success" } else { "failure" },
        frames.len()
    );
    write_rrd(py, &a.out, &title, &frames)?;
    println!("{title}\nwrote {} (view: rerun {})", a.out.display(), a.out.display());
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
    // the reduced benchmark of the paper's comparison: both baselines and the shipped GraspARL and
    // vanilla-RL policies (policies/<name>/; the ablations' policies there are for `grasparl eval`)
    let mut methods = vec!["ukf_cp".to_string(), "dgrma".to_string()];
    methods.extend(
        ["grasparl", "vanilla_rl"]
            .into_iter()
            .filter(|n| std::path::Path::new("policies").join(n).is_dir())
            .map(String::from),
    );
    println!("== benchmark (reduced protocol): {} ==", methods.join(", "));
    let out = std::path::Path::new(&a.out).join("eval");
    let ev = EvalArgs {
        methods,
        patterns: ["arc", "oval", "random_waypoint", "random_action"].map(String::from).to_vec(),
        speed_ratios: "0.1,0.3,0.5".into(),
        speed_step: 0.1,
        objects: "all".into(),
        seeds: 1,
        episodes: 2,
        obs: "state".into(),
        policy: vec![],
        seed: 0,
        env: vec![],
        run: RunOpts::default(),
        // a finished demo reprints its results, a killed one continues, a first one starts; a
        // policy updated since (a pull) is evaluated again
        resume: true,
        redo_stale: true,
        out,
        quiet: false,
        json: false,
    };
    eval_cmd(py, &ev)?;
    println!("report: {}", ev.out.join("report.html").display());
    println!("== a recording ==");
    record_cmd(
        py,
        &RecordArgs {
            method: "ukf_cp".into(),
            policy: None,
            pattern: "arc".into(),
            speed_ratio: "0.3".into(),
            object: "rubiks_cube".into(),
            seed: 0,
            run: RunOpts::default(),
            out: std::path::Path::new(&a.out).join("ukf_cp_arc.rrd"),
        },
    )?;
    println!("== motion patterns ==");
    figure_patterns(py, &PatternsArgs { out: format!("{}/patterns.png", a.out), episodes: 6, seed: 0 })?;
    Ok(code)
}

/// `R` or `LO:HI` as a speed interval (LO, HI]; a single value gives LO = HI = R.
pub fn parse_speed(s: &str) -> Result<(f64, f64)> {
    let parse = |x: &str| -> Result<f64> {
        let v: f64 = x.trim().parse().map_err(|_| anyhow::anyhow!("--speed-ratio: {x:?} is not a number"))?;
        if !(0.0..=1.0).contains(&v) {
            bail!("--speed-ratio must lie in [0, 1], got {v}");
        }
        Ok(v)
    };
    match s.split_once(':') {
        Some((a, b)) => {
            let (lo, hi) = (parse(a)?, parse(b)?);
            if lo >= hi {
                bail!("--speed-ratio interval {s} needs LO < HI");
            }
            Ok((lo, hi))
        }
        None => {
            let v = parse(s)?;
            Ok((v, v))
        }
    }
}

fn baseline_cmd(py: Python<'_>, a: &BaselineArgs) -> Result<i32> {
    use crate::backend::PyBackend;
    use crate::baseline::{dgrma_controllers, planning, run, sr_ael, ukf_cp_controllers, BaselinesConfig};
    use crate::eval::Slots;

    if a.episodes == 0 {
        bail!("--episodes must be positive");
    }
    let (mut lo, mut hi) = parse_speed(&a.speed_ratio)?;
    let cfg = match &a.run.config {
        Some(p) => BaselinesConfig::load(p)?,
        None => BaselinesConfig::default(),
    };
    let b = PyBackend::new(py, &json!({"backend": a.run.backend.name()}).to_string())?;
    let pattern = if a.pattern == "still" {
        (lo, hi) = (0.0, 0.0);
        b.pattern_id("line")?
    } else {
        b.pattern_id(&a.pattern)?
    };
    let objs: Vec<usize> = if a.object == "all" {
        (0..b.info.objects.len()).collect()
    } else {
        a.object.split(',').map(|o| b.object_id(o.trim())).collect::<Result<_>>()?
    };
    let mut slot_set = Slots::default();
    for &o in &objs {
        for _ in 0..a.episodes {
            slot_set.push(o, pattern, lo, hi);
        }
    }
    let slots = &slot_set.objects;
    let t0 = std::time::Instant::now();
    let ep = match a.method {
        Method::UkfCp => run(&b, ukf_cp_controllers(&b, &cfg, slots.len()), &slot_set, a.seed)?,
        Method::Dgrma => {
            let plan = planning(&b, &cfg.dgrma, &a.run.cache)?;
            run(&b, dgrma_controllers(&b, &cfg, &plan, slots.len()), &slot_set, a.seed)?
        }
    };
    let max = b.info.max_steps;
    let mut rows = Vec::new();
    for &o in &objs {
        let idx: Vec<usize> = (0..slots.len()).filter(|&i| slots[i] == o).collect();
        let s: Vec<bool> = idx.iter().map(|&i| ep.success[i]).collect();
        let l: Vec<u32> = idx.iter().map(|&i| ep.length[i]).collect();
        let (sr, ael) = sr_ael(&s, &l, max);
        let fell = idx.iter().filter(|&&i| ep.fell[i]).count();
        let mut stuck = std::collections::BTreeMap::<&str, usize>::new();
        for &i in idx.iter().filter(|&&i| !ep.success[i]) {
            *stuck.entry(ep.final_phase[i]).or_default() += 1;
        }
        rows.push(json!({"object": b.info.objects[o], "episodes": idx.len(), "sr": sr, "ael": ael, "fell": fell,
                         "failed_in_phase": stuck}));
    }
    let (sr, ael) = sr_ael(&ep.success, &ep.length, max);
    let summary = json!({"method": format!("{:?}", a.method), "pattern": a.pattern, "speed_ratio": [lo, hi],
                         "backend": b.info.backend, "device": b.info.device, "sr": sr, "ael": ael,
                         "wall_s": t0.elapsed().as_secs_f64(), "per_object": rows});
    if a.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{:?} on {} at speed ratio {lo}..{hi} ({} backend)", a.method, a.pattern, b.info.backend);
        println!("{:<18} {:>8} {:>6} {:>7} {:>5}", "object", "episodes", "SR", "AEL", "fell");
        for r in &rows {
            println!(
                "{:<18} {:>8} {:>6.2} {:>7.1} {:>5}",
                r["object"].as_str().unwrap_or("?"),
                r["episodes"].as_u64().unwrap_or(0),
                r["sr"].as_f64().unwrap_or(0.0),
                r["ael"].as_f64().unwrap_or(0.0),
                r["fell"].as_u64().unwrap_or(0)
            );
        }
        println!("{:<18} {:>8} {:>6.2} {:>7.1}", "all", slots.len(), sr, ael);
    }
    Ok(0)
}

fn dispatch(py: Python<'_>, command: Command) -> Result<i32> {
    match command {
        Command::Baseline(a) => baseline_cmd(py, &a),
        Command::Eval(a) => eval_cmd(py, &a),
        Command::Record(a) => record_cmd(py, &a),
        Command::TrainPredictor(a) => {
            if a.steps == 0 {
                bail!("--steps must be positive");
            }
            let m: Value =
                bridge::call(py, "train_predictor", kwargs(json!({"out": a.out, "steps": a.steps, "seed": a.seed})))?;
            println!("{}", serde_json::to_string_pretty(&m)?);
            Ok(0)
        }
        Command::EnvCheck(a) => env_check(py, &a),
        Command::Bench { what: BenchCommand::Env(a) } => bench_env(py, &a),
        Command::Bench { what: BenchCommand::Train(a) } => {
            if a.iterations == 0 || a.batch.contains(&0) || a.seeds == Some(0) {
                bail!("--iterations, --batch and --seeds must be positive");
            }
            let rows = crate::train::bench_train(py, &a.config, &a.batch, &a.backend, a.iterations, a.seeds)?;
            if a.json {
                println!("{}", serde_json::to_string_pretty(&rows)?);
            } else {
                println!(
                    "{:<28} {:>7} {:>6} {:>6} {:>7} {:>12} {:>14} {:>10}",
                    "device", "physics", "seeds", "batch", "unroll", "s/iteration", "env steps/s", "compile s"
                );
                for r in &rows {
                    println!(
                        "{:<28} {:>7} {:>6} {:>6} {:>7} {:>12.3} {:>14.0} {:>10.1}",
                        r.device,
                        format!("{:?}", r.backend).to_lowercase(),
                        r.seeds,
                        r.batch,
                        r.unroll,
                        r.seconds_per_iteration,
                        r.env_steps_per_s,
                        r.compile_s
                    );
                }
            }
            Ok(0)
        }
        Command::Bench { what: BenchCommand::Baselines(a) } => {
            if a.batch.is_empty() || a.batch.contains(&0) || a.steps == 0 {
                bail!("--batch needs positive batch sizes and --steps must be positive");
            }
            let rows = py.detach(|| crate::bench::run(&a.batch, a.steps));
            if a.json {
                println!("{}", serde_json::to_string_pretty(&rows)?);
            } else {
                println!(
                    "{:<8} {:>6} {:>8} {:>14} {:>12} {:>16}",
                    "method", "batch", "threads", "median us/env", "p99 us/env", "clarabel med us"
                );
                for r in &rows {
                    let c = r.clarabel_median_us.map(|x| format!("{x:.1}")).unwrap_or_else(|| "-".into());
                    println!(
                        "{:<8} {:>6} {:>8} {:>14.1} {:>12.1} {:>16}",
                        r.method, r.batch, r.threads, r.median_us_per_env_step, r.p99_us_per_env_step, c
                    );
                }
            }
            Ok(0)
        }
        Command::Figure { what: FigureCommand::Patterns(a) } => figure_patterns(py, &a),
        Command::Figure { what: FigureCommand::Curves(a) } => figure_curves(py, &a),
        Command::Demo(a) => demo(py, &a),
        Command::Train(a) => train_cmd(py, &a),
        Command::Pool { what: PoolCommand::List { run } } => {
            print!("{}", crate::train::pool_list(&run)?);
            Ok(0)
        }
    }
}

fn train_cmd(py: Python<'_>, a: &TrainCliArgs) -> Result<i32> {
    if a.seeds == Some(0) || a.population == Some(0) {
        bail!("--seeds and --population must be positive");
    }
    if a.max_minutes.is_some_and(|m| m.is_nan() || m <= 0.0) {
        bail!("--max-minutes must be positive");
    }
    let args = crate::train::TrainArgs {
        config: a.config.clone(),
        out: a.out.clone(),
        resume: a.resume,
        branch: a.branch.clone(),
        seeds: a.seeds,
        population: a.population,
        max_minutes: a.max_minutes,
        stop_after: a.stop_after,
        quiet: a.quiet,
        coordinator: a.coordinator.clone(),
        processes: a.processes,
        process_id: a.process_id,
    };
    let s = crate::train::train(py, &args)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        let state = if s.finished { "finished" } else { "stopped (continue with --resume)" };
        println!(
            "{}: {state} in phase {:?} after {} env steps, {:.0} s on {}",
            s.out, s.phase, s.env_steps, s.wall_s, s.device
        );
        if !s.final_success_rate.is_empty() {
            let sr: Vec<String> = s.final_success_rate.iter().map(|x| format!("{x:.2}")).collect();
            println!("selection-pattern success rate per seed: [{}]", sr.join(", "));
        }
    }
    Ok(0)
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
    fn eval_defaults_are_the_spec_protocol() {
        let cli = Cli::try_parse_from(["grasparl", "eval"]).unwrap();
        match cli.command {
            Command::Eval(a) => {
                assert_eq!(a.methods, ["grasparl", "vanilla_rl", "ukf_cp", "dgrma"]);
                assert_eq!(a.patterns, ["arc", "oval", "random_waypoint", "random_action"]);
                assert_eq!((a.seeds, a.episodes, a.obs.as_str()), (3, 50, "state"));
                assert_eq!(crate::eval::parse_intervals(&a.speed_ratios, a.speed_step).unwrap().len(), 10);
                assert_eq!(a.run.backend, Backend::Auto);
            }
            _ => panic!("wrong command"),
        }
    }

    #[test]
    fn parses_train_and_pool_commands() {
        let cli =
            Cli::try_parse_from(["grasparl", "train", "--config", "c.toml", "--population", "3", "--max-minutes", "9"])
                .unwrap();
        match cli.command {
            Command::Train(a) => {
                assert_eq!((a.population, a.seeds, a.max_minutes), (Some(3), None, Some(9.0)));
                assert!(!a.resume);
            }
            _ => panic!("wrong command"),
        }
        // the several-host flags come together
        assert!(Cli::try_parse_from(["grasparl", "train", "--processes", "2"]).is_err());
        let three = ["grasparl", "train", "--coordinator", "h:1", "--processes", "2", "--process-id", "1"];
        assert!(Cli::try_parse_from(three).is_ok());
        // --seeds (independent runs) and --population (one shared pool) exclude each other
        assert!(Cli::try_parse_from(["grasparl", "train", "--seeds", "2", "--population", "2"]).is_err());
        assert!(Cli::try_parse_from(["grasparl", "pool", "list", "runs/x"]).is_ok());
        // a branch is a new run with its own config
        assert!(Cli::try_parse_from(["grasparl", "train", "--branch", "runs/a", "--out", "runs/b"]).is_err());
        assert!(
            Cli::try_parse_from(["grasparl", "train", "--branch", "runs/a", "--config", "c.toml", "--resume"]).is_err()
        );
        assert!(Cli::try_parse_from(["grasparl", "train", "--branch", "runs/a", "--config", "c.toml"]).is_ok());
        let cli = Cli::try_parse_from(["grasparl", "bench", "train", "--batch", "1024,4096"]).unwrap();
        assert!(matches!(cli.command, Command::Bench { what: BenchCommand::Train(a) } if a.batch == vec![1024, 4096]));
    }

    #[test]
    fn speed_ratio_values_and_intervals() {
        assert_eq!(parse_speed("0.2").unwrap(), (0.2, 0.2));
        assert_eq!(parse_speed("0.1:0.3").unwrap(), (0.1, 0.3));
        assert!(parse_speed("0.3:0.1").is_err());
        assert!(parse_speed("1.5").is_err());
        assert!(parse_speed("fast").is_err());
    }

    #[test]
    fn rejects_unknown_flags_and_backends() {
        assert!(Cli::try_parse_from(["grasparl", "env-check", "--bogus"]).is_err());
        assert!(Cli::try_parse_from(["grasparl", "env-check", "--backend", "gpu"]).is_err());
        assert!(Cli::try_parse_from(["grasparl", "bench", "env", "--batch", "x"]).is_err());
    }
}
