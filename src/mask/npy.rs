//! Reader for NumPy `.npy` files (format versions 1.0, 2.0 and 3.0) holding a
//! 1D or 2D array: `bool`, signed or unsigned integers of 1, 2, 4 or 8 bytes, or
//! `float32`/`float64`, little- or big-endian, C or Fortran order. The values are read as `f64`
//! (exact for every integer of at most 53 bits) and then as a mask by
//! [`super::raw::interpret`].
//!
//! The header is a Python dict literal; only the three standard keys are read.
//! Every malformed input gives a [`MaskError::Npy`] naming the problem.

use super::raw::{interpret, RawArray, ReadOptions};
use super::{Mask, MaskError, MAX_CELLS};

const MAGIC: &[u8] = b"\x93NUMPY";

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Bool,
    Int,
    Uint,
    Float,
}

#[derive(Debug, Clone, Copy)]
struct Dtype {
    kind: Kind,
    size: usize,
    big_endian: bool,
}

fn err(s: impl Into<String>) -> MaskError {
    MaskError::Npy(s.into())
}

/// Parse the bytes of a `.npy` file into a mask (NaN refused).
pub fn parse_npy(bytes: &[u8]) -> Result<Mask, MaskError> {
    interpret(parse_npy_raw(bytes)?, ReadOptions::default()).map(|r| r.mask)
}

/// Parse the bytes of a `.npy` file into raw values, row-major.
pub fn parse_npy_raw(bytes: &[u8]) -> Result<RawArray, MaskError> {
    let (shape, values) = parse_npy_nd(bytes, MAX_CELLS, |s| match s {
        [_] | [_, _] => Ok(()),
        [] => Err(err("the array is a scalar (shape ()); a 1D or 2D array is required")),
        s => Err(err(format!(
            "the array has {} dimensions; a 1D or 2D array is required",
            s.len()
        ))),
    })?;
    let one_dimensional = shape.len() == 1;
    let (rows, cols) = match shape.as_slice() {
        [n] => (1usize, *n),
        [r, c] => (*r, *c),
        _ => unreachable!("shape checked above"),
    };
    RawArray::new(rows, cols, one_dimensional, values)
}

