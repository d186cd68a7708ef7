//! The model pool of mover policies (SPEC §2): snapshots taken during the adversarial phase,
//! opponents sampled from it during finetuning.
//!
//! Bounded: when full, a new member evicts the oldest (`oldest`) or the one the robot beats most
//! easily (`weakest`, lowest win rate). Sampling is `uniform`, `recency` (weight halves every
//! `half_life` members back) or `win_rate` (weight (win rate + 0.05) ^ `win_rate_power`; a
//! member's win rate is the one it entered with, against the training phase's robot of the time,
//! until the finetuning plays it, then its record there). Each member keeps its metadata (env
//! step, seed, iteration, win rate, games); the pool's index is a JSON file next to the members'
//! safetensors files.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Eviction {
    Oldest,
    Weakest,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    Uniform,
    Recency,
    WinRate,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Member {
    pub id: u64,
    /// File name inside the pool folder.
    pub file: String,
    /// Total environment steps of the run when the snapshot was taken.
    pub env_steps: u64,
    pub iteration: u64,
    /// The training seed whose mover this is.
    pub seed: u32,
    /// Fraction of games this mover won (the robot failed) against the robot it last played.
    pub win_rate: f64,
    /// Episodes that went into `win_rate`.
    pub games: u64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
pub struct Pool {
    pub capacity: usize,
    pub eviction: Eviction,
    pub members: Vec<Member>,
    pub next_id: u64,
}

/// Deterministic sampling without a dependency: SplitMix64 seeded per draw.
pub fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn unit(seed: u64) -> f64 {
    (splitmix(seed) >> 11) as f64 / (1u64 << 53) as f64
}

impl Pool {
    pub fn new(capacity: usize, eviction: Eviction) -> Self {
        Pool { capacity: capacity.max(1), eviction, members: Vec::new(), next_id: 0 }
    }

    pub fn len(&self) -> usize {
        self.members.len()
    }

    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Adds a member (its file is named by the id); returns the new member and the evicted one.
    pub fn add(&mut self, env_steps: u64, iteration: u64, seed: u32, win_rate: f64) -> (Member, Option<Member>) {
        let id = self.next_id;
        self.next_id += 1;
        let mut evicted = None;
        if self.members.len() >= self.capacity {
            let idx = match self.eviction {
                Eviction::Oldest => 0,
                Eviction::Weakest => {
                    // never the newest member: it has not been played yet
                    let n = self.members.len().saturating_sub(1).max(1);
                    (0..n)
                        .min_by(|&a, &b| self.members[a].win_rate.total_cmp(&self.members[b].win_rate).then(a.cmp(&b)))
                        .unwrap_or(0)
                }
            };
            evicted = Some(self.members.remove(idx));
        }
        let m =
            Member { id, file: format!("mover_{id:05}.safetensors"), env_steps, iteration, seed, win_rate, games: 0 };
        self.members.push(m.clone());
        (m, evicted)
    }

    /// Sampling weights of the members, in order (they sum to 1). The 0.05 keeps a mover that has
    /// not won yet in play; a power above 1 sharpens the weights where every mover wins rarely
    /// (prioritised fictitious self-play's "hard" weighting).
    pub fn weights(&self, sampling: Sampling, half_life: f64, win_rate_power: f64) -> Vec<f64> {
        let n = self.members.len();
        let w: Vec<f64> = match sampling {
            Sampling::Uniform => vec![1.0; n],
            Sampling::Recency => (0..n).map(|i| 0.5f64.powf((n - 1 - i) as f64 / half_life.max(1e-9))).collect(),
            Sampling::WinRate => {
                self.members.iter().map(|m| (m.win_rate.clamp(0.0, 1.0) + 0.05).powf(win_rate_power)).collect()
            }
        };
        let s: f64 = w.iter().sum();
        w.into_iter().map(|x| x / s).collect()
    }

    /// Index of a member drawn with `weights`, or None for an empty pool.
    pub fn sample(&self, sampling: Sampling, half_life: f64, win_rate_power: f64, seed: u64) -> Option<usize> {
        if self.members.is_empty() {
            return None;
        }
        let u = unit(seed);
        let mut acc = 0.0;
        let w = self.weights(sampling, half_life, win_rate_power);
        for (i, x) in w.iter().enumerate() {
            acc += x;
            if u < acc {
                return Some(i);
            }
        }
        Some(w.len() - 1)
    }

    /// Records `games` episodes against member `id` of which the robot won `robot_wins`
    /// (a running average over all games played).
    pub fn record(&mut self, id: u64, games: u64, robot_wins: f64) {
        if let Some(m) = self.members.iter_mut().find(|m| m.id == id) {
            if games == 0 {
                return;
            }
            let won = games as f64 - robot_wins;
            m.win_rate = (m.win_rate * m.games as f64 + won) / (m.games + games) as f64;
            m.games += games;
        }
    }

    pub fn path(dir: &Path, m: &Member) -> PathBuf {
        dir.join(&m.file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_with_oldest_eviction() {
        let mut p = Pool::new(3, Eviction::Oldest);
        for i in 0..5 {
            let (m, ev) = p.add(i * 100, i, 0, 0.5);
            assert_eq!(m.id, i);
            assert_eq!(ev.map(|e| e.id), if i >= 3 { Some(i - 3) } else { None });
        }
        assert_eq!(p.members.iter().map(|m| m.id).collect::<Vec<_>>(), vec![2, 3, 4]);
    }

    #[test]
    fn weakest_eviction_spares_the_newest() {
        let mut p = Pool::new(3, Eviction::Weakest);
        p.add(0, 0, 0, 0.9);
        p.add(1, 1, 0, 0.1);
        p.add(2, 2, 0, 0.0);
        let (_, ev) = p.add(3, 3, 0, 0.5);
        // member 2 has the lowest win rate but is the newest; member 1 goes
        assert_eq!(ev.unwrap().id, 1);
    }

    #[test]
    fn sampling_strategies_weigh_as_documented() {
        let mut p = Pool::new(8, Eviction::Oldest);
        for i in 0..4 {
            p.add(i, i, 0, [0.0, 0.2, 0.9, 0.45][i as usize]);
        }
        let u = p.weights(Sampling::Uniform, 2.0, 1.0);
        assert!(u.iter().all(|w| (w - 0.25).abs() < 1e-12));
        let r = p.weights(Sampling::Recency, 1.0, 1.0);
        assert!((r[3] / r[2] - 2.0).abs() < 1e-9 && (r[2] / r[1] - 2.0).abs() < 1e-9);
        let w = p.weights(Sampling::WinRate, 1.0, 1.0);
        assert!(w[2] > w[3] && w[3] > w[1] && w[1] > w[0] && w[0] > 0.0);
        assert!((w[1] / w[0] - 0.25 / 0.05).abs() < 1e-9);
        // a power sharpens the same order: (0.25 / 0.05)^3
        let h = p.weights(Sampling::WinRate, 1.0, 3.0);
        assert!((h[1] / h[0] - 125.0).abs() < 1e-6 && h[2] > w[2]);
        // empirical frequencies follow the weights
        let mut counts = [0usize; 4];
        for s in 0..20000 {
            counts[p.sample(Sampling::WinRate, 1.0, 1.0, s).unwrap()] += 1;
        }
        for i in 0..4 {
            assert!((counts[i] as f64 / 20000.0 - w[i]).abs() < 0.02, "{counts:?} vs {w:?}");
        }
        assert_eq!(Pool::new(2, Eviction::Oldest).sample(Sampling::Uniform, 1.0, 1.0, 0), None);
    }

    #[test]
    fn win_rates_average_over_games() {
        let mut p = Pool::new(2, Eviction::Oldest);
        let (m, _) = p.add(0, 0, 0, 0.0);
        p.record(m.id, 10, 7.0); // robot won 7 of 10: the mover won 3
        p.record(m.id, 10, 3.0);
        assert!((p.members[0].win_rate - 0.5).abs() < 1e-12 && p.members[0].games == 20);
    }

    #[test]
    fn pool_index_round_trips_through_json() {
        let mut p = Pool::new(4, Eviction::Weakest);
        p.add(10, 1, 2, 0.25);
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Pool>(&text).unwrap(), p);
    }
}
