//! Text forms of a mask: a `--seq` string such as `1110100`, or a text/CSV file with one row per
//! line (cells separated by commas, spaces, tabs, semicolons or nothing). A line without
//! separators is a row of `0`/`1` characters when it holds only those, otherwise one value (so
//! `numpy.savetxt` of a 1D array, one `%.18e` value per line, is read as an `n x 1` array).

use super::raw::{interpret, RawArray, ReadOptions};
use super::{Mask, MaskError};

/// Parse a 1D sequence string: `0` and `1` characters, optionally separated by
/// commas or spaces (`1110100`, `1,1,1,0,1,0,0`); `-1`/`+1` values are read as closed/open.
pub fn parse_seq(s: &str) -> Result<Mask, MaskError> {
    let values = parse_line(s.trim(), 1, 0)?;
    let raw = RawArray::new(1, values.len().max(1), true, values)?;
    interpret(raw, ReadOptions::default()).map(|r| r.mask)
}

fn parse_line(line: &str, line_no: usize, row: usize) -> Result<Vec<f64>, MaskError> {
    if line.is_empty() {
        return Ok(Vec::new());
    }
    let separated = line.contains([',', ' ', '\t', ';']);
    if !separated && line.len() > 1 && line.bytes().all(|b| b == b'0' || b == b'1') {
        return Ok(line.bytes().map(|b| f64::from(b - b'0')).collect());
    }
    if !separated && line.chars().all(|c| c.is_ascii_digit()) && line.len() > 1 {
        // Digits other than 0/1 run together: name the first such digit.
        let (i, c) = line
            .char_indices()
            .find(|&(_, c)| c != '0' && c != '1')
            .expect("a digit other than 0 or 1");
        return Err(MaskError::BadValue {
            row,
            col: i,
            value: c.to_string(),
        });
    }
    // Between commas or semicolons every field must hold a value: "1,,0,1" is four fields, one
    // of them missing, not three cells (spaces and tabs may repeat).
    if line.contains([',', ';']) {
        for field in line.split([',', ';']) {
            if field.trim_matches([' ', '\t']).is_empty() {
                return Err(MaskError::BadToken {
                    line: line_no,
                    token: "(an empty field between separators)".into(),
                });
            }
        }
    }
    line.split([',', ' ', '\t', ';'])
        .filter(|t| !t.is_empty())
        .map(|tok| parse_token(tok, line_no))
        .collect()
}

fn parse_token(tok: &str, line_no: usize) -> Result<f64, MaskError> {
    match tok.to_ascii_lowercase().as_str() {
        "false" => Ok(0.0),
        "true" => Ok(1.0),
        "nan" | "+nan" | "-nan" => Ok(f64::NAN),
        t => match t.parse::<f64>() {
            // A nonzero value that rounds to 0 (1e-400) is refused like one that overflows
            // (1e400): either would be read as a different number.
            Ok(x)
                if x == 0.0
                    && t.split(['e', 'E'])
                        .next()
                        .is_some_and(|m| m.bytes().any(|b| (b'1'..=b'9').contains(&b))) =>
            {
                Err(MaskError::BadToken {
                    line: line_no,
                    token: tok.to_string(),
                })
            }
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(MaskError::BadToken {
                line: line_no,
                token: tok.to_string(),
            }),
        },
    }
}

/// Parse text into raw values: one row per non-empty line; `#` starts a comment.
pub fn parse_text_raw(text: &str) -> Result<RawArray, MaskError> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        // Count the line's cells before any is stored: a 476 MiB one-line file once became
        // 3.3 GB of values before its cell count was refused.
        let so_far = rows.len() * rows.first().map_or(0, Vec::len);
        let count = if !line.contains([',', ' ', '\t', ';']) {
            line.len()
        } else {
            line.split([',', ' ', '\t', ';']).filter(|t| !t.is_empty()).count()
        };
        if so_far.saturating_add(count) > super::MAX_CELLS {
            return Err(MaskError::TooLarge {
                cells: so_far.saturating_add(count),
            });
        }
        let cells = parse_line(line, i + 1, rows.len())?;
        if let Some(first) = rows.first() {
            if first.len() != cells.len() {
                return Err(MaskError::Ragged {
                    line: i + 1,
                    expected: first.len(),
                    found: cells.len(),
                });
            }
        }
        rows.push(cells);
        if rows.len().saturating_mul(rows[0].len()) > super::MAX_CELLS {
            return Err(MaskError::TooLarge {
                cells: rows.len() * rows[0].len(),
            });
        }
    }
    let r = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    RawArray::new(r, c, r == 1, rows.concat())
}

/// Parse a text/CSV mask (see [`parse_text_raw`]) and read it as a mask, NaN refused.
pub fn parse_text(text: &str) -> Result<Mask, MaskError> {
    interpret(parse_text_raw(text)?, ReadOptions::default()).map(|r| r.mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_of_the_same_sequence() {
        let a = parse_seq("1110100").unwrap();
        let b = parse_seq("1,1,1,0,1,0,0").unwrap();
        let c = parse_text("1 1 1 0 1 0 0\n").unwrap();
        let d = parse_text("1\n1\n1\n0\n1\n0\n0\n").unwrap();
        let e = parse_text(
            "1.000000000000000000e+00\n1.000000000000000000e+00\n1.000000000000000000e+00\n0.000000000000000000e+00\n1.000000000000000000e+00\n0.000000000000000000e+00\n0.000000000000000000e+00\n",
        )
        .unwrap();
        let f = parse_seq("1 1 1 -1 1 -1 -1").unwrap();
        for m in [&b, &c, &d, &e, &f] {
            assert_eq!(&a, m);
        }
    }

    #[test]
    fn errors_name_the_problem() {
        assert!(matches!(parse_seq(""), Err(MaskError::Empty)));
        assert!(matches!(parse_seq("1"), Err(MaskError::TooSmall)));
        assert!(matches!(
            parse_seq("1102"),
            Err(MaskError::BadValue { row: 0, col: 3, .. })
        ));
        assert!(matches!(
            parse_text("101\n10\n"),
            Err(MaskError::Ragged { line: 2, .. })
        ));
        assert!(matches!(parse_text("1,x,0"), Err(MaskError::BadToken { .. })));
        assert!(matches!(
            parse_text("1,0.5,0"),
            Err(MaskError::BadValue { row: 0, col: 1, .. })
        ));
        assert!(matches!(
            parse_text("1 0\n0 nan\n"),
            Err(MaskError::NanCell {
                row: 1,
                col: 1,
                count: 1
            })
        ));
        // 0 with -1 mixes the two alphabets.
        assert!(matches!(parse_text("1 0 -1"), Err(MaskError::BadValue { col: 2, .. })));
    }

    #[test]
    fn empty_fields_and_underflowing_values_are_refused() {
        assert!(parse_text("1,,0,1\n").is_err(), "1,,0,1 is not three cells");
        assert!(parse_text("1;0;;1\n").is_err());
        assert!(parse_text("1e-400 1 0\n").is_err(), "1e-400 is not 0");
        assert!(parse_text("1e400 1 0\n").is_err());
        assert_eq!(parse_text("1  0\t1\n").unwrap().cells, vec![1, 0, 1]);
        assert_eq!(parse_text("0e5, 1, 0.0e-400\n").unwrap().cells, vec![0, 1, 0]);
    }
}
