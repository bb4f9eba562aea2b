//! 0/1 masks (1D sequences or 2D arrays): reading them from the command line,
//! text/CSV files and NumPy `.npy` files, and the exact report of
//! `umbra mask check`.

pub mod decoder;
pub mod hex;
pub mod npy;
pub mod parse;
pub mod raw;
pub mod report;
pub mod spectrum;
pub mod structure;
pub mod write;

pub use parse::{parse_seq, parse_text};
pub use raw::{ReadOptions, Reading};
pub use report::{check_mask, MaskReport};

/// Largest number of cells accepted (a 2D mask of 4096 x 4096); beyond it the
/// exact correlation would not finish in reasonable time.
pub const MAX_CELLS: usize = 1 << 24;

/// The largest mask file read, in bytes: a `.npy` of [`MAX_CELLS`] float64 cells, or a text
/// file of that many cells written by `numpy.savetxt` in `%.18e` format, fits.
pub const MAX_MASK_FILE_BYTES: u64 = 512 << 20;

/// Read a mask file: a NumPy `.npy` file (recognised by its magic bytes, whatever its name) or
/// text (one row per line; a byte-order mark and CR or CRLF line ends are accepted). Only
/// regular files of at most [`MAX_MASK_FILE_BYTES`] are read. The values are read as a mask by
/// the rules of [`raw::interpret`] with NaN refused.
pub fn read_mask_file(path: &std::path::Path) -> Result<Mask, MaskError> {
    read_mask_file_with(path, ReadOptions::default()).map(|r| r.mask)
}

/// [`read_mask_file`] with options, keeping what the reading decided (value mapping, a column
/// read as 1D, the support of a NaN-padded array).
pub fn read_mask_file_with(path: &std::path::Path, opts: ReadOptions) -> Result<Reading, MaskError> {
    raw::interpret(read_raw_file(path)?, opts)
}

/// Read a file into a [`raw::RawArray`] of values, without deciding what they mean.
pub fn read_raw_file(path: &std::path::Path) -> Result<raw::RawArray, MaskError> {
    let bytes = crate::io::read_limited(path, MAX_MASK_FILE_BYTES)
        .map_err(|e| MaskError::Io(format!("{}: {e}", path.display())))?;
    if bytes.starts_with(b"\x93NUMPY") {
        return npy::parse_npy_raw(&bytes);
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let text = std::str::from_utf8(bytes).map_err(|_| {
        MaskError::Io(format!(
            "{} is neither text nor a .npy file (no NumPy magic bytes)",
            path.display()
        ))
    })?;
    parse::parse_text_raw(&text.replace("\r\n", "\n").replace('\r', "\n"))
}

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
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MaskError {
    /// No cells at all.
    #[error("the mask is empty: give at least two cells of 0 or 1")]
    Empty,
    /// Only one cell: nothing to correlate.
    #[error("the mask has one cell: a mask needs at least two cells")]
    TooSmall,
    /// Rows of different lengths.
    #[error("ragged rows: line {line} has {found} cells but earlier rows have {expected}; every row must have the same length")]
    Ragged {
        /// The line (1-based).
        line: usize,
        /// Cells of the first row.
        expected: usize,
        /// Cells of this row.
        found: usize,
    },
    /// A cell that is not 0 or 1 (position in row-major order, or a line:column text).
    #[error("cell {position} is {value}: only 0 and 1 are accepted (or 0.0 and 1.0, true and false)")]
    NonBinary {
        /// Row-major position.
        position: usize,
        /// The value found.
        value: String,
    },
    /// A value that is neither in {0, 1} nor in {-1, +1} (row and column, 0-based).
    #[error("cell (row {row}, column {col}) is {value}: a mask holds 0 and 1 (also 0.0/1.0, true/false) or -1 and +1 (read as closed/open)")]
    BadValue {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The value found.
        value: String,
    },
    /// A NaN cell where NaN is not accepted.
    #[error("cell (row {row}, column {col}) is NaN ({count} NaN cell{} in all): a rectangular mask has no NaN; for a hexagonal mask stored with NaN outside the hexagon, read it as hexagonal (--hexagonal; hexagonal=True in Python)", if *.count == 1 { "" } else { "s" })]
    NanCell {
        /// Row of the first NaN (0-based).
        row: usize,
        /// Column of the first NaN (0-based).
        col: usize,
        /// Number of NaN cells.
        count: usize,
    },
    /// A token that could not be read.
    #[error("line {line}: cannot read {token:?} as a cell; cells are 0 or 1 separated by spaces, commas or nothing")]
    BadToken {
        /// The line (1-based).
        line: usize,
        /// The token.
        token: String,
    },
    /// Inconsistent shape.
    #[error("bad shape: {0}")]
    Shape(String),
    /// More cells than [`MAX_CELLS`].
    #[error("the mask has {cells} cells; at most {MAX_CELLS} (4096 x 4096) are accepted")]
    TooLarge {
        /// Cells found.
        cells: usize,
    },
    /// A malformed `.npy` file.
    #[error("malformed .npy file: {0}")]
    Npy(String),
    /// The file could not be read.
    #[error("cannot read the mask: {0}")]
    Io(String),
    /// A mask file could not be encoded or written.
    #[error("{0}")]
    Write(String),
    /// An exact quantity was not computed (the reason).
    #[error("{0}")]
    NotComputed(String),
}
