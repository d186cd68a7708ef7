//! `grasparl train`: the training loop and its phases (SPEC §2), owned by Rust.
//!
//! 1. `train`: adversarial self-play (robot and mover from scratch; a mover snapshot enters the
//!    pool every `pool.snapshot_every` iterations), or the robot against scripted movers.
//! 2. `selection`: robot candidates kept during phase 1 are scored on held-out scripted
//!    patterns; each seed keeps its best.
//! 3. `finetune`: the best robot trains against pool movers (observation delay/hold and action
//!    repeat drawn per episode) at the finetuning learning rate.
//!
//! The run folder holds everything: `config.toml`, `state.json` (the commit point of a
//! checkpoint: phase, counters, pools, candidates), `checkpoints/<n>/seed<k>_<agent>.safetensors`
//! (full learner states), `pool/<g>/mover_<id>.safetensors`, `candidates/<it>/seed<k>.safetensors`,
//! `metrics.jsonl` (one line per iteration) and `policies/` (the results). Every file is written
//! atomically; files no committed state refers to are removed after each checkpoint, so a run
//! killed at any moment resumes (`--resume`) from its last checkpoint with the same pool.

use std::collections::{BTreeSet, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pyo3::Python;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::checkpoint::{load_json, load_map, save_json, save_map, write_atomic, TensorMap};
use crate::pool::{splitmix, Pool};
use crate::train_config::{Mode, Problem, Sources, TrainConfig};
use crate::trainer::{PyTrainer, Slots};

const STATE_VERSION: u32 = 1;
const MAX_ROLLBACKS: u32 = 5;
const SELECTION_OBJECTS: usize = 6;

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    Train,
    Selection,
    Finetune,
    Done,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Candidate {
    pub iteration: u64,
    pub env_steps: u64,
    /// Folder under `candidates/` with one robot policy per seed.
    pub dir: String,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Selected {
    pub candidate: Option<usize>,
    pub success_rate: f64,
}

/// `[finetune] keep_better`'s verdict for one seed: both robots' success rates on the same fresh
/// selection episodes (not the selection's own, whose best-of-candidates score is biased upward).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Kept {
    pub finetuned_success_rate: f64,
    pub selected_success_rate: f64,
    pub finetuned: bool,
}

/// The seed of finetuning iteration `it`'s opponent draw for robot `i`: a rolled-back run draws
/// anew, and `pool.draw_seed` (0: none) another sequence.
fn draw_hash(run_seed: u64, it: u64, i: usize, rollbacks: u64, draw_seed: u64) -> u64 {
    let salt = if draw_seed == 0 { 0 } else { splitmix(draw_seed) };
    splitmix(run_seed ^ (it << 8) ^ i as u64 ^ (rollbacks << 48) ^ salt)
}

/// Everything a resumed run needs besides the tensors (serde, `state.json`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct RunState {
    pub version: u32,
    pub phase: Phase,
    /// Iterations done in the current phase (in selection: candidates scored).
    pub iteration: u64,
    pub env_steps: u64,
    pub wall_s: f64,
    pub pools: Vec<Pool>,
    pub candidates: Vec<Candidate>,
    pub selected: Vec<Selected>,
    /// The pool member each seed plays in finetuning.
    pub opponents: Vec<Option<u64>>,
    /// Folder under `checkpoints/` of the tensors that go with this state.
    pub checkpoint: String,
    pub rollbacks: u32,
    pub final_success_rate: Vec<f64>,
    /// Per seed, after finetuning with `keep_better` (empty otherwise; absent in older states).
    #[serde(default)]
    pub kept: Vec<Kept>,
    /// The physics the run trains on, defaults included (`TrainerInfo::physics`; absent in
    /// states written before session 39, which are resumed unchecked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<String>,
}

/// The phase end at which `grasparl train --stop-after` stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StopAfter {
    /// the adversarial (or scripted) training phase
    Train,
    /// the selection of the best robot, before finetuning
    Selection,
}

/// A resumed run must train on the physics it started on: its `config.toml` holds only the
/// `[env]` keys it was given, so a default changed since (the solver went from 6 / 8 to 4 / 6 in
/// session 39) would otherwise switch the physics in the middle of the run.
fn check_physics(recorded: Option<&str>, now: &str, config: &Path) -> Result<()> {
    match recorded {
        Some(was) if was != now => bail!(
            "the run was trained on physics `{was}`, but its config now gives `{now}` (a default changed): \
             add the differing keys to the [env] table of {} to resume it on its own physics",
            config.display()
        ),
        _ => Ok(()),
    }
}

pub struct TrainArgs {
    pub config: Option<PathBuf>,
    pub out: PathBuf,
    pub resume: bool,
    /// A new run in `out` that continues another run's last checkpoint with `config`, which may
    /// differ from that run's in what its finetuning alone reads (`BRANCHABLE`).
    pub branch: Option<PathBuf>,
    pub seeds: Option<u32>,
    pub population: Option<u32>,
    pub max_minutes: Option<f64>,
    pub stop_after: Option<StopAfter>,
    pub quiet: bool,
    /// A several-host run (all three or none): process 0's `HOST:PORT`, the process count and
    /// this process's index.
    pub coordinator: Option<String>,
    pub processes: Option<u32>,
    pub process_id: Option<u32>,
}

/// Loads and validates a training config (all tables; file and line in every error).
pub fn load_config(py: Python<'_>, path: &Path) -> Result<(TrainConfig, Sources)> {
    let (cfg, sources) = TrainConfig::load(path).map_err(anyhow::Error::msg)?;
    let tables = json!({"env": cfg.env, "robot": cfg.robot, "mover": cfg.mover, "finetune.env": cfg.finetune.env});
    if let Some(p) = PyTrainer::check_config(py, &tables.to_string())?.first() {
        bail!("{}", sources.describe(p));
    }
    Ok((cfg, sources))
}

struct Run<'py> {
    cfg: TrainConfig,
    dir: PathBuf,
    t: PyTrainer<'py>,
    st: RunState,
    seeds: usize,
    started: Instant,
    wall_at_start: f64,
    last_ckpt: Instant,
    quiet: bool,
    selection_ids: Vec<usize>,
}

fn seed_dir(i: usize) -> String {
    format!("seed{i}")
}

impl<'py> Run<'py> {
    fn pool_of(&self, seed: usize) -> usize {
        if self.cfg.run.population {
            0
        } else {
            seed
        }
    }

