//! `grasparl eval`: SPEC §6's benchmark. Every method × seed × test pattern × speed interval ×
//! object × episode, first episodes of at most `max_steps` steps, batched on the device.
//!
//! Work is split into units (method, seed, pattern); each finished unit is written atomically
//! to `units/`, so an interrupted evaluation resumes where it stopped (`--resume`). All methods
//! meet the same episodes: a unit's reset seed depends on the run seed, the seed index and the
//! pattern only. At the end: `results.csv` (one row per episode), `summary.json` (SR and AEL
//! with 95 % confidence intervals), the figures and `report.html`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use pyo3::Python;
use serde::{Deserialize, Serialize};

use crate::backend::PyBackend;
use crate::baseline::{dgrma_controllers, planning, run, ukf_cp_controllers, BaselinesConfig};
use crate::checkpoint::{load_json, load_map, save_json, write_atomic};

/// Evaluation slots: one object, pattern id and speed interval each.
#[derive(Clone, Debug, Default)]
pub struct Slots {
    pub objects: Vec<usize>,
    pub patterns: Vec<usize>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

impl Slots {
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    pub fn push(&mut self, object: usize, pattern: usize, lo: f64, hi: f64) {
        self.objects.push(object);
        self.patterns.push(pattern);
        self.lo.push(lo);
        self.hi.push(hi);
    }
}

/// How a method acts: a classical controller (Rust) or an RL robot policy (one file per seed).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MethodKind {
    UkfCp,
    Dgrma,
    Policy { files: Vec<PathBuf> },
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Method {
    pub name: String,
    #[serde(flatten)]
    pub kind: MethodKind,
}

/// The file in an evaluation's folder that holds its `Protocol` (its presence marks a run to resume).
pub const PROTOCOL_FILE: &str = "protocol.json";

/// Everything that defines the numbers of an evaluation (`protocol.json` in the run folder).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Protocol {
    pub methods: Vec<Method>,
    pub patterns: Vec<String>,
    /// Speed-ratio intervals (lo, hi]; the ratio is drawn uniformly inside.
    pub intervals: Vec<[f64; 2]>,
    pub objects: Vec<String>,
    pub seeds: u32,
    pub episodes: u32,
    pub seed: u64,
    pub obs: String,
    pub backend: String,
    pub baselines_config: Option<PathBuf>,
    pub cache: PathBuf,
    pub command: String,
    /// `--env` settings of the environment (validated by the backend; none: its defaults).
    #[serde(default, skip_serializing_if = "serde_json::Map::is_empty")]
    pub env: serde_json::Map<String, serde_json::Value>,
}

/// `--env KEY=VALUE` pairs, each VALUE a TOML value (`16`, `true`, `"heading"`, `[0.1, 0.2]`).
pub fn parse_env(pairs: &[String]) -> Result<serde_json::Map<String, serde_json::Value>> {
    let mut out = serde_json::Map::new();
    for pair in pairs {
        let (k, v) = pair.split_once('=').with_context(|| format!("--env {pair:?}: expected KEY=VALUE"))?;
        let k = k.trim();
        if k.is_empty() {
            bail!("--env {pair:?}: empty key");
        }
        let table: toml::Table = toml::from_str(&format!("v = {v}"))
            .with_context(|| format!("--env {pair:?}: {v:?} is not a TOML value"))?;
        let value = serde_json::to_value(&table["v"])?;
        if out.insert(k.to_string(), value).is_some() {
            bail!("--env {k}: given twice");
        }
    }
    Ok(out)
}

/// One episode of `results.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Row {
    pub method: String,
    pub seed: u32,
    pub pattern: String,
    pub speed_lo: f64,
    pub speed_hi: f64,
    pub object: String,
    pub episode: u32,
    pub success: bool,
    pub length: u32,
    pub collided: bool,
    pub fell: bool,
}

/// `--speed-ratios`: `LO:HI` (the intervals of width `step` whose upper ends run from LO to HI,
/// SPEC's ten intervals for 0.1:1.0) or a comma list of upper ends (`0.1,0.3,0.5`).
pub fn parse_intervals(text: &str, step: f64) -> Result<Vec<[f64; 2]>> {
    if !(step > 0.0 && step <= 1.0) {
        bail!("--speed-step must be in (0, 1], got {step}");
    }
    let num = |s: &str| -> Result<f64> {
        let v: f64 = s.trim().parse().with_context(|| format!("--speed-ratios: {s:?} is not a number"))?;
        if !(v > 0.0 && v <= 1.0 + 1e-9) {
            bail!("--speed-ratios: {v} is outside (0, 1]");
        }
        Ok(v)
    };
    let uppers: Vec<f64> = if let Some((a, b)) = text.split_once(':') {
        let (a, b) = (num(a)?, num(b)?);
        if b < a {
            bail!("--speed-ratios {text}: the upper end is below the lower");
        }
        let n = ((b - a) / step + 1e-6).floor() as usize;
        (0..=n).map(|k| a + k as f64 * step).collect()
    } else {
        text.split(',').map(num).collect::<Result<_>>()?
    };
    Ok(uppers.iter().map(|&h| [((h - step) * 1e6).round().max(0.0) / 1e6, (h * 1e6).round() / 1e6]).collect())
}

