//! Pieces of the online variant (thesis 4.5.16) whose printed form can be checked: the
//! uniformity term `f_unif`, the replacement rule with its growth constants, and the occluder
//! recovery function `g(C)` (threshold at the mean, optionally keep the largest chunk).
//!
//! The printed rule replaces the current candidate `C_old`, `t` frames old, when
//! `f(C_new) < f(C_old) k1 G(t)`, with `k1 = 0.8`, `k2 = 0.997` and the text's remark that a new
//! occluder is then chosen "approximately every 75 frames". The OCR shows `G(t) = e^(k2 t)`;
//! [`Growth`] declares it and the reading `G(t) = k2^(-t)` that the remark implies.

use super::model::Image;
use serde::{Deserialize, Serialize};

/// Readings of the uniformity term `f_unif(c)` of the fraction `c` of open cells in `g(C)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Uniformity {
    /// As printed: `c ln c - (1 - c) ln(1 - c)`.
    Printed,
    /// As the research code computes it: `-c ln c - (1 - c) ln c = -ln c`.
    ResearchCode,
    /// The negative binary entropy `c ln c + (1 - c) ln(1 - c)`: lowest at `c = 1/2`, rising to 0
    /// at both ends, which is what "a penalty for all-on or all-off" describes.
    NegativeEntropy,
}

/// `f_unif(c)` under a reading (`0 < c < 1`; the ends are the limits, `-ln c` is `+inf` at 0).
pub fn uniformity(c: f64, reading: Uniformity) -> f64 {
    let xlx = |x: f64| if x == 0.0 { 0.0 } else { x * x.ln() };
    match reading {
        Uniformity::Printed => xlx(c) - xlx(1.0 - c),
        Uniformity::ResearchCode => -c.ln(),
        Uniformity::NegativeEntropy => xlx(c) + xlx(1.0 - c),
    }
}

/// Readings of the replacement rule's growth `G(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Growth {
    /// `G(t) = e^(k2 t)`, as the OCR shows it.
    Printed,
    /// `G(t) = k2^(-t)`: the old penalty grows by `1 / k2` per frame.
    Reciprocal,
}

/// `G(t)`.
pub fn growth(t: f64, k2: f64, reading: Growth) -> f64 {
    match reading {
        Growth::Printed => (k2 * t).exp(),
        Growth::Reciprocal => k2.powf(-t),
    }
}

/// The first age `t` (frames, up to `limit`) at which a new candidate with the same score
/// `f > 0` as the old one replaces it, `k1 G(t) > 1`; `None` if it never does by `limit`.
pub fn replacement_age(k1: f64, k2: f64, reading: Growth, limit: usize) -> Option<usize> {
    (0..=limit).find(|&t| k1 * growth(t as f64, k2, reading) > 1.0)
}

/// `g(C)`: 1 where `C > mean(C)`, else 0; with `largest_chunk`, every 0 cell outside the largest
/// 4-connected region of 0 cells is set to 1 (4.5.16, "only the largest contiguous chunk of 0's
/// is kept").
pub fn occluder_from_frame(c: &Image, largest_chunk: bool) -> Image {
    let mut g = super::estimate::threshold_at_mean(c);
    if largest_chunk {
        let label = zero_chunks(&g);
        let mut sizes = std::collections::HashMap::new();
        for &l in label.iter().flatten() {
            *sizes.entry(l).or_insert(0usize) += 1;
        }
        if let Some((&keep, _)) = sizes.iter().max_by_key(|(l, s)| (**s, std::cmp::Reverse(**l))) {
            for (v, l) in g.data.iter_mut().zip(&label) {
                if l.is_some_and(|l| l != keep) {
                    *v = 1.0;
                }
            }
        }
    }
    g
}

/// A label per cell: the 4-connected region of 0 cells it belongs to (`None` for 1 cells).
fn zero_chunks(g: &Image) -> Vec<Option<usize>> {
    let (h, w) = (g.rows, g.cols);
    let mut label = vec![None; h * w];
    let mut next = 0;
    for start in 0..h * w {
        if g.data[start] != 0.0 || label[start].is_some() {
            continue;
        }
        let mut stack = vec![start];
        label[start] = Some(next);
        while let Some(p) = stack.pop() {
            let (r, c) = (p / w, p % w);
            let mut push = |q: usize| {
                if g.data[q] == 0.0 && label[q].is_none() {
                    label[q] = Some(next);
                    stack.push(q);
                }
            };
            if r > 0 {
                push(p - w);
            }
            if r + 1 < h {
                push(p + w);
            }
            if c > 0 {
                push(p - 1);
            }
            if c + 1 < w {
                push(p + 1);
            }
        }
        next += 1;
    }
    label
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readings_of_the_uniformity_term_have_their_stated_shapes() {
        // Negative entropy: 0 at the ends, -ln 2 at 1/2.
        assert!((uniformity(0.5, Uniformity::NegativeEntropy) + std::f64::consts::LN_2).abs() < 1e-15);
        assert_eq!(uniformity(1.0, Uniformity::NegativeEntropy), 0.0);
        // Printed: odd about 1/2, so zero there and at both ends.
        for c in [0.1, 0.3] {
            let (a, b) = (
                uniformity(c, Uniformity::Printed),
                uniformity(1.0 - c, Uniformity::Printed),
            );
            assert!((a + b).abs() < 1e-15);
        }
        assert!((uniformity(0.25, Uniformity::ResearchCode) - 4f64.ln()).abs() < 1e-15);
    }

    #[test]
    fn replacement_ages_by_hand() {
        // 0.8 / 0.997^t > 1 first at t = 75 (ln 1.25 / -ln 0.997 = 74.27).
        assert_eq!(replacement_age(0.8, 0.997, Growth::Reciprocal, 1000), Some(75));
        // 0.8 e^(0.997 t) > 1 at t = 1.
        assert_eq!(replacement_age(0.8, 0.997, Growth::Printed, 1000), Some(1));
    }

    #[test]
    fn only_the_largest_chunk_of_zeros_is_kept() {
        let c = Image::new(
            3,
            5,
            vec![
                0.0, 0.0, 9.0, 0.0, 9.0, 0.0, 9.0, 9.0, 9.0, 9.0, 9.0, 9.0, 0.0, 9.0, 9.0,
            ],
        )
        .unwrap();
        let g = occluder_from_frame(&c, true);
        assert_eq!(
            g.data,
            vec![0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
        );
    }
}
