//! The reconstruction of thesis 3.6 (lines 1978-1986): the posterior mean of a Gaussian scene
//! `x ~ N(0, Q)` seen through `y = A x + e`, `e ~ N(0, I / sigma)` (`sigma` the SNR), and the
//! printed estimator it is checked against.
//!
//! The posterior mean is `x_hat = K y` with
//! `K = Q A^T (A Q A^T + I / sigma)^{-1} = sigma (sigma Q A^T A + I)^{-1} Q A^T`
//! (push-through identity). The OCR of the printed formula (line 1983,
//! `i =o0(cATQA+ 1)1 ATy`) leaves two readings ([`PrintedLmmse`]); both coincide with `K`
//! for `Q = I`, and they are compared with `K` and with a Monte Carlo regression of `x` on `y`
//! that uses neither formula (docs/conventions.md, section 8b).

use super::InfoError;
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The two readings of the printed estimator of thesis 3.6 (line 1983).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PrintedLmmse {
    /// `x_hat = sigma (sigma A^T Q A + I)^{-1} A^T y` (the stray `0` dropped).
    AsRead,
    /// `x_hat = sigma Q (sigma A^T Q A + I)^{-1} A^T y` (the stray `0` read as `Q`, as the OCR
    /// renders `Q` as `()` and `@` in the same paragraph).
    LeadingQ,
}

fn square(a: &DMatrix<f64>, q: &DMatrix<f64>, sigma: f64) -> Result<(), InfoError> {
    let n = a.ncols();
    if q.nrows() != n || q.ncols() != n {
        return Err(InfoError::Size(format!(
            "the covariance is {} x {}; the transfer matrix has {n} columns, so Q must be {n} x {n}",
            q.nrows(),
            q.ncols()
        )));
    }
    if !(sigma > 0.0 && sigma.is_finite()) {
        return Err(InfoError::Domain {
            name: "sigma",
            value: sigma,
            accepted: "a positive finite SNR",
        });
    }
    Ok(())
}

fn solve(m: DMatrix<f64>, rhs: &DMatrix<f64>, what: &str) -> Result<DMatrix<f64>, InfoError> {
    m.lu()
        .solve(rhs)
        .ok_or_else(|| InfoError::Accuracy(format!("{what} is singular to working precision")))
}

/// The posterior-mean gain `K = Q A^T (A Q A^T + I / sigma)^{-1}` (`A` is `m x n`, `Q` is
/// `n x n`). Solved by LU of the `m x m` system; relative accuracy about `cond eps`.
pub fn posterior_gain(a: &DMatrix<f64>, q: &DMatrix<f64>, sigma: f64) -> Result<DMatrix<f64>, InfoError> {
    square(a, q, sigma)?;
    let m = a.nrows();
    let s = a * q * a.transpose() + DMatrix::identity(m, m) / sigma;
    // K = Q A^T S^{-1}, i.e. K^T = S^{-1} A Q (S symmetric).
    Ok(solve(s, &(a * q), "A Q A^T + I / sigma")?.transpose())
}

/// The gain of the printed estimator under `form` (thesis 3.6, line 1983).
pub fn printed_gain(
    form: PrintedLmmse,
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
    sigma: f64,
) -> Result<DMatrix<f64>, InfoError> {
    square(a, q, sigma)?;
    let n = a.ncols();
    let inner = a.transpose() * q * a * sigma + DMatrix::identity(n, n);
    let g = solve(inner, &(a.transpose() * sigma), "sigma A^T Q A + I")?;
    Ok(match form {
        PrintedLmmse::AsRead => g,
        PrintedLmmse::LeadingQ => q * g,
    })
}

/// The linear least-squares regression of `x` on `y` from `samples` draws of the model
/// (`x = L w`, `Q = L L^T` by Cholesky, `e` of variance `1 / sigma`): `K_hat = C_xy C_yy^{-1}`,
/// which tends to the posterior-mean gain (for Gaussians the conditional mean is linear) with a
/// relative error of order `sqrt(n / samples)`. Uses neither the posterior formula nor the
/// printed one.
pub fn regression_gain(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
    sigma: f64,
    samples: usize,
    seed: u64,
) -> Result<DMatrix<f64>, InfoError> {
    use rand::RngExt;
    square(a, q, sigma)?;
    let (m, n) = (a.nrows(), a.ncols());
    if samples < 4 * (m + n) {
        return Err(InfoError::Size(format!(
            "samples = {samples}: a regression of {n} unknowns on {m} observations needs at least {}",
            4 * (m + n)
        )));
    }
    let l = nalgebra::Cholesky::new(q.clone())
        .ok_or_else(|| InfoError::Accuracy("the covariance Q is not positive definite".into()))?
        .l();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut normal =
        |len: usize| DMatrix::from_fn(len, samples, |_, _| rng.sample::<f64, _>(rand_distr::StandardNormal));
    let x = &l * normal(n);
    let y = a * &x + normal(m) / sigma.sqrt();
    let cxy = &x * y.transpose();
    let cyy = &y * y.transpose();
    // K_hat = C_xy C_yy^{-1}: K_hat^T = C_yy^{-1} C_yx.
    Ok(solve(cyy, &cxy.transpose(), "the sample covariance of y")?.transpose())
}

