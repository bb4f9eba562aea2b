//! Every family's first members are difference sets with the promised
//! parameters (claims `hadamard-circulant-core`, `quartic-octic-flat`).

use umbra::exact::diffset::flatness_1d;
use umbra::families::{Family, ALL_FAMILIES};

#[test]
fn first_members_of_every_family_are_certified() {
    for f in ALL_FAMILIES {
        let ns = f.admissible_below(30_000);
        assert!(!ns.is_empty(), "{} has no member below 30000", f.name());
        for &n in ns.iter().take(4) {
            let c = f.construct(n).unwrap();
            let got = flatness_1d(&c.seq).difference_set;
            assert_eq!(got, Some(c.claimed), "{} at n = {n}", f.name());
        }
    }
}

#[test]
fn thesis_examples_of_quartic_and_octic_families() {
    // Thesis 3.9: 37 and 101 (about 1/4), 73 and 26041 (about 1/8).
    assert!(Family::ChowlaQuartic.admissible(37).is_ok());
    assert!(Family::ChowlaQuartic.admissible(101).is_ok());
    assert!(Family::LehmerOctic.admissible(73).is_ok());
    assert!(Family::LehmerOcticZero.admissible(26041).is_ok());
    assert!(Family::LehmerOctic.admissible(26041).is_err());
}

#[test]
fn inadmissible_lengths_name_the_condition() {
    let e = Family::Paley.construct(13).unwrap_err();
    assert!(e.to_string().contains("3 mod 4"), "{e}");
    let e = Family::Singer.construct(10).unwrap_err();
    assert!(e.to_string().contains("2^m - 1"), "{e}");
}

/// The DC terms `xor-2d-flat` reports: the XOR product of flat sequences of lengths n and m
/// (weights (n+1)/2, (m+1)/2) has (nm - 1)/2 ones and its complement (XNOR) (nm + 1)/2, counted
/// here by the independent count k_a (m - k_b) + (n - k_a) k_b of unequal pairs.
#[test]
fn xor_and_xnor_products_have_the_dc_terms_the_claim_reports() {
    use umbra::families::xor2d::xor_outer;
    use umbra::families::Family;
    for (fa, n, fb, m) in [
        (Family::PaleyZero, 7u64, Family::Singer, 15u64),
        (Family::PaleyZero, 11, Family::PaleyZero, 19),
        (Family::Singer, 31, Family::TwinPrimeComplement, 35),
    ] {
        let a = fa.construct(n).unwrap().seq;
        let b = fb.construct(m).unwrap().seq;
        let (ka, kb) = (
            a.iter().map(|&x| x as u64).sum::<u64>(),
            b.iter().map(|&x| x as u64).sum::<u64>(),
        );
        assert_eq!((ka, kb), ((n + 1) / 2, (m + 1) / 2));
        let xor_ones = xor_outer(&a, &b).iter().map(|&x| x as u64).sum::<u64>();
        assert_eq!(xor_ones, ka * (m - kb) + (n - ka) * kb);
        assert_eq!(2 * xor_ones, n * m - 1, "n = {n}, m = {m}");
        assert_eq!(2 * (n * m - xor_ones), n * m + 1);
    }
}
