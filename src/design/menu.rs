//! Menus of spectrally flat masks (thesis 3.4, 3.5).

use crate::families::{Family, ALL_FAMILIES};
use crate::info::mi::mi_circulant;
use crate::info::model::Model;
use crate::info::InfoError;
use serde::Serialize;

/// A flat sequence of length `m` resampled to length `n` by nearest-cell stretching,
/// `a_j = s[floor(j m / n)]` for `j = 0..n`. The thesis does not say how it resamples its menu;
/// this is the rule used throughout umbra (exact: no interpolation, the result stays 0/1).
pub fn stretch(s: &[u8], n: usize) -> Vec<f64> {
    let m = s.len();
    (0..n).map(|j| s[j * m / n] as f64).collect()
}

/// Every balanced stretching of `s` (length `m`) to length `n = q m + r`: each cell of `s`
/// covers `q` or `q + 1` pixels, `r` of them `q + 1`, in every one of the `C(m, r)` choices
/// (capped at `limit` choices, in lexicographic order). Floor stretching is one of them.
pub fn balanced_stretches(s: &[u8], n: usize, limit: usize) -> Vec<Vec<f64>> {
    let m = s.len();
    let (q, r) = (n / m, n % m);
    let mut out = vec![];
    let mut pick: Vec<usize> = (0..r).collect();
    loop {
        let mut a = Vec::with_capacity(n);
        for (c, &v) in s.iter().enumerate() {
            let w = q + pick.contains(&c) as usize;
            a.extend(std::iter::repeat_n(v as f64, w));
        }
        out.push(a);
        if out.len() >= limit {
            break;
        }
        // Next r-combination of 0..m.
        let mut i = r;
        while i > 0 && pick[i - 1] == m - r + i - 1 {
            i -= 1;
        }
        if i == 0 {
            break;
        }
        pick[i - 1] += 1;
        for k in i..r {
            pick[k] = pick[k - 1] + 1;
        }
    }
    out
}

/// One menu entry: a flat mask of length `scale` (its effective pixel count), stretched to `n`.
#[derive(Debug, Clone, Serialize)]
pub struct MenuEntry {
    /// The length of the flat sequence before stretching (1 for the open aperture).
    pub scale: usize,
    /// Where it comes from (`open` or a family name).
    pub source: String,
    /// Transmissivity `k / v` of the flat sequence.
    pub p: f64,
    /// The mask of length `n`.
    #[serde(skip)]
    pub mask: Vec<f64>,
}

/// The thesis' menu at `n = 2^K - 1` (3.5): the open aperture (scale 1) and the Singer masks at
/// every scale `2^k - 1 <= n`, stretched to `n`.
pub fn singer_menu(n: usize) -> Result<Vec<MenuEntry>, crate::families::ConditionError> {
    singer_menu_to(n, n)
}

/// The open aperture and the Singer masks at every scale `2^k - 1 <= top`, stretched to `n`.
pub fn singer_menu_to(top: usize, n: usize) -> Result<Vec<MenuEntry>, crate::families::ConditionError> {
    let mut out = vec![open_entry(n)];
    let mut m = 3;
    while m <= top {
        let c = Family::Singer.construct(m as u64)?;
        out.push(entry(&c.seq, m, Family::Singer.name(), n));
        m = 2 * m + 1;
    }
    Ok(out)
}

/// The general menu at any `n >= 2`: the open aperture and, for every scale `m <= n` at which
/// some family near transmissivity 1/2 exists, one flat mask of length `m` stretched to `n`
/// (the first family of [`ALL_FAMILIES`] admissible at `m`).
pub fn half_menu(n: usize) -> Vec<MenuEntry> {
    let mut out = vec![open_entry(n)];
    for m in 3..=n {
        if let Some(f) = ALL_FAMILIES
            .iter()
            .find(|f| near_half(**f) && f.admissible(m as u64).is_ok())
        {
            if let Ok(c) = f.construct(m as u64) {
                out.push(entry(&c.seq, m, f.name(), n));
            }
        }
    }
    out
}

/// Families whose weight is about half the length.
fn near_half(f: Family) -> bool {
    !matches!(
        f,
        Family::ChowlaQuartic | Family::LehmerQuarticZero | Family::LehmerOctic | Family::LehmerOcticZero
    )
}