/// `||B - C||_F / ||C||_F`.
pub fn relative_difference(b: &DMatrix<f64>, c: &DMatrix<f64>) -> f64 {
    (b - c).norm() / c.norm().max(f64::MIN_POSITIVE)
}

/// The expected squared error `E ||x - G y||^2 = tr Q - 2 tr(G A Q) + tr(G S G^T)`,
/// `S = A Q A^T + I / sigma`, of any linear estimator `G` (exact, no sampling).
pub fn mse(g: &DMatrix<f64>, a: &DMatrix<f64>, q: &DMatrix<f64>, sigma: f64) -> f64 {
    let m = a.nrows();
    let s = a * q * a.transpose() + DMatrix::identity(m, m) / sigma;
    q.trace() - 2.0 * (g * a * q).trace() + (g * s * g.transpose()).trace()
}

/// `(mse(G) - mse(K)) / mse(K)` for the posterior gain `K`, computed as
/// `tr((G - K) S (G - K)^T) / mse(K)` (the cross term vanishes at the optimum), so that it is
/// free of the cancellation in the difference of two MSEs.
pub fn excess_mse(g: &DMatrix<f64>, k: &DMatrix<f64>, a: &DMatrix<f64>, q: &DMatrix<f64>, sigma: f64) -> f64 {
    let m = a.nrows();
    let s = a * q * a.transpose() + DMatrix::identity(m, m) / sigma;
    let d = g - k;
    (&d * s * d.transpose()).trace() / mse(k, a, q, sigma)
}

/// `||A^T Q A - A^T A Q||_F / ||A^T A Q||_F`: zero exactly when the reading
/// [`PrintedLmmse::LeadingQ`] equals the posterior mean (for invertible factors), e.g. when `A`
/// and `Q` are both circulant.
pub fn commutation_defect(a: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    let ata_q = a.transpose() * a * q;
    relative_difference(&(a.transpose() * q * a), &ata_q)
}

/// One case of [`printed_against_posterior`]: the printed gain and a Monte Carlo regression,
/// each against the posterior-mean gain.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GainComparison {
    /// `circulant` (the Paley mask repeated once) or `toeplitz` (a non-repeating random mask).
    pub transfer: &'static str,
    /// `iid`, `stationary` (exponential decay, circulant `Q`) or `ar1` (`rho^|i-j|`, not circulant).
    pub prior: &'static str,
    /// The SNR.
    pub sigma: f64,
    /// `||K_printed - K|| / ||K||`.
    pub printed: f64,
    /// `(mse(K_printed) - mse(K)) / mse(K)`: how much worse the printed reconstruction is.
    pub printed_excess: f64,
    /// `(mse(K_regression) - mse(K)) / mse(K)` (of order `m / samples` for the regression).
    pub regression_excess: f64,
    /// [`commutation_defect`] of the case.
    pub commutation: f64,
}

