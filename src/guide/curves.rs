//! The guidance curves of an edited SVG: every shape in the layer labelled
//! `guidance` (found by its `inkscape:label` with roxmltree, as usvg drops
//! labels), converted by usvg with all transforms applied, flattened to
//! polylines in image pixel coordinates.

use crate::vocabulary::{Layer, INKSCAPE_NS};
use crate::{Error, Result};
use kurbo::{Affine, BezPath, PathEl, Point};
use std::path::Path;

/// Flattening tolerance for curves, in pixels.
pub const TOLERANCE: f64 = 0.1;
/// Points closer than this to the last one kept are dropped (pixels).
pub const MIN_SPACING: f64 = 0.25;
/// Curves longer than this many times (width + height), in all, are cut.
pub const LENGTH_BUDGET: f64 = 64.0;

/// Guidance read from a document, and what was noticed on the way.
#[derive(Clone, Debug, Default)]
pub struct Guidance {
    /// Polylines in pixel coordinates (pixel (i, j) covers [i, i+1]×[j, j+1]).
    pub curves: Vec<Vec<Point>>,
    /// One line each: no layer, an empty or hidden layer, skipped points…
    pub warnings: Vec<String>,
}

/// usvg options that load nothing from outside the document: no resources
/// directory, and an image resolver that resolves nothing (not even `data:`
/// URLs, which guidance does not need).
pub fn sealed_options() -> usvg::Options<'static> {
    usvg::Options {
        resources_dir: None,
        image_href_resolver: usvg::ImageHrefResolver {
            resolve_data: Box::new(|_, _, _| None),
            resolve_string: Box::new(|_, _| None),
        },
        ..usvg::Options::default()
    }
}

/// True for a `<g>` that Inkscape shows as the layer `guidance`.
pub fn is_guidance_layer(n: &roxmltree::Node) -> bool {
    n.is_element()
        && n.tag_name().name() == "g"
        && n.attribute((INKSCAPE_NS, "label")) == Some(Layer::Guidance.label())
        && n.attribute((INKSCAPE_NS, "groupmode")) == Some("layer")
}

fn hidden(n: &roxmltree::Node) -> bool {
    n.ancestors().filter(|a| a.is_element()).any(|a| {
        a.attribute("display").map(str::trim) == Some("none")
            || a.attribute("style").is_some_and(|s| {
                s.split(';').any(|decl| {
                    let mut kv = decl.splitn(2, ':');
                    kv.next().map(str::trim) == Some("display")
                        && kv.next().map(str::trim) == Some("none")
                })
            })
    })
}

const SHAPES: [&str; 7] = [
    "path", "line", "polyline", "polygon", "rect", "circle", "ellipse",
];
const GEOMETRY: [&str; 16] = [
    "d",
    "points",
    "x",
    "y",
    "width",
    "height",
    "cx",
    "cy",
    "r",
    "rx",
    "ry",
    "x1",
    "y1",
    "x2",
    "y2",
    "transform",
];

