//! Numbers as people read them in messages and reports: `1e300` stays `1e300`, not a 1 and three
//! hundred zeros; ordinary magnitudes print as usual.

/// A float for a message: plain decimal for `1e-4 <= |x| < 1e6` (and zero), scientific
/// otherwise; non-finite values by name.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let a = x.abs();
    if a == 0.0 || (1e-4..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A float with ten digits after the point, in plain decimal for `1e-4 <= |x| < 1e6` (and
/// zero) and in scientific notation otherwise (`3.0000000000e41`, not 42 digits).
pub fn ten(x: f64) -> String {
    fixed(x, 10)
}

/// A float with `digits` digits after the point, in plain decimal for `1e-4 <= |x| < 1e6` (and
/// zero) and in scientific notation otherwise, so that `1e-300` is not printed as `0.000000000`.
pub fn fixed(x: f64, digits: usize) -> String {
    let a = x.abs();
    if !x.is_finite() {
        num(x)
    } else if a == 0.0 || (1e-4..1e6).contains(&a) {
        format!("{x:.digits$}")
    } else {
        format!("{x:.digits$e}")
    }
}

/// A parser's message for a person: every line cut to at most 240 characters (a TOML error
/// quotes the offending line, which may be a 200 KB array).
pub fn clip_lines(msg: &str) -> String {
    msg.lines()
        .map(|l| {
            if l.chars().count() > 240 {
                let head: String = l.chars().take(240).collect();
                format!("{head} ... ({} characters in all)", l.chars().count())
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::{num, ten};

    #[test]
    fn ten_digits_stay_compact_at_the_extremes() {
        assert_eq!(ten(3e41), "3.0000000000e41");
        assert_eq!(ten(137.8313201059), "137.8313201059");
        assert_eq!(ten(5e-324), "4.9406564584e-324");
    }

    #[test]
    fn huge_and_tiny_numbers_print_compactly() {
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(-2.5e-9), "-2.5e-9");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(12345.0), "12345");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(0.0), "0");
    }
}