/// Read a `.npy` array of any number of dimensions into its shape and its values in C
/// (row-major) order, whatever the file's order. `accept_shape` refuses a shape before the
/// data is read; more than `max_cells` values are refused from the header alone. Integer values
/// beyond `2^53` are refused exactly (an `f64` would round them).
pub fn parse_npy_nd(
    bytes: &[u8],
    max_cells: usize,
    accept_shape: impl Fn(&[usize]) -> Result<(), MaskError>,
) -> Result<(Vec<usize>, Vec<f64>), MaskError> {
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err(err("missing the \\x93NUMPY magic string at the start of the file"));
    }
    let major = bytes[6];
    let (header_len, start) = match major {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10usize),
        2 | 3 => {
            if bytes.len() < 12 {
                return Err(err("file ends inside the header length"));
            }
            (
                u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
                12,
            )
        }
        v => {
            return Err(err(format!(
                "format version {v}.{} is not supported (1.0, 2.0 and 3.0 are)",
                bytes[7]
            )))
        }
    };
    let end = start
        .checked_add(header_len)
        .ok_or_else(|| err("header length overflows"))?;
    if end > bytes.len() {
        return Err(err(format!(
            "header claims {header_len} bytes but the file has only {}",
            bytes.len() - start
        )));
    }
    let header = std::str::from_utf8(&bytes[start..end]).map_err(|_| err("header is not valid text"))?;
    let descr = dict_value(header, "descr")?;
    let fortran = dict_value(header, "fortran_order")?;
    let shape_src = dict_value(header, "shape")?;
    let dtype = parse_descr(descr)?;
    let fortran = match fortran.trim() {
        "True" => true,
        "False" => false,
        v => return Err(err(format!("fortran_order is {v:?}; expected True or False"))),
    };
    let shape = parse_shape(shape_src)?;
    accept_shape(&shape)?;
    let cells = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or_else(|| err("shape product overflows"))?;
    if cells > max_cells {
        return Err(MaskError::TooLarge { cells });
    }
    let need = cells
        .checked_mul(dtype.size)
        .ok_or_else(|| err("data size overflows"))?;
    let data = &bytes[end..];
    if data.len() < need {
        return Err(err(format!(
            "data section has {} bytes; shape {shape:?} of {descr} needs {need}",
            data.len()
        )));
    }
    if data.len() > need {
        // np.save never pads: bytes after the array are a second array appended to the file
        // (np.save on a file opened for appending) or a header that understates the shape.
        // Reading only the first array would silently ignore the rest.
        let extra = data.len() - need;
        let more = if data[need..].starts_with(MAGIC) {
            " (another .npy array starts there: several arrays appended with np.save to one file)"
        } else {
            ""
        };
        return Err(err(format!(
            "{extra} byte{} follow{} the data of shape {shape:?} of {descr}{more}; a .npy file holds one array: save each array to its own file",
            if extra == 1 { "" } else { "s" },
            if extra == 1 { "s" } else { "" }
        )));
    }
    // C-order strides of the shape; a Fortran-order file stores the first axis fastest.
    let mut c_strides = vec![1usize; shape.len()];
    for d in (0..shape.len().saturating_sub(1)).rev() {
        c_strides[d] = c_strides[d + 1] * shape[d + 1];
    }
    let mut out = vec![0f64; cells];
    let mut index = vec![0usize; shape.len()];
    for idx in 0..cells {
        let chunk = &data[idx * dtype.size..(idx + 1) * dtype.size];
        let at = if fortran {
            // idx -> multi-index with axis 0 fastest.
            let mut rest = idx;
            for (d, &n) in shape.iter().enumerate() {
                index[d] = rest % n.max(1);
                rest /= n.max(1);
            }
            index.iter().zip(&c_strides).map(|(i, s)| i * s).sum()
        } else {
            idx
        };
        let v = read_value(chunk, dtype);
        // An integer cell beyond 2^53 would be rounded by the f64 it is read into (and then
        // reported rounded): refuse it exactly here.
        if v.abs() > 9_007_199_254_740_992.0 && matches!(dtype.kind, Kind::Int | Kind::Uint) {
            let exact = exact_int(chunk, dtype);
            let last = *shape.last().unwrap_or(&1);
            return Err(MaskError::BadValue {
                row: at / last.max(1),
                col: at % last.max(1),
                value: exact,
            });
        }
        out[at] = v;
    }
    Ok((shape, out))
}

/// The text of `'key': value` in the header dict (up to the next top-level comma or brace).
fn dict_value<'a>(header: &'a str, key: &str) -> Result<&'a str, MaskError> {
    let pat1 = format!("'{key}'");
    let pat2 = format!("\"{key}\"");
    // A key given twice is ambiguous (numpy's literal_eval keeps the last, a reader that
    // stops at the first keeps the other): refuse it.
    if header.matches(&pat1).count() + header.matches(&pat2).count() > 1 {
        return Err(err(format!(
            "header gives the '{key}' key more than once: a .npy header names each key once"
        )));
    }
    let pos = header
        .find(&pat1)
        .or_else(|| header.find(&pat2))
        .ok_or_else(|| err(format!("header has no '{key}' key")))?;
    let rest = &header[pos + pat1.len()..];
    let rest = rest
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(|| err(format!("no ':' after '{key}'")))?;
    let rest = rest.trim_start();
    let mut depth = 0i32;
    for (i, ch) in rest.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' | '}' if depth == 0 => return Ok(rest[..i].trim()),
            _ => {}
        }
        if depth < 0 {
            return Err(err(format!("unbalanced brackets in the value of '{key}'")));
        }
    }
    Err(err(format!("value of '{key}' is not terminated")))
}

