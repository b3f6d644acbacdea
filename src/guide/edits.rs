//! A user's edits to the generated lines, carried over a re-run: paint
//! changed on a stroke's path (Inkscape's Fill and Stroke: `style`,
//! `stroke…`, `opacity`, a new `fill`) is put on the same stroke's new path,
//! and a stroke whose path was deleted stays deleted.
//!
//! Strokes are matched by id first and by position when ids shift: each
//! drawn stroke has its centre line in the `centerlines` layer (`<id>-c`),
//! and a new stroke of the same kind and visibility whose centre line runs
//! along an old one (mean distance within [`MATCH_DISTANCE`] px both ways)
//! is the same stroke. A deleted stroke is one whose centre line is there
//! but whose path in `lines` or `hidden` is not; its centre line goes into
//! the provenance (`deleted`), so it stays deleted on every later re-run,
//! after `centerlines` itself has been regenerated.

use crate::drawing::DeletedStroke;
use crate::vocabulary::Layer;
use crate::{Drawing, Stroke};
use kurbo::{BezPath, ParamCurve, Point};
use std::collections::HashMap;

/// Mean distance in px under which two centre lines are the same stroke.
pub const MATCH_DISTANCE: f64 = 3.0;

/// Points a centre line is sampled at for matching.
const SAMPLES: usize = 16;

/// Whether the attribute `name` on a line's path is paint the user set:
/// `style`, `opacity`, `class`, `stroke…`, `fill-rule`, `filter`, `mask`,
/// `paint-order`. fewlines writes only `fill` and `fill-opacity` there (a
/// changed `fill` is told apart in [`Edits::read`]; `fill-opacity` is the
/// run's own, from blurriness). Moves and node edits (`transform`, `d`) are
/// not carried: the stroke is where the new run puts it.
fn is_user_paint(name: &str) -> bool {
    matches!(
        name,
        "style" | "opacity" | "class" | "fill-rule" | "filter" | "mask" | "paint-order"
    ) || name.starts_with("stroke")
}

/// The fill this run's style gives the stroke of an old id, if known.
pub type FreshFill<'a> = dyn Fn(&str) -> Option<String> + 'a;

/// What a user changed in a drawing's generated lines.
#[derive(Debug, Default)]
pub struct Edits {
    /// Strokes whose paint the user changed: their centre line, kind and
    /// visibility, and the attributes to carry over.
    pub repainted: Vec<(StrokeKey, Vec<(String, String)>)>,
    /// Strokes the user deleted, old and new.
    pub deleted: Vec<DeletedStroke>,
}

/// What identifies a stroke across a re-run.
#[derive(Clone, Debug, PartialEq)]
pub struct StrokeKey {
    /// Its id in the old document.
    pub id: String,
    /// Its line kind's name (`image`, `silhouette`…).
    pub kind: String,
    /// False for a hidden line.
    pub visible: bool,
    /// Its centre line, sampled.
    pub centre: Vec<Point>,
}

impl Edits {
    /// The edits in `doc`, with the deletions `stored` in its provenance.
    /// A path's `fill` counts as changed when it differs from `fresh_fill`'s
    /// answer for its id (the fill this run's style gives it), which is
    /// asked only when the style is the one the drawing was made with.
    pub fn read(
        doc: &roxmltree::Document,
        stored: &[DeletedStroke],
        fresh_fill: Option<&FreshFill<'_>>,
    ) -> Edits {
        let centres: HashMap<&str, Vec<Point>> = layer(doc, Layer::Centerlines)
            .map(|l| {
                l.descendants()
                    .filter(|n| n.has_tag_name("path"))
                    .filter_map(|n| {
                        let id = n.attribute("id")?.strip_suffix("-c")?;
                        Some((id, sample(&BezPath::from_svg(n.attribute("d")?).ok()?)))
                    })
                    .filter(|(_, c)| !c.is_empty())
                    .collect()
            })
            .unwrap_or_default();
        let mut paths: HashMap<&str, roxmltree::Node> = HashMap::new();
        for l in [Layer::Lines, Layer::Hidden] {
            if let Some(l) = layer(doc, l) {
                for n in l.descendants().filter(|n| n.has_tag_name("path")) {
                    if let Some(id) = n.attribute("id") {
                        paths.insert(id, n);
                    }
                }
            }
        }
        let mut edits = Edits {
            deleted: stored.to_vec(),
            ..Edits::default()
        };
        let mut ids: Vec<&&str> = centres.keys().collect();
        ids.sort();
        for &&id in &ids {
            let Some((kind, visible)) = parse_id(id) else {
                continue;
            };
            let key = StrokeKey {
                id: id.to_string(),
                kind: kind.to_string(),
                visible,
                centre: centres[id].clone(),
            };
            let Some(path) = paths.get(id) else {
                edits.deleted.push(DeletedStroke {
                    kind: key.kind,
                    visible,
                    centre: key
                        .centre
                        .iter()
                        .map(|p| [round(p.x), round(p.y)])
                        .collect(),
                });
                continue;
            };
            let mut changed: Vec<(String, String)> = path
                .attributes()
                .filter(|a| a.namespace().is_none())
                .filter(|a| is_user_paint(a.name()))
                .map(|a| (a.name().to_string(), a.value().to_string()))
                .collect();
            if let (Some(fill), Some(fresh)) = (path.attribute("fill"), fresh_fill) {
                if fresh(id).is_some_and(|f| !f.eq_ignore_ascii_case(fill)) {
                    changed.push(("fill".into(), fill.to_string()));
                }
            }
            if !changed.is_empty() {
                edits.repainted.push((key, changed));
            }
        }
        edits
    }

