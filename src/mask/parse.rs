//! Text forms of a mask: a `--seq` string such as `1110100`, or a text/CSV
//! file with one row per line (cells separated by commas, spaces, tabs or nothing).

use super::{Mask, MaskError};

/// Parse a 1D sequence string: `0` and `1` characters, optionally separated by
/// commas or spaces (`1110100`, `1,1,1,0,1,0,0`).
pub fn parse_seq(s: &str) -> Result<Mask, MaskError> {
    let cells = parse_line(s, 1)?;
    Mask::new(1, cells.len(), cells)
}

fn parse_line(line: &str, line_no: usize) -> Result<Vec<u8>, MaskError> {
    let separated = line.contains([',', ' ', '\t', ';']);
    let mut cells = Vec::new();
    if separated {
        for tok in line.split([',', ' ', '\t', ';']).filter(|t| !t.is_empty()) {
            cells.push(parse_token(tok, line_no, cells.len())?);
        }
    } else {
        for (i, ch) in line.chars().enumerate() {
            cells.push(match ch {
                '0' => 0,
                '1' => 1,
                c if c.is_ascii_digit() => {
                    return Err(MaskError::NonBinary {
                        position: i,
                        value: format!("{c} (line {line_no})"),
                    })
                }
                c => {
                    return Err(MaskError::BadToken {
                        line: line_no,
                        token: c.to_string(),
                    })
                }
            });
        }
    }
    Ok(cells)
}

fn parse_token(tok: &str, line_no: usize, col: usize) -> Result<u8, MaskError> {
    match tok.to_ascii_lowercase().as_str() {
        "0" | "0.0" | "false" => Ok(0),
        "1" | "1.0" | "true" => Ok(1),
        t => match t.parse::<f64>() {
            Ok(0.0) => Ok(0),
            Ok(1.0) => Ok(1),
            Ok(_) => Err(MaskError::NonBinary {
                position: col,
                value: format!("{tok} (line {line_no})"),
            }),
            Err(_) => Err(MaskError::BadToken {
                line: line_no,
                token: tok.to_string(),
            }),
        },
    }
}

/// Parse a text/CSV mask: one row per non-empty line; `#` starts a comment.
pub fn parse_text(text: &str) -> Result<Mask, MaskError> {
    let mut rows: Vec<Vec<u8>> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let cells = parse_line(line, i + 1)?;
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
    Mask::new(r, c, rows.concat())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_of_the_same_sequence() {
        let a = parse_seq("1110100").unwrap();
        let b = parse_seq("1,1,1,0,1,0,0").unwrap();
        let c = parse_text("1 1 1 0 1 0 0\n").unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
    }

    #[test]
    fn errors_name_the_problem() {
        assert!(matches!(parse_seq(""), Err(MaskError::Empty)));
        assert!(matches!(parse_seq("1"), Err(MaskError::TooSmall)));
        assert!(matches!(parse_seq("1102"), Err(MaskError::NonBinary { .. })));
        assert!(matches!(
            parse_text("101\n10\n"),
            Err(MaskError::Ragged { line: 2, .. })
        ));
        assert!(matches!(parse_text("1,x,0"), Err(MaskError::BadToken { .. })));
        assert!(matches!(parse_text("1,0.5,0"), Err(MaskError::NonBinary { .. })));
    }
}
