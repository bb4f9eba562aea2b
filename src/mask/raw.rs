//! Arrays as users save them, before they are read as masks.
//!
//! A file is first read into a [`RawArray`] of `f64` values (NaN allowed), whatever its format:
//! `numpy.savetxt` text (one value per line for a 1D array, `%.18e` floats included), CSV,
//! compact `0`/`1` lines, or `.npy` of any supported dtype. [`interpret`] then decides how the
//! values are a mask, and says so in [`Reading`]:
//!
//! - values all in `{0, 1}` (integers, floats `0.0`/`1.0`, booleans) are the mask as given;
//! - values all in `{-1, +1}` are a `+-1` mask, read as `-1 -> 0` (closed) and `+1 -> 1` (open),
//!   the convention of `docs/conventions.md` (`s = 2a - 1`);
//! - an `n x 1` column or a `1 x n` row is a 1D mask of length `n`;
//! - NaN cells are refused, with their position, unless the caller reads a hexagonal mask,
//!   where NaN marks the cells outside the hexagon (the support).

use super::{Mask, MaskError, MAX_CELLS};

/// A rectangular array of values, row-major, as stored in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct RawArray {
    /// Rows (1 for a 1D array).
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Whether the file stored a 1D array (`.npy` shape `(n,)`, or one text line).
    pub one_dimensional: bool,
    /// Values, row-major; NaN where the file has NaN.
    pub values: Vec<f64>,
}

impl RawArray {
    /// Check the shape and size.
    pub fn new(rows: usize, cols: usize, one_dimensional: bool, values: Vec<f64>) -> Result<Self, MaskError> {
        if rows == 0 || cols == 0 || values.is_empty() {
            return Err(MaskError::Empty);
        }
        if values.len() > MAX_CELLS {
            return Err(MaskError::TooLarge { cells: values.len() });
        }
        if rows.checked_mul(cols) != Some(values.len()) {
            return Err(MaskError::Shape(format!(
                "{} values do not fill a {rows} x {cols} array",
                values.len()
            )));
        }
        Ok(RawArray {
            rows,
            cols,
            one_dimensional,
            values,
        })
    }

    /// `(row, column)` of a row-major position.
    pub fn position(&self, idx: usize) -> (usize, usize) {
        (idx / self.cols, idx % self.cols)
    }
}

/// How the values of a file were read as a mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ValueMapping {
    /// Values in `{0, 1}`: `1` is open.
    ZeroOne,
    /// Values in `{-1, +1}`: `-1 -> 0` (closed), `+1 -> 1` (open).
    PlusMinusOne,
}

impl ValueMapping {
    /// The mapping in words.
    pub fn describe(self) -> &'static str {
        match self {
            Self::ZeroOne => "values 0/1, 1 = open",
            Self::PlusMinusOne => "values -1/+1 read as -1 -> 0 (closed), +1 -> 1 (open)",
        }
    }
}

/// A mask read from a file, with what the reading decided.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// The 0/1 mask (NaN cells, when allowed, are 0 here and `false` in `support`).
    pub mask: Mask,
    /// Which value mapping was applied.
    pub mapping: ValueMapping,
    /// `Some` when NaN cells were allowed: `true` for the cells that belong to the mask.
    pub support: Option<Vec<bool>>,
    /// What else the reading decided, in words (e.g. a column read as a 1D mask).
    pub notes: Vec<String>,
}

/// Options for [`interpret`].
#[derive(Debug, Clone, Copy, Default)]
pub struct ReadOptions {
    /// Accept NaN cells as outside the mask's support (hexagonal masks stored in a rectangle).
    pub allow_nan: bool,
}

fn describe_value(x: f64) -> String {
    // 5e-324 or 1e300 stay short (not hundreds of digits); NaN by name.
    crate::display::num(x)
}

/// Decide how a raw array is a 0/1 mask; see the module documentation for the rules.
pub fn interpret(raw: RawArray, opts: ReadOptions) -> Result<Reading, MaskError> {
    let mut notes = Vec::new();
    let finite: Vec<(usize, f64)> = raw
        .values
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, x)| !x.is_nan())
        .collect();
    if let Some(idx) = raw.values.iter().position(|x| x.is_nan()) {
        if !opts.allow_nan {
            let (r, c) = raw.position(idx);
            return Err(MaskError::NanCell {
                row: r,
                col: c,
                count: raw.values.iter().filter(|x| x.is_nan()).count(),
            });
        }
    }
    if finite.is_empty() {
        return Err(MaskError::Empty);
    }
    let in_01 = finite.iter().all(|&(_, x)| x == 0.0 || x == 1.0);
    let in_pm = finite.iter().all(|&(_, x)| x == -1.0 || x == 1.0);
    let has_minus = finite.iter().any(|&(_, x)| x == -1.0);
    let mapping = if in_01 {
        ValueMapping::ZeroOne
    } else if in_pm && has_minus {
        ValueMapping::PlusMinusOne
    } else {
        // Name the first value that fits neither alphabet.
        let (idx, x) = if finite.iter().any(|&(_, x)| x == 0.0) {
            *finite
                .iter()
                .find(|&&(_, x)| x != 0.0 && x != 1.0)
                .expect("some value is not 0/1")
        } else {
            *finite
                .iter()
                .find(|&&(_, x)| x != -1.0 && x != 1.0)
                .expect("some value is neither 0/1 nor -1/+1")
        };
        let (row, col) = raw.position(idx);
        return Err(MaskError::BadValue {
            row,
            col,
            value: describe_value(x),
        });
    };
    if mapping == ValueMapping::PlusMinusOne {
        notes.push(mapping.describe().to_string());
    }
    let cells: Vec<u8> = raw.values.iter().map(|&x| u8::from(!x.is_nan() && x == 1.0)).collect();
    let support = opts
        .allow_nan
        .then(|| raw.values.iter().map(|x| !x.is_nan()).collect::<Vec<bool>>());
    let (rows, cols) = if raw.cols == 1 && raw.rows > 1 && support.is_none() {
        if !raw.one_dimensional {
            notes.push(format!(
                "a {} x 1 column, read as a 1D mask of length {}",
                raw.rows, raw.rows
            ));
        }
        (1, raw.rows)
    } else {
        (raw.rows, raw.cols)
    };
    let mask = Mask::new(rows, cols, cells)?;
    Ok(Reading {
        mask,
        mapping,
        support,
        notes,
    })
}
