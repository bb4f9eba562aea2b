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

/// Several scene planes seen at once (thesis 3.16): the planes' operators, each taking its own
/// block of the scene vector.
impl super::Representation for Vec<Operator> {
    fn rows(&self) -> usize {
        self.first().map_or(0, |p| p.rows())
    }
    fn cols(&self) -> usize {
        self.iter().map(|p| p.cols()).sum()
    }
    fn kind(&self) -> &'static str {
        super::kind::STACK
    }
    fn cost(&self) -> super::Cost {
        cost(self.iter().map(|p| p.cost()))
    }
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        apply(self, super::Representation::rows(self), x)
    }
    fn apply_t(&self, y: &[f64]) -> Vec<f64> {
        apply_t(self, y)
    }
}
