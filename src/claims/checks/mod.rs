//! Checkers of the claims catalogue, grouped by the mathematics they check. Each checker is a
//! parameter struct (read from the claim file) implementing [`crate::claims::params::Check`]:
//! it calls the library, compares with the thresholds the claim file declares, and words the
//! result from the computed values.

pub mod attained;
pub mod blind;
pub mod circulant;
pub mod design;
pub mod discretisation;
pub mod families;
pub mod geometry;
pub mod grey;
pub mod hadamard;
pub mod info;
pub mod lightfield;
pub mod maxdet;
pub mod nlos;
pub mod occluders;
pub mod paraxial;
pub mod phase;
pub mod reconstruction;
pub mod separable;
pub mod toeplitz;
pub mod xor2d;

/// `|a - b| / |b|` (with `|b|` floored at the smallest normal number).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Values printed with `digits` decimals, as a list.
pub fn fmt_vals(v: &[f64], digits: usize) -> String {
    format!(
        "[{}]",
        v.iter().map(|x| format!("{x:.digits$}")).collect::<Vec<_>>().join(", ")
    )
}

/// Lines joined with `; `.
pub fn fmt_list(v: &[String]) -> String {
    v.join("; ")
}

/// A power-law rate `err ~ n^slope` fitted by least squares on log-log axes, with its 95%
/// interval (Student t; infinite with fewer than three points).
#[derive(Debug, Clone, Copy)]
pub struct Rate {
    /// The fitted exponent.
    pub slope: f64,
    /// Its 95% interval.
    pub interval: (f64, f64),
    /// Points used.
    pub points: usize,
}

impl Rate {
    /// Fit `(n, err)` pairs; errors that are not positive and finite are left out.
    pub fn fit(points: &[(f64, f64)]) -> Rate {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.1 > 0.0 && p.1.is_finite() && p.0 > 0.0)
            .map(|&(n, e)| (n.ln(), e.ln()))
            .collect();
        if pts.len() < 2 {
            return Rate {
                slope: f64::NAN,
                interval: (f64::NEG_INFINITY, f64::INFINITY),
                points: pts.len(),
            };
        }
        let (slope, _, interval) = crate::stats::linear_fit(&pts);
        Rate {
            slope,
            interval,
            points: pts.len(),
        }
    }

    /// `n^-1.00 [-1.02, -0.98] (4 points)`.
    pub fn describe(&self) -> String {
        if self.interval.0.is_finite() {
            format!(
                "n^{:.2} [{:.2}, {:.2}] ({} points)",
                self.slope, self.interval.0, self.interval.1, self.points
            )
        } else {
            format!("n^{:.2} ({} points, no interval)", self.slope, self.points)
        }
    }
}

/// `Display` for a reading enum by its claim-file name (the serde kebab-case name), so that
/// reports never show Rust debug text.
macro_rules! display_by_name {
    ($t:ty) => {
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                let v = serde_json::to_value(self).map_err(|_| std::fmt::Error)?;
                f.write_str(v.as_str().unwrap_or("?"))
            }
        }
    };
}
pub(crate) use display_by_name;
