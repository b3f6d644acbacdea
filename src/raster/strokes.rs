//! From extracted pixel paths to styled [`Stroke`]s: sub-pixel points, point
//! sampling (eq. (11)), Catmull-Rom curves, the T_c length cut, and width
//! and opacity from feature scale and blurriness (§5.1–5.3).

use super::extract::PixelPath;
use super::fields::Fields;
use super::ridge::Ridges;
use crate::curve::refit::{refit, IMAGE_TOLERANCE};
use crate::curve::{catmull_rom, sampling::sample_points};
use crate::{LineKind, Stroke, StrokeAttributes};
use kurbo::Point;

/// How strokes are kept and drawn (§5.2–5.3, §8); the defaults are
/// [`super::options::ImageOptions`]'s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeParams {
    /// T_c: strokes shorter than this many pixels are removed (default 12).
    pub min_length: f32,
    /// f_l: strokes with a lower feature scale are omitted, or drawn at the
    /// minimum width with `keep_details` (default 0.4).
    pub detail_low: f32,
    /// f_h: strokes with a higher feature scale get the maximum width (0.7).
    pub detail_high: f32,
    /// b_l: strokes with a lower blurriness are fully opaque (default 0.2).
    pub focus_low: f32,
    /// b_h: strokes with a higher blurriness are transparent, so removed (0.6).
    pub focus_high: f32,
    /// Width in pixels at f ≤ f_l (default 0.6).
    pub min_width: f32,
    /// Width in pixels at f ≥ f_h (default 2.5).
    pub max_width: f32,
    /// Draw strokes below f_l at `min_width` instead of omitting them.
    pub keep_details: bool,
}

/// Where `v` lies between `lo` and `hi`, clamped to [0, 1].
fn ramp(v: f32, lo: f32, hi: f32) -> f32 {
    if hi <= lo {
        return if v >= hi { 1.0 } else { 0.0 };
    }
    ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
}

/// §5.2: width from a stroke's mean feature scale f, linear from the
/// minimum at f_l to the maximum at f_h; `None` if the stroke is omitted.
pub fn stroke_width(f: f32, p: &StrokeParams) -> Option<f32> {
    if f < p.detail_low && !p.keep_details {
        return None;
    }
    Some(p.min_width + (p.max_width - p.min_width) * ramp(f, p.detail_low, p.detail_high))
}

/// §5.3: opacity from a stroke's mean blurriness b, 1 at b_l falling
/// linearly to 0 at b_h.
pub fn stroke_opacity(b: f32, p: &StrokeParams) -> f32 {
    1.0 - ramp(b, p.focus_low, p.focus_high)
}

/// Turns a pixel path with its linking `salience` into a stroke, or `None`
/// if it is shorter than T_c, below f_l (unless kept) or fully transparent.
pub fn build_stroke(
    path: &PixelPath,
    salience: f32,
    ridges: &Ridges,
    fields: &Fields,
    p: &StrokeParams,
) -> Option<Stroke> {
    let w = ridges.width;
    let points: Vec<[f32; 2]> = path
        .pixels
        .iter()
        .map(|&i| {
            let n = ridges.normal[i];
            let o = ridges.offset[i];
            [
                (i % w) as f32 + 0.5 + o * n[0],
                (i / w) as f32 + 0.5 + o * n[1],
            ]
        })
        .collect();
    // T_c judges the ridge points as traced; the smoothing below shapes
    // the line, not which lines there are.
    let mut length: f32 = points
        .windows(2)
        .map(|s| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]))
        .sum();
    if path.closed && points.len() > 1 {
        let (a, b) = (points[0], points[points.len() - 1]);
        length += (a[0] - b[0]).hypot(a[1] - b[1]);
    }
    if length < p.min_length {
        return None;
    }
    let count = path.pixels.len() as f32;
    let f = path
        .pixels
        .iter()
        .map(|&i| fields.feature_scale[i])
        .sum::<f32>()
        / count;
    let b = path
        .pixels
        .iter()
        .map(|&i| fields.blurriness[i])
        .sum::<f32>()
        / count;
    let width = stroke_width(f, p)?;
    let opacity = stroke_opacity(b, p);
    if opacity <= 0.0 {
        return None;
    }
    let points = smooth_along(&points, path.closed, SMOOTHING_PASSES);
    let normals: Vec<[f32; 2]> = path.pixels.iter().map(|&i| ridges.normal[i]).collect();
    let kept = sample_points(&points, &normals, path.closed);
    let samples: Vec<Point> = kept
        .iter()
        .map(|&k| Point::new(f64::from(points[k][0]), f64::from(points[k][1])))
        .collect();
    Some(Stroke {
        kind: LineKind::Image,
        curve: refit(&catmull_rom(&samples, path.closed), &[], IMAGE_TOLERANCE).0,
        points: samples,
        profile: Vec::new(),
        closed: path.closed,
        width: f64::from(width),
        opacity: f64::from(opacity),
        visible: true,
        attributes: StrokeAttributes {
            feature_scale: Some(f),
            blurriness: Some(b),
            curvature: None,
            salience: Some(salience),
            cut_ends: [false; 2],
        },
    })
}

