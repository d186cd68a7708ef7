//! The training configuration (`configs/grasparl.toml` and its variants), validated strictly:
//! unknown keys and out-of-range values are errors that name the file and the line.
//!
//! The orchestrator's own tables (`run`, `schedule`, `pool`, `selection`, `finetune`) are typed
//! here; `env`, `robot` and `mover` are the Python side's `EnvConfig` and `LearnerConfig`, passed
//! through as tables and checked by `jax_env.trainer.check_config` (same file/line errors).
//!
//! A variant names what it changes only: `extends = "grasparl.toml"` (a path relative to the file)
//! takes every table of that file, and the variant's keys replace the base's one by one. Each file
//! is checked on its own first, so an error names the file and line where the key was written.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::pool::{Eviction, Sampling};

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Robot and mover learn together (GraspARL and the w/o OGAR / w/o CC ablations).
    Adversarial,
    /// The robot learns against the scripted train patterns (vanilla RL, w/o ADV).
    Scripted,
}

/// Where the physics of training runs.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Physics {
    /// MJX inside jit, on any device (the accelerator's path).
    Mjx,
    /// MuJoCo's C engine on the CPU cores (about 10x MJX on a CPU), the learners still in JAX.
    Native,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    pub mode: Mode,
    pub seed: u64,
    /// Independent runs trained together on one device (vmapped over seeds).
    pub seeds: u32,
    /// Population-based finetuning: the seeds share one pool and the best robot is kept.
    pub population: bool,
    /// Environments per seed.
    pub batch: u32,
    /// Control steps per environment per iteration (one rollout, one update per agent).
    pub unroll: u32,
    pub checkpoint_minutes: f64,
    /// Local devices the environments are split across (0: all of them; jax_env/devices.py).
    pub devices: u32,
    /// Where the training physics runs (`mjx` or `native`).
    pub backend: Physics,
    /// The mixed opponent (adversarial mode): this share of each seed's environments keeps the
    /// scripted train patterns in both phases with a mover; the mover learns from the rest only.
    /// 0 is the paper's game (every plate moved by the mover).
    pub scripted_share: f64,
    /// Fictitious self-play (adversarial mode): in the training phase this share of each seed's
    /// environments (after the scripted ones) plays a frozen mover drawn from the pool every
    /// `pool.opponent_every` iterations, as finetuning does; the learning mover plays, and learns
    /// from, the rest. Until the first snapshot the share plays the mover's initial policy. 0 is
    /// the paper's game (the robot plays the current mover only).
    pub pool_share: f64,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            mode: Mode::Adversarial,
            seed: 0,
            seeds: 1,
            population: false,
            batch: 4096,
            unroll: 32,
            checkpoint_minutes: 5.0,
            devices: 0,
            backend: Physics::Mjx,
            scripted_share: 0.0,
            pool_share: 0.0,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ScheduleConfig {
    /// Environment steps (per seed) of the adversarial or scripted phase.
    pub train_env_steps: u64,
    /// Environment steps (per seed) of finetuning after selection, at `finetune_learning_rate`
    /// (0: none): against pool movers in the adversarial mode, against the same scripted movers
    /// in the scripted mode (a low-rate tail, to tell the pool's part from the rate's).
    pub finetune_env_steps: u64,
    /// A scripted warm-up (adversarial mode): the first this many of `train_env_steps` play the
    /// scripted train patterns while the mover waits (no updates, no pool snapshots); the mover
    /// then starts learning against a robot that can already grasp. 0: the paper's game.
    pub warmup_env_steps: u64,
    /// γ1 = min(gamma_max, gamma_start + gamma_growth × t), t = env steps of the seed so far (all
    /// of its environments: the paper's global step count, so the schedule is batch-independent).
    pub gamma_start: f64,
    pub gamma_growth: f64,
    pub gamma_max: f64,
    pub mover_gamma: f64,
    /// The robot's learning rate in the first phase, and the mover's unless `mover_learning_rate`
    /// is set (the agents' tables take none: the schedule owns both).
    pub learning_rate: f64,
    /// The adversarial mover's own rate (default: `learning_rate`).
    pub mover_learning_rate: Option<f64>,
    pub finetune_learning_rate: f64,
}