/// A unit's reset seed: the same for every method, so all meet the same episodes.
fn unit_seed(run_seed: u64, seed: u32, pattern: usize) -> u64 {
    // 31 bits: the Python side makes a JAX key of it
    crate::pool::splitmix(run_seed ^ ((seed as u64) << 32) ^ ((pattern as u64) << 16) ^ 0x6576_616c) & 0x7fff_ffff
}

fn unit_file(dir: &Path, method: &str, seed: u32, pattern: &str) -> PathBuf {
    dir.join("units").join(format!("{method}.seed{seed}.{pattern}.csv"))
}

/// Where and how fast a unit ran (`units/NAME.json` beside its CSV): a resumed evaluation can
/// span several machines, so the report takes devices and throughput from the units, not from
/// the last invocation.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct UnitTiming {
    pub method: String,
    pub device: String,
    pub episodes: usize,
    /// Wall time of the unit's episodes (the first unit of a process includes compilation).
    pub seconds: f64,
    /// What acted (`unit_source`): a unit found in `units/` is reused only if it matches, so a
    /// units folder copied from another evaluation cannot pass off another policy's episodes
    /// (units written before session 22 have none and are trusted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The physics settings it ran on (`BackendInfo::physics`): the protocol records only the
    /// `--env` overrides, so a unit of an earlier default (the solver was 6 / 8 until session 39)
    /// is found here. Units written before session 39 have none and are not reused: the defaults
    /// have changed since (sessions 39 and 40), so their physics is unknown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<String>,
}

/// FNV-1a of a file's bytes: a content fingerprint, stable across Rust versions.
fn fingerprint(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3));
    Ok(format!("{h:016x}"))
}

/// What acts in method `m`'s units of seed `s`: the policy file's content, or the baseline and
/// the content of `--baselines-config` (the built-in defaults: "default").
fn unit_source(m: &Method, s: u32, p: &Protocol) -> Result<String> {
    let config = || p.baselines_config.as_deref().map(fingerprint).transpose().map(|h| h.unwrap_or("default".into()));
    Ok(match &m.kind {
        MethodKind::UkfCp => format!("ukf_cp:{}", config()?),
        MethodKind::Dgrma => format!("dgrma:{}", config()?),
        MethodKind::Policy { files } => format!("policy:{}", fingerprint(policy_file(m, files, s, p.seeds)?)?),
    })
}

/// Seed `s`'s policy file of method `m`.
fn policy_file<'a>(m: &Method, files: &'a [PathBuf], s: u32, seeds: u32) -> Result<&'a PathBuf> {
    files
        .get(s as usize)
        .with_context(|| format!("method {}: {} policy file(s) for {seeds} seeds", m.name, files.len()))
}

/// A unit found on disk must be the one this protocol would run: its rows (method, seed,
/// pattern, episode count) and, where recorded, its source and physics. `Err` says what differs.
fn check_unit(
    file: &Path,
    rows: &[Row],
    timing: Option<&UnitTiming>,
    expect: (&str, u32, &str, usize),
    source: &str,
    physics: &str,
) -> Result<(), String> {
    let (method, seed, pattern, n) = expect;
    if rows.len() != n || rows.iter().any(|r| r.method != method || r.seed != seed || r.pattern != pattern) {
        return Err(format!(
            "{} holds {} episodes of another protocol (this one has {n} of {method}, seed {seed}, {pattern})",
            file.display(),
            rows.len(),
        ));
    }
    if let Some(found) = timing.and_then(|t| t.source.as_deref()).filter(|f| *f != source) {
        return Err(format!("{} was evaluated with another {method} ({found}, now {source})", file.display()));
    }
    match timing.and_then(|t| t.physics.as_deref()) {
        Some(found) if found == physics => Ok(()),
        Some(found) => Err(format!("{} was evaluated on other physics ({found}; now {physics})", file.display())),
        None => Err(format!(
            "{} records no physics (written before session 39; the default physics has changed since, now {physics})",
            file.display()
        )),
    }
}

pub fn write_csv(path: &Path, rows: &[Row]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    Ok(write_atomic(path, &w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))?)?)
}

pub fn read_csv(path: &Path) -> Result<Vec<Row>> {
    let mut r = csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    r.deserialize()
        .enumerate()
        .map(|(i, row)| row.with_context(|| format!("{}: row {}", path.display(), i + 2)))
        .collect()
}

/// What one evaluation produced.
pub struct Outcome {
    pub rows: Vec<Row>,
    pub max_steps: u32,
    /// One per unit that recorded its timing, in protocol order.
    pub timings: Vec<UnitTiming>,
    pub objects: Vec<String>,
}

/// Throughput of one method on one device, over the units that recorded timings.
#[derive(Clone, Debug, PartialEq)]
pub struct Throughput {
    pub method: String,
    pub device: String,
    pub units: usize,
    pub episodes: usize,
    pub seconds: f64,
}