    /// The learners a checkpoint holds (a scripted run has no mover).
    fn agents(&self) -> &'static [&'static str] {
        if self.cfg.run.mode == Mode::Adversarial {
            &["robot", "mover"]
        } else {
            &["robot"]
        }
    }

    /// Seed `i`'s robot policy of the candidate kept in `candidates/<dir>/`.
    fn candidate_path(&self, dir: &str, i: usize) -> PathBuf {
        self.dir.join("candidates").join(dir).join(format!("{}.safetensors", seed_dir(i)))
    }

    /// Environment steps of one seed per iteration (the run's step counter: every seed of a
    /// `--seeds` run trains for the configured steps).
    fn per_iter(&self) -> u64 {
        self.cfg.run.batch as u64 * self.cfg.run.unroll as u64
    }

    fn phase_iters(&self, phase: Phase) -> u64 {
        let steps = match phase {
            Phase::Train => self.cfg.schedule.train_env_steps,
            Phase::Finetune => self.cfg.schedule.finetune_env_steps,
            _ => 0,
        };
        steps.div_ceil(self.per_iter())
    }

    /// Whether `phase` plays pool movers: finetuning in the adversarial mode. The scripted
    /// mode's finetuning is a low-rate tail against the same scripted movers (GraspARL's
    /// schedule without its pool opponents).
    fn plays_pool(&self, phase: Phase) -> bool {
        phase == Phase::Finetune && self.cfg.run.mode == Mode::Adversarial
    }

    /// Whether the training phase's pool slots play pool movers (`run.pool_share`, fictitious
    /// self-play), once the pool has members.
    fn trains_against_pool(&self, phase: Phase) -> bool {
        phase == Phase::Train && self.cfg.run.mode == Mode::Adversarial && self.cfg.run.pool_share > 0.0
    }

    /// Whether the iteration that starts at `env_steps` of the training phase belongs to the
    /// scripted warm-up (`schedule.warmup_env_steps`, adversarial mode).
    fn warming_up(&self, phase: Phase, env_steps: u64) -> bool {
        phase == Phase::Train
            && self.cfg.run.mode == Mode::Adversarial
            && env_steps < self.cfg.schedule.warmup_env_steps
    }

    /// The Python trainer's phase for `phase` at `env_steps`: its scripted movers, the learning
    /// mover or the frozen pool opponents.
    fn py_phase(&self, phase: Phase, env_steps: u64) -> &'static str {
        match (phase, self.cfg.run.mode) {
            (_, Mode::Scripted) => "scripted",
            (Phase::Finetune, Mode::Adversarial) => "finetune",
            _ if self.warming_up(phase, env_steps) => "scripted",
            (_, Mode::Adversarial) => "adversarial",
        }
    }

    fn wall(&self) -> f64 {
        self.wall_at_start + self.started.elapsed().as_secs_f64()
    }

    // ------------------------------------------------------------------ checkpoints
    /// A checkpoint when `run.checkpoint_minutes` have passed since the last (every process agrees).
    fn checkpoint_if_due(&mut self) -> Result<()> {
        let due = self.last_ckpt.elapsed().as_secs_f64() >= self.cfg.run.checkpoint_minutes * 60.0;
        if self.t.agree(due)? {
            self.checkpoint()?;
        }
        Ok(())
    }

    fn checkpoint(&mut self) -> Result<()> {
        let name = format!("{:012}_{:?}_{}", self.st.env_steps, self.st.phase, self.st.iteration).to_lowercase();
        let dir = self.dir.join("checkpoints").join(&name);
        for agent in self.agents() {
            let maps = self.t.get_state(agent, "full")?;
            for (i, m) in maps.iter().enumerate() {
                save_map(&dir.join(format!("{}_{agent}.safetensors", seed_dir(i))), m, &HashMap::new())?;
            }
        }
        self.st.checkpoint = name;
        self.st.wall_s = self.wall();
        save_json(&self.dir.join("state.json"), &self.st)?;
        self.last_ckpt = Instant::now();
        self.collect_garbage()?;
        Ok(())
    }

    /// Removes files the committed state no longer refers to (older checkpoints, evicted pool
    /// members, dropped candidates): only after `state.json` is in place.
    fn collect_garbage(&self) -> Result<()> {
        let keep_ckpt: BTreeSet<String> = [self.st.checkpoint.clone()].into();
        remove_except(&self.dir.join("checkpoints"), &keep_ckpt)?;
        for (g, pool) in self.st.pools.iter().enumerate() {
            let keep: BTreeSet<String> = pool.members.iter().map(|m| m.file.clone()).collect();
            remove_except(&self.dir.join("pool").join(g.to_string()), &keep)?;
        }
        let keep: BTreeSet<String> = self.st.candidates.iter().map(|c| c.dir.clone()).collect();
        remove_except(&self.dir.join("candidates"), &keep)?;
        Ok(())
    }

    fn restore(&mut self) -> Result<()> {
        let dir = self.dir.join("checkpoints").join(&self.st.checkpoint);
        for agent in self.agents() {
            let maps = (0..self.seeds)
                .map(|i| load_map(&dir.join(format!("{}_{agent}.safetensors", seed_dir(i)))))
                .collect::<std::result::Result<Vec<_>, _>>()?;
            self.t.set_state(agent, &maps, "full")?;
        }
        // a run stopped at the start of finetuning has drawn no opponents yet: its first
        // iteration draws them
        let pooled = self.plays_pool(self.st.phase) || self.trains_against_pool(self.st.phase);
        if pooled && self.st.opponents.iter().all(Option::is_some) {
            self.load_opponents()?;
        }
        Ok(())
    }

    fn log(&self, bar: Option<&ProgressBar>, msg: &str) {
        match bar {
            Some(b) if !b.is_hidden() => b.println(msg),
            _ if !self.quiet => eprintln!("{msg}"),
            _ => {}
        }
    }

    // ------------------------------------------------------------------ metrics
    fn append_metrics(&self, line: &Value) -> Result<()> {
        let path = self.dir.join("metrics.jsonl");
        let mut f = std::fs::OpenOptions::new().create(true).append(true).open(&path)?;
        writeln!(f, "{line}")?;
        f.flush()?;
        Ok(())
    }

    /// On resume: drop metric lines written after the checkpoint being resumed.
    fn truncate_metrics(&self) -> Result<()> {
        let path = self.dir.join("metrics.jsonl");
        let Ok(text) = std::fs::read_to_string(&path) else { return Ok(()) };
        let keep: Vec<&str> = text
            .lines()
            .filter(|l| {
                serde_json::from_str::<Value>(l)
                    .ok()
                    .and_then(|v| v.get("env_steps").and_then(Value::as_u64))
                    .is_some_and(|s| s <= self.st.env_steps)
            })
            .collect();
        let mut out = keep.join("\n");
        if !out.is_empty() {
            out.push('\n');
        }
        write_atomic(&path, out.as_bytes())?;
        Ok(())
    }

    // ------------------------------------------------------------------ phases
    fn progress(&self, phase: Phase, total: u64) -> ProgressBar {
        let bar = if self.quiet {
            ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
        } else {
            ProgressBar::new(total)
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>9} [{bar:30}] {human_pos}/{human_len} env steps per seed  ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(format!("{phase:?}").to_lowercase());
        bar
    }

    fn iterate_phase(&mut self, phase: Phase, deadline: Option<Instant>) -> Result<bool> {
        let iters = self.phase_iters(phase);
        let sched = self.cfg.schedule.clone();
        // lr_m is the rate of a mover that learns: none in finetuning (a frozen pool member) or
        // in the scripted mode
        let (lr_r, lr_m) = match (phase, self.cfg.run.mode) {
            (Phase::Finetune, _) => (sched.finetune_learning_rate, 0.0),
            (_, Mode::Scripted) => (sched.learning_rate, 0.0),
            (_, Mode::Adversarial) => (sched.learning_rate, sched.mover_lr()),
        };
        let pool_opponents = self.plays_pool(phase);
        let train_pool = self.trains_against_pool(phase);
        let mut py_phase = self.py_phase(phase, self.st.env_steps);
        self.t.start(py_phase, self.st.env_steps)?;
        let bar = self.progress(phase, iters * self.per_iter());
        bar.set_position(self.st.iteration * self.per_iter());
        let inject = std::env::var("GRASPARL_INJECT_NAN_AT").ok().and_then(|v| v.parse::<u64>().ok());
        while self.st.iteration < iters {
            if self.t.agree(deadline.is_some_and(|d| Instant::now() >= d))? {
                self.checkpoint()?;
                bar.abandon();
                return Ok(false);
            }
            let it = self.st.iteration;
            // the end of the scripted warm-up: fresh environments, now with the mover's plates
            let warm = self.warming_up(phase, self.st.env_steps);
            let now = self.py_phase(phase, self.st.env_steps);
            if now != py_phase {
                py_phase = now;
                self.t.start(py_phase, self.st.env_steps)?;
            }
            let lr_m = if warm { 0.0 } else { lr_m };
            // the training phase's pool slots wait for the first snapshot (and the end of a warm-up)
            let fsp = train_pool && !warm && self.st.pools.iter().all(|p| !p.members.is_empty());
            if (pool_opponents || fsp) && it.is_multiple_of(self.cfg.pool.opponent_every) {
                self.draw_opponents(it, phase)?;
            }
            if inject == Some(it) && self.st.rollbacks == 0 && phase == Phase::Train {
                self.t.inject_nan()?;
            }
            let gamma = sched.gamma(self.st.env_steps);
            // a rolled-back run draws fresh keys (attempt), so it does not replay the same failure
            let m = self.t.iterate(it, self.st.rollbacks, (gamma, sched.mover_gamma), (lr_r, lr_m))?;
            if !m.finite.iter().all(|f| *f) {
                let bad: Vec<usize> = m.finite.iter().enumerate().filter(|(_, f)| !**f).map(|(i, _)| i).collect();
                if self.st.rollbacks >= MAX_ROLLBACKS {
                    bail!("non-finite losses or parameters (seeds {bad:?}) after {MAX_ROLLBACKS} rollbacks; stopping");
                }
                let committed: RunState = load_json(&self.dir.join("state.json"))?;
                let rollbacks = self.st.rollbacks + 1;
                self.log(
                    Some(&bar),
                    &format!(
                        "warning: non-finite losses or parameters at {phase:?} iteration {it} (seeds {bad:?}); \
                         rolled back to checkpoint {} (iteration {})",
                        committed.checkpoint, committed.iteration
                    ),
                );
                self.st = RunState { rollbacks, ..committed };
                self.restore()?;
                self.truncate_metrics()?;
                self.append_metrics(&json!({"event": "rollback", "phase": phase, "at_iteration": it,
                    "to_iteration": self.st.iteration, "env_steps": self.st.env_steps, "seeds": bad}))?;
                py_phase = self.py_phase(phase, self.st.env_steps);
                self.t.start(py_phase, self.st.env_steps)?;
                bar.set_position(self.st.iteration * self.per_iter());
                continue;
            }
            self.st.iteration += 1;
            self.st.env_steps += self.per_iter();
            // throughput counts every seed's environments
            let sps = self.t.info.env_steps_per_iteration as f64 / m.seconds.max(1e-9);
            let mut line = json!({"phase": phase, "iteration": self.st.iteration, "env_steps": self.st.env_steps,
                "gamma_robot": gamma, "lr_robot": lr_r, "lr_mover": lr_m, "seconds": m.seconds, "env_steps_per_s": sps,
                "wall_s": self.wall()});
            if warm {
                line["warmup"] = json!(true);
            }
            for (k, v) in &m.values {
                line[k] = json!(v);
            }
            if pool_opponents || (fsp && self.st.opponents.iter().all(Option::is_some)) {
                self.record_games(&m, phase)?;
                line["opponents"] = json!(self.st.opponents);
            }
            self.append_metrics(&line)?;
            let sr = mean(m.values.get("success_rate").map(Vec::as_slice).unwrap_or(&[]));
            bar.set_position(self.st.iteration * self.per_iter());
            bar.set_message(format!("SR {sr:.2}  γ1 {gamma:.3}  {sps:.0} steps/s"));
            if phase == Phase::Train {
                self.snapshots(&m, warm)?;
            }
            let every = self.cfg.monitor.every;
            if every > 0 && (self.st.iteration.is_multiple_of(every) || self.st.iteration == iters) {
                self.monitor(phase)?;
            }
            self.checkpoint_if_due()?;
        }
        bar.finish_and_clear();
        Ok(true)
    }

    /// Adversarial phase bookkeeping: mover snapshots into the pool (none of the mover that
    /// waits out a warm-up), robot candidates.
    fn snapshots(&mut self, m: &crate::trainer::IterMetrics, warm: bool) -> Result<()> {
        let it = self.st.iteration;
        let last = it == self.phase_iters(Phase::Train);
        if self.cfg.run.mode == Mode::Adversarial && !warm && (it.is_multiple_of(self.cfg.pool.snapshot_every) || last)
        {
            let maps = self.t.get_state("mover", "policy")?;
            let sr = m.values.get("success_rate").cloned().unwrap_or_default();
            for (i, map) in maps.iter().enumerate() {
                let g = self.pool_of(i);
                let win = 1.0 - sr.get(i).copied().unwrap_or(0.0);
                let (member, _) = self.st.pools[g].add(self.st.env_steps, it, i as u32, win);
                let meta = HashMap::from([
                    ("agent".to_string(), "mover".to_string()),
                    ("seed".to_string(), i.to_string()),
                    ("env_steps".to_string(), self.st.env_steps.to_string()),
                    ("learner".to_string(), json!(self.cfg.mover).to_string()),
                ]);
                save_map(&self.dir.join("pool").join(g.to_string()).join(&member.file), map, &meta)?;
            }
            // a pool opponent the snapshot evicted is replaced at once, so that every checkpoint's
            // opponents are in the pool (a resumed run loads them)
            let evicted = |i: usize| {
                self.st.opponents[i]
                    .is_some_and(|id| !self.st.pools[self.pool_of(i)].members.iter().any(|m| m.id == id))
            };
            if self.trains_against_pool(Phase::Train) && (0..self.seeds).any(evicted) {
                self.draw_opponents(it, Phase::Train)?;
            }
        }
        if it.is_multiple_of(self.cfg.selection.candidate_every) || last {
            let maps = self.t.get_state("robot", "policy")?;
            let dir = format!("{it:08}");
            for (i, map) in maps.iter().enumerate() {
                // with the learner and env metadata, a candidate of a stopped run is a policy
                // file `grasparl eval --policy` and `record` accept
                let mut meta = self.policy_meta(i);
                meta.remove("selection_success_rate");
                meta.insert("iteration".to_string(), it.to_string());
                save_map(&self.candidate_path(&dir, i), map, &meta)?;
            }
            self.st.candidates.retain(|c| c.dir != dir);
            self.st.candidates.push(Candidate { iteration: it, env_steps: self.st.env_steps, dir });
        }
        Ok(())
    }

    /// Each seed's opponent for the iterations from `it` of `phase` (finetuning, or the training
    /// phase's pool slots), drawn from its pool.
    fn draw_opponents(&mut self, it: u64, phase: Phase) -> Result<()> {
        let p = &self.cfg.pool;
        // the training phase's draws are another sequence than finetuning's
        let it = if phase == Phase::Train { it | 1 << 40 } else { it };
        for i in 0..self.seeds {
            let pool = &self.st.pools[self.pool_of(i)];
            let draw = draw_hash(self.cfg.run.seed, it, i, self.st.rollbacks as u64, p.draw_seed);
            let idx = pool
                .sample(p.sampling, p.half_life, p.win_rate_power, draw)
                .context("playing pool movers needs a non-empty pool")?;
            self.st.opponents[i] = Some(pool.members[idx].id);
        }
        self.load_opponents()
    }

    fn load_opponents(&self) -> Result<()> {
        let mut maps: Vec<TensorMap> = Vec::new();
        for i in 0..self.seeds {
            let g = self.pool_of(i);
            let id = self.st.opponents[i].context("no opponent drawn")?;
            let m = self.st.pools[g].members.iter().find(|m| m.id == id).context("opponent left the pool")?;
            maps.push(load_map(&Pool::path(&self.dir.join("pool").join(g.to_string()), m))?);
        }
        self.t.set_opponents(&maps)
    }

    /// The opponents' games of the iteration (the pool slots' alone in the training phase), for
    /// their win rates.
    fn record_games(&mut self, m: &crate::trainer::IterMetrics, phase: Phase) -> Result<()> {
        let (e, s) =
            if phase == Phase::Train { ("episodes_pool", "success_rate_pool") } else { ("episodes", "success_rate") };
        let eps = m.values.get(e).cloned().unwrap_or_default();
        let sr = m.values.get(s).cloned().unwrap_or_default();
        for i in 0..self.seeds {
            let (Some(id), Some(n), Some(s)) = (self.st.opponents[i], eps.get(i), sr.get(i)) else { continue };
            let g = self.pool_of(i);
            self.st.pools[g].record(id, *n as u64, s * n);
        }
        Ok(())
    }

    /// One slot per (pattern, object, episode), speed ratios drawn in `ratio`.
    fn slots(&self, patterns: &[String], ratio: [f64; 2], episodes: u32) -> Result<Slots> {
        let mut s = Slots::default();
        for p in patterns {
            let pid =
                self.t.info.patterns.iter().position(|x| x == p).with_context(|| format!("unknown pattern {p}"))?;
            for &o in &self.selection_ids {
                for _ in 0..episodes {
                    s.push(o, pid, ratio[0], ratio[1]);
                }
            }
        }
        Ok(s)
    }

    fn selection_slots(&self) -> Result<Slots> {
        let sel = &self.cfg.selection;
        self.slots(&sel.patterns, sel.speed_ratio, sel.episodes)
    }

    /// The learning curve: the current robots on the test patterns, logged only.
    fn monitor(&mut self, phase: Phase) -> Result<()> {
        let mon = self.cfg.monitor.clone();
        let slots = self.slots(&mon.patterns, mon.speed_ratio, mon.episodes)?;
        let r = self.t.evaluate(None, &slots, self.cfg.run.seed ^ 0x6d6f6e)?;
        let per = slots.objects.len() / mon.patterns.len();
        let mut by_pattern = serde_json::Map::new();
        for (k, p) in mon.patterns.iter().enumerate() {
            let v: Vec<f64> = (0..self.seeds).map(|i| rate(&r.success[i][k * per..(k + 1) * per])).collect();
            by_pattern.insert(p.clone(), json!(v));
        }
        let sr: Vec<f64> = (0..self.seeds).map(|i| rate(&r.success[i])).collect();
        self.append_metrics(&json!({"event": "monitor", "phase": phase, "iteration": self.st.iteration,
            "env_steps": self.st.env_steps, "wall_s": self.wall(), "test_success_rate": sr,
            "by_pattern": by_pattern, "speed_ratio": mon.speed_ratio, "episodes": slots.objects.len(),
            "device": self.t.info.device}))
    }

    /// Scores the candidates on the selection slots, each seed keeping its best. `st.iteration`
    /// counts the candidates scored, and a checkpoint (when due, and at the deadline) keeps the
    /// scores so far: a selection stopped by `--max-minutes` or killed goes on from the next
    /// candidate when resumed, instead of scoring them all again (minutes on a shared card).
    /// Returns false when the deadline came first.
    fn select(&mut self, deadline: Option<Instant>) -> Result<bool> {
        if self.st.iteration == 0 {
            self.st.selected = vec![Selected { candidate: None, success_rate: -1.0 }; self.seeds];
        }
        let slots = self.selection_slots()?;
        while (self.st.iteration as usize) < self.st.candidates.len() {
            if self.t.agree(deadline.is_some_and(|d| Instant::now() >= d))? {
                self.checkpoint()?;
                return Ok(false);
            }
            let ci = self.st.iteration as usize;
            let c = self.st.candidates[ci].clone();
            let maps = (0..self.seeds)
                .map(|i| load_map(&self.candidate_path(&c.dir, i)))
                .collect::<std::result::Result<Vec<_>, _>>()?;
            let r = self.t.evaluate(Some(&maps), &slots, self.cfg.run.seed)?;
            for (i, b) in self.st.selected.iter_mut().enumerate() {
                let sr = rate(&r.success[i]);
                // ties go to the later candidate (more training)
                if sr >= b.success_rate {
                    *b = Selected { candidate: Some(ci), success_rate: sr };
                }
            }
            if !self.quiet {
                let srs: Vec<String> = (0..self.seeds).map(|i| format!("{:.2}", rate(&r.success[i]))).collect();
                eprintln!("selection: candidate at iteration {} SR [{}]", c.iteration, srs.join(", "));
            }
            self.st.iteration += 1;
            self.checkpoint_if_due()?;
        }
        Ok(true)
    }

    /// Each seed's selected candidate, as a parameter map.
    fn selected_maps(&self) -> Result<Vec<TensorMap>> {
        let mut maps = Vec::new();
        for (i, s) in self.st.selected.iter().enumerate() {
            let c = &self.st.candidates[s.candidate.context("no candidate selected")?];
            maps.push(load_map(&self.candidate_path(&c.dir, i))?);
        }
        Ok(maps)
    }

    fn load_selected(&self) -> Result<()> {
        self.t.set_state("robot", &self.selected_maps()?, "policy")
    }

    /// `[finetune] keep_better`: where a seed's selected candidate beats its finetuned robot on
    /// fresh selection episodes, the candidate goes back in; the finetuned one is kept beside it as
    /// `robot_seedN_finetuned.safetensors`.
    fn keep_better(&mut self) -> Result<()> {
        let slots = self.selection_slots()?;
        let seed = self.cfg.run.seed ^ 0x6b65_6570; // "keep": other episodes than the selection's
        let finetuned = self.t.get_state("robot", "policy")?;
        let selected = self.selected_maps()?;
        let f = self.t.evaluate(None, &slots, seed)?;
        let c = self.t.evaluate(Some(&selected), &slots, seed)?;
        self.st.kept = (0..self.seeds)
            .map(|i| {
                let (fs, cs) = (rate(&f.success[i]), rate(&c.success[i]));
                Kept { finetuned_success_rate: fs, selected_success_rate: cs, finetuned: fs >= cs }
            })
            .collect();
        let mut maps = Vec::with_capacity(self.seeds);
        for (i, (fm, sm)) in finetuned.into_iter().zip(selected).enumerate() {
            if self.st.kept[i].finetuned {
                maps.push(fm);
            } else {
                let name = format!("robot_{}_finetuned.safetensors", seed_dir(i));
                let mut meta = self.policy_meta(i);
                meta.insert("finetuned".into(), "true".into());
                meta.insert("selection_success_rate".into(), format!("{:.4}", self.st.kept[i].finetuned_success_rate));
                save_map(&self.dir.join("policies").join(name), &fm, &meta)?;
                maps.push(sm);
            }
        }
        self.t.set_state("robot", &maps, "policy")?;
        self.append_metrics(&json!({"event": "keep_better", "env_steps": self.st.env_steps, "wall_s": self.wall(),
            "kept": self.st.kept, "episodes": slots.objects.len()}))
    }

    fn write_policies(&mut self) -> Result<()> {
        let slots = self.selection_slots()?;
        let r = self.t.evaluate(None, &slots, self.cfg.run.seed)?;
        self.st.final_success_rate = (0..self.seeds).map(|i| rate(&r.success[i])).collect();
        let maps = self.t.get_state("robot", "policy")?;
        let best = (0..self.seeds)
            .max_by(|&a, &b| self.st.final_success_rate[a].total_cmp(&self.st.final_success_rate[b]).then(b.cmp(&a)))
            .unwrap_or(0);
        for (i, m) in maps.iter().enumerate() {
            let meta = self.policy_meta(i);
            save_map(&self.dir.join("policies").join(format!("robot_{}.safetensors", seed_dir(i))), m, &meta)?;
        }
        if self.cfg.run.population || self.seeds == 1 {
            save_map(&self.dir.join("policies").join("robot.safetensors"), &maps[best], &self.policy_meta(best))?;
        }
        Ok(())
    }

    /// A policy's `env` metadata: the run's `[env]` table with every action key filled in.
    fn policy_env(&self) -> serde_json::Value {
        let mut env = match json!(self.cfg.env) {
            serde_json::Value::Object(m) => m,
            _ => serde_json::Map::new(),
        };
        for (k, v) in &self.t.info.action_reading {
            env.entry(k.clone()).or_insert_with(|| v.clone());
        }
        serde_json::Value::Object(env)
    }

    fn policy_meta(&self, i: usize) -> HashMap<String, String> {
        HashMap::from([
            ("agent".to_string(), "robot".to_string()),
            ("seed".to_string(), (self.cfg.run.seed + i as u64).to_string()),
            ("env_steps".to_string(), self.st.env_steps.to_string()),
            ("learner".to_string(), json!(self.cfg.robot).to_string()),
            ("env".to_string(), self.policy_env().to_string()),
            (
                "selection_success_rate".to_string(),
                format!("{:.4}", self.st.final_success_rate.get(i).copied().unwrap_or(0.0)),
            ),
            (
                "finetuned".to_string(),
                self.st.kept.get(i).map_or(self.cfg.schedule.finetune_env_steps > 0, |k| k.finetuned).to_string(),
            ),
        ])
    }
}

