//! Least-squares cubic Béziers through a run of samples with known
//! tangents, for [`super::refit`]: the classic fit of digitized curves
//! (Schneider, *Graphics Gems* 1990) with the source curve's own tangents.
//!
//! A piece from sample i to sample j is the cubic P₀ = pᵢ, P₁ = P₀ + α₁tᵢ,
//! P₂ = P₃ − α₂tⱼ, P₃ = pⱼ, with tᵢ, tⱼ the unit tangents of the source
//! there; α₁, α₂ minimise Σ |Q(u_k) − p_k|² over the samples between, u_k
//! their chord-length parameters, improved by Newton steps toward each
//! sample's nearest point on Q while that helps. When a sample stays farther than the
//! tolerance, the run is split at the farthest sample and both halves are
//! fitted with the source's tangent there, so the pieces meet with one
//! tangent (G1). Adjacent pieces are then merged wherever one cubic over
//! both is within the tolerance. Every split shortens a run, so the work
//! is bounded by the number of samples.

use kurbo::{BezPath, CubicBez, ParamCurve, ParamCurveDeriv, Point, Vec2};

/// A point of the source curve and its unit tangent (direction of travel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Where the source curve passes.
    pub point: Point,
    /// The source's unit tangent there.
    pub tangent: Vec2,
}

/// Newton steps on the parameters, at most, before a run is split.
const REPARAMETERISE: usize = 12;

/// Reparameterising goes on while each step takes at least this share off
/// the worst squared error.
const PROGRESS: f64 = 0.02;

/// Appends to `out` (whose current point is `samples[0].point`) cubics
/// through `samples` within `tolerance` of every sample, G1 at the joins.
pub fn fit_section(samples: &[Sample], tolerance: f64, out: &mut BezPath) {
    if samples.len() < 2 {
        return;
    }
    let mut pieces = Vec::new();
    split_fit(samples, 0, samples.len() - 1, tolerance, &mut pieces);
    merge(samples, tolerance, &mut pieces);
    for (_, _, c) in pieces {
        out.curve_to(c.p1, c.p2, c.p3);
    }
}

/// A fitted piece: its first and last sample and its cubic.
type Piece = (usize, usize, CubicBez);

/// Fits samples `i..=j`, splitting at the worst sample until every piece
/// is within `tolerance`.
fn split_fit(s: &[Sample], i: usize, j: usize, tolerance: f64, pieces: &mut Vec<Piece>) {
    // An explicit stack (last pushed, first fitted) keeps pieces in order
    // without recursion as deep as the run is long.
    let mut stack = vec![(i, j)];
    while let Some((i, j)) = stack.pop() {
        match fit_one(s, i, j, tolerance) {
            Ok(c) => pieces.push((i, j, c)),
            Err(worst) => {
                let k = worst.clamp(i + 1, j - 1);
                stack.push((k, j));
                stack.push((i, k));
            }
        }
    }
}

/// Merges neighbouring pieces wherever one cubic over both fits.
fn merge(s: &[Sample], tolerance: f64, pieces: &mut Vec<Piece>) {
    let mut k = 0;
    while k + 1 < pieces.len() {
        let (i, _, _) = pieces[k];
        let (_, j, _) = pieces[k + 1];
        match fit_one(s, i, j, tolerance) {
            Ok(c) => {
                pieces[k] = (i, j, c);
                pieces.remove(k + 1);
                // The merged piece may now merge with the one before.
                k = k.saturating_sub(1);
            }
            Err(_) => k += 1,
        }
    }
}

/// One cubic over samples `i..=j` within `tolerance` of each, or the index
/// of the sample farthest from the best one found. Two samples (or a run
/// whose ends coincide with nothing between) take the straight cubic.
fn fit_one(s: &[Sample], i: usize, j: usize, tolerance: f64) -> Result<CubicBez, usize> {
    let (p0, p3) = (s[i].point, s[j].point);
    let (t0, t1) = (s[i].tangent, s[j].tangent);
    let chord = (p3 - p0).hypot();
    if j == i + 1 {
        return Ok(cubic(p0, p3, t0, t1, chord / 3.0, chord / 3.0));
    }
    let run = &s[i..=j];
    let mut u = chord_parameters(run);
    let tol_sq = tolerance * tolerance;
    let mut worst = (f64::INFINITY, (i + j) / 2);
    for step in 0..=REPARAMETERISE {
        let (a1, a2) = alphas(run, &u, t0, t1);
        let c = cubic(p0, p3, t0, t1, a1, a2);
        let (err, at) = max_error(&c, run, &u);
        if err <= tol_sq {
            return Ok(c);
        }
        let stalled = err > worst.0 * (1.0 - PROGRESS);
        if err < worst.0 {
            worst = (err, i + at);
        }
        if stalled || step == REPARAMETERISE {
            break;
        }
        for (uk, sk) in u.iter_mut().zip(run) {
            *uk = newton(&c, sk.point, *uk);
        }
    }
    Err(worst.1)
}

/// The cubic from `p0` along `t0` to `p3`, arriving along `t1`.
fn cubic(p0: Point, p3: Point, t0: Vec2, t1: Vec2, a1: f64, a2: f64) -> CubicBez {
    CubicBez::new(p0, p0 + t0 * a1, p3 - t1 * a2, p3)
}

