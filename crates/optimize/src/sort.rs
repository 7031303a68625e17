//! Fast non-dominated sorting and crowding distance (Deb et al. 2002, sections III-A and III-B),
//! and the constrained sort of Deb (2000): feasible designs by Pareto fronts, then infeasible
//! ones by increasing constraint violation.

/// Whether `a` Pareto-dominates `b` (no worse in every objective, better in one; minimisation).
#[inline]
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            strictly = true;
        }
    }
    strictly
}

/// Deb's fast non-dominated sort of `n` points stored row-wise in `objectives` (`n * m`).
/// Returns the fronts as index lists, best first; indices ascend within a front.
pub fn fast_non_dominated_sort(objectives: &[f64], m: usize) -> Vec<Vec<usize>> {
    let n = objectives.len() / m;
    let row = |i: usize| &objectives[i * m..(i + 1) * m];
    let mut dominated_by_count = vec![0usize; n];
    let mut dominates_list: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if dominates(row(i), row(j)) {
                dominates_list[i].push(j);
                dominated_by_count[j] += 1;
            } else if dominates(row(j), row(i)) {
                dominates_list[j].push(i);
                dominated_by_count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by_count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominates_list[i] {
                dominated_by_count[j] -= 1;
                if dominated_by_count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// Fronts under Deb's constrained domination (Deb 2000, "An efficient constraint handling
/// method for genetic algorithms"): a feasible design (violation 0) beats an infeasible one, two
/// infeasible designs compare by their violation alone, two feasible ones by Pareto dominance.
/// So the feasible designs' fronts come first, as [`fast_non_dominated_sort`] gives them, then
/// one front per distinct violation, smallest first. Indices ascend within a front. With every
/// violation 0 this is [`fast_non_dominated_sort`].
pub fn constrained_non_dominated_sort(
    objectives: &[f64],
    m: usize,
    violation: &[f64],
) -> Vec<Vec<usize>> {
    if violation.iter().all(|&v| v == 0.0) {
        return fast_non_dominated_sort(objectives, m);
    }
    let feasible: Vec<usize> = (0..violation.len())
        .filter(|&i| violation[i] == 0.0)
        .collect();
    let rows: Vec<f64> = feasible
        .iter()
        .flat_map(|&i| objectives[i * m..(i + 1) * m].iter().copied())
        .collect();
    let mut fronts: Vec<Vec<usize>> = fast_non_dominated_sort(&rows, m)
        .into_iter()
        .map(|front| front.into_iter().map(|k| feasible[k]).collect())
        .collect();
    let mut infeasible: Vec<usize> = (0..violation.len())
        .filter(|&i| violation[i] != 0.0)
        .collect();
    infeasible.sort_by(|&a, &b| violation[a].total_cmp(&violation[b]).then(a.cmp(&b)));
    for i in infeasible {
        match fronts.last_mut() {
            Some(last) if violation[last[0]] != 0.0 && violation[last[0]] == violation[i] => {
                last.push(i)
            }
            _ => fronts.push(vec![i]),
        }
    }
    fronts
}

/// Crowding distance of each member of `front` (indices into `objectives`), in front order.
/// Boundary points of every objective get `+inf`; an objective with zero range adds nothing.
pub fn crowding_distance(objectives: &[f64], m: usize, front: &[usize]) -> Vec<f64> {
    let k = front.len();
    let mut distance = vec![0.0; k];
    if k <= 2 {
        distance.iter_mut().for_each(|d| *d = f64::INFINITY);
        return distance;
    }
    let mut order: Vec<usize> = (0..k).collect();
    for obj in 0..m {
        let value = |p: usize| objectives[front[p] * m + obj];
        // Stable sort with index tie-break: deterministic whatever the input order.
        order.sort_by(|&a, &b| value(a).total_cmp(&value(b)).then(front[a].cmp(&front[b])));
        let lo = value(order[0]);
        let hi = value(order[k - 1]);
        distance[order[0]] = f64::INFINITY;
        distance[order[k - 1]] = f64::INFINITY;
        let range = hi - lo;
        // Skip a zero range, and a NaN one (infinite objectives: inf - inf).
        if range.is_nan() || range <= 0.0 {
            continue;
        }
        for p in 1..k - 1 {
            distance[order[p]] += (value(order[p + 1]) - value(order[p - 1])) / range;
        }
    }
    distance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feasible_fronts_then_infeasible_by_violation() {
        // Four designs, two objectives: 0 and 1 feasible (1 dominates 0), 2 and 3 infeasible.
        let f = [2.0, 2.0, 1.0, 1.0, 0.0, 0.0, f64::NAN, f64::NAN];
        let fronts = constrained_non_dominated_sort(&f, 2, &[0.0, 0.0, 0.5, f64::INFINITY]);
        assert_eq!(fronts, vec![vec![1], vec![0], vec![2], vec![3]]);
        let ties = constrained_non_dominated_sort(&f, 2, &[0.0, 0.0, 0.5, 0.5]);
        assert_eq!(ties, vec![vec![1], vec![0], vec![2, 3]]);
        let free = constrained_non_dominated_sort(&f[..6], 2, &[0.0; 3]);
        assert_eq!(free, fast_non_dominated_sort(&f[..6], 2));
    }
}
