//! The counts, positions and ratios the newer checkers' summaries name, checked on small cases
//! against computations written out here (by hand or by a direct count), not against the
//! checkers themselves.

use umbra::claims::registry::lookup;
use umbra::claims::{Outcome, Verdict};

fn run(checker: &str, table: &str) -> Outcome {
    let t: toml::Table = toml::from_str(table).unwrap();
    (lookup(checker).unwrap().run)(&t).unwrap_or_else(|e| panic!("{checker}: {e}"))
}

#[test]
fn circulant_once_counts_periods_and_repeating_masks() {
    let o = run(
        "circulant_once",
        "exhaustive_max_n = 4\nconverse_max_n = 3\nrandom_n = [5]\nseed = 1\n",
    );
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
    // Periods: every 0/1 row of length 2, 3, 4 plus one random: 4 + 8 + 16 + 1.
    assert!(o.summary.contains("for all 29 periods"), "{}", o.summary);
    // Masks of 2n - 1 cells that repeat with period n are fixed by their first n cells: 2^2 + 2^3.
    assert!(o.summary.contains("exactly the 12 that repeat"), "{}", o.summary);
}

#[test]
fn left_stochastic_grid_reports_its_count_and_runner_up() {
    // n = 2, q = 2: columns (1, 0), (1/2, 1/2), (0, 1): 9 matrices; |det| is 1 at the two
    // permutations, 1/2 for a unit column beside the (1/2, 1/2) column, else 0.
    let o = run("left_stochastic_det", "grids = [[2, 2]]\n");
    assert_eq!(o.verdict, Verdict::Holds);
    assert!(
        o.summary.contains("(9 matrices in all)") && o.summary.contains("at most 0.5000"),
        "{}",
        o.summary
    );
}

#[test]
fn paley_nearby_names_the_crossover_and_the_worst_n() {
    // Primes = 3 mod 4 below 24: 3, 7, 11, 19, 23. Within 30%: n = 5 is 2/5 away from 3 and 7,
    // every n from 6 on is within (15 is 4/15 = 26.667% from 11 and 19, the worst of [12, 24)).
    let o = run(
        "paley_nearby",
        "ranges = [[12, 24]]\ntolerance = 0.3\ntolerance_from = 12\n",
    );
    assert_eq!(o.verdict, Verdict::Supported, "{}", o.summary);
    assert!(o.summary.contains("every n from 6 to 24"), "{}", o.summary);
    assert!(o.summary.contains("the last farther one is n = 5"), "{}", o.summary);
    assert!(o.summary.contains("26.667% (n = 15"), "{}", o.summary);
    // Asked from n = 4, the crossover 6 comes too late: corrected, naming it.
    let c = run(
        "paley_nearby",
        "ranges = [[4, 24]]\ntolerance = 0.3\ntolerance_from = 4\n",
    );
    assert_eq!(c.verdict, Verdict::HoldsCorrected);
    assert!(
        c.correction.as_deref().unwrap_or("").contains("every n >= 6"),
        "{:?}",
        c.correction
    );
}

#[test]
fn pm1_divisibility_reports_the_exact_power_and_the_example() {
    let o = run(
        "pm1_det_divisible",
        "exhaustive_orders = [2, 3]\nrandom_orders = [4]\nrandom_samples = 3\nseed = 1\nexample_b = [[1, 0, 1], [1, 1, 0], [0, 1, 1]]\nexample_legible_rows = [[2, -1, 1, 1, -1]]\n",
    );
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
    // 2^4 + 2^9 matrices and 3 random ones of order 4; at order 2 the determinants are 0, +-2, at
    // order 3 0, +-4: the power is exactly 2^(m-1) at both. det B = 1*1 - 0 + 1*1 = 2, so det A = 2^3 * 2 = 16 = 4^2.
    assert!(
        o.summary.contains("(531 matrices)") && o.summary.contains("orders [2, 3"),
        "{}",
        o.summary
    );
    assert!(
        o.summary.contains("det B = 2 and det A = 16") && o.summary.contains("attains"),
        "{}",
        o.summary
    );
    // A legible row that the reconstruction does not match refutes the example.
    let bad = run(
        "pm1_det_divisible",
        "exhaustive_orders = [2]\nrandom_orders = [3]\nrandom_samples = 1\nseed = 1\nexample_b = [[1, 0, 1], [1, 1, 0], [0, 1, 1]]\nexample_legible_rows = [[2, 1, 1, 1, -1]]\n",
    );
    assert_eq!(bad.verdict, Verdict::Refuted);
}