fn rate(v: &[bool]) -> f64 {
    v.iter().filter(|x| **x).count() as f64 / v.len().max(1) as f64
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn remove_except(dir: &Path, keep: &BTreeSet<String>) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(()) };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if !keep.contains(&name) {
            let p = e.path();
            if p.is_dir() {
                std::fs::remove_dir_all(&p)?;
            } else {
                std::fs::remove_file(&p)?;
            }
        }
    }
    Ok(())
}

/// The Python trainer's settings (JSON) for a config at `batch` environments per seed.
/// `dist`: this process of a several-host run.
fn trainer_config(cfg: &TrainConfig, batch: u32, seeds: u32, dist: Option<&Distributed>) -> String {
    let f = &cfg.finetune;
    let mut c = json!({"env": cfg.env, "robot": cfg.robot, "mover": cfg.mover, "batch": batch, "unroll": cfg.run.unroll,
        "seeds": seeds, "seed": cfg.run.seed, "devices": cfg.run.devices, "backend": cfg.run.backend, "train_patterns": ["line", "sine", "circle"],
        "augment": [f.max_delay, f.max_hold, f.max_repeat], "scripted_share": cfg.run.scripted_share,
        "pool_share": cfg.run.pool_share, "finetune_env": f.env});
    if let Some(d) = dist {
        c["distributed"] = json!({"coordinator": d.coordinator, "processes": d.processes, "process_id": d.process_id});
    }
    c.to_string()
}

