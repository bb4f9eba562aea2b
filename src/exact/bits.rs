//! Bit-packed 0/1 rows with cyclic shifts, the workhorse of the exact
//! correlation code: a periodic correlation costs `O(n^2 / 64)` word operations.

/// A 0/1 row of length `n`, packed 64 cells per word.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BitRow {
    /// Length in cells.
    pub n: usize,
    /// Packed cells, least significant bit first; bits past `n` are zero.
    pub words: Vec<u64>,
}

impl BitRow {
    /// Pack a 0/1 slice (any nonzero byte counts as 1).
    pub fn from_cells(cells: &[u8]) -> Self {
        let n = cells.len();
        let mut words = vec![0u64; n.div_ceil(64)];
        for (i, &c) in cells.iter().enumerate() {
            if c != 0 {
                words[i / 64] |= 1 << (i % 64);
            }
        }
        BitRow { n, words }
    }

    /// Number of ones.
    pub fn weight(&self) -> u64 {
        self.words.iter().map(|w| w.count_ones() as u64).sum()
    }

    /// Cell `i`.
    pub fn get(&self, i: usize) -> bool {
        self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// The row cyclically shifted left by `s`: cell `i` of the result is cell `(i + s) mod n`.
    pub fn rotated(&self, s: usize) -> BitRow {
        let n = self.n;
        let s = if n == 0 { 0 } else { s % n };
        let mut out = BitRow {
            n,
            words: vec![0u64; self.words.len()],
        };
        // Window [s, s + n) of the doubled row, assembled a word at a time.
        for w in 0..out.words.len() {
            let mut word = 0u64;
            let start = w * 64;
            let len = (n - start).min(64);
            let mut filled = 0;
            while filled < len {
                let src = (s + start + filled) % n;
                let take = (64 - src % 64).min(n - src).min(len - filled);
                let chunk = (self.words[src / 64] >> (src % 64)) & mask(take);
                word |= chunk << filled;
                filled += take;
            }
            out.words[w] = word;
        }
        out
    }

    /// Number of positions where both rows are 1.
    pub fn and_count(&self, other: &BitRow) -> u64 {
        self.words
            .iter()
            .zip(&other.words)
            .map(|(a, b)| (a & b).count_ones() as u64)
            .sum()
    }
}

fn mask(bits: usize) -> u64 {
    if bits >= 64 {
        u64::MAX
    } else {
        (1u64 << bits) - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_matches_definition() {
        for n in [1usize, 5, 63, 64, 65, 130, 200] {
            let cells: Vec<u8> = (0..n).map(|i| ((i * 7 + i / 3) % 3 == 0) as u8).collect();
            let row = BitRow::from_cells(&cells);
            for s in [0, 1, 17, 63, 64, n - 1] {
                let r = row.rotated(s);
                for i in 0..n {
                    assert_eq!(r.get(i), cells[(i + s) % n] == 1, "n={n} s={s} i={i}");
                }
            }
        }
    }
}