/// Reads the guidance of `doc` for a `width`×`height` image whose pixel
/// grid is the document's viewBox (checked by the caller). A missing, empty
/// or hidden layer gives no curves and a warning; so do unreadable shapes.
pub fn read_guidance(
    path: &Path,
    doc: &roxmltree::Document,
    width: u32,
    height: u32,
) -> Result<Guidance> {
    let mut out = Guidance::default();
    let name = path.display();
    let layers: Vec<_> = doc
        .descendants()
        .filter(is_guidance_layer)
        .filter(|n| !n.ancestors().skip(1).any(|a| is_guidance_layer(&a)))
        .collect();
    if layers.is_empty() {
        out.warnings.push(format!(
            "{name}: no layer labelled \"guidance\"; re-running without guidance"
        ));
        return Ok(out);
    }
    let mut ids = Vec::new();
    for layer in &layers {
        let shapes = layer
            .descendants()
            .filter(|n| n.is_element() && SHAPES.contains(&n.tag_name().name()))
            .count();
        if shapes == 0 {
            continue;
        }
        if hidden(layer) {
            out.warnings.push(format!(
                "{name}: the guidance layer is hidden; its {shapes} shape(s) are not used"
            ));
            continue;
        }
        let bad = layer
            .descendants()
            .filter(|n| n.is_element())
            .filter(|n| {
                n.attributes().any(|a| {
                    GEOMETRY.contains(&a.name()) && {
                        let v = a.value().to_ascii_lowercase();
                        v.contains("nan") || v.contains("inf")
                    }
                })
            })
            .count();
        if bad > 0 {
            out.warnings.push(format!(
                "{name}: {bad} guidance shape(s) have NaN or infinite coordinates; the unreadable parts are skipped"
            ));
        }
        match layer.attribute("id") {
            Some(id) if !id.is_empty() => ids.push(id),
            _ => out
                .warnings
                .push(format!("{name}: a guidance layer has no id; it is skipped")),
        }
    }
    if ids.is_empty() {
        if out.warnings.is_empty() {
            out.warnings.push(format!(
                "{name}: the guidance layer is empty; re-running without guidance"
            ));
        }
        return Ok(out);
    }
    let tree = usvg::Tree::from_xmltree(doc, &sealed_options())
        .map_err(|e| Error::bad_input(path, format!("cannot read the SVG's shapes: {e}")))?;
    let to_pixels = pixel_transform(doc, &tree, width, height);
    let mut paths = Vec::new();
    for id in ids {
        if let Some(usvg::Node::Group(g)) = tree.node_by_id(id) {
            collect(g, &mut paths);
        }
    }
    let mut raw_points = 0usize;
    let mut non_finite = 0usize;
    for (data, ts) in paths {
        let affine = to_pixels * ts;
        let bez = to_bezpath(&data, affine, &mut non_finite);
        let mut current: Vec<Point> = Vec::new();
        let mut tail = None;
        let mut start = None;
        kurbo::flatten(bez, TOLERANCE, |el| {
            raw_points += 1;
            match el {
                PathEl::MoveTo(p) => {
                    finish(&mut current, &mut tail, &mut out.curves);
                    current.push(p);
                    start = Some(p);
                }
                PathEl::LineTo(p) => push_spaced(&mut current, &mut tail, p),
                PathEl::ClosePath => {
                    if let Some(s) = start {
                        push_spaced(&mut current, &mut tail, s);
                    }
                }
                _ => {}
            }
        });
        finish(&mut current, &mut tail, &mut out.curves);
    }
    if non_finite > 0 {
        out.warnings.push(format!(
            "{name}: skipped {non_finite} guidance point(s) with non-finite coordinates"
        ));
    }
    let kept: usize = out.curves.iter().map(Vec::len).sum();
    if raw_points > 10_000 && kept < raw_points {
        out.warnings.push(format!(
            "{name}: simplified {raw_points} guidance points to {kept} (at most one every {MIN_SPACING} px)"
        ));
    }
    cut_to_budget(
        &mut out,
        f64::from(width + height) * LENGTH_BUDGET,
        &name.to_string(),
    );
    if out.curves.is_empty() && out.warnings.is_empty() {
        out.warnings.push(format!(
            "{name}: the guidance layer has no drawable shapes; re-running without guidance"
        ));
    }
    Ok(out)
}

/// Appends `p` when it lies at least [`MIN_SPACING`] from the last point
/// kept; otherwise remembers it in `tail`, so that [`finish`] can end the
/// curve exactly where it ends.
fn push_spaced(current: &mut Vec<Point>, tail: &mut Option<Point>, p: Point) {
    match current.last() {
        Some(last) if last.distance(p) < MIN_SPACING => *tail = Some(p),
        _ => {
            current.push(p);
            *tail = None;
        }
    }
}

/// Ends a curve at its real end point and hands it out if it has a length.
fn finish(current: &mut Vec<Point>, tail: &mut Option<Point>, curves: &mut Vec<Vec<Point>>) {
    if let Some(t) = tail.take() {
        if current.len() > 1 {
            if let Some(l) = current.last_mut() {
                *l = t;
            }
        } else {
            current.push(t);
        }
    }
    if current.len() > 1 {
        curves.push(std::mem::take(current));
    }
    current.clear();
}

fn cut_to_budget(out: &mut Guidance, budget: f64, name: &str) {
    let mut total = 0.0;
    for (k, curve) in out.curves.iter_mut().enumerate() {
        for i in 1..curve.len() {
            total += curve[i - 1].distance(curve[i]);
            if total > budget {
                curve.truncate(i);
                let dropped = k + 1;
                out.warnings.push(format!(
                    "{name}: the guidance curves are over {budget:.0} px long in all; only the first {dropped} are used, the last one cut"
                ));
                out.curves.truncate(dropped);
                return;
            }
        }
    }
}

fn collect(group: &usvg::Group, out: &mut Vec<(usvg::tiny_skia_path::Path, Affine)>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect(g, out),
            usvg::Node::Path(p) => out.push((p.data().clone(), affine(p.abs_transform()))),
            _ => {}
        }
    }
}

fn affine(t: usvg::Transform) -> Affine {
    Affine::new([
        t.sx.into(),
        t.ky.into(),
        t.kx.into(),
        t.sy.into(),
        t.tx.into(),
        t.ty.into(),
    ])
}