/// The flat mask closest to length `n` (the largest admissible length `m <= n`, stretched to
/// `n`) among families whose transmissivity is nearest `p`. Returns the entry and, when the
/// nearest available transmissivity differs from `p` by more than 0.05, a note saying what was
/// substituted. `None` if no family exists below `n`.
pub fn flat_near(p: f64, n: usize) -> Option<(MenuEntry, Option<String>)> {
    let mut best: Option<(f64, usize, Family)> = None;
    for &f in &ALL_FAMILIES {
        let lens = f.admissible_below(n as u64 + 1);
        if let Some(&m) = lens.last() {
            let (v, k, _) = f.claimed_parameters(m);
            let q = k as f64 / v as f64;
            let key = ((q - p).abs(), usize::MAX - m as usize);
            if best.is_none_or(|b| key < ((b.0 - p).abs(), usize::MAX - b.1)) {
                best = Some((q, m as usize, f));
            }
        }
    }
    let (q, m, f) = best?;
    let c = f.construct(m as u64).ok()?;
    let e = entry(&c.seq, m, f.name(), n);
    let note = ((q - p).abs() > 0.05).then(|| {
        format!(
            "no flat family has transmissivity near {p:.3} at length <= {n}; substituted {} at m = {m} (p = {q:.3})",
            f.name()
        )
    });
    Some((e, note))
}

/// The index of the menu entry with the largest thesis-convention MI under `model`, and that MI
/// in bits. Ties keep the earlier (smaller-scale) entry. Exact (FFT per entry).
pub fn best_entry(menu: &[MenuEntry], model: &Model) -> Result<(usize, f64), InfoError> {
    let mut best = (0usize, f64::NEG_INFINITY);
    for (i, e) in menu.iter().enumerate() {
        let v = mi_circulant(&e.mask, model)?.mi_bits;
        if v > best.1 {
            best = (i, v);
        }
    }
    Ok(best)
}

/// The scale of the best menu entry ([`best_entry`]): the thesis' effective pixel count (3.4).
pub fn winning_scale(menu: &[MenuEntry], model: &Model) -> Result<usize, InfoError> {
    Ok(menu.get(best_entry(menu, model)?.0).map_or(1, |e| e.scale))
}

/// The effective pixel map of Fig 3-6: [`winning_scale`] of `menu` at every `(theta, beta)`
/// under [`super::design_model`] with `J = 0`; rows follow `thetas`, columns `betas`.
///
/// `model` builds the conditions at `(theta, beta)`: the caller states the normalisation,
/// prior conventions and noise (the figure uses [`super::design_model`] with `J = 0`).
pub fn effective_pixel_map(
    menu: &[MenuEntry],
    thetas: &[f64],
    betas: &[f64],
    model: &dyn Fn(f64, f64) -> Result<crate::info::model::Model, InfoError>,
) -> Result<Vec<Vec<usize>>, InfoError> {
    thetas
        .iter()
        .map(|&t| betas.iter().map(|&b| winning_scale(menu, &model(t, b)?)).collect())
        .collect()
}

fn open_entry(n: usize) -> MenuEntry {
    MenuEntry {
        scale: 1,
        source: "open".into(),
        p: 1.0,
        mask: vec![1.0; n],
    }
}

fn entry(seq: &[u8], m: usize, source: &str, n: usize) -> MenuEntry {
    MenuEntry {
        scale: m,
        source: source.into(),
        p: seq.iter().map(|&x| x as f64).sum::<f64>() / m as f64,
        mask: stretch(seq, n),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretch_is_identity_at_its_own_length_and_keeps_weight_fraction() {
        let s = [1u8, 1, 1, 0, 1, 0, 0];
        assert_eq!(stretch(&s, 7), s.iter().map(|&x| x as f64).collect::<Vec<_>>());
        let t = stretch(&s, 21);
        assert_eq!(t.iter().sum::<f64>(), 12.0);
    }

    #[test]
    fn menus_have_the_expected_scales() {
        let m = singer_menu(15).unwrap();
        assert_eq!(m.iter().map(|e| e.scale).collect::<Vec<_>>(), vec![1, 3, 7, 15]);
        let h = half_menu(31);
        assert!(h.iter().any(|e| e.scale == 31) && h.iter().any(|e| e.scale == 19));
        let (e, note) = flat_near(0.25, 101).unwrap();
        assert!((e.p - 0.25).abs() < 0.05 && note.is_none(), "{e:?}");
        let (_, note) = flat_near(0.02, 50).unwrap();
        let v = balanced_stretches(&[1, 1, 1, 0, 1, 0, 0], 15, 100);
        assert_eq!(v.len(), 7);
        assert!(v.iter().all(|a| a.len() == 15 && a.iter().sum::<f64>() >= 8.0));
        assert!(note.unwrap().contains("substituted"));
    }
}