/// Groups unit timings by method and device (first-seen order).
pub fn throughput(timings: &[UnitTiming]) -> Vec<Throughput> {
    let mut out: Vec<Throughput> = Vec::new();
    for t in timings {
        match out.iter_mut().find(|o| o.method == t.method && o.device == t.device) {
            Some(o) => {
                o.units += 1;
                o.episodes += t.episodes;
                o.seconds += t.seconds;
            }
            None => out.push(Throughput {
                method: t.method.clone(),
                device: t.device.clone(),
                units: 1,
                episodes: t.episodes,
                seconds: t.seconds,
            }),
        }
    }
    out
}

/// The devices the units ran on, for titles: `A`, `A + B`, or "device not recorded".
pub fn devices(timings: &[UnitTiming]) -> String {
    let mut names: Vec<&str> = Vec::new();
    for t in timings {
        if !names.contains(&t.device.as_str()) {
            names.push(&t.device);
        }
    }
    if names.is_empty() {
        "device not recorded".into()
    } else {
        names.join(" + ")
    }
}

/// The backend of a protocol with its patterns, objects and baselines config resolved: built
/// before a new run folder is written, so that a bad `--env`, pattern or object leaves none.
pub struct Prepared<'py> {
    b: PyBackend<'py>,
    pats: Vec<usize>,
    names: Vec<String>,
    objs: Vec<usize>,
    cfg: BaselinesConfig,
}

pub fn prepare<'py>(py: Python<'py>, p: &Protocol) -> Result<Prepared<'py>> {
    let b = PyBackend::new(py, &serde_json::json!({"backend": p.backend, "env": p.env}).to_string())?;
    let pats: Vec<usize> = p.patterns.iter().map(|n| b.pattern_id(n)).collect::<Result<_>>()?;
    let names: Vec<String> =
        if p.objects.iter().any(|o| o == "all") { b.info.objects.clone() } else { p.objects.clone() };
    let objs: Vec<usize> = names.iter().map(|n| b.object_id(n)).collect::<Result<_>>()?;
    let cfg = match &p.baselines_config {
        Some(path) => BaselinesConfig::load(path)?,
        None => BaselinesConfig::default(),
    };
    Ok(Prepared { b, pats, names, objs, cfg })
}

/// Runs (or resumes) the evaluation in `dir`; returns every episode's row.
pub fn evaluate(prep: Prepared<'_>, p: &Protocol, dir: &Path, redo_stale: bool, quiet: bool) -> Result<Outcome> {
    let Prepared { b, pats, names, objs, cfg } = prep;
    let mut plan = None;
    let mut rows = Vec::new();
    let mut timings = Vec::new();
    let total = p.methods.len() * p.seeds as usize * p.patterns.len();
    let per_unit = p.intervals.len() * objs.len() * p.episodes as usize;
    let mut done = 0;
    for m in &p.methods {
        for s in 0..p.seeds {
            // one fingerprint per method and seed: its units share the policy file
            let source = unit_source(m, s, p)?;
            for (pi, pat) in p.patterns.iter().enumerate() {
                let file = unit_file(dir, &m.name, s, pat);
                done += 1;
                if file.is_file() {
                    let unit = read_csv(&file)?;
                    // units written before timings were recorded have none
                    let tf = file.with_extension("json");
                    let timing = if tf.is_file() { Some(load_json::<UnitTiming>(&tf)?) } else { None };
                    match check_unit(&file, &unit, timing.as_ref(), (&m.name, s, pat, per_unit), &source, &b.info.physics)
                    {
                        Ok(()) => {
                            rows.extend(unit);
                            timings.extend(timing);
                            continue;
                        }
                        // --redo-stale: the unit is run below and overwritten
                        Err(why) if redo_stale => eprintln!("{why}: evaluating it again (--redo-stale)"),
                        Err(why) => bail!(
                            "{why}: remove {} (and its .json) or pass --redo-stale to evaluate it again, or choose another --out",
                            file.display()
                        ),
                    }
                }
                let mut slots = Slots::default();
                let mut keys = Vec::new();
                for iv in &p.intervals {
                    for (oi, &o) in objs.iter().enumerate() {
                        for e in 0..p.episodes {
                            slots.push(o, pats[pi], iv[0], iv[1]);
                            keys.push((*iv, oi, e));
                        }
                    }
                }
                let t0 = Instant::now();
                let seed = unit_seed(p.seed, s, pats[pi]);
                let ep = match &m.kind {
                    MethodKind::UkfCp => run(&b, ukf_cp_controllers(&b, &cfg, slots.len()), &slots, seed)?,
                    MethodKind::Dgrma => {
                        if plan.is_none() {
                            plan = Some(planning(&b, &cfg.dgrma, &p.cache)?);
                        }
                        let pl = plan.as_ref().context("planning data")?;
                        run(&b, dgrma_controllers(&b, &cfg, pl, slots.len()), &slots, seed)?
                    }
                    MethodKind::Policy { files } => {
                        let (map, learner, env) = load_policy(policy_file(m, files, s, p.seeds)?)?;
                        b.evaluate_policy(&learner, &map, &env, &slots, seed)?
                    }
                };
                let unit: Vec<Row> = keys
                    .iter()
                    .enumerate()
                    .map(|(i, (iv, oi, e))| Row {
                        method: m.name.clone(),
                        seed: s,
                        pattern: pat.clone(),
                        speed_lo: iv[0],
                        speed_hi: iv[1],
                        object: names[*oi].clone(),
                        episode: *e,
                        success: ep.success[i],
                        length: ep.length[i],
                        collided: ep.collided[i],
                        fell: ep.fell[i],
                    })
                    .collect();
                // the timing first: the CSV marks the unit done, so a finished unit always has both
                let timing = UnitTiming {
                    method: m.name.clone(),
                    device: b.info.device.clone(),
                    episodes: unit.len(),
                    seconds: t0.elapsed().as_secs_f64(),
                    source: Some(source.clone()),
                    physics: Some(b.info.physics.clone()),
                };
                save_json(&file.with_extension("json"), &timing)?;
                write_csv(&file, &unit)?;
                if !quiet {
                    let sr = unit.iter().filter(|r| r.success).count() as f64 / unit.len().max(1) as f64;
                    eprintln!(
                        "[{done}/{total}] {} seed {s} {pat}: {} episodes, SR {sr:.2}, {:.1} s",
                        m.name,
                        unit.len(),
                        timing.seconds
                    );
                }
                timings.push(timing);
                rows.extend(unit);
                if std::env::var("GRASPARL_EVAL_STOP_AFTER").ok().and_then(|v| v.parse::<usize>().ok()) == Some(done) {
                    bail!("stopped after {done} units (GRASPARL_EVAL_STOP_AFTER)");
                }
            }
        }
    }
    Ok(Outcome { rows, max_steps: b.info.max_steps, timings, objects: names })
}