    /// Removes from `drawing` the strokes that match a deleted one, and
    /// returns the deletions to record (all of them, matched or not, so
    /// that a stroke that comes back on a later run is still deleted).
    pub fn remove_deleted(&self, drawing: &mut Drawing, ids: &[String]) -> Vec<DeletedStroke> {
        let doomed: Vec<bool> = drawing
            .strokes
            .iter()
            .zip(ids)
            .map(|(st, _)| {
                self.deleted.iter().any(|d| {
                    d.kind == st.kind.name()
                        && d.visible == st.visible
                        && mean_distance(&d.points(), &sample(&st.curve)) < MATCH_DISTANCE
                })
            })
            .collect();
        let mut k = 0;
        drawing.strokes.retain(|_| {
            k += 1;
            !doomed[k - 1]
        });
        self.deleted.clone()
    }

    /// For each repainted stroke, the id of the new stroke it is (the same
    /// id when that stroke still runs there, else the nearest new stroke of
    /// its kind and visibility within [`MATCH_DISTANCE`]) with the
    /// attributes to put on it.
    pub fn matches(
        &self,
        strokes: &[Stroke],
        ids: &[String],
    ) -> Vec<(String, Vec<(String, String)>)> {
        let samples: Vec<Vec<Point>> = strokes.iter().map(|s| sample(&s.curve)).collect();
        let mut out = Vec::new();
        for (key, attrs) in &self.repainted {
            let same_kind =
                |k: usize| strokes[k].kind.name() == key.kind && strokes[k].visible == key.visible;
            let near = |k: usize| mean_distance(&key.centre, &samples[k]);
            let by_id = ids
                .iter()
                .position(|i| *i == key.id)
                .filter(|&k| same_kind(k) && near(k) < MATCH_DISTANCE);
            let nearest = || {
                (0..strokes.len())
                    .filter(|&k| same_kind(k))
                    .map(|k| (near(k), k))
                    .filter(|(d, _)| *d < MATCH_DISTANCE)
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|(_, k)| k)
            };
            if let Some(k) = by_id.or_else(nearest) {
                out.push((ids[k].clone(), attrs.clone()));
            }
        }
        out
    }
}

/// Puts `attrs` on the path `id` of `svg` (fewlines' own fresh SVG):
/// replaced where the path has the attribute, added otherwise.
pub fn repaint(svg: &str, id: &str, attrs: &[(String, String)]) -> String {
    let needle = format!("<path id=\"{id}\" ");
    let Some(start) = svg.find(&needle) else {
        return svg.to_string();
    };
    let end = start + svg[start..].find("/>").unwrap_or(needle.len());
    let mut tag = svg[start..end].to_string();
    for (name, value) in attrs {
        let value = crate::render::svg::escape(value);
        let at = format!(" {name}=\"");
        match tag.find(&at) {
            Some(i) => {
                let v0 = i + at.len();
                let v1 = v0 + tag[v0..].find('"').unwrap_or(0);
                tag.replace_range(v0..v1, &value);
            }
            None => tag.push_str(&format!(" {name}=\"{value}\"")),
        }
    }
    format!("{}{tag}{}", &svg[..start], &svg[end..])
}

/// The layer `layer` of `doc`, by id.
fn layer<'a>(doc: &'a roxmltree::Document, layer: Layer) -> Option<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(layer.id()))
}