fn parse_descr(v: &str) -> Result<Dtype, MaskError> {
    let s = v.trim().trim_matches(|c| c == '\'' || c == '"');
    if s.len() < 2 || !s.is_ascii() {
        return Err(err(format!(
            "dtype {v} is not supported (bool, integer or float arrays are)"
        )));
    }
    let (order, rest) = s.split_at(1);
    let big_endian = match order {
        ">" => true,
        "<" | "|" | "=" => false,
        _ => return Err(err(format!("dtype {v} has no byte-order mark"))),
    };
    let (k, size) = rest.split_at(1);
    let size: usize = size.parse().map_err(|_| err(format!("dtype {v}: bad item size")))?;
    let kind = match (k, size) {
        ("b", 1) => Kind::Bool,
        ("i", 1 | 2 | 4 | 8) => Kind::Int,
        ("u", 1 | 2 | 4 | 8) => Kind::Uint,
        ("f", 4 | 8) => Kind::Float,
        _ => {
            return Err(err(format!(
                "dtype {v} is not supported (b1, i1-i8, u1-u8, f4 and f8 are)"
            )))
        }
    };
    Ok(Dtype { kind, size, big_endian })
}

fn parse_shape(v: &str) -> Result<Vec<usize>, MaskError> {
    let inner = v
        .trim()
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
        .ok_or_else(|| err(format!("shape {v} is not a tuple")))?;
    inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.trim_end_matches('L')
                .parse::<usize>()
                .map_err(|_| err(format!("shape entry {s:?} is not a size")))
        })
        .collect()
}

fn raw_u64(chunk: &[u8], big: bool) -> u64 {
    let mut buf = [0u8; 8];
    if big {
        buf[8 - chunk.len()..].copy_from_slice(chunk);
        u64::from_be_bytes(buf)
    } else {
        buf[..chunk.len()].copy_from_slice(chunk);
        u64::from_le_bytes(buf)
    }
}

/// An integer cell's exact decimal value.
fn exact_int(chunk: &[u8], d: Dtype) -> String {
    let raw = raw_u64(chunk, d.big_endian);
    match d.kind {
        Kind::Int => {
            let shift = 64 - 8 * d.size as u32;
            (((raw << shift) as i64) >> shift).to_string()
        }
        _ => raw.to_string(),
    }
}

fn read_value(chunk: &[u8], d: Dtype) -> f64 {
    let raw = raw_u64(chunk, d.big_endian);
    match d.kind {
        Kind::Bool => f64::from(u8::from(raw != 0)),
        Kind::Uint => raw as f64,
        Kind::Int => {
            let shift = 64 - 8 * d.size as u32;
            (((raw << shift) as i64) >> shift) as f64
        }
        Kind::Float if d.size == 4 => f32::from_bits(raw as u32) as f64,
        Kind::Float => f64::from_bits(raw),
    }
}

/// Serialise a mask as a `.npy` file (`|u1`, C order), for writing masks out.
pub fn to_npy(mask: &Mask) -> Vec<u8> {
    let shape = if mask.is_1d() {
        format!("({},)", mask.cols)
    } else {
        format!("({}, {})", mask.rows, mask.cols)
    };
    let mut header = format!("{{'descr': '|u1', 'fortran_order': False, 'shape': {shape}, }}");
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + mask.cells.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&mask.cells);
    out
}

/// Serialise a float64 array (`<f8`, C order) of shape `shape` (1 or 2 dimensions), for
/// scenes, observations and reconstructions that users re-plot.
pub fn f64_npy(shape: &[usize], values: &[f64]) -> Vec<u8> {
    let shape_text = match shape {
        [n] => format!("({n},)"),
        dims => format!(
            "({})",
            dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")
        ),
    };
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    npy_bytes("<f8", false, &shape_text, &data)
}