/// One process of a several-host run (`--coordinator`, `--processes`, `--process-id`).
#[derive(Clone, Debug, PartialEq)]
pub struct Distributed {
    pub coordinator: String,
    pub processes: u32,
    pub process_id: u32,
}

impl Distributed {
    /// From the three flags: all or none, a process id below the count.
    pub fn from_flags(
        coordinator: Option<&str>,
        processes: Option<u32>,
        process_id: Option<u32>,
    ) -> Result<Option<Self>> {
        match (coordinator, processes, process_id) {
            (None, None, None) => Ok(None),
            (Some(c), Some(n), Some(i)) => {
                if n < 1 || i >= n {
                    bail!("--process-id {i} must be below --processes {n}");
                }
                if !c.contains(':') {
                    bail!("--coordinator {c:?} must be HOST:PORT (process 0's host)");
                }
                Ok(if n == 1 { None } else { Some(Self { coordinator: c.to_string(), processes: n, process_id: i }) })
            }
            _ => bail!("a run of several processes needs all of --coordinator, --processes and --process-id"),
        }
    }

    /// Where this process keeps its files: process 0 the run folder itself, each other process
    /// its own `processK/` inside it (the same files, since every process makes the same
    /// decisions; with a run folder on a shared filesystem only process 0's are read by people).
    pub fn dir(&self, out: &Path) -> PathBuf {
        if self.process_id == 0 {
            out.to_path_buf()
        } else {
            out.join(format!("process{}", self.process_id))
        }
    }
}