/// The printed estimator under `form` against the posterior mean, for the four pairings of a
/// circulant or Toeplitz transfer matrix (`A = C / n`, as in `info::dense`) with an IID,
/// stationary exponential-decay (`beta` with the declared `exponent` convention and normaliser
/// `z`) or AR(1) (`rho`) prior, at each SNR. The circulant is the Paley mask with 0 at the prime `n = 3 mod 4`;
/// the Toeplitz mask is `2n - 1` seeded random cells.
pub fn printed_against_posterior(
    form: PrintedLmmse,
    n: usize,
    (beta, exponent, z): (f64, super::model::DecayExponent, super::model::DecayNormaliser),
    rho: f64,
    sigmas: &[f64],
    samples: usize,
    seed: u64,
) -> Result<Vec<GainComparison>, InfoError> {
    use rand::RngExt;
    if crate::families::residue::paley_condition(n as u64).is_none() {
        return Err(InfoError::Size(format!(
            "n = {n}: the Paley mask needs a prime n = 3 mod 4"
        )));
    }
    if !(rho > -1.0 && rho < 1.0) {
        return Err(InfoError::Domain {
            name: "rho",
            value: rho,
            accepted: "strictly between -1 and 1",
        });
    }
    let paley: Vec<f64> = crate::families::residue::paley(n as u64, true)
        .iter()
        .map(|&b| b as f64)
        .collect();
    let circ = super::dense::transfer_matrix(&paley);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cells: Vec<f64> = (0..2 * n - 1).map(|_| rng.random_range(0..2u8) as f64).collect();
    let toep = super::toeplitz::toeplitz_from_mask(&cells)? / n as f64;
    let prior = super::model::Prior::exp_decay(beta, exponent, z)?;
    let stationary = super::dense::circulant_from_spectrum(&prior.spectrum(n)?);
    let ar1 = DMatrix::from_fn(n, n, |i, j| rho.powi((i as i32 - j as i32).abs()));
    let iid = DMatrix::identity(n, n);
    let cases = [
        ("circulant", &circ, "iid", &iid),
        ("circulant", &circ, "stationary", &stationary),
        ("toeplitz", &toep, "stationary", &stationary),
        ("circulant", &circ, "ar1", &ar1),
    ];
    let mut out = vec![];
    for (s_index, &sigma) in sigmas.iter().enumerate() {
        for (c_index, (transfer, a, prior, q)) in cases.iter().enumerate() {
            let k = posterior_gain(a, q, sigma)?;
            let p = printed_gain(form, a, q, sigma)?;
            let mc = regression_gain(
                a,
                q,
                sigma,
                samples,
                seed ^ ((s_index * cases.len() + c_index) as u64 + 1),
            )?;
            out.push(GainComparison {
                transfer,
                prior,
                sigma,
                printed: relative_difference(&p, &k),
                printed_excess: excess_mse(&p, &k, a, q, sigma),
                regression_excess: excess_mse(&mc, &k, a, q, sigma),
                commutation: commutation_defect(a, q),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ar1(n: usize, rho: f64) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |i, j| rho.powi((i as i32 - j as i32).abs()))
    }

    #[test]
    fn the_posterior_gain_has_both_forms_and_the_regression_finds_it() {
        let n = 6;
        let a = DMatrix::from_fn(n, n, |i, j| {
            ((i * 3 + j * 5) % 4) as f64 / 4.0 + f64::from(u8::from(i == j))
        });
        let q = ar1(n, 0.7);
        let sigma = 5.0;
        let k = posterior_gain(&a, &q, sigma).unwrap();
        // The other side of the push-through identity, computed directly.
        let other = (&q * a.transpose() * &a * sigma + DMatrix::identity(n, n))
            .try_inverse()
            .unwrap()
            * &q
            * a.transpose()
            * sigma;
        assert!(relative_difference(&k, &other) < 1e-12);
        let mc = regression_gain(&a, &q, sigma, 200_000, 1).unwrap();
        assert!(relative_difference(&mc, &k) < 0.03, "{}", relative_difference(&mc, &k));
        // The excess-MSE shortcut equals the difference of the two MSEs.
        let g = &k * 1.1;
        let direct = (mse(&g, &a, &q, sigma) - mse(&k, &a, &q, sigma)) / mse(&k, &a, &q, sigma);
        assert!((excess_mse(&g, &k, &a, &q, sigma) - direct).abs() < 1e-10);
        assert!(excess_mse(&mc, &k, &a, &q, sigma) < 1e-3);
    }

    #[test]
    fn the_readings_agree_with_the_posterior_exactly_where_expected() {
        let n = 7;
        let mask = [1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0];
        let circ = crate::info::dense::transfer_matrix(&mask);
        let iid = DMatrix::identity(n, n);
        let stationary = crate::info::dense::circulant_from_spectrum(&[3.0, 1.0, 0.2, 0.1, 0.1, 0.2, 1.0]);
        for sigma in [0.1, 10.0] {
            let k_iid = posterior_gain(&circ, &iid, sigma).unwrap();
            for form in [PrintedLmmse::AsRead, PrintedLmmse::LeadingQ] {
                assert!(relative_difference(&printed_gain(form, &circ, &iid, sigma).unwrap(), &k_iid) < 1e-12);
            }
            let k = posterior_gain(&circ, &stationary, sigma).unwrap();
            let lead = printed_gain(PrintedLmmse::LeadingQ, &circ, &stationary, sigma).unwrap();
            let read = printed_gain(PrintedLmmse::AsRead, &circ, &stationary, sigma).unwrap();
            assert!(relative_difference(&lead, &k) < 1e-12);
            assert!(relative_difference(&read, &k) > 0.1);
        }
        assert!(commutation_defect(&circ, &stationary) < 1e-13);
        assert!(commutation_defect(&circ, &ar1(n, 0.7)) > 1e-3);
    }

    #[test]
    fn bad_shapes_and_snrs_are_refused() {
        let a = DMatrix::identity(3, 3);
        assert!(posterior_gain(&a, &DMatrix::identity(2, 2), 1.0).is_err());
        assert!(printed_gain(PrintedLmmse::AsRead, &a, &a, f64::NAN).is_err());
        assert!(regression_gain(&a, &a, 1.0, 5, 0).is_err());
    }
}