/// A policy file: its parameters, the learner config of its `learner` metadata and its `env`
/// metadata (a JSON object, `{}` when absent), whose action keys say how its actions are read:
/// the backend evaluates each policy with its own (`EnvConfig.with_action_reading`).
pub fn load_policy(path: &Path) -> Result<(crate::checkpoint::TensorMap, String, String)> {
    let map = load_map(path)?;
    let meta = crate::checkpoint::load_metadata(path)?;
    let learner = meta
        .get("learner")
        .cloned()
        .with_context(|| format!("{}: no learner config in the metadata (not a grasparl policy?)", path.display()))?;
    let env = match meta.get("env") {
        Some(env) => {
            serde_json::from_str::<serde_json::Map<String, serde_json::Value>>(env)
                .with_context(|| format!("{}: the `env` metadata is not a JSON object", path.display()))?;
            env.clone()
        }
        None => "{}".to_string(),
    };
    Ok((map, learner, env))
}

/// Wilson score interval of a proportion (95 %).
pub fn wilson(successes: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let (z, n, p) = (1.959_963_984_540_054, n as f64, successes as f64 / n as f64);
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * ((p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt()) / d;
    [(c - h).max(0.0), (c + h).min(1.0)]
}

/// SR and AEL of a group of episodes, with 95 % intervals (Wilson for SR; normal for AEL, a
/// failure counting `max_steps`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Stats {
    pub episodes: usize,
    pub sr: f64,
    pub sr_ci: [f64; 2],
    pub ael: f64,
    pub ael_ci: [f64; 2],
    pub collision_rate: f64,
    pub fall_rate: f64,
}

pub fn stats(rows: &[&Row], max_steps: u32) -> Stats {
    let n = rows.len();
    let k = rows.iter().filter(|r| r.success).count();
    let len: Vec<f64> = rows.iter().map(|r| if r.success { r.length as f64 } else { max_steps as f64 }).collect();
    let nf = n.max(1) as f64;
    let mean = len.iter().sum::<f64>() / nf;
    let var = if n > 1 { len.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1) as f64 } else { 0.0 };
    let h = 1.959_963_984_540_054 * (var / nf).sqrt();
    Stats {
        episodes: n,
        sr: k as f64 / nf,
        sr_ci: wilson(k, n),
        ael: mean,
        ael_ci: [mean - h, mean + h],
        collision_rate: rows.iter().filter(|r| r.collided).count() as f64 / nf,
        fall_rate: rows.iter().filter(|r| r.fell).count() as f64 / nf,
    }
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Cell {
    pub method: String,
    pub pattern: String,
    pub speed: [f64; 2],
    #[serde(flatten)]
    pub stats: Stats,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ObjectCell {
    pub method: String,
    pub object: String,
    #[serde(flatten)]
    pub stats: Stats,
}

/// Where the results are read in two speed bands: the speeds of training (speed ratio up to 0.5,
/// `env.speed_ratio_high`'s default; where issue 3's success criterion is read) and the faster
/// ones above, which no robot trained on.
pub const LOW_SPEED_MAX: f64 = 0.5;

/// One method in one speed band (the intervals ending at or below `LOW_SPEED_MAX`, or the ones
/// above), pooled over seeds and objects: over every pattern (`pattern` None) or one.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct BandCell {
    pub method: String,
    pub pattern: Option<String>,
    /// The band's lowest interval start and highest interval end among its episodes.
    pub speed: [f64; 2],
    #[serde(flatten)]
    pub stats: Stats,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub max_steps: u32,
    /// Per method × pattern × speed interval (episodes pooled over seeds and objects).
    pub cells: Vec<Cell>,
    /// Per method × object (over every pattern and speed).
    pub objects: Vec<ObjectCell>,
    /// Per method over everything.
    pub methods: BTreeMap<String, Stats>,
    /// Per method × speed band, over all patterns and per pattern (summaries written before
    /// the bands existed read as none).
    #[serde(default)]
    pub bands: Vec<BandCell>,
}

