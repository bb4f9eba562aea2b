//! 0/1 masks (1D sequences or 2D arrays): reading them from the command line,
//! text/CSV files and NumPy `.npy` files, and the exact report of
//! `umbra mask check`.

pub mod npy;
pub mod parse;
pub mod report;

pub use parse::{parse_seq, parse_text};
pub use report::{check_mask, MaskReport};

/// Largest number of cells accepted (a 2D mask of 4096 x 4096); beyond it the
/// exact correlation would not finish in reasonable time.
pub const MAX_CELLS: usize = 1 << 24;

/// A 0/1 mask, row-major; a 1D mask has one row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mask {
    /// Number of rows (1 for a sequence).
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Cells, each 0 or 1.
    pub cells: Vec<u8>,
}

impl Mask {
    /// Whether the mask is a single row.
    pub fn is_1d(&self) -> bool {
        self.rows == 1
    }

    /// Build a checked mask from raw values.
    pub fn new(rows: usize, cols: usize, cells: Vec<u8>) -> Result<Mask, MaskError> {
        if rows == 0 || cols == 0 || cells.is_empty() {
            return Err(MaskError::Empty);
        }
        if rows.checked_mul(cols) != Some(cells.len()) {
            return Err(MaskError::Shape(format!(
                "{} cells do not fill a {rows} x {cols} array",
                cells.len()
            )));
        }
        if cells.len() > MAX_CELLS {
            return Err(MaskError::TooLarge { cells: cells.len() });
        }
        if let Some(pos) = cells.iter().position(|&c| c > 1) {
            return Err(MaskError::NonBinary {
                position: pos,
                value: cells[pos].to_string(),
            });
        }
        if rows * cols < 2 {
            return Err(MaskError::TooSmall);
        }
        Ok(Mask { rows, cols, cells })
    }
}

/// Errors reading or checking a mask.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MaskError {
    /// No cells at all.
    Empty,
    /// Only one cell: nothing to correlate.
    TooSmall,
    /// Rows of different lengths.
    Ragged {
        /// The line (1-based).
        line: usize,
        /// Cells of the first row.
        expected: usize,
        /// Cells of this row.
        found: usize,
    },
    /// A cell that is not 0 or 1 (position in row-major order, or a line:column text).
    NonBinary {
        /// Row-major position.
        position: usize,
        /// The value found.
        value: String,
    },
    /// A token that could not be read.
    BadToken {
        /// The line (1-based).
        line: usize,
        /// The token.
        token: String,
    },
    /// Inconsistent shape.
    Shape(String),
    /// More cells than [`MAX_CELLS`].
    TooLarge {
        /// Cells found.
        cells: usize,
    },
    /// A malformed `.npy` file.
    Npy(String),
    /// The file could not be read.
    Io(String),
}

impl std::fmt::Display for MaskError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Empty => write!(f, "the mask is empty: give at least two cells of 0 or 1"),
            Self::TooSmall => write!(f, "the mask has one cell: a mask needs at least two cells"),
            Self::Ragged { line, expected, found } => write!(
                f,
                "ragged rows: line {line} has {found} cells but earlier rows have {expected}; every row must have the same length"
            ),
            Self::NonBinary { position, value } => {
                write!(f, "cell {position} is {value}: only 0 and 1 are accepted (or 0.0 and 1.0, true and false)")
            }
            Self::BadToken { line, token } => {
                write!(f, "line {line}: cannot read {token:?} as a cell; cells are 0 or 1 separated by spaces, commas or nothing")
            }
            Self::Shape(s) => write!(f, "bad shape: {s}"),
            Self::TooLarge { cells } => {
                write!(f, "the mask has {cells} cells; at most {MAX_CELLS} (4096 x 4096) are accepted")
            }
            Self::Npy(s) => write!(f, "malformed .npy file: {s}"),
            Self::Io(s) => write!(f, "cannot read the mask: {s}"),
        }
    }
}

impl std::error::Error for MaskError {}