/// Chord-length parameters of a run, 0 at its first sample, 1 at its last.
fn chord_parameters(run: &[Sample]) -> Vec<f64> {
    let mut u = Vec::with_capacity(run.len());
    let mut sum = 0.0;
    u.push(0.0);
    for w in run.windows(2) {
        sum += (w[1].point - w[0].point).hypot();
        u.push(sum);
    }
    if sum > 0.0 {
        u.iter_mut().for_each(|x| *x /= sum);
    } else {
        let n = (run.len() - 1) as f64;
        u.iter_mut()
            .enumerate()
            .for_each(|(k, x)| *x = k as f64 / n);
    }
    u
}

/// The least-squares handle lengths α₁, α₂ for parameters `u`, with the
/// chord's third for both where the system is singular or a length comes
/// out too short or negative (the tangents then disagree with the run).
fn alphas(run: &[Sample], u: &[f64], t0: Vec2, t1: Vec2) -> (f64, f64) {
    let p0 = run[0].point.to_vec2();
    let p3 = run[run.len() - 1].point.to_vec2();
    let (mut c00, mut c01, mut c11, mut x0, mut x1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (sk, &t) in run.iter().zip(u) {
        let b = bernstein(t);
        let a1 = t0 * b[1];
        let a2 = -t1 * b[2];
        c00 += a1.dot(a1);
        c01 += a1.dot(a2);
        c11 += a2.dot(a2);
        let rest = sk.point.to_vec2() - (p0 * (b[0] + b[1]) + p3 * (b[2] + b[3]));
        x0 += a1.dot(rest);
        x1 += a2.dot(rest);
    }
    let det = c00 * c11 - c01 * c01;
    let chord = (p3 - p0).hypot();
    let fallback = (chord / 3.0, chord / 3.0);
    if det.abs() < 1e-12 {
        return fallback;
    }
    let a1 = (x0 * c11 - x1 * c01) / det;
    let a2 = (c00 * x1 - c01 * x0) / det;
    let least = 1e-6 * chord;
    let usable = a1 > least && a2 > least && a1.is_finite() && a2.is_finite();
    if !usable {
        return fallback;
    }
    (a1, a2)
}

/// The cubic Bernstein polynomials at `t`.
fn bernstein(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t]
}

/// The largest squared distance from a sample to the cubic at its
/// parameter, and that sample's index in the run.
fn max_error(c: &CubicBez, run: &[Sample], u: &[f64]) -> (f64, usize) {
    let mut worst = (0.0, run.len() / 2);
    for (k, (sk, &t)) in run.iter().zip(u).enumerate().skip(1) {
        if k == run.len() - 1 {
            break;
        }
        let d = (c.eval(t) - sk.point).hypot2();
        if d > worst.0 {
            worst = (d, k);
        }
    }
    worst
}

/// One Newton step of `t` toward the point of `c` nearest `p`.
fn newton(c: &CubicBez, p: Point, t: f64) -> f64 {
    let d1 = c.deriv();
    let d2 = d1.deriv();
    let q = c.eval(t) - p;
    let q1 = d1.eval(t).to_vec2();
    let q2 = d2.eval(t).to_vec2();
    let denominator = q1.dot(q1) + q.dot(q2);
    if denominator.abs() < 1e-12 {
        return t;
    }
    (t - q.dot(q1) / denominator).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn along(c: &CubicBez, n: usize) -> Vec<Sample> {
        let d = c.deriv();
        (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                let v = d.eval(t).to_vec2();
                Sample {
                    point: c.eval(t),
                    tangent: v / v.hypot(),
                }
            })
            .collect()
    }

    #[test]
    fn samples_of_one_cubic_give_one_cubic_back() {
        let c = CubicBez::new((0.0, 0.0), (30.0, 40.0), (70.0, 40.0), (100.0, 0.0));
        let mut out = BezPath::new();
        out.move_to(c.p0);
        fit_section(&along(&c, 120), 0.1, &mut out);
        let segs: Vec<_> = out.segments().collect();
        assert_eq!(segs.len(), 1, "{out:?}");
        for k in 0..=20 {
            let t = f64::from(k) / 20.0;
            let near = kurbo::ParamCurveNearest::nearest(&segs[0], c.eval(t), 1e-9);
            assert!(near.distance_sq.sqrt() < 0.1);
        }
    }

    #[test]
    fn an_s_bend_is_split_and_every_sample_is_within_the_tolerance() {
        // Two cubics joined smoothly, their samples fitted as one run.
        let a = CubicBez::new((0.0, 0.0), (20.0, 60.0), (40.0, 60.0), (60.0, 0.0));
        let b = CubicBez::new((60.0, 0.0), (80.0, -60.0), (100.0, -60.0), (120.0, 0.0));
        let mut s = along(&a, 80);
        s.extend(along(&b, 80).into_iter().skip(1));
        let mut out = BezPath::new();
        out.move_to(s[0].point);
        fit_section(&s, 0.25, &mut out);
        let segs: Vec<_> = out.segments().collect();
        assert!((2..=4).contains(&segs.len()), "{} pieces", segs.len());
        for sk in &s {
            let d = segs
                .iter()
                .map(|g| kurbo::ParamCurveNearest::nearest(g, sk.point, 1e-9).distance_sq)
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert!(d <= 0.25 + 1e-6, "{d}");
        }
        assert_eq!(segs.last().unwrap().end(), Point::new(120.0, 0.0));
    }
}
