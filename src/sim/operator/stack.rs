//! Several scene planes seen at once (thesis 3.16): `y = sum_l A_l x_l`, `x = [x_1; x_2; ...]`.

use super::Operator;

/// `sum_l A_l x_l`.
pub(super) fn apply(parts: &[Operator], rows: usize, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; rows];
    let mut off = 0;
    for p in parts {
        let part = p.apply(&x[off..off + p.cols()]);
        y.iter_mut().zip(part).for_each(|(a, b)| *a += b);
        off += p.cols();
    }
    y
}

/// `[A_1^T y; A_2^T y; ...]`.
pub(super) fn apply_t(parts: &[Operator], y: &[f64]) -> Vec<f64> {
    parts.iter().flat_map(|p| p.apply_t(y)).collect()
}

/// Cost of one product: the planes' costs summed.
pub(super) fn cost(parts: impl Iterator<Item = super::Cost>) -> super::Cost {
    parts.fold(super::Cost { flops: 0.0, bytes: 0.0 }, |a, b| super::Cost {
        flops: a.flops + b.flops,
        bytes: a.bytes.max(b.bytes),
    })
}
