//! Binary Lyndon words (aperiodic necklaces) of length `n` and weight `k`, by the
//! Fredricksen-Kessler-Maiorana recursion, split into independent chunks by prefix.
//!
//! Only aperiodic words matter: a word of period `d < n` has `a(w^j) = 0` for some
//! `j`, so its circulant is singular. Each rotation class is visited exactly once,
//! through its lexicographically least rotation.

use serde::{Deserialize, Serialize};

/// A subtree of the recursion: the words of weight `k` extending `prefix`
/// (positions `1..=prefix.len()`), with the FKM period `p` of the prefix.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
pub struct Chunk {
    /// Target weight.
    pub k: usize,
    /// Prefix bits.
    pub prefix: Vec<u8>,
    /// FKM period of the prefix.
    pub p: usize,
}

/// Visitor called for every step of the recursion.
pub trait Visitor {
    /// Position `t` (1-based) was set to 1 (`ones` ones now placed, counting it). There is no
    /// undo: a visitor keeps its state per number of ones, so a later push overwrites it.
    fn push_one(&mut self, t: usize, ones: usize);
    /// A complete Lyndon word `a[1..=n]` of the target weight.
    fn leaf(&mut self, a: &[u8]);
}

/// All chunks of weight `k` cut at depth `depth` (a prefix shorter than `depth`
/// only when `n` is smaller), in lexicographic order.
pub fn chunks(n: usize, k: usize, depth: usize) -> Vec<Chunk> {
    let depth = depth.min(n);
    let mut out = Vec::new();
    let mut a = vec![0u8; n + 1];
    cut(n, k, depth, 1, 1, 0, &mut a, &mut out);
    out
}

#[allow(clippy::too_many_arguments)]
fn cut(n: usize, k: usize, depth: usize, t: usize, p: usize, ones: usize, a: &mut [u8], out: &mut Vec<Chunk>) {
    if t > depth {
        out.push(Chunk {
            k,
            prefix: a[1..=depth].to_vec(),
            p,
        });
        return;
    }
    let prev = a[t - p];
    let o = ones + prev as usize;
    if o <= k && o + (n - t) >= k {
        a[t] = prev;
        cut(n, k, depth, t + 1, p, o, a, out);
    }
    if prev == 0 && ones < k && ones + 1 + (n - t) >= k {
        a[t] = 1;
        cut(n, k, depth, t + 1, t, ones + 1, a, out);
    }
    a[t] = 0;
}

/// Visit every Lyndon word of length `n` in the chunk.
pub fn walk_chunk<V: Visitor>(n: usize, chunk: &Chunk, v: &mut V) {
    let mut a = vec![0u8; n + 1];
    let mut ones = 0;
    for (i, &b) in chunk.prefix.iter().enumerate() {
        a[i + 1] = b;
        if b == 1 {
            ones += 1;
            v.push_one(i + 1, ones);
        }
    }
    rec(n, chunk.k, chunk.prefix.len() + 1, chunk.p, ones, &mut a, v);
}

fn rec<V: Visitor>(n: usize, k: usize, t: usize, p: usize, ones: usize, a: &mut [u8], v: &mut V) {
    if t > n {
        if p == n && ones == k {
            v.leaf(&a[1..=n]);
        }
        return;
    }
    let prev = a[t - p];
    // Branch 1: copy a[t - p] (period p continues).
    let o = ones + prev as usize;
    if o <= k && o + (n - t) >= k {
        a[t] = prev;
        if prev == 1 {
            v.push_one(t, o);
        }
        rec(n, k, t + 1, p, o, a, v);
    }
    // Branch 2: a[t] = 1 > a[t - p] = 0 (new period t).
    if prev == 0 && ones < k && ones + 1 + (n - t) >= k {
        a[t] = 1;
        v.push_one(t, ones + 1);
        rec(n, k, t + 1, t, ones + 1, a, v);
    }
    a[t] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Collect(Vec<Vec<u8>>);
    impl Visitor for Collect {
        fn push_one(&mut self, _: usize, _: usize) {}
        fn leaf(&mut self, a: &[u8]) {
            self.0.push(a.to_vec());
        }
    }

    fn is_lyndon(w: &[u8]) -> bool {
        (1..w.len()).all(|s| {
            let r: Vec<u8> = w[s..].iter().chain(&w[..s]).copied().collect();
            w < r.as_slice()
        })
    }

    #[test]
    fn chunks_cover_exactly_the_lyndon_words() {
        for n in 2..=14 {
            for k in 1..n {
                let mut got = Collect(Vec::new());
                for depth in [1usize, 3, n] {
                    got.0.clear();
                    for c in chunks(n, k, depth) {
                        walk_chunk(n, &c, &mut got);
                    }
                    let mut expect: Vec<Vec<u8>> = (0u32..1 << n)
                        .map(|x| (0..n).map(|i| (x >> (n - 1 - i) & 1) as u8).collect::<Vec<u8>>())
                        .filter(|w| w.iter().filter(|&&b| b == 1).count() == k && is_lyndon(w))
                        .collect();
                    expect.sort();
                    let mut g = got.0.clone();
                    g.sort();
                    assert_eq!(g, expect, "n={n} k={k} depth={depth}");
                }
            }
        }
    }
}