/// Summary of a finished (or stopped) run, printed and kept as `summary.json`.
#[derive(Debug, Serialize)]
pub struct TrainSummary {
    pub out: String,
    pub finished: bool,
    pub phase: Phase,
    pub env_steps: u64,
    pub wall_s: f64,
    pub device: String,
    pub selected: Vec<Selected>,
    pub final_success_rate: Vec<f64>,
    pub kept: Vec<Kept>,
    pub pool_sizes: Vec<usize>,
    pub rollbacks: u32,
}

/// `--branch FROM`: writes the new run folder `dir` as a copy of FROM's committed run (its last
/// checkpoint, pools, candidates and metrics; not its policies or summary) with `cfg` as its
/// config, after checking that `cfg` changes only keys FROM has not read yet. Returns the changed
/// keys. FROM should be stopped (e.g. by `--stop-after selection`): a running FROM may replace its
/// checkpoint while it is copied, which the copy detects.
fn branch(from: &Path, dir: &Path, cfg: &TrainConfig, sources: &Sources) -> Result<Vec<String>> {
    let st: RunState =
        load_json(&from.join("state.json")).with_context(|| format!("{}: no run to branch from", from.display()))?;
    if st.phase == Phase::Done {
        bail!("{} has finished; branch from a run stopped before its end (--stop-after selection)", from.display());
    }
    if dir.join("state.json").exists() {
        bail!("{} already holds a run; choose another --out for the branch", dir.display());
    }
    let (old, _) = TrainConfig::load(&from.join("config.toml")).map_err(anyhow::Error::msg)?;
    let changed = old.changed_keys(cfg);
    if let Some(p) = TrainConfig::branch_problems(&changed, from).first() {
        bail!("{}", sources.describe(p));
    }
    // a finetuning under way has read its keys already
    if st.phase == Phase::Finetune && st.iteration > 0 && !changed.is_empty() {
        bail!(
            "{} has finetuned {} iterations already; branch from a run stopped at the finetuning's start \
             (--stop-after selection)",
            from.display(),
            st.iteration
        );
    }
    copy_tree(from, dir, &["config.toml", "state.json", "summary.json", "policies"])?;
    if !dir.join("checkpoints").join(&st.checkpoint).is_dir() {
        bail!(
            "{}'s checkpoint {} changed while it was copied; stop that run and branch again",
            from.display(),
            st.checkpoint
        );
    }
    write_atomic(&dir.join("config.toml"), toml::to_string(cfg).context("serialising the config")?.as_bytes())?;
    save_json(&dir.join("state.json"), &st)?; // the state read first, whose files were copied after it
    Ok(changed)
}

