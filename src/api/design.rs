//! Occluder design as the front ends ask for it (`umbra design`, `umbra.design`; thesis 3.4,
//! 3.5, 3.13): a resolution or the user's own mask, 1D or 2D, ranked by the same dispatch.

use super::ApiError;
use crate::design::rank::{rank, Options, Ranking};
use crate::design::rank2d::rank_2d;
use crate::info::model::{Convention, Model};

/// The user's mask: where it came from, its shape and its cells (row-major).
#[derive(Debug, Clone)]
pub struct UserMask {
    /// A name for the reports (a file path, or "the given array").
    pub name: String,
    /// Rows (1 for a sequence).
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Cells, row-major.
    pub cells: Vec<f64>,
}

/// Rank every candidate for `n` pixels, or for the sensor of the user's `mask` (2D when it has
/// more than one row and column, with the mask among the candidates), under `model`, reported
/// in `convention`. Exactly one of `n` and `mask` is given.
pub fn design(
    model: &Model,
    convention: Convention,
    mut opt: Options,
    n: Option<usize>,
    mask: Option<UserMask>,
) -> Result<Ranking, ApiError> {
    let ranked = match (n, mask) {
        (Some(_), Some(_)) => return Err(ApiError::value("n", "give n or mask, not both (a mask sets n)")),
        (None, None) => {
            return Err(ApiError::value(
                "n",
                "give n (the resolution) or mask (your mask, 1D or 2D)",
            ))
        }
        (Some(n), None) => rank(n, model, &opt)?,
        (None, Some(m)) => {
            let two_d = m.rows > 1 && m.cols > 1;
            let (rows, cols, len) = (m.rows, m.cols, m.cells.len());
            opt.user_mask = Some((m.name, m.cells));
            if two_d {
                rank_2d(rows, cols, model, &opt)?
            } else {
                rank(len, model, &opt)?
            }
        }
    };
    Ok(ranked.in_convention(convention))
}
