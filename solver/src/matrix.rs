//! Coordinate (triplet) matrices: the Jacobian of the kept rows and the
//! lower triangle of the Hessian of the Lagrangian, as the linear solvers see
//! them. Duplicate entries are summed by every consumer.

use nalgebra::DMatrix;

/// A general `nrows x ncols` matrix in triplet form.
#[derive(Clone, Debug)]
pub(crate) struct Coo {
    pub(crate) nrows: usize,
    pub(crate) ncols: usize,
    pub(crate) rows: Vec<usize>,
    pub(crate) cols: Vec<usize>,
    pub(crate) vals: Vec<f64>,
}

impl Coo {
    /// An all-zero matrix with the given pattern.
    pub(crate) fn new(nrows: usize, ncols: usize, pattern: &[(usize, usize)]) -> Self {
        Self {
            nrows,
            ncols,
            rows: pattern.iter().map(|p| p.0).collect(),
            cols: pattern.iter().map(|p| p.1).collect(),
            vals: vec![0.0; pattern.len()],
        }
    }

    /// `A x`.
    pub(crate) fn mul(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.nrows];
        for k in 0..self.vals.len() {
            y[self.rows[k]] += self.vals[k] * x[self.cols[k]];
        }
        y
    }

    /// `A^T y`.
    pub(crate) fn tr_mul(&self, y: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.ncols];
        for k in 0..self.vals.len() {
            x[self.cols[k]] += self.vals[k] * y[self.rows[k]];
        }
        x
    }

    /// Dense copy (duplicates summed).
    pub(crate) fn to_dense(&self) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(self.nrows, self.ncols);
        for k in 0..self.vals.len() {
            a[(self.rows[k], self.cols[k])] += self.vals[k];
        }
        a
    }

    /// `max_j |A_ij|` of every row (duplicates not summed: a scaling measure).
    pub(crate) fn row_amax(&self) -> Vec<f64> {
        let mut m = vec![0.0f64; self.nrows];
        for k in 0..self.vals.len() {
            m[self.rows[k]] = m[self.rows[k]].max(self.vals[k].abs());
        }
        m
    }
}

/// A symmetric `n x n` matrix: lower-triangle triplets (`row >= col`) plus
/// an extra diagonal.
#[derive(Clone, Debug)]
pub(crate) struct SymCoo {
    pub(crate) lower: Coo,
    pub(crate) diag: Vec<f64>,
}

impl SymCoo {
    /// Zero values on the lower-triangle `pattern`.
    pub(crate) fn new(n: usize, pattern: &[(usize, usize)]) -> Self {
        Self {
            lower: Coo::new(n, n, pattern),
            diag: vec![0.0; n],
        }
    }

    /// The full lower triangle of a dense symmetric matrix.
    pub(crate) fn from_dense(a: &DMatrix<f64>) -> Self {
        let n = a.nrows();
        let pattern = dense_lower(n);
        let mut s = Self::new(n, &pattern);
        for (k, &(i, j)) in pattern.iter().enumerate() {
            s.lower.vals[k] = a[(i, j)];
        }
        s
    }

    /// Size `n`.
    pub(crate) fn n(&self) -> usize {
        self.diag.len()
    }

    /// `A x`.
    pub(crate) fn mul(&self, x: &[f64]) -> Vec<f64> {
        let l = &self.lower;
        let mut y: Vec<f64> = self.diag.iter().zip(x).map(|(d, x)| d * x).collect();
        for k in 0..l.vals.len() {
            let (i, j, v) = (l.rows[k], l.cols[k], l.vals[k]);
            y[i] += v * x[j];
            if i != j {
                y[j] += v * x[i];
            }
        }
        y
    }

    /// Dense copy (both triangles).
    pub(crate) fn to_dense(&self) -> DMatrix<f64> {
        let n = self.n();
        let mut a = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&self.diag));
        let l = &self.lower;
        for k in 0..l.vals.len() {
            let (i, j, v) = (l.rows[k], l.cols[k], l.vals[k]);
            a[(i, j)] += v;
            if i != j {
                a[(j, i)] += v;
            }
        }
        debug_assert_eq!(a.nrows(), n);
        a
    }
}

/// The lower triangle of an `n x n` matrix, row-major: the Hessian structure
/// ([`crate::Nlp::hessian_structure`]) of a problem with a dense Hessian.
pub fn dense_lower(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_match_the_dense_matrices() {
        let a = Coo {
            nrows: 2,
            ncols: 3,
            rows: vec![0, 1, 1, 0],
            cols: vec![0, 2, 1, 0],
            vals: vec![1.0, 2.0, -3.0, 0.5],
        };
        let x = [1.0, 2.0, 3.0];
        let d = a.to_dense();
        let y = &d * nalgebra::DVector::from_column_slice(&x);
        assert_eq!(a.mul(&x), y.as_slice());
        assert_eq!(a.mul(&x), vec![1.5, 0.0]);
        let t = d.tr_mul(&nalgebra::DVector::from_column_slice(&[1.0, -1.0]));
        assert_eq!(a.tr_mul(&[1.0, -1.0]), t.as_slice());
        let mut s = SymCoo::new(2, &[(1, 0), (1, 1)]);
        s.lower.vals = vec![2.0, 3.0];
        s.diag = vec![1.0, 1.0];
        assert_eq!(s.mul(&[1.0, 1.0]), vec![3.0, 6.0]);
        let sd = s.to_dense();
        assert_eq!(sd[(0, 1)], 2.0);
        assert_eq!(SymCoo::from_dense(&sd).to_dense(), sd);
    }
}
