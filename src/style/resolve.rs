//! A style applied to a drawing: each stroke becomes zero or more [`Mark`]s
//! (one per pass), with the colour, width, opacity, profile and dash pieces
//! every writer draws alike.

use super::pathops::{dash, jitter, length};
use super::spec::{KindSpec, OpacityDriver, Unit, WidthDriver};
use super::{Brush, Style};
use crate::{Drawing, Stroke};
use kurbo::BezPath;
use rayon::prelude::*;

/// One pass of one styled stroke.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Index of the stroke in `Drawing::strokes`.
    pub stroke: usize,
    /// Pass number, 0 first.
    pub pass: u32,
    /// RGB colour.
    pub colour: [u8; 3],
    /// Fill opacity 0..1.
    pub opacity: f64,
    /// Full width in canvas pixels at profile 1.
    pub width: f64,
    /// Relative width along the curve parameter (see [`Stroke::profile`]).
    pub profile: Vec<f32>,
    /// The centre line, jittered for this pass.
    pub centre: BezPath,
    /// The drawn pieces of the centre line: one when solid, the dashes otherwise.
    pub pieces: Vec<BezPath>,
    /// True when the single piece is a closed loop.
    pub closed: bool,
    /// End shape.
    pub brush: Brush,
}

/// Range of a stroke attribute over a drawing, for normalising it.
#[derive(Clone, Copy)]
struct Range(f64, f64);

impl Range {
    fn of(values: impl Iterator<Item = f64>) -> Range {
        values.fold(Range(f64::INFINITY, f64::NEG_INFINITY), |r, v| {
            Range(r.0.min(v), r.1.max(v))
        })
    }

    fn normalise(self, v: f64) -> f64 {
        if self.1 - self.0 > 1e-9 {
            ((v - self.0) / (self.1 - self.0)).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }
}

fn feature(s: &Stroke) -> f64 {
    s.attributes.feature_scale.map_or(s.width, f64::from)
}

fn curvature(s: &Stroke) -> f64 {
    s.attributes
        .curvature
        .map_or(s.width, |c| f64::from(c.abs()))
}

fn blur(s: &Stroke) -> f64 {
    s.attributes.blurriness.map_or(1.0 - s.opacity, f64::from)
}

/// Whether the style leaves `stroke` out (small details, §5.2 / Fig. 11).
pub fn omitted(style: &Style, stroke: &Stroke) -> bool {
    let spec = &style.spec;
    if spec.min_feature_scale > 0.0
        && stroke
            .attributes
            .feature_scale
            .is_some_and(|f| f64::from(f) < spec.min_feature_scale)
    {
        return true;
    }
    spec.min_length > 0.0 && length(&stroke.curve) < spec.min_length
}

/// The marks of every stroke, in stroke order (`out[k]` for stroke k; empty
/// for strokes the style leaves out). `px_per_mm` converts the style's mm.
pub fn resolve(drawing: &Drawing, style: &Style, px_per_mm: f64) -> Vec<Vec<Mark>> {
    let strokes = &drawing.strokes;
    let features = Range::of(strokes.iter().map(feature));
    let curvatures = Range::of(strokes.iter().map(curvature));
    let blurs = Range::of(strokes.iter().map(blur));
    let spec = &style.spec;
    let unit = match spec.width.unit {
        Unit::Px => 1.0,
        Unit::Mm => px_per_mm,
    };
    // Stroke by stroke in parallel: a stroke's marks depend on it, the
    // ranges above and its own seed only, and collect keeps stroke order.
    strokes
        .par_iter()
        .enumerate()
        .map(|(k, st)| {
            if omitted(style, st) {
                return Vec::new();
            }
            let no = KindSpec::default();
            let kind = spec.kinds.get(st.kind.name()).unwrap_or(&no);
            let hidden = (!st.visible)
                .then(|| spec.kinds.get("hidden"))
                .flatten()
                .unwrap_or(&no);
            let w = &spec.width;
            let mut width = match w.driver {
                WidthDriver::Stroke => st.width * w.scale,
                WidthDriver::FeatureScale => {
                    unit * (w.min + (w.max - w.min) * features.normalise(feature(st)))
                }
                WidthDriver::Curvature => {
                    unit * (w.min + (w.max - w.min) * curvatures.normalise(curvature(st)))
                }
                WidthDriver::Constant => unit * w.max,
            };
            for o in [kind, hidden] {
                if let Some(c) = o.width {
                    width = c * unit;
                }
                width *= o.width_scale.unwrap_or(1.0);
            }
            let o = &spec.opacity;
            let strength = match o.driver {
                OpacityDriver::Stroke => st.opacity.clamp(0.0, 1.0),
                OpacityDriver::Blurriness => 1.0 - blurs.normalise(blur(st)),
                OpacityDriver::Constant => 1.0,
            };
            let mut opacity = o.min + (o.max - o.min) * strength.powf(o.gamma);
            if strength <= 0.0 && o.driver != OpacityDriver::Constant {
                // A stroke the pipeline made invisible stays invisible.
                opacity = 0.0;
            }
            opacity *= kind.opacity_scale.unwrap_or(1.0) * hidden.opacity_scale.unwrap_or(1.0);
            let colour = [hidden, kind]
                .iter()
                .find_map(|o| o.colour.as_deref())
                .and_then(super::spec::parse_colour)
                .unwrap_or(style.colour);
            let pattern: Vec<f64> = [hidden, kind]
                .iter()
                .find_map(|o| o.dash.clone())
                .unwrap_or_else(|| spec.dash.clone())
                .iter()
                .map(|d| d * unit)
                .collect();
            let profile = profile(st, style);
            // A mesh line cut by an occlusion keeps its width at the cut
            // (issue 12, item 5): only a tapering brush has anything to do.
            let cut = st.attributes.cut_ends;
            let blunt = cut.contains(&true)
                && !st.closed
                && !spec.plotter
                && pattern.is_empty()
                && style.brush.taper > 0.0;
            let passes = if spec.plotter { 1 } else { spec.passes };
            let pass_opacity = if passes > 1 { spec.pass_opacity } else { 1.0 };
            (0..passes)
                .map(|pass| {
                    let seed = spec
                        .seed
                        .wrapping_mul(0x100_0000_01B3)
                        .wrapping_add(k as u64 * 16 + u64::from(pass));
                    let amount = if spec.plotter {
                        0.0
                    } else {
                        spec.jitter * unit
                    };
                    let centre = jitter(&st.curve, amount, seed);
                    let pieces = dash(&centre, &pattern);
                    let closed = st.closed && pattern.is_empty();
                    let tapered = blunt
                        .then(|| {
                            let ends = [!cut[0], !cut[1]];
                            super::brush::taper_ends(
                                &pieces[0],
                                width,
                                &profile,
                                &style.brush,
                                ends,
                            )
                        })
                        .flatten();
                    let brush = match tapered {
                        Some(_) => Brush {
                            taper: 0.0,
                            ..style.brush
                        },
                        None => style.brush,
                    };
                    Mark {
                        stroke: k,
                        pass,
                        colour,
                        opacity: (opacity * pass_opacity).clamp(0.0, 1.0),
                        width,
                        profile: match tapered {
                            Some(p) => p,
                            None if pattern.is_empty() => profile.clone(),
                            None => Vec::new(),
                        },
                        centre,
                        pieces,
                        closed,
                        brush,
                    }
                })
                .collect()
        })
        .collect()
}

/// The stroke's own profile (unless the width is constant) times the style's
/// pressure profile, both along the curve parameter.
fn profile(st: &Stroke, style: &Style) -> Vec<f32> {
    let spec = &style.spec;
    let own: &[f32] = if spec.width.driver == WidthDriver::Constant || spec.plotter {
        &[]
    } else {
        &st.profile
    };
    let pressure = if spec.plotter {
        &[][..]
    } else {
        &spec.pressure[..]
    };
    if pressure.is_empty() {
        return own.to_vec();
    }
    let n = own.len().max(pressure.len() * 4).max(2);
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            let p: Vec<f32> = pressure.iter().map(|&v| v as f32).collect();
            (super::brush::profile_at(own, t) * super::brush::profile_at(&p, t)) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LineKind, Provenance, SourceImage, StrokeAttributes};