impl Default for ScheduleConfig {
    fn default() -> Self {
        ScheduleConfig {
            train_env_steps: 100_000_000,
            finetune_env_steps: 20_000_000,
            warmup_env_steps: 0,
            gamma_start: 0.5,
            gamma_growth: 5e-6,
            gamma_max: 0.96,
            mover_gamma: 0.9,
            learning_rate: 1e-3,
            mover_learning_rate: None,
            finetune_learning_rate: 1e-4,
        }
    }
}

impl ScheduleConfig {
    /// The robot's discount after `t` env steps (per seed).
    pub fn gamma(&self, t: u64) -> f64 {
        (self.gamma_start + self.gamma_growth * t as f64).min(self.gamma_max)
    }

    /// The mover's learning rate in the adversarial phase.
    pub fn mover_lr(&self) -> f64 {
        self.mover_learning_rate.unwrap_or(self.learning_rate)
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PoolConfig {
    pub capacity: usize,
    /// A mover snapshot enters the pool every this many iterations of the adversarial phase.
    pub snapshot_every: u64,
    pub eviction: Eviction,
    pub sampling: Sampling,
    /// For `recency` sampling: the weight halves every this many members back.
    pub half_life: f64,
    /// For `win_rate` sampling: a member weighs (win rate + 0.05) to this power. 1 weighs movers
    /// that win 2 % and 12 % of their games 1 : 2.4; 4 weighs them 1 : 35.
    pub win_rate_power: f64,
    /// Finetuning draws a new opponent every this many iterations.
    pub opponent_every: u64,
    /// Mixed into every finetuning draw (0 keeps the draws of runs before it): another value
    /// draws another sequence of opponents, the episodes' own randomness unchanged, so branches
    /// that differ in it alone measure how much the draws move a finetuning.
    pub draw_seed: u64,
}

impl Default for PoolConfig {
    fn default() -> Self {
        PoolConfig {
            capacity: 32,
            snapshot_every: 20,
            eviction: Eviction::Oldest,
            sampling: Sampling::Uniform,
            half_life: 8.0,
            win_rate_power: 1.0,
            opponent_every: 5,
            draw_seed: 0,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SelectionConfig {
    /// A robot candidate is kept every this many iterations of the first phase (and at its end).
    pub candidate_every: u64,
    /// Held-out scripted patterns that score the candidates (never the test patterns).
    pub patterns: Vec<String>,
    pub speed_ratio: [f64; 2],
    /// Episodes per pattern and object.
    pub episodes: u32,
}

impl Default for SelectionConfig {
    fn default() -> Self {
        SelectionConfig {
            candidate_every: 20,
            patterns: vec!["line".into(), "sine".into(), "circle".into()],
            speed_ratio: [0.0, 0.5],
            episodes: 4,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FinetuneConfig {
    /// Per episode, the pool mover sees observations up to `max_delay` steps old, refreshed
    /// every 1..=`max_hold` steps, and repeats each action 1..=`max_repeat` steps.
    pub max_delay: u32,
    pub max_hold: u32,
    pub max_repeat: u32,
    /// After finetuning, each seed's finetuned robot and its selected candidate are scored on
    /// fresh selection episodes and the better is kept (ties: the finetuned one). Off by default:
    /// on session 21's test-pattern measurement finetuning helped every run (+0.02 to +0.08 SR
    /// at speed <= 0.5) even where it lowered the selection-pattern score.
    pub keep_better: bool,
    /// `[finetune.env]`: reward keys of `[env]` (`jax_env.config.REWARD_KEYS`) that the
    /// finetuning phase pays differently, e.g. SPEC's collision check after an `open_pads`
    /// training phase; empty: the training phase's rewards. Checked by `check_config`.
    #[serde(skip_serializing_if = "toml::Table::is_empty")]
    pub env: toml::Table,
}

impl Default for FinetuneConfig {
    fn default() -> Self {
        FinetuneConfig { max_delay: 3, max_hold: 3, max_repeat: 3, keep_better: false, env: toml::Table::new() }
    }
}

/// Periodic evaluation on the test patterns, only logged (`"event": "monitor"` lines of
/// `metrics.jsonl`): the learning curve. It never feeds selection, which uses train patterns.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MonitorConfig {
    /// Every this many iterations of the train and finetune phases (0: off), and at each end.
    pub every: u64,
    pub patterns: Vec<String>,
    pub speed_ratio: [f64; 2],
    /// Episodes per pattern and object.
    pub episodes: u32,
}

impl Default for MonitorConfig {
    fn default() -> Self {
        MonitorConfig {
            every: 0,
            patterns: TEST_PATTERNS.iter().map(|p| p.to_string()).collect(),
            speed_ratio: [0.0, 0.5],
            episodes: 4,
        }
    }
}

/// SPEC §3's test patterns, never seen in training or selection.
pub const TEST_PATTERNS: [&str; 4] = ["arc", "oval", "random_waypoint", "random_action"];

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// The base config this file changes (resolved by `Sources`; never in a run's saved config).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extends: Option<String>,
    pub run: RunConfig,
    pub schedule: ScheduleConfig,
    pub pool: PoolConfig,
    pub selection: SelectionConfig,
    pub finetune: FinetuneConfig,
    pub monitor: MonitorConfig,
    /// `jax_env.config.EnvConfig` keys.
    pub env: toml::Table,
    /// `jax_env.learner.LearnerConfig` keys of each agent.
    pub robot: toml::Table,
    pub mover: toml::Table,
}

/// The line (1-based) where `key` is set inside `[table]` of a TOML text, else the table's
/// header line, else None.
pub fn line_of(text: &str, table: &str, key: Option<&str>) -> Option<usize> {
    key.and_then(|k| key_line(text, table, k)).or_else(|| header_line(text, table))
}

/// The table a `[header]` line opens, if the line is one.
fn header_of(line: &str) -> Option<&str> {
    line.trim().strip_prefix('[').map(|r| r.trim_end_matches(']').trim())
}

fn header_line(text: &str, table: &str) -> Option<usize> {
    text.lines().position(|l| header_of(l) == Some(table)).map(|i| i + 1)
}

/// The line (1-based) where `key` is set inside `[table]`, if this text sets it.
fn key_line(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(name) = header_of(line) {
            current = name.to_string();
            continue;
        }
        let name = line.split('=').next().unwrap_or("").trim().trim_matches('"');
        if current == table && line.contains('=') && name == key {
            return Some(i + 1);
        }
    }
    None
}

/// A validation problem: which table and key, and what is wrong.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Problem {
    pub table: String,
    pub key: Option<String>,
    pub message: String,
}

impl Problem {
    /// A problem with a dotted key (`env.max_steps`; a bare `finetune` names its table).
    pub fn at(dotted: &str, message: String) -> Self {
        let (table, key) = dotted.rsplit_once('.').unwrap_or((dotted, ""));
        Problem { table: table.into(), key: (!key.is_empty()).then(|| key.to_string()), message }
    }
}

pub fn describe(path: &Path, text: &str, p: &Problem) -> String {
    let at = line_of(text, &p.table, p.key.as_deref()).map(|l| format!(", line {l}")).unwrap_or_default();
    let key = p.key.as_ref().map(|k| format!("{}.{k}", p.table)).unwrap_or_else(|| format!("[{}]", p.table));
    format!("{}{at}: {key}: {}", path.display(), p.message)
}

/// A config file and the chain of files it `extends`, the file itself first.
#[derive(Clone, Debug)]
pub struct Sources(pub Vec<(PathBuf, String)>);

/// How many files a chain of `extends` may hold (a cycle is an error before that).
const MAX_EXTENDS: usize = 8;

impl Sources {
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
        Self::from_text(path, text)
    }

    /// `text` is the file at `path`; the files it extends are read from disk.
    pub fn from_text(path: &Path, text: String) -> Result<Self, String> {
        let mut chain = vec![(path.to_path_buf(), text)];
        loop {
            let (p, t) = chain.last().expect("the chain holds the file itself");
            // each file alone is a valid config (every table and key has a default), so the toml
            // crate's own errors (unknown key, wrong type) name the file and line it is in
            let cfg: TrainConfig = toml::from_str(t).map_err(|e| format!("{}: {e}", p.display()))?;
            let Some(base) = cfg.extends else { return Ok(Self(chain)) };
            let next = p.parent().unwrap_or(Path::new(".")).join(&base);
            if chain.iter().any(|(q, _)| q == &next) || chain.len() >= MAX_EXTENDS {
                let line = line_of(t, "", Some("extends")).map(|l| format!(", line {l}")).unwrap_or_default();
                return Err(format!(
                    "{}{line}: extends: {base} makes a cycle or a chain of more than {MAX_EXTENDS} files",
                    p.display()
                ));
            }
            let text = std::fs::read_to_string(&next)
                .map_err(|e| format!("{}: extends: reading {}: {e}", p.display(), next.display()))?;
            chain.push((next, text));
        }
    }

    /// The configs merged, the base first: a table's keys replace the base's one by one.
    fn merged(&self) -> Result<TrainConfig, String> {
        fn merge(into: &mut toml::Table, from: toml::Table) {
            for (k, v) in from {
                match (into.get_mut(&k), v) {
                    (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
                    (_, v) => {
                        into.insert(k, v);
                    }
                }
            }
        }
        let mut table = toml::Table::new();
        for (p, t) in self.0.iter().rev() {
            merge(&mut table, toml::from_str(t).map_err(|e| format!("{}: {e}", p.display()))?);
        }
        table.remove("extends");
        toml::Value::Table(table).try_into().map_err(|e| format!("{}: {e}", self.0[0].0.display()))
    }

    /// The problem with the file and line where its key was set: the first file of the chain
    /// that sets it, else the first with its table.
    pub fn describe(&self, p: &Problem) -> String {
        let set = |(_, t): &&(PathBuf, String)| p.key.as_deref().is_some_and(|k| key_line(t, &p.table, k).is_some());
        let has_table = |(_, t): &&(PathBuf, String)| header_line(t, &p.table).is_some();
        let (path, text) = self.0.iter().find(set).or_else(|| self.0.iter().find(has_table)).unwrap_or(&self.0[0]);
        describe(path, text, p)
    }
}

impl TrainConfig {
    /// Reads, resolves (`extends`) and checks a config file.
    pub fn load(path: &Path) -> Result<(Self, Sources), String> {
        let sources = Sources::read(path)?;
        Ok((Self::from_sources(&sources)?, sources))
    }

    /// `text` as the file at `path` (a base it extends is read from disk).
    pub fn parse(path: &Path, text: &str) -> Result<Self, String> {
        Self::from_sources(&Sources::from_text(path, text.to_string())?)
    }

    fn from_sources(sources: &Sources) -> Result<Self, String> {
        let cfg = sources.merged()?;
        if let Some(p) = cfg.problems().first() {
            return Err(sources.describe(p));
        }
        Ok(cfg)
    }

    /// Range checks of the orchestrator's tables.
    pub fn problems(&self) -> Vec<Problem> {
        let mut out = Vec::new();
        let mut bad = |table: &str, key: &str, ok: bool, msg: &str| {
            if !ok {
                out.push(Problem { table: table.into(), key: Some(key.into()), message: msg.into() });
            }
        };
        let (r, s, p, sel, f) = (&self.run, &self.schedule, &self.pool, &self.selection, &self.finetune);
        bad("run", "seeds", (1..=64).contains(&r.seeds), "must be between 1 and 64");
        bad("run", "batch", r.batch >= 1, "must be positive");
        bad("run", "unroll", (1..=1000).contains(&r.unroll), "must be between 1 and 1000");
        bad(
            "run",
            "devices",
            r.devices == 0 || r.batch % r.devices == 0,
            "must divide the batch (0: all local devices)",
        );
        bad("run", "checkpoint_minutes", r.checkpoint_minutes > 0.0, "must be positive");
        // environments a share takes, rounded as jax_env/trainer.py does
        let slots = |share: f64| (share * r.batch as f64).round();
        bad(
            "run",
            "scripted_share",
            (0.0..1.0).contains(&r.scripted_share) && slots(r.scripted_share) < r.batch as f64,
            "must be in [0, 1) and leave the mover at least one environment",
        );
        bad(
            "run",
            "scripted_share",
            r.scripted_share == 0.0 || r.mode == Mode::Adversarial,
            "mixes scripted and learned movers: needs mode = \"adversarial\"",
        );
        bad(
            "run",
            "pool_share",
            (0.0..1.0).contains(&r.pool_share) && slots(r.scripted_share) + slots(r.pool_share) < r.batch as f64,
            "must be in [0, 1) and, with scripted_share, leave the mover at least one environment",
        );
        bad(
            "run",
            "pool_share",
            r.pool_share == 0.0 || r.mode == Mode::Adversarial,
            "plays pool movers beside the learning one: needs mode = \"adversarial\"",
        );
        bad("schedule", "train_env_steps", s.train_env_steps >= 1, "must be positive");
        bad(
            "schedule",
            "warmup_env_steps",
            s.warmup_env_steps < s.train_env_steps,
            "must be below train_env_steps (the mover needs steps of its own)",
        );
        bad(
            "schedule",
            "warmup_env_steps",
            s.warmup_env_steps == 0 || r.mode == Mode::Adversarial,
            "warms the robot up before its mover: needs mode = \"adversarial\"",
        );
        bad("schedule", "gamma_start", (0.0..1.0).contains(&s.gamma_start), "must be in [0, 1)");
        bad("schedule", "gamma_max", s.gamma_max >= s.gamma_start && s.gamma_max < 1.0, "must be in [gamma_start, 1)");
        bad("schedule", "gamma_growth", s.gamma_growth >= 0.0, "must not be negative");
        bad("schedule", "mover_gamma", (0.0..1.0).contains(&s.mover_gamma), "must be in [0, 1)");
        bad("schedule", "learning_rate", s.learning_rate > 0.0 && s.learning_rate < 1.0, "must be in (0, 1)");
        bad("schedule", "mover_learning_rate", s.mover_lr() > 0.0 && s.mover_lr() < 1.0, "must be in (0, 1)");
        // LearnerConfig has a learning_rate for direct use from Python; in a run the schedule
        // sets both agents' rates every iteration, so one in an agent's table would do nothing
        for (table, t, instead) in [
            ("robot", &self.robot, "learning_rate and finetune_learning_rate"),
            ("mover", &self.mover, "mover_learning_rate"),
        ] {
            bad(
                table,
                "learning_rate",
                !t.contains_key("learning_rate"),
                &format!("the schedule sets it: use [schedule] {instead}"),
            );
        }
        bad(
            "schedule",
            "finetune_learning_rate",
            s.finetune_learning_rate > 0.0 && s.finetune_learning_rate < 1.0,
            "must be in (0, 1)",
        );
        bad("pool", "capacity", p.capacity >= 1, "must be positive");
        bad("pool", "snapshot_every", p.snapshot_every >= 1, "must be positive");
        bad("pool", "opponent_every", p.opponent_every >= 1, "must be positive");
        bad("pool", "half_life", p.half_life > 0.0, "must be positive");
        bad("pool", "win_rate_power", p.win_rate_power > 0.0 && p.win_rate_power <= 16.0, "must be in (0, 16]");
        bad("selection", "candidate_every", sel.candidate_every >= 1, "must be positive");
        bad("selection", "episodes", sel.episodes >= 1, "must be positive");
        bad("selection", "patterns", !sel.patterns.is_empty(), "must name at least one pattern");
        let [lo, hi] = sel.speed_ratio;
        bad("selection", "speed_ratio", 0.0 <= lo && lo <= hi && hi <= 1.0, "must be [lo, hi] within [0, 1]");
        let mon = &self.monitor;
        bad("monitor", "episodes", mon.episodes >= 1, "must be positive");
        bad("monitor", "patterns", !mon.patterns.is_empty(), "must name at least one pattern");
        let [lo, hi] = mon.speed_ratio;
        bad("monitor", "speed_ratio", 0.0 <= lo && lo <= hi && hi <= 1.0, "must be [lo, hi] within [0, 1]");
        for bad_p in sel.patterns.iter().filter(|p| TEST_PATTERNS.contains(&p.as_str())) {
            out.push(Problem {
                table: "selection".into(),
                key: Some("patterns".into()),
                message: format!("{bad_p} is a test pattern; selection must use held-out train patterns"),
            });
        }
        let mut bad = |key: &str, ok: bool| {
            if !ok {
                out.push(Problem { table: "finetune".into(), key: Some(key.into()), message: "out of range".into() });
            }
        };
        bad("max_delay", f.max_delay <= 50);
        bad("max_hold", (1..=50).contains(&f.max_hold));
        bad("max_repeat", (1..=50).contains(&f.max_repeat));
        out
    }
}

/// What a branch (`grasparl train --branch RUN`) may set otherwise than RUN: keys that only the
/// finetuning (or the logged-only monitor) reads, so that the phases RUN has already run stay
/// the ones its checkpoint holds. A table name covers all of its keys.
pub const BRANCHABLE: [&str; 9] = [
    "finetune",
    "monitor",
    "pool.sampling",
    "pool.half_life",
    "pool.win_rate_power",
    "pool.opponent_every",
    "pool.draw_seed",
    "schedule.finetune_env_steps",
    "schedule.finetune_learning_rate",
];

impl TrainConfig {
    /// The dotted keys (`pool.sampling`, `finetune.env.collision_rule`) whose values differ from
    /// `other`'s, defaults included, in key order.
    pub fn changed_keys(&self, other: &TrainConfig) -> Vec<String> {
        fn diff(prefix: &str, a: Option<&toml::Value>, b: Option<&toml::Value>, out: &mut Vec<String>) {
            // a table that one side lacks compares key by key with an empty one
            fn table<'a>(v: Option<&'a toml::Value>, empty: &'a toml::Table) -> Option<&'a toml::Table> {
                match v {
                    Some(toml::Value::Table(t)) => Some(t),
                    None => Some(empty),
                    _ => None,
                }
            }
            let empty = toml::Table::new();
            match (table(a, &empty), table(b, &empty)) {
                (Some(x), Some(y)) if a.is_some() || b.is_some() => {
                    let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
                    for k in keys {
                        let name = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                        diff(&name, x.get(k), y.get(k), out);
                    }
                }
                _ if a != b => out.push(prefix.to_string()),
                _ => {}
            }
        }
        let (a, b) = (toml::Value::try_from(self).ok(), toml::Value::try_from(other).ok());
        let mut out = Vec::new();
        diff("", a.as_ref(), b.as_ref(), &mut out);
        out
    }

    /// A branch's problems: every changed key outside [`BRANCHABLE`], as the table and key a
    /// [`Sources::describe`] finds in the branch's config file.
    pub fn branch_problems(changed: &[String], from: &Path) -> Vec<Problem> {
        let allowed = |k: &str| BRANCHABLE.iter().any(|b| k == *b || k.starts_with(&format!("{b}.")));
        changed
            .iter()
            .filter(|k| !allowed(k))
            .map(|k| {
                Problem::at(
                    k,
                    format!(
                        "differs from {}'s config; a branch may change only what the finetuning alone reads ({})",
                        from.display(),
                        BRANCHABLE.join(", ")
                    ),
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_configs_parse() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs");
        let names =
            ["grasparl", "grasparl_open_pads", "vanilla_rl", "no_adv", "no_ogar", "no_cc", "no_adv_no_ogar", "smoke"];
        for name in names {
            let path = dir.join(format!("{name}.toml"));
            let text = std::fs::read_to_string(&path).unwrap();
            TrainConfig::parse(&path, &text).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn branches_change_only_what_the_finetuning_reads() {
        let p = Path::new("b.toml");
        let base = TrainConfig::parse(p, "[pool]\nsampling = \"uniform\"\n").unwrap();
        let text = "[pool]\nsampling = \"win_rate\"\nwin_rate_power = 4.0\ndraw_seed = 2\n\n[finetune]\nmax_repeat = 9\n\n[finetune.env]\np_time = -0.01\n";
        let ok = TrainConfig::parse(p, text).unwrap();
        let changed = base.changed_keys(&ok);
        assert_eq!(
            changed,
            ["finetune.env.p_time", "finetune.max_repeat", "pool.draw_seed", "pool.sampling", "pool.win_rate_power"]
        );
        assert!(TrainConfig::branch_problems(&changed, Path::new("runs/a")).is_empty());
        assert!(base.changed_keys(&base).is_empty());
        // the training phase's keys, the env's and the pool's size are not a branch's to change
        let text = "[pool]\ncapacity = 8\n\n[env]\nsubsteps = 5\n\n[schedule]\ntrain_env_steps = 7\n";
        let (bad, sources) = (TrainConfig::parse(p, text).unwrap(), Sources::from_text(p, text.into()).unwrap());
        let problems = TrainConfig::branch_problems(&base.changed_keys(&bad), Path::new("runs/a"));
        let keys: Vec<String> =
            problems.iter().map(|q| format!("{}.{}", q.table, q.key.clone().unwrap_or_default())).collect();
        assert_eq!(keys, ["env.substeps", "pool.capacity", "schedule.train_env_steps"]);
        let msg = sources.describe(&problems[0]);
        assert!(msg.contains("b.toml, line 5: env.substeps: differs from runs/a's config"), "{msg}");
    }

    #[test]
    fn unknown_keys_and_ranges_name_the_line() {
        let p = Path::new("x.toml");
        let err = TrainConfig::parse(p, "[run]\nseed = 1\nbatchsize = 4\n").unwrap_err();
        assert!(err.contains("batchsize") && err.contains("line 3") && err.contains("x.toml"), "{err}");
        let err = TrainConfig::parse(p, "[run]\nseed = 1\n\n[schedule]\ngamma_start = 1.5\n").unwrap_err();
        assert!(err.contains("line 5") && err.contains("schedule.gamma_start"), "{err}");
        let err = TrainConfig::parse(p, "[selection]\npatterns = [\"arc\"]\n").unwrap_err();
        assert!(err.contains("test pattern") && err.contains("line 2"), "{err}");
        // the scripted mode's finetuning: a low-rate tail against its own scripted movers
        assert!(TrainConfig::parse(p, "[run]\nmode = \"scripted\"\n[schedule]\nfinetune_env_steps = 5\n").is_ok());
        // the mixed opponent: a share of the environments below one, in the adversarial mode only
        assert!(TrainConfig::parse(p, "[run]\nscripted_share = 0.5\n").is_ok());
        let err = TrainConfig::parse(p, "[run]\nscripted_share = 1.0\n").unwrap_err();
        assert!(err.contains("run.scripted_share") && err.contains("line 2"), "{err}");
        let err = TrainConfig::parse(p, "[run]\nmode = \"scripted\"\nscripted_share = 0.5\n").unwrap_err();
        assert!(err.contains("adversarial") && err.contains("line 3"), "{err}");
        // fictitious self-play: pool slots beside the scripted ones leave the mover an environment
        assert!(TrainConfig::parse(p, "[run]\npool_share = 0.5\nscripted_share = 0.25\n").is_ok());
        let err = TrainConfig::parse(p, "[run]\nbatch = 4\npool_share = 0.5\nscripted_share = 0.5\n").unwrap_err();
        assert!(err.contains("run.pool_share") && err.contains("line 3"), "{err}");
        let err = TrainConfig::parse(p, "[run]\nmode = \"scripted\"\npool_share = 0.5\n").unwrap_err();
        assert!(err.contains("adversarial") && err.contains("line 3"), "{err}");
        // the scripted warm-up: part of the training phase, in the adversarial mode only
        assert!(TrainConfig::parse(p, "[schedule]\ntrain_env_steps = 10\nwarmup_env_steps = 5\n").is_ok());
        let err = TrainConfig::parse(p, "[schedule]\ntrain_env_steps = 10\nwarmup_env_steps = 10\n").unwrap_err();
        assert!(err.contains("schedule.warmup_env_steps") && err.contains("line 3"), "{err}");
        let err = TrainConfig::parse(p, "[run]\nmode = \"scripted\"\n[schedule]\nwarmup_env_steps = 5\n").unwrap_err();
        assert!(err.contains("adversarial") && err.contains("line 4"), "{err}");
        let err = TrainConfig::parse(p, "[pool]\nsampling = \"win_rate\"\nwin_rate_power = 0.0\n").unwrap_err();
        assert!(err.contains("pool.win_rate_power") && err.contains("line 3"), "{err}");
    }

    #[test]
    fn a_variant_extends_its_base_key_by_key() {
        let dir = std::env::temp_dir().join(format!("grasparl_extends_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let base = "[run]\nbatch = 64\nunroll = 8\n\n[env]\nreward = \"ogar\"\ncollision_check = true\n";
        std::fs::write(dir.join("base.toml"), base).unwrap();
        let variant = dir.join("variant.toml");
        let cfg =
            TrainConfig::parse(&variant, "extends = \"base.toml\"\n[run]\nunroll = 4\n[env]\nreward = \"vanilla\"\n")
                .unwrap();
        assert_eq!((cfg.run.batch, cfg.run.unroll), (64, 4));
        assert_eq!(cfg.env.get("reward").and_then(|v| v.as_str()), Some("vanilla"));
        assert_eq!(cfg.env.get("collision_check").and_then(|v| v.as_bool()), Some(true));
        assert!(cfg.extends.is_none() && !toml::to_string(&cfg).unwrap().contains("extends"));
        // a range error names the file and line that set the key: the variant's, else the base's
        let err = TrainConfig::parse(&variant, "extends = \"base.toml\"\n[run]\nunroll = 0\n").unwrap_err();
        assert!(err.contains("variant.toml, line 3") && err.contains("run.unroll"), "{err}");
        std::fs::write(dir.join("bad_base.toml"), "[run]\nbatch = 0\n").unwrap();
        let err = TrainConfig::parse(&variant, "extends = \"bad_base.toml\"\n[run]\nunroll = 4\n").unwrap_err();
        assert!(err.contains("bad_base.toml, line 2") && err.contains("run.batch"), "{err}");
        // an unknown key in the base, a missing base and a cycle are errors naming the file
        std::fs::write(dir.join("typo.toml"), "[pool]\ncapacty = 3\n").unwrap();
        let err = TrainConfig::parse(&variant, "extends = \"typo.toml\"\n").unwrap_err();
        assert!(err.contains("typo.toml") && err.contains("capacty"), "{err}");
        let err = TrainConfig::parse(&variant, "extends = \"missing.toml\"\n").unwrap_err();
        assert!(err.contains("variant.toml") && err.contains("missing.toml"), "{err}");
        std::fs::write(dir.join("loop.toml"), "extends = \"loop.toml\"\n").unwrap();
        let err = TrainConfig::load(&dir.join("loop.toml")).unwrap_err();
        assert!(err.contains("cycle") && err.contains("line 1"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn gamma_curriculum_grows_to_its_cap() {
        let s = ScheduleConfig::default();
        assert_eq!(s.gamma(0), 0.5);
        assert!((s.gamma(10_000) - 0.55).abs() < 1e-12);
        assert_eq!(s.gamma(92_000), 0.96);
        assert_eq!(s.gamma(10_000_000), 0.96);
    }
}
