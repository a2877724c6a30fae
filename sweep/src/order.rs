//! The continuation order, fixed before anything runs: a forest of chains
//! along one axis, the chain axis. Each line of the grid along it (all other
//! axes fixed) has a root, solved cold; every other point warm-starts from
//! its neighbour one step nearer the root. So a point's seed depends only on
//! the grid, never on which point finished first, and lines are independent
//! (parallel, and whole units of work for `--shard`).
//!
//! The root is the point nearest the base value of the chain axis's name
//! (the configured plan, where a cold start is known to work) when that lies
//! inside the axis's range, else the middle one. Which axis chains is the
//! spec's choice ([`crate::Spec::chain`]).

use crate::error::SweepError;
use crate::grid::Grid;
use serde::{Deserialize, Serialize};

/// `--shard K/N`: the `K`-th (1-based) of `N` deterministic slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which slice, `1 ≤ k ≤ n`.
    pub k: usize,
    /// How many slices.
    pub n: usize,
}

impl Shard {
    /// Parse `K/N`.
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::Shard {
            arg: text.to_string(),
            reason: why.to_string(),
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 2/8"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if k == 0 || k > n {
            return Err(bad(&format!("shard out of range: K must lie in 1..={n}")));
        }
        Ok(Self { k, n })
    }
}

/// Who warm-starts from whom, and how the points fall into units of work.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    /// `pred[k]`: the point whose seed point `k` starts from (`None`: cold root).
    pub pred: Vec<Option<usize>>,
    /// Root position along the chain axis (the same on every line).
    pub root: usize,
    /// Points per chain line (the chain axis's count).
    pub line_len: usize,
    /// Index distance between neighbours along the chain axis (the product
    /// of the counts of the axes after it; row-major points).
    pub stride: usize,
}

impl Schedule {
    /// The schedule of `grid` with chains along axis `chain`; `base` is that
    /// axis's base value, if any.
    pub fn new(grid: &Grid, chain: usize, base: Option<f64>) -> Self {
        let chain = chain.min(grid.axes.len() - 1);
        let axis = &grid.axes[chain];
        let n = axis.count;
        let stride: usize = grid.axes[chain + 1..].iter().map(|a| a.count).product();
        let (lo, hi) = (axis.start.min(axis.stop), axis.start.max(axis.stop));
        let root = match base {
            Some(b) if b >= lo && b <= hi => (0..n)
                .min_by(|&i, &j| {
                    (axis.value(i) - b)
                        .abs()
                        .total_cmp(&(axis.value(j) - b).abs())
                })
                .unwrap_or(0),
            _ => (n - 1) / 2,
        };
        let pred = (0..grid.len())
            .map(|k| {
                let c = (k / stride) % n;
                match c.cmp(&root) {
                    std::cmp::Ordering::Equal => None,
                    std::cmp::Ordering::Greater => Some(k - stride),
                    std::cmp::Ordering::Less => Some(k + stride),
                }
            })
            .collect();
        Self {
            pred,
            root,
            line_len: n,
            stride,
        }
    }

    /// Position of point `k` along the chain axis.
    fn position(&self, k: usize) -> usize {
        (k / self.stride) % self.line_len
    }

    /// The chain line point `k` lies on (`0..len / line_len`).
    fn line(&self, k: usize) -> usize {
        (k / (self.stride * self.line_len)) * self.stride + k % self.stride
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.pred.len()
    }

    /// Whether there are no points (never, for a valid grid).
    pub fn is_empty(&self) -> bool {
        self.pred.is_empty()
    }

    /// The points that warm-start from point `k`.
    pub fn children(&self) -> Vec<Vec<usize>> {
        let mut ch = vec![Vec::new(); self.len()];
        for (k, p) in self.pred.iter().enumerate() {
            if let Some(p) = p {
                ch[*p].push(k);
            }
        }
        ch
    }

    /// Unit of work of point `k` when there are `shards` slices: its chain
    /// line if there are at least as many lines as slices, else its half-line
    /// (the root and the points after it, or the points before it).
    fn unit(&self, k: usize, shards: usize) -> usize {
        let lines = self.len() / self.line_len;
        let line = self.line(k);
        if lines >= shards {
            line
        } else {
            2 * line + usize::from(self.position(k) < self.root)
        }
    }