fn to_bezpath(data: &usvg::tiny_skia_path::Path, ts: Affine, non_finite: &mut usize) -> BezPath {
    use usvg::tiny_skia_path::PathSegment;
    let mut bez = BezPath::new();
    let pt = |p: usvg::tiny_skia_path::Point| ts * Point::new(p.x.into(), p.y.into());
    let ok = |ps: &[Point]| ps.iter().all(|p| p.x.is_finite() && p.y.is_finite());
    let mut open = false;
    for seg in data.segments() {
        match seg {
            PathSegment::MoveTo(p) => {
                let p = pt(p);
                open = ok(&[p]);
                if open {
                    bez.move_to(p);
                } else {
                    *non_finite += 1;
                }
            }
            PathSegment::LineTo(p) => {
                let p = pt(p);
                if open && ok(&[p]) {
                    bez.line_to(p);
                } else {
                    *non_finite += 1;
                }
            }
            PathSegment::QuadTo(a, p) => {
                let (a, p) = (pt(a), pt(p));
                if open && ok(&[a, p]) {
                    bez.quad_to(a, p);
                } else {
                    *non_finite += 1;
                }
            }
            PathSegment::CubicTo(a, b, p) => {
                let (a, b, p) = (pt(a), pt(b), pt(p));
                if open && ok(&[a, b, p]) {
                    bez.curve_to(a, b, p);
                } else {
                    *non_finite += 1;
                }
            }
            PathSegment::Close => {
                if open {
                    bez.close_path();
                }
            }
        }
    }
    bez
}

