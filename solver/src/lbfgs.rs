//! Limited-memory BFGS approximation of the Hessian of the Lagrangian, kept
//! as a dense matrix (the dense KKT path needs it explicitly).

use std::collections::VecDeque;

use nalgebra::{DMatrix, DVector};

/// Stored pairs `s = x_{k+1} - x_k`, `y = ∇_x L(x_{k+1}) - ∇_x L(x_k)`.
#[derive(Clone, Debug)]
pub(crate) struct Lbfgs {
    memory: usize,
    pairs: VecDeque<(DVector<f64>, DVector<f64>)>,
}

impl Lbfgs {
    pub(crate) fn new(memory: usize) -> Self {
        Self {
            memory,
            pairs: VecDeque::new(),
        }
    }

    /// Record a pair; skipped unless `sᵀy > 1e-8 ‖s‖ ‖y‖` (keeps `B` positive definite).
    pub(crate) fn update(&mut self, s: &[f64], y: &[f64]) {
        let s = DVector::from_column_slice(s);
        let y = DVector::from_column_slice(y);
        let sy = s.dot(&y);
        if sy.is_nan() || sy <= 1e-8 * s.norm() * y.norm() || !sy.is_finite() {
            return;
        }
        if self.pairs.len() == self.memory {
            self.pairs.pop_front();
        }
        self.pairs.push_back((s, y));
    }

    /// The dense approximation `B`, built from `σ I` by the stored BFGS updates.
    pub(crate) fn matrix(&self, n: usize) -> DMatrix<f64> {
        let sigma = match self.pairs.back() {
            Some((s, y)) => (y.dot(y) / s.dot(y)).clamp(1e-8, 1e8),
            None => 1.0,
        };
        let mut b = DMatrix::identity(n, n) * sigma;
        for (s, y) in &self.pairs {
            let bs = &b * s;
            let sbs = s.dot(&bs);
            if sbs <= 0.0 {
                continue;
            }
            b -= &bs * bs.transpose() / sbs;
            b += y * y.transpose() / s.dot(y);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// BFGS satisfies the secant equation `B s = y` for the newest pair.
    #[test]
    fn secant_equation_holds() {
        let mut l = Lbfgs::new(3);
        l.update(&[1.0, 0.0], &[2.0, 0.5]);
        l.update(&[0.3, 1.0], &[1.1, 3.0]);
        let b = l.matrix(2);
        let bs = &b * DVector::from_column_slice(&[0.3, 1.0]);
        assert!((bs[0] - 1.1).abs() < 1e-12 && (bs[1] - 3.0).abs() < 1e-12);
    }
}