    /// The points a shard owns (writes rows for), in point order; all points
    /// without a shard. Units go round-robin to the slices.
    pub fn owned(&self, shard: Option<Shard>) -> Vec<usize> {
        match shard {
            None => (0..self.len()).collect(),
            Some(s) => (0..self.len())
                .filter(|&k| self.unit(k, s.n) % s.n == s.k - 1)
                .collect(),
        }
    }

    /// `owned` and every ancestor of it (the seeds it needs), in point order.
    pub fn needed(&self, owned: &[usize]) -> Vec<usize> {
        let mut need = vec![false; self.len()];
        for &k in owned {
            let mut p = Some(k);
            while let Some(q) = p {
                if need[q] {
                    break;
                }
                need[q] = true;
                p = self.pred[q];
            }
        }
        (0..self.len()).filter(|&k| need[k]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Axis;

    fn grid(spec: &[&str]) -> Grid {
        Grid::new(spec.iter().map(|s| Axis::parse(s).unwrap()).collect()).unwrap()
    }

    #[test]
    fn chains_run_from_the_root_outwards() {
        let g = grid(&["a=0:1:2", "b=-0.3:-0.05:6"]);
        // Base -0.1 is nearest column 4 (-0.1).
        let s = Schedule::new(&g, 1, Some(-0.1));
        assert_eq!(s.root, 4);
        assert_eq!(
            &s.pred[..6],
            &[Some(1), Some(2), Some(3), Some(4), None, Some(4)]
        );
        assert_eq!(s.pred[10], None);
        assert_eq!(s.pred[6], Some(7));
        // Outside the range: the middle.
        assert_eq!(Schedule::new(&g, 1, Some(3.0)).root, 2);
        assert_eq!(Schedule::new(&g, 1, None).root, 2);
    }

    #[test]
    fn chains_can_run_along_the_first_axis() {
        // 3 x 4, chains along a (stride 4): root a = 1 (base 1.0).
        let g = grid(&["a=0:2:3", "b=0:1:4"]);
        let s = Schedule::new(&g, 0, Some(1.0));
        assert_eq!((s.root, s.line_len, s.stride), (1, 3, 4));
        for b in 0..4 {
            assert_eq!(s.pred[4 + b], None);
            assert_eq!(s.pred[b], Some(4 + b));
            assert_eq!(s.pred[8 + b], Some(4 + b));
        }
        // Each line (fixed b) is one unit when there are enough slices.
        let own = s.owned(Some(Shard { k: 2, n: 4 }));
        assert_eq!(own, vec![1, 5, 9]);
    }

    #[test]
    fn shards_partition_and_carry_their_ancestors() {
        for (spec, n) in [
            (vec!["a=0:1:3", "b=0:1:5"], 2),
            (vec!["b=0:1:7"], 2),
            (vec!["b=0:1:7"], 3),
            (vec!["a=0:1:4", "b=0:1:3", "c=0:1:2"], 5),
        ] {
            let g = grid(&spec);
            for chain in 0..g.axes.len() {
                let s = Schedule::new(&g, chain, None);
                let mut seen = vec![0; g.len()];
                for k in 1..=n {
                    let own = s.owned(Some(Shard { k, n }));
                    for &p in &own {
                        seen[p] += 1;
                    }
                    let need = s.needed(&own);
                    for &p in &need {
                        if let Some(q) = s.pred[p] {
                            assert!(need.contains(&q), "{spec:?}: {p} needs {q}");
                        }
                    }
                }
                assert!(seen.iter().all(|&c| c == 1), "{spec:?}: {seen:?}");
            }
        }
        // A 1-D sweep in two slices: one half each; the lower half needs the root.
        let s = Schedule::new(&grid(&["b=0:1:7"]), 0, None);
        assert_eq!(s.owned(Some(Shard { k: 1, n: 2 })), vec![3, 4, 5, 6]);
        assert_eq!(
            s.needed(&s.owned(Some(Shard { k: 2, n: 2 }))),
            vec![0, 1, 2, 3]
        );
    }

    #[test]
    fn bad_shards_are_clear_errors() {
        for (t, needle) in [
            ("3/2", "out of range"),
            ("0/2", "out of range"),
            ("1/0", "at least 1"),
            ("2", "K/N"),
            ("a/2", "K is not"),
        ] {
            let e = Shard::parse(t).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains(t), "{t}: {e}");
        }
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { k: 2, n: 4 });
    }
}