    fn stroke(kind: LineKind, visible: bool, width: f64) -> Stroke {
        let mut curve = BezPath::new();
        curve.move_to((0.0, 0.0));
        curve.curve_to((10.0, 0.0), (20.0, 0.0), (30.0, 0.0));
        Stroke {
            kind,
            points: vec![],
            profile: vec![],
            curve,
            closed: false,
            width,
            opacity: 0.5,
            visible,
            attributes: StrokeAttributes::default(),
        }
    }

    fn drawing(strokes: Vec<Stroke>) -> Drawing {
        Drawing {
            width: 40,
            height: 10,
            strokes,
            source: SourceImage::None,
            provenance: Provenance {
                generator: "t".into(),
                input_kind: "mesh".into(),
                source: "t".into(),
                parameters: serde_json::Value::Null,
                output: None,
                seed: 0,
                deleted: Vec::new(),
            },
            guides: Vec::new(),
        }
    }

    #[test]
    fn technical_widths_follow_iso_and_dash_hidden_lines() {
        let d = drawing(vec![
            stroke(LineKind::Silhouette, true, 3.0),
            stroke(LineKind::Crease, true, 1.0),
            stroke(LineKind::Silhouette, false, 3.0),
        ]);
        let style = super::super::preset("technical").unwrap();
        let marks = resolve(&d, &style, 4.0);
        assert_eq!(marks[0][0].width, 2.0, "0.5 mm at 4 px/mm");
        assert_eq!(marks[1][0].width, 1.0, "0.25 mm creases");
        assert_eq!(marks[0][0].opacity, 1.0, "no opacity variation");
        assert_eq!(marks[0][0].pieces.len(), 1);
        assert_eq!(
            marks[2][0].pieces.len(),
            2,
            "hidden lines are dashed: 12 px on, 6 off, 12 on"
        );
    }

    #[test]
    fn ink_keeps_the_pipeline_look_and_pastel_makes_passes() {
        let d = drawing(vec![stroke(LineKind::Image, true, 2.0)]);
        let ink = resolve(&d, &Style::default(), 3.78);
        assert_eq!(
            (ink[0].len(), ink[0][0].width, ink[0][0].opacity),
            (1, 2.0, 0.5)
        );
        let pastel = resolve(&d, &super::super::preset("pastel").unwrap(), 3.78);
        assert_eq!(pastel[0].len(), 3);
        assert_ne!(
            pastel[0][0].centre, pastel[0][1].centre,
            "passes wobble apart"
        );
    }

    #[test]
    fn sumi_removes_small_details() {
        let mut short = stroke(LineKind::Image, true, 2.0);
        short.attributes.feature_scale = Some(0.3);
        let d = drawing(vec![short]);
        assert!(resolve(&d, &super::super::preset("sumi").unwrap(), 1.0)[0].is_empty());
    }
}
