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

/// The largest resolution [`pixels_of_sensor`] gives.
pub const MAX_SENSOR_PIXELS: f64 = 65536.0;

/// The pixel count of a sensor `width` wide with pixel `pitch` (one length unit):
/// `floor(width / pitch)`, where a ratio within `1e-9` (relative) of an integer is that integer,
/// so that `0.3 / 0.1 = 2.9999999999999996` is 3 pixels. Both must be positive and finite, and
/// the count at most [`MAX_SENSOR_PIXELS`].
pub fn pixels_of_sensor(width: f64, pitch: f64) -> Result<usize, ApiError> {
    if !(width.is_finite() && pitch.is_finite() && width > 0.0 && pitch > 0.0) {
        return Err(ApiError::value(
            "sensor_width",
            format!(
                "sensor width {} and pixel pitch {}: both must be positive and finite",
                crate::display::num(width),
                crate::display::num(pitch)
            ),
        ));
    }
    let x = width / pitch;
    let n = if (x - x.round()).abs() <= 1e-9 * x.max(1.0) {
        x.round()
    } else {
        x.floor()
    };
    if n > MAX_SENSOR_PIXELS {
        return Err(ApiError::value(
            "sensor_width",
            format!(
                "sensor width {} / pixel pitch {} = {} pixels: at most {MAX_SENSOR_PIXELS}",
                crate::display::num(width),
                crate::display::num(pitch),
                crate::display::num(n)
            ),
        ));
    }
    if n < 1.0 {
        return Err(ApiError::value(
            "sensor_width",
            format!(
                "sensor width {} is narrower than one pixel pitch {}",
                crate::display::num(width),
                crate::display::num(pitch)
            ),
        ));
    }
    Ok(n as usize)
}

/// The SVG bar chart of MI per pixel of every candidate of `r` but the lens (which is stated in
/// the title rather than drawn, so that its bar does not flatten the occluders' differences),
/// the recommended one highlighted; `conditions` goes into the title, `x_label` under the bars.
pub fn chart(r: &Ranking, conditions: &str, x_label: &str) -> Result<String, ApiError> {
    use crate::design::rank::Kind;
    let lens = r.candidates.iter().find(|c| c.kind == Kind::Lens);
    let shown: Vec<(usize, &crate::design::rank::Candidate)> = r
        .candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| c.kind != Kind::Lens)
        .collect();
    let bars: Vec<(String, f64)> = shown
        .iter()
        .map(|(i, c)| {
            let mark = if *i == r.recommended { "  (recommended)" } else { "" };
            (format!("{}{mark}", c.name), c.mi_bits_per_pixel.max(0.0))
        })
        .collect();
    let highlight = shown.iter().position(|(i, _)| *i == r.recommended);
    let title = format!(
        "MI per pixel; {conditions}{}",
        lens.map_or(String::new(), |l| format!(
            "; lens {:.3} bits/pixel",
            l.mi_bits_per_pixel
        ))
    );
    Ok(crate::plot::bar_chart(&title, x_label, &bars, highlight)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensor_s_pixel_count_is_the_floor_up_to_round_off() {
        assert_eq!(pixels_of_sensor(0.3, 0.1).unwrap(), 3);
        assert_eq!(pixels_of_sensor(1.0, 0.3).unwrap(), 3);
        assert_eq!(pixels_of_sensor(65536.0, 1.0).unwrap(), 65536);
        for (w, p) in [(65537.0, 1.0), (-1.0, 1.0), (1.0, f64::NAN), (0.5, 1.0)] {
            let e = pixels_of_sensor(w, p).unwrap_err();
            assert_eq!(e.key.as_deref(), Some("sensor_width"), "{e}");
        }
    }
}