/// Build a `.npy` file with an arbitrary header and data (for tests and fixtures).
pub fn npy_bytes(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}",
        if fortran { "True" } else { "False" }
    );
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_extremes_are_reported_exactly() {
        for (descr, bytes, want) in [
            ("<i8", i64::MAX.to_le_bytes(), "9223372036854775807"),
            ("<i8", i64::MIN.to_le_bytes(), "-9223372036854775808"),
            ("<u8", u64::MAX.to_le_bytes(), "18446744073709551615"),
        ] {
            let mut data = bytes.to_vec();
            data.extend(1u64.to_le_bytes());
            let e = parse_npy(&npy_bytes(descr, false, "(2,)", &data))
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{descr}: {e}");
        }
    }

    #[test]
    fn a_key_given_twice_is_refused() {
        // numpy keeps the last 'shape' (here (2, 3)); a reader that kept the first would read
        // a (6,) sequence: the header is ambiguous and refused.
        let cells = [1u8, 0, 1, 1, 0, 0];
        let bytes = npy_bytes("|u1", false, "(6,), 'shape': (2, 3)", &cells);
        let e = parse_npy(&bytes).unwrap_err().to_string();
        assert!(e.contains("more than once"), "{e}");
    }

    #[test]
    fn reads_every_supported_dtype() {
        let cells = [1u8, 0, 1, 1, 0, 0];
        let m = parse_npy(&npy_bytes("|b1", false, "(6,)", &cells)).unwrap();
        assert_eq!(m.cells, cells);
        let le8: Vec<u8> = cells.iter().flat_map(|&c| (c as i64).to_le_bytes()).collect();
        assert_eq!(parse_npy(&npy_bytes("<i8", false, "(6,)", &le8)).unwrap().cells, cells);
        let be4: Vec<u8> = cells.iter().flat_map(|&c| (c as f32).to_be_bytes()).collect();
        assert_eq!(parse_npy(&npy_bytes(">f4", false, "(6,)", &be4)).unwrap().cells, cells);
        let f8: Vec<u8> = cells.iter().flat_map(|&c| (c as f64).to_le_bytes()).collect();
        assert_eq!(parse_npy(&npy_bytes("<f8", false, "(6,)", &f8)).unwrap().cells, cells);
    }

    #[test]
    fn fortran_order_is_transposed() {
        // Logical 2 x 3 array [[1,0,0],[1,1,0]] stored column by column.
        let col_major = [1u8, 1, 0, 1, 0, 0];
        let m = parse_npy(&npy_bytes("|u1", true, "(2, 3)", &col_major)).unwrap();
        assert_eq!((m.rows, m.cols), (2, 3));
        assert_eq!(m.cells, vec![1, 0, 0, 1, 1, 0]);
    }

    #[test]
    fn round_trip() {
        let m = Mask::new(2, 3, vec![1, 0, 1, 0, 1, 1]).unwrap();
        assert_eq!(parse_npy(&to_npy(&m)).unwrap(), m);
    }

    #[test]
    fn malformed_headers_are_errors() {
        assert!(parse_npy(b"not numpy").is_err());
        assert!(parse_npy(&npy_bytes("<c16", false, "(2,)", &[0; 32])).is_err());
        assert!(parse_npy(&npy_bytes("|u1", false, "(2, 2, 2)", &[0; 8])).is_err());
        assert!(parse_npy(&npy_bytes("|u1", false, "(4,)", &[0, 1])).is_err());
        assert!(matches!(
            parse_npy(&npy_bytes("<f8", false, "(1,)", &0.5f64.to_le_bytes())),
            Err(MaskError::BadValue { .. }) | Err(MaskError::TooSmall)
        ));
        assert!(matches!(
            parse_npy(&npy_bytes("|u1", false, "(100000, 100000)", &[])),
            Err(MaskError::TooLarge { .. })
        ));
    }
}