/// Copies the files under `from` into `to`, leaving out the top-level entries named in `skip`.
fn copy_tree(from: &Path, to: &Path, skip: &[&str]) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    for e in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let e = e?;
        if skip.iter().any(|s| e.file_name() == *s) {
            continue;
        }
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type()?.is_dir() {
            copy_tree(&src, &dst, &[])?;
        } else {
            std::fs::copy(&src, &dst).with_context(|| format!("copying {}", src.display()))?;
        }
    }
    Ok(())
}

pub fn train(py: Python<'_>, a: &TrainArgs) -> Result<TrainSummary> {
    let dist = Distributed::from_flags(a.coordinator.as_deref(), a.processes, a.process_id)?;
    let dir = match &dist {
        Some(d) => d.dir(&a.out),
        None => a.out.clone(),
    };
    let saved = dir.join("config.toml");
    // --seeds/--population fold into a new run's config; a resume reads the folded config back
    let fold = |cfg: &mut TrainConfig| {
        if let Some(n) = a.population {
            cfg.run.seeds = n;
            cfg.run.population = true;
        }
        if let Some(n) = a.seeds {
            cfg.run.seeds = n;
            cfg.run.population = false;
        }
    };
    if a.branch.is_some() && (a.resume || dist.is_some()) {
        bail!("--branch starts a new run folder from another: without --resume, on one host");
    }
    let mut branched = None;
    let (cfg, sources) = if let Some(from) = &a.branch {
        let c = a.config.as_ref().context("--branch needs the branch's --config")?;
        let (mut cfg, sources) = load_config(py, c)?;
        fold(&mut cfg);
        branched = Some(branch(from, &dir, &cfg, &sources)?);
        (cfg, sources)
    } else if a.resume {
        if !dir.join("state.json").exists() {
            bail!("{}: nothing to resume (no state.json)", dir.display());
        }
        let (old, sources) = load_config(py, &saved)?;
        // the same config file (and flags) as the run's start may be repeated: compared as configs,
        // since the run folder keeps the effective config without the file's comments and layout
        if let Some(c) = &a.config {
            let (mut new, new_sources) = load_config(py, c)?;
            fold(&mut new);
            if toml::to_string(&new)? != toml::to_string(&old)? {
                // name the first differing key, where the given file sets it
                let what = match new.changed_keys(&old).first() {
                    Some(k) => new_sources.describe(&Problem::at(k, format!("differs from {}", saved.display()))),
                    None => format!("{} differs from {}", c.display(), saved.display()),
                };
                bail!("--resume with a config that differs from the run's: {what}; omit --config to continue");
            }
        }
        (old, sources)
    } else {
        let c = a.config.as_ref().context("--config is required for a new run")?;
        if dir.join("state.json").exists() {
            bail!("{} already holds a run; pass --resume to continue it or choose another --out", dir.display());
        }
        let (mut cfg, sources) = load_config(py, c)?;
        fold(&mut cfg);
        (cfg, sources)
    };
    // --seeds / --population folded in may be out of range
    if let Some(p) = cfg.problems().first() {
        bail!("{}", sources.describe(p));
    }
    // the effective config (with --seeds/--population folded in) is what a resume reads
    let effective = toml::to_string(&cfg).context("serialising the config")?;
    let resume = a.resume || branched.is_some();
    if !resume {
        write_atomic(&saved, effective.as_bytes())?;
    }
    let seeds = cfg.run.seeds as usize;
    let t = PyTrainer::new(py, &trainer_config(&cfg, cfg.run.batch, cfg.run.seeds, dist.as_ref()))?;
    let n_pools = if cfg.run.population { 1 } else { seeds };
    let st = if resume {
        let st: RunState = load_json(&dir.join("state.json"))?;
        if st.version != STATE_VERSION {
            bail!("{}: state version {} (this build reads {STATE_VERSION})", dir.display(), st.version);
        }
        check_physics(st.physics.as_deref(), &t.info.physics, &saved)?;
        st
    } else {
        RunState {
            version: STATE_VERSION,
            phase: Phase::Train,
            iteration: 0,
            env_steps: 0,
            wall_s: 0.0,
            pools: (0..n_pools).map(|_| Pool::new(cfg.pool.capacity, cfg.pool.eviction)).collect(),
            candidates: Vec::new(),
            selected: Vec::new(),
            opponents: vec![None; seeds],
            checkpoint: String::new(),
            rollbacks: 0,
            final_success_rate: Vec::new(),
            kept: Vec::new(),
            physics: Some(t.info.physics.clone()),
        }
    };
    let wall_at_start = st.wall_s;
    let quiet = a.quiet || dist.as_ref().is_some_and(|d| d.process_id > 0); // one progress display
    let mut run = Run {
        cfg,
        dir: dir.clone(),
        t,
        st,
        seeds,
        started: Instant::now(),
        wall_at_start,
        last_ckpt: Instant::now(),
        quiet,
        selection_ids: (0..SELECTION_OBJECTS).collect(),
    };
    if resume {
        run.restore()?;
        run.truncate_metrics()?;
        if let (Some(from), Some(changed)) = (&a.branch, &branched) {
            let st = &run.st;
            run.append_metrics(&json!({"event": "branch", "from": from.display().to_string(), "changed": changed,
                "phase": st.phase, "iteration": st.iteration, "env_steps": st.env_steps}))?;
        }
        run.log(
            None,
            &format!(
                "resumed {} at {:?} iteration {} ({} env steps)",
                dir.display(),
                run.st.phase,
                run.st.iteration,
                run.st.env_steps
            ),
        );
    } else {
        run.checkpoint()?; // the initial state: what a rollback before the first checkpoint returns to
    }
    let deadline = a.max_minutes.map(|m| Instant::now() + std::time::Duration::from_secs_f64(m * 60.0));
    let finished = loop {
        match run.st.phase {
            Phase::Train => {
                if !run.iterate_phase(Phase::Train, deadline)? {
                    break false;
                }
                run.st.phase = Phase::Selection;
                run.st.iteration = 0;
                // the training phase's pool opponents (`run.pool_share`) are not finetuning's
                run.st.opponents = vec![None; run.seeds];
                run.checkpoint()?;
                if a.stop_after == Some(StopAfter::Train) {
                    break false;
                }
            }
            Phase::Selection => {
                if !run.select(deadline)? {
                    break false;
                }
                run.load_selected()?;
                let ft = run.cfg.schedule.finetune_env_steps > 0;
                run.st.phase = if ft { Phase::Finetune } else { Phase::Done };
                run.st.iteration = 0;
                if !ft {
                    run.write_policies()?;
                }
                run.checkpoint()?;
                if ft && a.stop_after == Some(StopAfter::Selection) {
                    break false;
                }
            }
            Phase::Finetune => {
                if !run.iterate_phase(Phase::Finetune, deadline)? {
                    break false;
                }
                run.st.phase = Phase::Done;
                if run.cfg.finetune.keep_better {
                    run.keep_better()?;
                }
                run.write_policies()?;
                run.checkpoint()?;
            }
            Phase::Done => break true,
        }
    };
    let summary = TrainSummary {
        out: dir.display().to_string(),
        finished,
        phase: run.st.phase,
        env_steps: run.st.env_steps,
        wall_s: run.wall(),
        device: run.t.info.device.clone(),
        selected: run.st.selected.clone(),
        final_success_rate: run.st.final_success_rate.clone(),
        kept: run.st.kept.clone(),
        pool_sizes: run.st.pools.iter().map(Pool::len).collect(),
        rollbacks: run.st.rollbacks,
    };
    save_json(&dir.join("summary.json"), &summary)?;
    Ok(summary)
}