/// Rounds of [`smooth_along`] on a stroke's ridge points: σ = √8 ≈ 2.8 px,
/// under the BSDS matching distance (4.3 px at 481×321) and above the
/// ridge offsets' noise. With 0, 4, 8 and 16 rounds the fitted lines of
/// the BSDS photographs turned 196°, 161°, 149° and 124° per 100 px.
const SMOOTHING_PASSES: usize = 16;

/// The sub-pixel ridge points smoothed along the path: `passes` rounds of
/// the [1, 2, 1]/4 kernel (a binomial, so a Gaussian of σ = √(passes/2)
/// points, about as many pixels), which takes out the pixel grid's
/// zig-zag and the ridge offsets' noise while a contour's shape, a few
/// pixels and more across, stays. An open path keeps its end points; a
/// closed one wraps.
fn smooth_along(points: &[[f32; 2]], closed: bool, passes: usize) -> Vec<[f32; 2]> {
    let n = points.len();
    let mut cur = points.to_vec();
    if n < 3 {
        return cur;
    }
    let mut next = cur.clone();
    for _ in 0..passes {
        for i in 0..n {
            let (a, b) = if closed {
                ((i + n - 1) % n, (i + 1) % n)
            } else if i == 0 || i == n - 1 {
                next[i] = cur[i];
                continue;
            } else {
                (i - 1, i + 1)
            };
            for c in 0..2 {
                next[i][c] = 0.25 * (cur[a][c] + 2.0 * cur[i][c] + cur[b][c]);
            }
        }
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn width_follows_feature_scale_between_thresholds() {
        let p = StrokeParams::default();
        assert_eq!(stroke_width(0.3, &p), None);
        assert_eq!(stroke_width(p.detail_low, &p), Some(p.min_width));
        assert_eq!(stroke_width(0.9, &p), Some(p.max_width));
        let mid = stroke_width(0.5 * (p.detail_low + p.detail_high), &p).unwrap();
        assert!((mid - 0.5 * (p.min_width + p.max_width)).abs() < 1e-5);
        let keep = StrokeParams {
            keep_details: true,
            ..p
        };
        assert_eq!(stroke_width(0.1, &keep), Some(p.min_width));
    }

    #[test]
    fn opacity_falls_with_blurriness() {
        let p = StrokeParams::default();
        assert_eq!(stroke_opacity(p.focus_low - 0.05, &p), 1.0);
        assert_eq!(stroke_opacity(p.focus_high + 0.05, &p), 0.0);
        let mid = 0.5 * (p.focus_low + p.focus_high);
        assert!((stroke_opacity(mid, &p) - 0.5).abs() < 1e-6);
    }
}