/// The map from usvg's canvas (the root viewport in px, where usvg applies
/// the viewBox) to image pixels: the inverse of the viewBox transform
/// (with `preserveAspectRatio`); user units are image pixels.
fn pixel_transform(
    doc: &roxmltree::Document,
    tree: &usvg::Tree,
    width: u32,
    height: u32,
) -> Affine {
    let vb = super::read::view_box(doc).unwrap_or([0.0, 0.0, width.into(), height.into()]);
    let size = tree.size();
    let (cw, ch) = (f64::from(size.width()), f64::from(size.height()));
    let par = doc
        .root_element()
        .attribute("preserveAspectRatio")
        .unwrap_or("xMidYMid meet");
    let (mut sx, mut sy) = (cw / vb[2], ch / vb[3]);
    let mut words = par.split_whitespace();
    let align = words.next().unwrap_or("xMidYMid");
    let slice = words.next() == Some("slice");
    let (mut tx, mut ty) = (0.0, 0.0);
    if align != "none" {
        let s = if slice { sx.max(sy) } else { sx.min(sy) };
        (sx, sy) = (s, s);
        let (fx, fy) = (cw - vb[2] * s, ch - vb[3] * s);
        tx = if align.contains("xMid") {
            fx / 2.0
        } else if align.contains("xMax") {
            fx
        } else {
            0.0
        };
        ty = if align.contains("YMid") {
            fy / 2.0
        } else if align.contains("YMax") {
            fy
        } else {
            0.0
        };
    }
    // canvas = (user − vb.xy) · s + t, so user = (canvas − t) / s + vb.xy.
    let to_user = Affine::translate((vb[0], vb[1]))
        * Affine::scale_non_uniform(1.0 / sx, 1.0 / sy)
        * Affine::translate((-tx, -ty));
    // The viewBox is the pixel grid or a page centred on it (checked by
    // the caller), so user units are already image pixels.
    to_user
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc_with(layer: &str) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" \
             xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" \
             width=\"200mm\" height=\"100mm\" viewBox=\"0 0 40 20\">\
             <g id=\"other\" inkscape:groupmode=\"layer\" inkscape:label=\"other\">\
             <path d=\"M0 0 L40 20\" stroke=\"red\"/></g>{layer}</svg>"
        )
    }

    fn read(text: &str) -> Guidance {
        let p = Path::new("g.svg");
        let doc = super::super::read::parse(p, text).unwrap();
        read_guidance(p, &doc, 40, 20).unwrap()
    }

    #[test]
    fn shapes_come_back_in_pixels_with_transforms() {
        let g = read(&doc_with(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\" transform=\"translate(2 1)\">\
             <g transform=\"scale(2)\"><line x1=\"1\" y1=\"1\" x2=\"5\" y2=\"1\" stroke=\"black\"/></g>\
             <rect x=\"10\" y=\"10\" width=\"4\" height=\"2\" fill=\"blue\"/>\
             <circle cx=\"30\" cy=\"10\" r=\"3\" style=\"fill:none;stroke:#000\"/></g>",
        ));
        assert!(g.warnings.is_empty(), "{:?}", g.warnings);
        assert_eq!(g.curves.len(), 3);
        let line = &g.curves[0];
        assert!((line[0] - Point::new(4.0, 3.0)).hypot() < 1e-4, "{line:?}");
        assert!((line[line.len() - 1] - Point::new(12.0, 3.0)).hypot() < 1e-4);
        let circle = &g.curves[2];
        for p in circle {
            let r = (*p - Point::new(32.0, 11.0)).hypot();
            assert!((r - 3.0).abs() < 0.15, "{r}");
        }
    }

    #[test]
    fn a_page_of_another_aspect_maps_back_onto_the_pixel_grid() {
        // 100×100 px page, viewBox 40×20: usvg centres it (xMidYMid meet).
        let text = doc_with(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\">\
             <line x1=\"1\" y1=\"1\" x2=\"5\" y2=\"1\" stroke=\"black\"/></g>",
        )
        .replace(
            "width=\"200mm\" height=\"100mm\"",
            "width=\"100\" height=\"100\"",
        );
        let g = read(&text);
        let line = &g.curves[0];
        assert!((line[0] - Point::new(1.0, 1.0)).hypot() < 1e-4, "{line:?}");
        assert!((line[line.len() - 1] - Point::new(5.0, 1.0)).hypot() < 1e-4);
    }

    #[test]
    fn a_page_around_the_grid_keeps_user_units_as_pixels() {
        // What `--page` writes: the page in canvas pixels, the 40×20 grid
        // centred on it (here 10 px of margin all round).
        let text = doc_with(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\">\
             <line x1=\"1\" y1=\"2\" x2=\"5\" y2=\"2\" stroke=\"black\"/></g>",
        )
        .replace(
            "width=\"200mm\" height=\"100mm\" viewBox=\"0 0 40 20\"",
            "width=\"60mm\" height=\"40mm\" viewBox=\"-10 -10 60 40\"",
        );
        let p = Path::new("g.svg");
        let doc = super::super::read::parse(p, &text).unwrap();
        super::super::read::check_grid(p, &doc, 40, 20).expect("a centred page passes");
        let g = read(&text);
        let line = &g.curves[0];
        assert!((line[0] - Point::new(1.0, 2.0)).hypot() < 1e-4, "{line:?}");
        assert!((line[line.len() - 1] - Point::new(5.0, 2.0)).hypot() < 1e-4);
        // A page that is not centred on the grid is some other document.
        let off = text.replace("viewBox=\"-10 -10 60 40\"", "viewBox=\"-10 -10 80 40\"");
        let doc = super::super::read::parse(p, &off).unwrap();
        assert!(super::super::read::check_grid(p, &doc, 40, 20).is_err());
    }

    #[test]
    fn missing_empty_and_hidden_layers_warn() {
        assert!(read(&doc_with("")).warnings[0].contains("no layer"));
        let empty = read(&doc_with(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\"/>",
        ));
        assert!(empty.curves.is_empty() && empty.warnings[0].contains("empty"));
        let hidden = read(&doc_with(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\" style=\"display:none\"><path d=\"M1 1 L5 5\" stroke=\"#000\"/></g>",
        ));
        assert!(hidden.curves.is_empty() && hidden.warnings[0].contains("hidden"));
    }

    #[test]
    fn nan_and_a_million_points_are_not_fatal() {
        let mut d = String::from("M 1 1");
        for k in 0..1_000_000 {
            let t = f64::from(k) / 1e6;
            d.push_str(&format!(
                " L {:.5} {:.5}",
                1.0 + 38.0 * t,
                10.0 + (t * 300.0).sin()
            ));
        }
        let g = read(&doc_with(&format!(
            "<g id=\"lg\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\">\
             <path d=\"M 1 1 L NaN 4 L 8 8\" stroke=\"#000\"/>\
             <polyline points=\"1,1 1e39,2 3,3\" stroke=\"#000\"/>\
             <path d=\"{d}\" stroke=\"#000\"/></g>"
        )));
        assert!(
            g.warnings.iter().any(|w| w.contains("NaN")),
            "{:?}",
            g.warnings
        );
        assert!(
            g.warnings.iter().any(|w| w.contains("simplified")),
            "{:?}",
            g.warnings
        );
        let n: usize = g.curves.iter().map(Vec::len).sum();
        assert!(n < 100_000, "{n}");
        assert!(g
            .curves
            .iter()
            .flatten()
            .all(|p| p.x.is_finite() && p.y.is_finite()));
    }
}