/// `grasparl pool list RUN`: the committed pools of a run.
pub fn pool_list(run: &Path) -> Result<String> {
    let st: RunState = load_json(&run.join("state.json"))?;
    let mut out = String::new();
    for (g, p) in st.pools.iter().enumerate() {
        out += &format!("pool {g}: {} of {} members (eviction {:?})\n", p.len(), p.capacity, p.eviction);
        out += &format!(
            "  {:>5} {:>12} {:>9} {:>5} {:>8} {:>7}  file\n",
            "id", "env_steps", "iteration", "seed", "win_rate", "games"
        );
        for m in &p.members {
            out += &format!(
                "  {:>5} {:>12} {:>9} {:>5} {:>8.3} {:>7}  {}\n",
                m.id, m.env_steps, m.iteration, m.seed, m.win_rate, m.games, m.file
            );
        }
    }
    Ok(out)
}

/// One row of `grasparl bench train`.
#[derive(Debug, Serialize)]
pub struct TrainBench {
    pub device: String,
    pub backend: crate::train_config::Physics,
    pub mode: Mode,
    pub seeds: u32,
    pub batch: u32,
    pub unroll: u32,
    pub iterations: u64,
    pub compile_s: f64,
    pub seconds_per_iteration: f64,
    /// All seeds' environment steps per second, learning included (median iteration).
    pub env_steps_per_s: f64,
}