/// The line kind and visibility an id names (`image-0007`,
/// `silhouette-hidden-0002`); pass paths (`-p2`) are not strokes.
fn parse_id(id: &str) -> Option<(&str, bool)> {
    let (rest, number) = id.rsplit_once('-')?;
    if number.len() != 4 || !number.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    match rest.strip_suffix("-hidden") {
        Some(kind) => Some((kind, false)),
        None => Some((rest, true)),
    }
}

/// [`SAMPLES`] points evenly along `curve`'s length, measured on its
/// polyline of 8 points a segment (no arc-length solving: an edited
/// document's curves may be huge or degenerate). Empty for a curve with a
/// non-finite point or no length.
pub fn sample(curve: &BezPath) -> Vec<Point> {
    const PER_SEGMENT: usize = 8;
    let mut poly: Vec<Point> = Vec::new();
    for seg in curve.segments() {
        if poly.is_empty() {
            poly.push(seg.start());
        }
        poly.extend((1..=PER_SEGMENT).map(|i| seg.eval(i as f64 / PER_SEGMENT as f64)));
    }
    if poly.len() < 2 || poly.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Vec::new();
    }
    let mut along = vec![0.0];
    for w in poly.windows(2) {
        along.push(along[along.len() - 1] + w[0].distance(w[1]));
    }
    let total = along[along.len() - 1];
    if !(total > 0.0 && total.is_finite()) {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(SAMPLES);
    let mut k = 1;
    for i in 0..SAMPLES {
        let at = total * i as f64 / (SAMPLES - 1) as f64;
        while k < along.len() - 1 && along[k] < at {
            k += 1;
        }
        let span = along[k] - along[k - 1];
        let t = if span > 0.0 {
            ((at - along[k - 1]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(poly[k - 1].lerp(poly[k], t));
    }
    out
}

/// The mean, both ways, of each point's distance to the other polyline's
/// nearest sample.
pub fn mean_distance(a: &[Point], b: &[Point]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return f64::INFINITY;
    }
    let one_way = |a: &[Point], b: &[Point]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| p.distance(*q))
                    .fold(f64::INFINITY, f64::min)
            })
            .sum::<f64>()
            / a.len() as f64
    };
    0.5 * (one_way(a, b) + one_way(b, a))
}

fn round(v: f64) -> f32 {
    ((v * 100.0).round() / 100.0) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_name_kind_and_visibility() {
        assert_eq!(parse_id("image-0007"), Some(("image", true)));
        assert_eq!(
            parse_id("silhouette-hidden-0002"),
            Some(("silhouette", false))
        );
        assert_eq!(parse_id("image-0007-p2"), None);
    }

    #[test]
    fn a_repaint_replaces_or_adds_attributes() {
        let svg =
            "<g><path id=\"image-0001\" d=\"M0 0 L1 1\" fill=\"#1a1a1a\" fill-opacity=\"1\"/></g>";
        let out = repaint(
            svg,
            "image-0001",
            &[
                ("fill".into(), "#ff0000".into()),
                ("style".into(), "stroke:#00f".into()),
            ],
        );
        assert_eq!(
            out,
            "<g><path id=\"image-0001\" d=\"M0 0 L1 1\" fill=\"#ff0000\" fill-opacity=\"1\" style=\"stroke:#00f\"/></g>"
        );
    }

    #[test]
    fn hostile_centre_lines_sample_to_nothing_or_stay_finite() {
        // A mutated document's curves: NaN, and a 1e300 control point (an
        // arc-length solver took minutes on such curves).
        let nan = BezPath::from_svg("M0 0 C1 1 NaN 2 3 3").unwrap_or_default();
        assert!(sample(&nan).is_empty());
        let huge = BezPath::from_svg("M0 0 C1e300 0 0 1e300 1 1 L5 5").unwrap();
        assert!(sample(&huge)
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite()));
        assert_eq!(sample(&BezPath::from_svg("M2 2 L2 2").unwrap()), vec![]);
    }

    #[test]
    fn shifted_centre_lines_still_match() {
        let mut a = BezPath::new();
        a.move_to((0.0, 0.0));
        a.line_to((40.0, 0.0));
        let mut b = BezPath::new();
        b.move_to((1.0, 1.0));
        b.line_to((41.0, 1.0));
        assert!(mean_distance(&sample(&a), &sample(&b)) < MATCH_DISTANCE);
        let mut c = BezPath::new();
        c.move_to((0.0, 10.0));
        c.line_to((40.0, 10.0));
        assert!(mean_distance(&sample(&a), &sample(&c)) > MATCH_DISTANCE);
    }
}