#[test]
fn constant_ranking_counts_the_nonsingular_finite_masks() {
    // Every 0/1 mask of 9 cells at n = 5, its Toeplitz matrix T_ij = c[j - i + 4], singular or
    // not by nalgebra's LU determinant (entries 0/1: |det| >= 1 when nonzero, rounding far below).
    let n = 5;
    let nonsingular = (0u64..1 << (2 * n - 1))
        .filter(|b| {
            nalgebra::DMatrix::from_fn(n, n, |i, j| ((b >> (j + n - 1 - i)) & 1) as f64)
                .determinant()
                .abs()
                > 0.5
        })
        .count();
    let o = run(
        "constant_ranking",
        "n = 5\nregime = \"high-snr\"\ndistances = [1.0]\nthetas = [1.0]\ntie = 1e-9\n",
    );
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
    assert!(
        o.summary
            .contains(&format!("each of the {nonsingular} nonsingular finite masks (of 512)")),
        "{nonsingular}: {}",
        o.summary
    );
}

#[test]
fn an_odd_alphabet_that_would_truncate_the_chirp_is_refused() {
    // The quadratic's exponents live on the 2n-th roots: on the n-th roots (factor 1) or any odd
    // multiple they would be truncated, a silently wrong sequence.
    for factor in [1, 3] {
        let t: toml::Table = toml::from_str(&format!("lengths = [3]\nalphabet_factor = {factor}\n")).unwrap();
        let e = (lookup("quadratic_optimal").unwrap().validate)(&t)
            .unwrap_err()
            .to_string();
        assert!(e.contains("alphabet_factor"), "{e}");
    }
    let t: toml::Table = toml::from_str("lengths = [3]\nalphabet_factor = 2\n").unwrap();
    assert!((lookup("quadratic_optimal").unwrap().validate)(&t).is_ok());
}

#[test]
fn dmbc_rows_count_the_matrices_and_name_the_orders_that_fail() {
    // Below 40: Paley (with and without 0) at 3, 7, 11, 19, 23, 31; twin primes at 15 = 3 * 5
    // and 35 = 5 * 7 (with complements); Singer at 3, 7, 15, 31. 6 + 6 + 2 + 2 + 4 = 20 matrices.
    let o = run(
        "dmbc_rows_equidistant",
        "dmbcs = \"hadamard-attaining\"\nfamilies = [\"paley-zero\", \"paley\", \"twin-prime-complement\", \"twin-prime\", \"singer\"]\nbelow = 40\norders = [3, 8]\n",
    );
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
    assert!(
        o.summary.contains("all 20 transfer matrices") && o.summary.contains("up to n = 35"),
        "{}",
        o.summary
    );
    // Orders 3..=8: only 3 and 7 are 3 mod 4 with a difference set; (n+1)/2 is not even an
    // integer at the even orders.
    let e = run(
        "dmbc_rows_equidistant",
        "dmbcs = \"every-order\"\nfamilies = [\"paley\"]\nbelow = 40\norders = [3, 8]\n",
    );
    assert_eq!(e.verdict, Verdict::Refuted);
    assert!(
        e.summary.contains("4 of 6 transfer matrices") && e.summary.contains("only at n = [3, 7]"),
        "{}",
        e.summary
    );
}

#[test]
fn glass_frame_count_names_the_inert_end_elements() {
    // n = 2: three elements; the end ones are crossed only by the straight rays (pixel 0 to 0,
    // 1 to 1), so 2^3 frames give 2^1 glass matrices; the 8 occluders are all different.
    let o = run(
        "glass_frame_count",
        "ns = [2]\nthicknesses = [0.5]\nindices = [1.5]\nwidth = 1.0\ndistance = 1.0\n",
    );
    assert_eq!(o.verdict, Verdict::HoldsCorrected, "{}", o.summary);
    assert!(
        o.summary.contains("1 of 1 settings") && o.summary.contains("1/4 as many") && o.summary.contains("[0, 2] of 3"),
        "{}",
        o.summary
    );
}

#[test]
fn focal_points_count_tilted_and_parallel_edges() {
    // 8 edges, every fourth parallel: edges 3 and 7, so 6 tilted; 3 lights each.
    let o = run(
        "focal_points",
        "edges = 8\nlights = 3\nbound = 50\ndenominator = 3\nseed = 1\nheight = 2\nslope_denominators = [1, 5]\n",
    );
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
    assert!(
        o.summary.contains("all 18 shadows of 6 tilted edges")
            && o.summary.contains("all 6 shadows of 2 parallel edges"),
        "{}",
        o.summary
    );
    // Rising 1 in d from height 2 meets the floor 2d away.
    assert!(o.summary.contains("distance 2, 10 for d = [1, 5]"), "{}", o.summary);
}

