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
    let a = x.abs();
    if !x.is_finite() {
        num(x)
    } else if a == 0.0 || (1e-4..1e6).contains(&a) {
        format!("{x:.10}")
    } else {
        format!("{x:.10e}")
    }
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