/// Times whole training iterations (both agents' rollout and updates) of a config's first
/// phase at each batch size; the first iteration (compilation) is timed apart.
pub fn bench_train(
    py: Python<'_>,
    config: &Path,
    batches: &[u32],
    backends: &[crate::train_config::Physics],
    iterations: u64,
    seeds: Option<u32>,
) -> Result<Vec<TrainBench>> {
    let (mut cfg, _) = load_config(py, config)?;
    let batches = if batches.is_empty() { vec![cfg.run.batch] } else { batches.to_vec() };
    let backends = if backends.is_empty() { vec![cfg.run.backend] } else { backends.to_vec() };
    let seeds = seeds.unwrap_or(cfg.run.seeds);
    let phase = if cfg.run.mode == Mode::Adversarial { "adversarial" } else { "scripted" };
    let mut rows = Vec::new();
    for (backend, b) in backends.iter().flat_map(|k| batches.iter().map(move |b| (*k, *b))) {
        cfg.run.backend = backend;
        let t = PyTrainer::new(py, &trainer_config(&cfg, b, seeds, None))?;
        t.start(phase, 0)?;
        let lr = (cfg.schedule.learning_rate, cfg.schedule.mover_lr());
        let g = (cfg.schedule.gamma_start, cfg.schedule.mover_gamma);
        let t0 = Instant::now();
        t.iterate(0, 0, g, lr)?;
        let compile_s = t0.elapsed().as_secs_f64();
        let mut secs: Vec<f64> = Vec::new();
        for it in 1..=iterations {
            let t1 = Instant::now();
            t.iterate(it, 0, g, lr)?;
            secs.push(t1.elapsed().as_secs_f64());
        }
        secs.sort_by(f64::total_cmp);
        let med = secs[secs.len() / 2];
        rows.push(TrainBench {
            device: t.info.device.clone(),
            backend,
            mode: cfg.run.mode,
            seeds,
            batch: b,
            unroll: cfg.run.unroll,
            iterations,
            compile_s,
            seconds_per_iteration: med,
            env_steps_per_s: t.info.env_steps_per_iteration as f64 / med,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draw_seed_zero_keeps_the_old_draws_and_others_draw_anew() {
        // the formula of runs before pool.draw_seed, so their branches and resumes draw the same
        let old = |it: u64, i: usize| splitmix(7 ^ (it << 8) ^ i as u64);
        let pool = {
            let mut p = crate::pool::Pool::new(40, crate::pool::Eviction::Oldest);
            for k in 0..40 {
                p.add(k, k, 0, 0.5);
            }
            p
        };
        let seq = |ds: u64| -> Vec<usize> {
            (0..60)
                .map(|k| pool.sample(crate::pool::Sampling::Uniform, 8.0, 1.0, draw_hash(7, k * 5, 1, 0, ds)).unwrap())
                .collect()
        };
        assert!((0..60).all(|k| draw_hash(7, k * 5, 1, 0, 0) == old(k * 5, 1)));
        let (a, b, c) = (seq(0), seq(1), seq(2));
        let same = |x: &[usize], y: &[usize]| x.iter().zip(y).filter(|(p, q)| p == q).count();
        // 60 uniform draws of 40 members: about 1.5 agree by chance
        assert!(same(&a, &b) < 10 && same(&b, &c) < 10 && same(&a, &c) < 10, "{a:?} {b:?} {c:?}");
        assert_eq!(seq(1), b, "a draw seed draws the same sequence every time");
    }

    #[test]
    fn a_resumed_run_keeps_the_physics_it_started_on() {
        let cfg = Path::new("runs/x/config.toml");
        let (now, was) = ("substeps=10 solver_iterations=4", "substeps=10 solver_iterations=6");
        check_physics(Some(now), now, cfg).unwrap();
        // states from before session 39 recorded none
        check_physics(None, now, cfg).unwrap();
        let e = check_physics(Some(was), now, cfg).unwrap_err().to_string();
        assert!(e.contains(was) && e.contains(now) && e.contains("runs/x/config.toml") && e.contains("[env]"), "{e}");
    }

    #[test]
    fn several_host_flags_come_together_and_give_each_process_its_folder() {
        assert_eq!(Distributed::from_flags(None, None, None).unwrap(), None);
        // one process is a plain run
        assert_eq!(Distributed::from_flags(Some("h:1"), Some(1), Some(0)).unwrap(), None);
        let d = Distributed::from_flags(Some("h:1234"), Some(2), Some(1)).unwrap().unwrap();
        assert_eq!(d.dir(Path::new("runs/x")), Path::new("runs/x/process1"));
        let d0 = Distributed { process_id: 0, ..d.clone() };
        assert_eq!(d0.dir(Path::new("runs/x")), Path::new("runs/x"));
        for (c, n, i, msg) in [
            (Some("h:1"), Some(2), Some(2), "below --processes"),
            (Some("h"), Some(2), Some(0), "HOST:PORT"),
            (None, Some(2), Some(0), "all of"),
        ] {
            let e = Distributed::from_flags(c, n, i).unwrap_err().to_string();
            assert!(e.contains(msg), "{e}");
        }
    }
}