/// The speed band of an interval ending at `speed_hi` (an episode's, or a band's own end):
/// 0 up to `LOW_SPEED_MAX`, 1 above.
pub fn speed_band(speed_hi: f64) -> usize {
    usize::from(speed_hi > LOW_SPEED_MAX + 1e-9)
}

fn band_cells(rows: &[Row], max_steps: u32) -> Vec<BandCell> {
    // methods and patterns in first-seen order (as the protocol lists them), all patterns first
    let mut rank: BTreeMap<&str, usize> = BTreeMap::new();
    let mut pattern_rank: BTreeMap<&str, usize> = BTreeMap::new();
    // (method rank, pattern rank (0: all), band) -> (method, pattern, episodes)
    type Group<'a> = (&'a str, Option<&'a str>, Vec<&'a Row>);
    let mut groups: BTreeMap<(usize, usize, usize), Group> = BTreeMap::new();
    for r in rows {
        let n = rank.len();
        let m = *rank.entry(r.method.as_str()).or_insert(n);
        let n = pattern_rank.len() + 1;
        let p = *pattern_rank.entry(r.pattern.as_str()).or_insert(n);
        for (pi, pat) in [(0, None), (p, Some(r.pattern.as_str()))] {
            groups
                .entry((m, pi, speed_band(r.speed_hi)))
                .or_insert_with(|| (r.method.as_str(), pat, Vec::new()))
                .2
                .push(r);
        }
    }
    groups
        .values()
        .map(|(method, pattern, g)| {
            let lo = g.iter().map(|r| r.speed_lo).fold(f64::INFINITY, f64::min);
            let hi = g.iter().map(|r| r.speed_hi).fold(f64::NEG_INFINITY, f64::max);
            BandCell {
                method: (*method).into(),
                pattern: pattern.map(Into::into),
                speed: [lo, hi],
                stats: stats(g, max_steps),
            }
        })
        .collect()
}

pub fn summarize(rows: &[Row], max_steps: u32) -> Summary {
    // first-seen order of methods, patterns, speeds and objects, as the protocol lists them
    let mut order: Vec<(&str, &str, [u64; 2])> = Vec::new();
    let mut groups: BTreeMap<(&str, &str, [u64; 2]), Vec<&Row>> = BTreeMap::new();
    let mut by_obj: Vec<(&str, &str)> = Vec::new();
    let mut obj_groups: BTreeMap<(&str, &str), Vec<&Row>> = BTreeMap::new();
    let mut methods: BTreeMap<String, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        let key = (r.method.as_str(), r.pattern.as_str(), [r.speed_lo.to_bits(), r.speed_hi.to_bits()]);
        let g = groups.entry(key).or_default();
        if g.is_empty() {
            order.push(key);
        }
        g.push(r);
        let ok = (r.method.as_str(), r.object.as_str());
        let g = obj_groups.entry(ok).or_default();
        if g.is_empty() {
            by_obj.push(ok);
        }
        g.push(r);
        methods.entry(r.method.clone()).or_default().push(r);
    }
    Summary {
        max_steps,
        cells: order
            .iter()
            .map(|k| Cell {
                method: k.0.into(),
                pattern: k.1.into(),
                speed: [f64::from_bits(k.2[0]), f64::from_bits(k.2[1])],
                stats: stats(&groups[k], max_steps),
            })
            .collect(),
        objects: by_obj
            .iter()
            .map(|k| ObjectCell { method: k.0.into(), object: k.1.into(), stats: stats(&obj_groups[k], max_steps) })
            .collect(),
        methods: methods.iter().map(|(m, r)| (m.clone(), stats(r, max_steps))).collect(),
        bands: band_cells(rows, max_steps),
    }
}

/// The SR of `method` in speed band `band` (0: up to `LOW_SPEED_MAX`, 1: above) over all
/// patterns, if the summary has episodes there.
pub fn band_sr(s: &Summary, method: &str, band: usize) -> Option<f64> {
    s.bands
        .iter()
        .find(|b| b.method == method && b.pattern.is_none() && speed_band(b.speed[1]) == band)
        .map(|b| b.stats.sr)
}

/// The SR / AEL table of a summary (methods, pooled over patterns and speeds, and SR in the two
/// speed bands), for the terminal.
pub fn table(s: &Summary) -> String {
    let mut out = format!(
        "{:<14} {:>9} {:>8} {:>11} {:>9} {:>9} {:>9}\n",
        "method", "episodes", "SR", "SR 95% CI", "AEL", "SR<=0.5", "SR>0.5"
    );
    let sr = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.3}"));
    for (m, st) in &s.methods {
        out += &format!(
            "{:<14} {:>9} {:>8.3} {:>5.2}-{:<5.2} {:>9.1} {:>9} {:>9}\n",
            m,
            st.episodes,
            st.sr,
            st.sr_ci[0],
            st.sr_ci[1],
            st.ael,
            sr(band_sr(s, m, 0)),
            sr(band_sr(s, m, 1))
        );
    }
    out
}