#[test]
fn lens_redirect_names_the_crossover_it_computes() {
    // n = 4, beta = 0.1 (u_k = 2k/n capped at 1: d = (1, beta^(1/2), beta, beta^(1/2))), bins of
    // 2 against the lens. The crossover is recomputed here from the 4 x 4 determinants directly.
    let o = run(
        "lens_redirect",
        "transfer = \"general\"\nn = 4\nbetas = [0.1]\nexponent = \"two-k-over-n\"\nz = \"one\"\ngammas = [1.0]\nsamples = 1\nseed = 1\nmax_bin = 2\nbracket = [1e-6, 1e6]\ntol_bits = 1e-9\n",
    );
    assert_eq!(o.verdict, Verdict::Refuted, "{}", o.summary);
    assert!(
        o.summary.contains("1 of 1 (prior, bin) pairs cross over"),
        "{}",
        o.summary
    );
    let n = 4usize;
    let b: f64 = 0.1;
    let d = [1.0, b.sqrt(), b, b.sqrt()];
    let col: Vec<f64> = (0..n)
        .map(|m| {
            (0..n)
                .map(|k| d[k] * (2.0 * std::f64::consts::PI * (k * m) as f64 / n as f64).cos())
                .sum::<f64>()
                / n as f64
        })
        .collect();
    let q = nalgebra::DMatrix::from_fn(n, n, |i, j| col[(i + n - j) % n]);
    let bin = nalgebra::DMatrix::from_fn(n, n, |i, j| if i == 2 * (j / 2) { 1.0 } else { 0.0 });
    let mi = |a: &nalgebra::DMatrix<f64>, g: f64| {
        (nalgebra::DMatrix::identity(n, n) + a * &q * a.transpose() * g)
            .determinant()
            .log2()
    };
    let lens = nalgebra::DMatrix::identity(n, n);
    let (mut lo, mut hi) = (1e-6f64, 1e6f64);
    for _ in 0..200 {
        let m = (lo * hi).sqrt();
        if mi(&bin, m) > mi(&lens, m) {
            lo = m
        } else {
            hi = m
        }
    }
    let expected = format!("at theta/W = {:.4}", lo);
    assert!(o.summary.contains(&expected), "{} (expected {expected})", o.summary);
}

/// `stereo-single-error-bias` names the depth bias at each point: at depth 1, x = 0.5, with
/// dy = 0.02 at both edges, recomputed here from the authors' printed form (adamyedidia/lux
/// `computePhi`: beta = atan2(dx, dy), maxLight = r - dy tan(theta) + dx, f = r - maxLight / 2,
/// phi = theta + asin(|d| sin(theta - beta) / f); the placed corner is on the dark side here)
/// and triangulated by hand.
#[test]
fn stereo_single_error_names_the_bias_the_printed_form_gives() {
    let o = run(
        "stereo_single_error",
        "baseline = 1.0\nr = 1.0\ndepths = [1.0]\nerrors = [[0.0, 0.02, 0.0, 0.02]]\nlateral = [0.5]\nsystematic = 0.001\nsymmetry_tol = 1e-9\n",
    );
    let (dx, dy, r) = (0.0f64, 0.02f64, 1.0f64);
    let theta = 0.5f64.atan2(1.0); // both edges see the middle of the door at the same angle
    let beta = dx.atan2(dy);
    let max_light = r - dy * theta.tan() + dx;
    let f = r - max_light / 2.0;
    let phi = theta + ((dx * dx + dy * dy).sqrt() * (theta - beta).sin() / f).asin();
    let z = 1.0 / (2.0 * phi.tan());
    let want = format!("{:+.4} at (x 0.5, z 1)", z - 1.0);
    assert!(o.summary.contains(&want), "{want} not in {}", o.summary);
    assert_eq!(o.verdict, Verdict::Holds, "{}", o.summary);
}

/// `corner-error-mean` counts the angles it keeps: of theta = 5, 50 and 99 pi / 200 at
/// sigma = 0.01 (first-order standard deviation 2 sigma = 0.02), a clip margin of 3 standard
/// deviations (0.06 rad) keeps 5 pi / 200 = 0.0785 and 50 pi / 200 and drops 99 pi / 200, which
/// is 0.0157 from pi/2.
#[test]
fn corner_error_mean_counts_the_unclipped_angles() {
    let o = run(
        "corner_error_mean",
        "estimate = \"geometric\"\nr = 1.0\nsigmas = [[0.01, 0.01]]\ntheta_k = [5, 50, 99]\ntheta_steps = 200\nsamples = 2000\nseed = 1\nz = 4.0\nclip_margin = 3.0\nlaw_tol = 0.25\n",
    );
    assert!(o.summary.contains(" of 2 angles"), "{}", o.summary);
}
