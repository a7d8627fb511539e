//! The Pareto front of two criteria to minimise: the points that no other point beats in one
//! criterion without losing in the other.

/// Whether each point is on the front of `points` (x, y), both to be minimised: true unless some
/// other point is at least as good in both and better in one. Equal points share their fate; a
/// point with a NaN is never on the front. O(n log n).
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    let mut order: Vec<usize> = (0..points.len()).filter(|&i| !points[i].0.is_nan() && !points[i].1.is_nan()).collect();
    order.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0).then(points[a].1.total_cmp(&points[b].1)));
    let mut on_front = vec![false; points.len()];
    // The lowest y among the points with a smaller x than the current group's.
    let mut best_before = f64::INFINITY;
    let mut group = 0;
    while group < order.len() {
        let x = points[order[group]].0;
        let end = group + order[group..].iter().take_while(|&&i| points[i].0 == x).count();
        // Sorted by y within the group: its first point has the group's lowest y.
        let lowest = points[order[group]].1;
        if lowest < best_before {
            for &i in &order[group..end] {
                on_front[i] = points[i].1 == lowest;
            }
        }
        best_before = best_before.min(lowest);
        group = end;
    }
    on_front
}

#[cfg(test)]
mod tests {
    use super::front;

    /// The definition, point against point.
    fn by_definition(points: &[(f64, f64)]) -> Vec<bool> {
        points
            .iter()
            .map(|&(x, y)| {
                !x.is_nan() && !y.is_nan() && !points.iter().any(|&(a, b)| a <= x && b <= y && (a < x || b < y))
            })
            .collect()
    }

    #[test]
    fn known_points() {
        // A staircase (1,5) (2,3) (4,1), with points behind it, one tied in x, one tied in y,
        // a duplicate of a front point, and a NaN.
        let points = [
            (2.0, 3.0),
            (1.0, 5.0),
            (4.0, 1.0),
            (3.0, 4.0),
            (2.0, 3.5),
            (5.0, 1.0),
            (1.0, 5.0),
            (f64::NAN, 0.0),
            (6.0, 6.0),
        ];
        let expected = [true, true, true, false, false, false, true, false, false];
        assert_eq!(front(&points), expected);
        assert_eq!(by_definition(&points), expected);
    }

    #[test]
    fn edge_cases() {
        assert_eq!(front(&[]), Vec::<bool>::new());
        assert_eq!(front(&[(1.0, 1.0)]), [true]);
        // One point better in both beats all.
        assert_eq!(front(&[(2.0, 2.0), (1.0, 1.0), (3.0, 0.5)]), [false, true, true]);
        // A vertical line: only its bottom; a horizontal line: only its left end.
        assert_eq!(front(&[(1.0, 3.0), (1.0, 2.0), (1.0, 1.0)]), [false, false, true]);
        assert_eq!(front(&[(3.0, 1.0), (2.0, 1.0), (1.0, 1.0)]), [false, false, true]);
    }

    #[test]
    fn agrees_with_the_definition_on_a_scatter() {
        // A deterministic pseudo-random cloud with many ties (values on a coarse lattice).
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 33) % 20) as f64
        };
        let points: Vec<(f64, f64)> = (0..400).map(|_| (next(), next())).collect();
        assert_eq!(front(&points), by_definition(&points));
    }
}
