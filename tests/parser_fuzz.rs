//! Fuzzing the mask parsers with proptest: no input may panic; every failure is
//! a typed error.

use proptest::prelude::*;
use umbra::mask::npy::{npy_bytes, parse_npy};
use umbra::mask::{parse_seq, parse_text};

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let _ = parse_npy(&bytes);
        let s = String::from_utf8_lossy(&bytes);
        let _ = parse_text(&s);
        let _ = parse_seq(&s);
    }

    #[test]
    fn mutated_npy_never_panics(
        descr in prop::sample::select(vec!["|b1", "<i8", ">i4", "<f8", ">f4", "|u1", "<u2", "<c8", "xx", "<f2"]),
        shape in prop::sample::select(vec!["(6,)", "(2, 3)", "(3, 2)", "()", "(1, 1, 6)", "(999999999999, 99999999)", "(a,)", "(-1,)"]),
        fortran in any::<bool>(),
        data in prop::collection::vec(any::<u8>(), 0..64),
        flip in 0usize..200,
        val in any::<u8>(),
    ) {
        let mut bytes = npy_bytes(descr, fortran, shape, &data);
        if flip < bytes.len() {
            bytes[flip] = val;
        }
        let _ = parse_npy(&bytes);
    }

    #[test]
    fn text_with_valid_cells_round_trips(rows in 1usize..6, cols in 2usize..9, cells in prop::collection::vec(0u8..2, 54)) {
        let text: String = (0..rows)
            .map(|i| (0..cols).map(|j| cells[i * 9 + j].to_string()).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
            .join("\n");
        let m = parse_text(&text).unwrap();
        prop_assert_eq!((m.rows, m.cols), (rows, cols));
        for i in 0..rows {
            for j in 0..cols {
                prop_assert_eq!(m.cells[i * cols + j] as u8, cells[i * 9 + j], "cell ({}, {})", i, j);
            }
        }
    }
}
