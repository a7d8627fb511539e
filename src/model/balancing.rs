//! Parlett & Reinsch's balancing (as LAPACK's gebal), shared by the comfort panels' exponentials
//! and the vibration modes' eigenvalues: a diagonal similarity of powers of two, so exact.

use nalgebra::SMatrix;

/// A diagonal D, powers of two, that balances M (Parlett & Reinsch's iteration, as LAPACK's
/// gebal): each state's row and column of D⁻¹MD get comparable 1-norms.
pub fn balancing<const K: usize>(m: &SMatrix<f64, K, K>) -> [f64; K] {
    let mut d = [1.0; K];
    for _ in 0..32 {
        let mut converged = true;
        for i in 0..K {
            let (mut column, mut row) = (0.0, 0.0);
            for j in (0..K).filter(|&j| j != i) {
                column += (m[(j, i)] * d[i] / d[j]).abs();
                row += (m[(i, j)] * d[j] / d[i]).abs();
            }
            if column == 0.0 || row == 0.0 || !(column + row).is_finite() {
                continue;
            }
            let mut f = 1.0;
            let (mut c, r) = (column, row);
            while c < r / 2.0 {
                c *= 4.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 4.0;
                f /= 2.0;
            }
            // Scale only where it shrinks the sum of the two norms by a fair margin.
            if (column * f + row / f) < 0.95 * (column + row) {
                d[i] *= f;
                converged = false;
            }
        }
        if converged {
            break;
        }
    }
    d
}
