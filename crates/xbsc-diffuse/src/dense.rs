//! Dense Cholesky factorisation in `f64`, for small symmetric positive definite systems (the
//! fronts of the direct solver).

/// Factors the `n x n` row-major matrix `a` in place into its lower Cholesky factor `L`
/// (`A = L L^T`), reading and writing the lower triangle only. Returns `false` when a pivot is
/// not positive (the matrix is not positive definite).
pub(crate) fn cholesky_in_place(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let row_j = &mut rest[..n];
        // Row j of L left of the diagonal: L[j][k] = (A[j][k] - sum_{m<k} L[j][m] L[k][m]) / L[k][k].
        for k in 0..j {
            let row_k = &done[k * n..k * n + n];
            let dot: f64 = row_j[..k].iter().zip(&row_k[..k]).map(|(x, y)| x * y).sum();
            row_j[k] = (row_j[k] - dot) / row_k[k];
        }
        let pivot = row_j[j] - row_j[..j].iter().map(|x| x * x).sum::<f64>();
        // Also false for NaN.
        if pivot.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        row_j[j] = pivot.sqrt();
    }
    true
}

#[cfg(test)]
/// Solves `L L^T x = b` in place for one right-hand side, given the factor from
/// [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let row = &l[i * n..i * n + n];
        let dot: f64 = row[..i].iter().zip(&b[..i]).map(|(x, y)| x * y).sum();
        b[i] = (b[i] - dot) / row[i];
    }
    for i in (0..n).rev() {
        b[i] /= l[i * n + i];
        let value = b[i];
        for k in 0..i {
            b[k] -= l[i * n + k] * value;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_system() {
        // A = [[4, 2, 0], [2, 5, 1], [0, 1, 3]], x = [1, -2, 3] gives b = A x.
        let mut a = vec![4.0, 2.0, 0.0, 2.0, 5.0, 1.0, 0.0, 1.0, 3.0];
        assert!(cholesky_in_place(&mut a, 3));
        let mut b = vec![0.0, -5.0, 7.0];
        cholesky_solve(&a, 3, &mut b);
        for (got, want) in b.iter().zip([1.0, -2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let mut a = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_in_place(&mut a, 2));
    }
}
