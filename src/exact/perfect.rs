//! A census of perfect sequences of roots of unity (thesis 3.22: "the optimal sequence ... is a
//! complex quadratic"): every sequence of `n` entries from the `N`-th roots of unity whose
//! periodic autocorrelation vanishes off the peak (so its circulant attains `|det| = n^(n/2)`,
//! the bound for entries of modulus at most 1), decided exactly ([`super::phase::phase_flatness`]),
//! and grouped into classes under the symmetries that keep `|det|` of the circulant: a cyclic
//! shift, a constant phase, a linear phase `zeta_n^(a k)`, complex conjugation, and a decimation
//! `k -> m k` by a unit `m` of `Z_n`.

use super::phase::{phase_flatness, PhaseFlatness};
use rayon::prelude::*;

/// One class of perfect sequences.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PerfectClass {
    /// The lexicographically least exponent vector of the class.
    pub canonical: Vec<u64>,
    /// Members among the sequences scanned.
    pub members: u64,
    /// Whether the class holds the complex quadratic (Zadoff-Chu) sequence given.
    pub holds_chirp: bool,
    /// Whether the class holds any quadratic `e_k = a k^2 + b k + c (mod N)`.
    pub holds_quadratic: bool,
}

/// The census at one length.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PerfectCensus {
    /// Length `n`.
    pub n: usize,
    /// The alphabet: `N`-th roots of unity.
    pub roots: u64,
    /// Sequences scanned (`N^(n-1)`: the first entry fixed to 1 by the constant phase).
    pub scanned: u64,
    /// Perfect ones among them.
    pub perfect: u64,
    /// Their classes.
    pub classes: Vec<PerfectClass>,
}

/// The largest `N^(n-1)` [`census`] scans.
pub const MAX_SCAN: u64 = 50_000_000;

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The least image of `e` under every symmetry of the class.
fn canonical(e: &[u64], big: u64) -> Vec<u64> {
    let n = e.len() as u64;
    let step = big / n; // zeta_n = zeta_N^step
    let mut best: Option<Vec<u64>> = None;
    for m in (1..n.max(2)).filter(|&m| gcd(m, n) == 1 || n == 1) {
        for conj in [false, true] {
            for s in 0..n {
                for a in 0..n {
                    // d'_k = d_(m k + s) zeta_n^(a k), then conjugated, then the constant phase
                    // chosen to make the first entry 1.
                    let mut v: Vec<u64> = (0..n)
                        .map(|k| {
                            let x = (e[((m * k + s) % n) as usize] + a * k % n * step) % big;
                            if conj {
                                (big - x) % big
                            } else {
                                x
                            }
                        })
                        .collect();
                    let c = v[0];
                    v.iter_mut().for_each(|x| *x = (*x + big - c) % big);
                    if best.as_ref().is_none_or(|b| v < *b) {
                        best = Some(v);
                    }
                }
            }
        }
    }
    best.unwrap_or_default()
}

/// Every perfect sequence of length `n` over the `roots`-th roots of unity (`n` must divide
/// `roots`), with its classes; `chirp` is the exponent vector of the complex quadratic to locate.
pub fn census(n: usize, roots: u64, chirp: &[u64]) -> Result<PerfectCensus, String> {
    if n < 2 || roots % n as u64 != 0 {
        return Err(format!(
            "the census needs n >= 2 dividing the alphabet size; got n = {n}, N = {roots}"
        ));
    }
    let scanned = roots
        .checked_pow(n as u32 - 1)
        .filter(|&s| s <= MAX_SCAN)
        .ok_or_else(|| {
            format!(
                "{roots}^{} sequences is more than the {MAX_SCAN} the census scans",
                n - 1
            )
        })?;
    let perfect: Vec<Vec<u64>> = (0..scanned)
        .into_par_iter()
        .filter_map(|idx| {
            let mut e = vec![0u64; n];
            let mut r = idx;
            for x in e.iter_mut().skip(1) {
                *x = r % roots;
                r /= roots;
            }
            (phase_flatness(&e, roots) == PhaseFlatness::Flat).then_some(e)
        })
        .collect();
    let chirp_class = canonical(chirp, roots);
    // Every perfect quadratic, canonicalised: the classes that hold a quadratic.
    let quadratic: std::collections::BTreeSet<Vec<u64>> = (0..roots * roots)
        .into_par_iter()
        .filter_map(|ab| {
            let (a, b) = (ab / roots, ab % roots);
            let e: Vec<u64> = (0..n as u64).map(|k| (a * (k * k % roots) + b * k) % roots).collect();
            (phase_flatness(&e, roots) == PhaseFlatness::Flat).then(|| canonical(&e, roots))
        })
        .collect();
    let mut classes: Vec<PerfectClass> = vec![];
    for c in perfect.par_iter().map(|e| canonical(e, roots)).collect::<Vec<_>>() {
        match classes.iter_mut().find(|k| k.canonical == c) {
            Some(k) => k.members += 1,
            None => classes.push(PerfectClass {
                holds_chirp: c == chirp_class,
                holds_quadratic: quadratic.contains(&c),
                canonical: c,
                members: 1,
            }),
        }
    }
    classes.sort_by(|a, b| a.canonical.cmp(&b.canonical));
    Ok(PerfectCensus {
        n,
        roots,
        scanned,
        perfect: perfect.len() as u64,
        classes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    // Length 2 over the 4th roots: (1, d) is perfect iff 1 * conj(d) + d * 1 = 0, i.e. d = +-i:
    // 2 sequences, one class (conjugates). The perfect counts at length 4 over the 4th and 8th
    // roots and at 3 over the 6th are from a direct floating-point scan written independently
    // (8, 16 and 6).
    #[test]
    fn small_censuses_by_hand() {
        let c2 = census(2, 4, &[0, 1]).unwrap();
        assert_eq!((c2.scanned, c2.perfect, c2.classes.len()), (4, 2, 1));
        assert!(c2.classes[0].holds_chirp);
        use crate::families::chirp::{chirp_exponents, ChirpRule};
        assert_eq!(census(4, 4, &[0, 1, 0, 3]).unwrap().perfect, 8);
        let c4 = census(4, 8, &chirp_exponents(4, ChirpRule::ByLengthParity)).unwrap();
        assert_eq!(c4.perfect, 16);
        assert_eq!(c4.classes.iter().filter(|c| c.holds_chirp).count(), 1);
        // (1, 1, 1, -1) is perfect and no quadratic: a_k^2 + b k = 0, 0, 0, 4 (mod 8) has no
        // solution (k = 1, 2 force 2a = 0, then k = 3 gives 0, not 4).
        assert!(c4
            .classes
            .iter()
            .any(|c| c.canonical == vec![0, 0, 0, 4] && !c.holds_quadratic));
        assert_eq!(c4.classes.iter().map(|c| c.members).sum::<u64>(), 16);
        assert_eq!(
            census(3, 6, &chirp_exponents(3, ChirpRule::ByLengthParity))
                .unwrap()
                .perfect,
            6
        );
        assert!(census(3, 4, &[0, 0, 0]).is_err());
    }
}
