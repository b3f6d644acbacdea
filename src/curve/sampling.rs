//! Point sampling along a stroke by the cost of eq. (11) (image paper §5.1).

/// eq. (11): s_{i,i+1} = l_{i,i+1} · δ_{i,i+1} · δ_{i+1,last}, with
/// δ_{i,j} = 1 − |n_i·n_j| / 2.
///
/// The printed text garbles the definitions ("δ_ij = 1 − |n_i·n_j|/2 · l_ij+1
/// is the distance between p_i and p_{i+1} · p_last"). We read them as in
/// eq. (5): δ from the normals, l_{i,i+1} the distance between consecutive
/// points, and p_last the last point sampled so far. Straight runs then cost
/// l/4 per step and bends up to l, so samples crowd where normals turn.
pub fn sampling_cost(l: f32, n_i: [f32; 2], n_next: [f32; 2], n_last: [f32; 2]) -> f32 {
    let delta = |a: [f32; 2], b: [f32; 2]| 1.0 - 0.5 * (a[0] * b[0] + a[1] * b[1]).abs();
    l * delta(n_i, n_next) * delta(n_next, n_last)
}

/// Every how many points a sample is taken regardless of cost (§5.1: 10).
pub const REGULAR_SAMPLE_EVERY: usize = 10;

/// The indices of the points of a stroke to keep. The first point is
/// sampled; walking along, the next point is sampled when the cost
/// accumulated since the last sample exceeds half the natural logarithm of
/// the stroke's length, or when `REGULAR_SAMPLE_EVERY` points have passed;
/// the last point is always kept (a closed stroke's first point closes it).
pub fn sample_points(points: &[[f32; 2]], normals: &[[f32; 2]], closed: bool) -> Vec<usize> {
    let n = points.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let dist = |a: [f32; 2], b: [f32; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let mut length: f32 = points.windows(2).map(|p| dist(p[0], p[1])).sum();
    if closed {
        length += dist(points[n - 1], points[0]);
    }
    let threshold = 0.5 * length.max(1.0).ln();
    let mut kept = vec![0];
    let mut last = 0;
    let mut cumulative = 0.0;
    for i in 0..n - 1 {
        cumulative += sampling_cost(
            dist(points[i], points[i + 1]),
            normals[i],
            normals[i + 1],
            normals[last],
        );
        if cumulative > threshold || i + 1 - last >= REGULAR_SAMPLE_EVERY {
            kept.push(i + 1);
            last = i + 1;
            cumulative = 0.0;
        }
    }
    if closed {
        // The closing point is the first one; drop a sample crowding it.
        if kept.len() > 3
            && n - 1 - kept[kept.len() - 1] == 0
            && dist(points[n - 1], points[0]) < 1.5
        {
            kept.pop();
        }
    } else if last != n - 1 {
        kept.push(n - 1);
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_strokes_are_sampled_sparsely_and_bends_densely() {
        let straight: Vec<[f32; 2]> = (0..60).map(|x| [x as f32, 0.0]).collect();
        let flat_normals = vec![[0.0, 1.0]; 60];
        let sparse = sample_points(&straight, &flat_normals, false);
        assert_eq!(sparse[0], 0);
        assert_eq!(*sparse.last().unwrap(), 59);
        // Never more than 10 points apart, never every point.
        assert!(sparse
            .windows(2)
            .all(|w| w[1] - w[0] <= REGULAR_SAMPLE_EVERY));
        assert!(sparse.len() < 15, "{sparse:?}");

        let turning: Vec<[f32; 2]> = (0..60).map(|k| [k as f32, 0.0]).collect();
        let turning_normals: Vec<[f32; 2]> = (0..60)
            .map(|k| {
                let a = k as f32 * 0.4;
                [a.sin(), a.cos()]
            })
            .collect();
        let dense = sample_points(&turning, &turning_normals, false);
        assert!(
            dense.len() > sparse.len(),
            "{} vs {}",
            dense.len(),
            sparse.len()
        );
    }

    #[test]
    fn collinear_normals_cost_a_quarter_of_the_length() {
        let n = [0.0, 1.0];
        assert!((sampling_cost(2.0, n, n, n) - 0.5).abs() < 1e-6);
        assert!((sampling_cost(2.0, n, [1.0, 0.0], n) - 2.0).abs() < 1e-6);
    }
}
