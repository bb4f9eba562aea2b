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

#[cfg(test)]
mod tests {
    use super::num;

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