/// Runs an evaluation to the end (results.csv, summary.json, figures, report.html): a new one with
/// protocol `p` in an empty `dir`, or, with `None`, the interrupted one in `dir`, under the
/// protocol it saved (`--resume`), so the command line need not repeat it.
pub fn eval(py: Python<'_>, p: Option<Protocol>, dir: &Path, redo_stale: bool, quiet: bool) -> Result<(Summary, f64)> {
    let proto_path = dir.join(PROTOCOL_FILE);
    let new = p.is_some();
    let p = match p {
        None => load_json::<Protocol>(&proto_path)
            .with_context(|| format!("resuming the evaluation in {}", dir.display()))?,
        Some(_) if proto_path.is_file() => bail!(
            "{} holds an evaluation already: pass --resume to continue it, or choose another --out",
            dir.display()
        ),
        Some(p) => {
            if p.obs != "state" {
                bail!("--obs {}: only the state mode (ground truth) exists so far; the visual mode is SPEC §7", p.obs);
            }
            p
        }
    };
    let prep = prepare(py, &p)?;
    if new {
        std::fs::create_dir_all(dir.join("units")).with_context(|| format!("creating {}", dir.display()))?;
        save_json(&proto_path, &p)?;
    }
    let t0 = Instant::now();
    let out = evaluate(prep, &p, dir, redo_stale, quiet)?;
    let wall = t0.elapsed().as_secs_f64();
    write_csv(&dir.join("results.csv"), &out.rows)?;
    let summary = summarize(&out.rows, out.max_steps);
    save_json(&dir.join("summary.json"), &summary)?;
    crate::figures::eval_figures(&summary, &p, dir, &devices(&out.timings), out.objects.len())?;
    crate::figures::report(&summary, &p, dir, &out.timings, wall)?;
    Ok((summary, wall))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn env_settings_parse_as_toml_values_and_bad_ones_say_why() {
        let m =
            parse_env(&["max_contacts=16".into(), "mover_action=\"heading\"".into(), "target_z=[-0.1, 0.2]".into()])
                .unwrap();
        assert_eq!(m["max_contacts"], serde_json::json!(16));
        assert_eq!(m["mover_action"], serde_json::json!("heading"));
        assert_eq!(m["target_z"], serde_json::json!([-0.1, 0.2]));
        assert!(parse_env(&[]).unwrap().is_empty());
        for (bad, why) in [("max_contacts", "KEY=VALUE"), ("=3", "empty key"), ("a=heading", "not a TOML value")] {
            let e = parse_env(&[bad.into()]).unwrap_err().to_string();
            assert!(e.contains(why), "{bad}: {e}");
        }
        assert!(parse_env(&["a=1".into(), "a=2".into()]).unwrap_err().to_string().contains("given twice"));
    }

    #[test]
    fn a_policy_carries_its_env_metadata_and_a_broken_one_is_refused() {
        use crate::checkpoint::{save_map, Dtype, Tensor, TensorMap};
        use std::collections::HashMap;
        let dir = std::env::temp_dir().join(format!("grasparl-policy-{}", std::process::id()));
        let mut m = TensorMap::new();
        m.insert("params/w".into(), Tensor::new("w", Dtype::F32, vec![1], 1f32.to_le_bytes().to_vec()).unwrap());
        let meta = |env: Option<&str>| {
            let mut h = HashMap::from([("learner".to_string(), "{}".to_string())]);
            if let Some(e) = env {
                h.insert("env".to_string(), e.to_string());
            }
            h
        };
        let wide = dir.join("wide.safetensors");
        save_map(&wide, &m, &meta(Some(r#"{"reward":"ogar","target_yaw":3.14}"#))).unwrap();
        let (_, learner, env) = load_policy(&wide).unwrap();
        assert_eq!((learner.as_str(), env.as_str()), ("{}", r#"{"reward":"ogar","target_yaw":3.14}"#));
        let bare = dir.join("bare.safetensors");
        save_map(&bare, &m, &meta(None)).unwrap();
        assert_eq!(load_policy(&bare).unwrap().2, "{}");
        let bad = dir.join("bad.safetensors");
        save_map(&bad, &m, &meta(Some("[1, 2]"))).unwrap();
        let err = format!("{:#}", load_policy(&bad).unwrap_err());
        assert!(err.contains("bad.safetensors") && err.contains("not a JSON object"), "{err}");
        std::fs::remove_dir_all(dir).ok();
    }

    fn row(method: &str, pattern: &str, hi: f64, object: &str, success: bool, length: u32) -> Row {
        Row {
            method: method.into(),
            seed: 0,
            pattern: pattern.into(),
            speed_lo: hi - 0.1,
            speed_hi: hi,
            object: object.into(),
            episode: 0,
            success,
            length,
            collided: !success,
            fell: false,
        }
    }

    #[test]
    fn throughput_groups_unit_timings_by_method_and_device() {
        let t = |m: &str, d: &str, e: usize, s: f64| UnitTiming {
            method: m.into(),
            device: d.into(),
            episodes: e,
            seconds: s,
            source: None,
            physics: None,
        };
        let ts = [t("a", "H100", 100, 2.0), t("b", "H100", 50, 1.0), t("a", "H100", 100, 3.0), t("a", "H200", 10, 1.0)];
        let g = throughput(&ts);
        assert_eq!(g.len(), 3);
        assert_eq!((g[0].method.as_str(), g[0].device.as_str(), g[0].units, g[0].episodes), ("a", "H100", 2, 200));
        assert!((g[0].seconds - 5.0).abs() < 1e-12);
        assert_eq!((g[2].device.as_str(), g[2].episodes), ("H200", 10));
        assert_eq!(devices(&ts), "H100 + H200");
        assert_eq!(devices(&[]), "device not recorded");
    }

    #[test]
    fn a_reused_unit_must_match_the_protocol_and_its_source() {
        let f = Path::new("units/m.seed0.arc.csv");
        let rows: Vec<Row> =
            (0..4).map(|i| Row { episode: i, ..row("m", "arc", 0.5, "sugar_box", i % 2 == 0, 9) }).collect();
        let timing = |src: Option<&str>, physics: Option<&str>| UnitTiming {
            method: "m".into(),
            device: "cpu".into(),
            episodes: 4,
            seconds: 1.0,
            source: src.map(String::from),
            physics: physics.map(String::from),
        };
        let (now, old) = ("solver 4/6", "solver 6/8");
        let ok = timing(Some("policy:01"), Some(now));
        check_unit(f, &rows, Some(&ok), ("m", 0, "arc", 4), "policy:01", now).unwrap();
        // a unit from before sources were recorded (session 22) is trusted as to what acted
        check_unit(f, &rows, Some(&timing(None, Some(now))), ("m", 0, "arc", 4), "policy:01", now).unwrap();
        // ... but not one from before physics was recorded (session 39): the defaults changed since
        for t in [None, Some(timing(None, None)), Some(timing(Some("policy:01"), None))] {
            let err = check_unit(f, &rows, t.as_ref(), ("m", 0, "arc", 4), "policy:01", now).unwrap_err();
            assert!(err.contains("records no physics") && err.contains(now), "{err}");
        }
        let err = check_unit(f, &rows, Some(&ok), ("m", 0, "arc", 4), "policy:02", now).unwrap_err();
        assert!(err.contains("another m") && err.contains("policy:01"), "{err}");
        // the same policy on another default physics
        let err =
            check_unit(f, &rows, Some(&timing(Some("policy:01"), Some(old))), ("m", 0, "arc", 4), "policy:01", now)
                .unwrap_err();
        assert!(err.contains("other physics") && err.contains(old) && err.contains(now), "{err}");
        for expect in [("m", 0, "arc", 8), ("m", 1, "arc", 4), ("m", 0, "oval", 4), ("n", 0, "arc", 4)] {
            let err = check_unit(f, &rows, Some(&ok), expect, "policy:01", now).unwrap_err();
            assert!(err.contains("another protocol"), "{err}");
        }
        let dir = std::env::temp_dir().join(format!("grasparl_fp_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a"), dir.join("b"));
        std::fs::write(&a, b"robot").unwrap();
        std::fs::write(&b, b"robot!").unwrap();
        assert_eq!(fingerprint(&a).unwrap(), fingerprint(&a).unwrap());
        assert_ne!(fingerprint(&a).unwrap(), fingerprint(&b).unwrap());
        // FNV-1a's published value for the empty input
        std::fs::write(&b, b"").unwrap();
        assert_eq!(fingerprint(&b).unwrap(), "cbf29ce484222325");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn intervals_of_the_protocol() {
        let iv = parse_intervals("0.1:1.0", 0.1).unwrap();
        assert_eq!(iv.len(), 10);
        assert_eq!(iv[0], [0.0, 0.1]);
        assert_eq!(iv[9], [0.9, 1.0]);
        assert_eq!(parse_intervals("0.2,0.5", 0.1).unwrap(), vec![[0.1, 0.2], [0.4, 0.5]]);
        assert!(parse_intervals("0.5:0.2", 0.1).is_err());
        assert!(parse_intervals("1.5", 0.1).is_err());
        assert!(parse_intervals("x", 0.1).is_err());
    }

    #[test]
    fn wilson_interval_matches_hand_values() {
        // 8 of 10: centre (0.8 + 1.92/10) / 1.384 = 0.7167, half-width 0.2159
        let [lo, hi] = wilson(8, 10);
        assert!((lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3, "{lo} {hi}");
        assert_eq!(wilson(0, 0), [0.0, 1.0]);
        let [lo, hi] = wilson(0, 20);
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 1e-3);
    }

    #[test]
    fn summary_from_a_constructed_results_csv() {
        let rows = vec![
            row("a", "arc", 0.1, "cube", true, 100),
            row("a", "arc", 0.1, "can", true, 200),
            row("a", "arc", 0.1, "cube", false, 300),
            row("a", "arc", 0.1, "can", false, 120),
            row("a", "oval", 0.2, "cube", true, 50),
            row("b", "arc", 0.1, "cube", false, 10),
        ];
        let dir = std::env::temp_dir().join(format!("grasparl_eval_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.csv");
        write_csv(&path, &rows).unwrap();
        let back = read_csv(&path).unwrap();
        assert_eq!(back, rows);
        let s = summarize(&back, 300);
        assert_eq!(s.cells.len(), 3);
        let c = &s.cells[0];
        assert_eq!((c.method.as_str(), c.pattern.as_str(), c.speed), ("a", "arc", [0.0, 0.1]));
        // SR 2/4; AEL (100 + 200 + 300 + 300) / 4 = 225 (failures count 300, whatever they lasted)
        assert_eq!(c.stats.episodes, 4);
        assert!((c.stats.sr - 0.5).abs() < 1e-12 && (c.stats.ael - 225.0).abs() < 1e-12);
        // sample sd of [100, 200, 300, 300] = 95.74; half-width 1.96 × 95.74 / 2 = 93.83
        assert!((c.stats.ael_ci[1] - 225.0 - 93.83).abs() < 0.01, "{:?}", c.stats.ael_ci);
        assert!((c.stats.collision_rate - 0.5).abs() < 1e-12);
        assert_eq!(s.cells[1].stats.sr, 1.0);
        assert_eq!(s.cells[2].stats.ael, 300.0);
        // per object: a/cube has 3 episodes, 2 successes
        let cube = s.objects.iter().find(|o| o.method == "a" && o.object == "cube").unwrap();
        assert_eq!(cube.stats.episodes, 3);
        assert!((cube.stats.sr - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.methods["a"].episodes, 5);
        assert!((s.methods["a"].sr - 0.6).abs() < 1e-12);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn speed_bands_split_at_half_the_speed_bound() {
        let rows = vec![
            row("a", "arc", 0.1, "cube", true, 100),
            row("a", "arc", 0.5, "cube", false, 300),
            row("a", "oval", 0.5, "cube", true, 50),
            row("a", "arc", 0.6, "cube", true, 80),
            row("a", "oval", 1.0, "cube", false, 300),
            row("a", "oval", 1.0, "can", false, 300),
            row("b", "arc", 0.1, "cube", false, 10),
        ];
        let s = summarize(&rows, 300);
        let find = |m: &str, p: Option<&str>, b: usize| {
            s.bands
                .iter()
                .find(|c| c.method == m && c.pattern.as_deref() == p && speed_band(c.speed[1]) == b)
                .unwrap_or_else(|| panic!("no band {m} {p:?} {b}"))
        };
        // a, up to 0.5: 2 of 3 over both patterns (the interval ending at 0.5 is in the low band)
        let low = find("a", None, 0);
        assert_eq!((low.stats.episodes, low.speed), (3, [0.0, 0.5]));
        assert!((low.stats.sr - 2.0 / 3.0).abs() < 1e-12);
        // a, above 0.5: 1 of 3; per pattern arc 1 of 1, oval 0 of 2
        let high = find("a", None, 1);
        assert_eq!(high.stats.episodes, 3);
        assert!((high.speed[0] - 0.5).abs() < 1e-9 && high.speed[1] == 1.0, "{:?}", high.speed);
        assert!((high.stats.sr - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(find("a", Some("arc"), 1).stats.sr, 1.0);
        assert_eq!(find("a", Some("oval"), 1).stats.episodes, 2);
        assert_eq!(find("a", Some("oval"), 0).stats.sr, 1.0);
        // b has no fast episodes: no band above, a dash in the terminal table
        assert!(s.bands.iter().all(|c| c.method != "b" || c.speed[1] <= LOW_SPEED_MAX));
        assert_eq!(s.bands.len(), 6 + 2);
        assert_eq!((band_sr(&s, "b", 0), band_sr(&s, "b", 1)), (Some(0.0), None));
        // order: methods as first seen, then all patterns before each pattern, low band first
        assert_eq!((s.bands[0].method.as_str(), s.bands[0].pattern.as_deref()), ("a", None));
        assert_eq!(s.bands[2].pattern.as_deref(), Some("arc"));
        let t = table(&s);
        assert!(t.lines().nth(1).unwrap().ends_with("0.667     0.333"), "{t}");
        assert!(t.lines().nth(2).unwrap().ends_with("0.000         -"), "{t}");
        // a summary written before the bands existed still reads
        let mut v = serde_json::to_value(&s).unwrap();
        v.as_object_mut().unwrap().remove("bands");
        let old: Summary = serde_json::from_value(v).unwrap();
        assert!(old.bands.is_empty());
    }

    #[test]
    fn bad_csv_rows_name_the_line() {
        let dir = std::env::temp_dir().join(format!("grasparl_eval_bad_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.csv");
        std::fs::write(
            &path,
            "method,seed,pattern,speed_lo,speed_hi,object,episode,success,length,collided,fell\n\
             a,0,arc,0,0.1,cube,0,true,10,false,false\na,0,arc,0,0.1,cube,1,maybe,10,false,false\n",
        )
        .unwrap();
        let e = read_csv(&path).unwrap_err();
        assert!(format!("{e:#}").contains("row 3"), "{e:#}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
