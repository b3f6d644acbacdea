//! The layered SVG writer (docs/ARCHITECTURE.md, "SVG"): Inkscape layers
//! `source`, `lines`, `hidden`, `centerlines` and `guidance`, provenance
//! JSON in `<metadata>`, and the viewBox on the input's pixel grid. The
//! names come from [`crate::vocabulary`].

use super::editable;
use super::page::Placement;
use super::plot::Plan;
use super::raster::PAPER_SHADE;
use crate::style::power::PowerStroke;
use crate::style::{hex, outline, resolve, Mark, Style};
use crate::vocabulary::{self as names, Layer, NAMESPACES};
use crate::{Drawing, LineKind, PartLayers, SourceImage, Stroke};
use base64::Engine;
use kurbo::{BezPath, PathEl};
use rayon::prelude::*;
use std::fmt::Write;

/// Renders `drawing` as SVG text with the default style.
pub fn to_string(drawing: &Drawing) -> String {
    to_string_styled(drawing, &Style::default())
}

/// Renders `drawing` as SVG text with `style`, at the canvas size in px.
/// The output depends only on its arguments, so identical inputs give
/// identical bytes.
pub fn to_string_styled(drawing: &Drawing, style: &Style) -> String {
    let placement = Placement::new(drawing.width, drawing.height, Default::default(), 0.0)
        .unwrap_or(Placement {
            page_width: 1.0,
            page_height: 1.0,
            left: 0.0,
            top: 0.0,
            mm_per_px: 1.0,
            physical: false,
        });
    let marks = resolve(drawing, style, placement.px_per_mm());
    let plan = style
        .plotter()
        .then(|| super::plot::plan(drawing, &marks, super::plot::JOIN_TOLERANCE));
    write(
        drawing,
        None,
        style,
        &marks,
        plan.as_ref(),
        &placement,
        false,
    )
}

/// Each mark's outline as path data, and with `editable` its power stroke
/// (nothing for the visible strokes a pen `plan` draws instead).
fn outlines(
    drawing: &Drawing,
    marks: &[Vec<Mark>],
    plan: Option<&Plan>,
    editable: bool,
) -> Vec<Vec<(String, Option<PowerStroke>)>> {
    marks
        .par_iter()
        .map(|ms| {
            ms.iter()
                .map(|m| {
                    if plan.is_some() && drawing.strokes[m.stroke].visible {
                        return (String::new(), None);
                    }
                    let power = if editable { editable::of_mark(m) } else { None };
                    (path_data(&mark_outline(m)), power)
                })
                .collect()
        })
        .collect()
}

/// The `xlink:href` of the source layer's image: a data URL of the
/// embedded file, or the escaped link.
fn source_href(source: &SourceImage) -> Option<String> {
    match source {
        SourceImage::Encoded { mime, bytes } => Some(format!(
            "data:{mime};base64,{}",
            base64::engine::general_purpose::STANDARD.encode(bytes)
        )),
        SourceImage::Linked { href } => Some(escape(href)),
        SourceImage::None => None,
    }
}

/// Renders `drawing` with resolved `marks` (and a pen `plan` in plotter
/// mode) on `placement`'s page; with `parts`, each part's strokes form a
/// sub-layer of `lines`, `hidden` and `centerlines`. With `editable`, each
/// solid mark also carries an Inkscape Power Stroke ([`super::editable`]).
pub fn write(
    drawing: &Drawing,
    parts: Option<&PartLayers>,
    style: &Style,
    marks: &[Vec<Mark>],
    plan: Option<&Plan>,
    placement: &Placement,
    editable: bool,
) -> String {
    let (w, h) = (drawing.width, drawing.height);
    let ids = stroke_ids(drawing);
    // Each mark's outline, and with `editable` its power stroke; meanwhile
    // the source image's reference (most of the file, for an embedded one).
    let (outlines, href) = rayon::join(
        || outlines(drawing, marks, plan, editable),
        || source_href(&drawing.source),
    );
    let href_len = href.as_ref().map_or(0, String::len);
    let mut s = String::with_capacity(4096 + drawing.strokes.len() * 400 + href_len);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n");
    let (sw, sh) = if placement.physical {
        (
            format!("{}mm", num(placement.page_width)),
            format!("{}mm", num(placement.page_height)),
        )
    } else {
        (w.to_string(), h.to_string())
    };
    s.push_str("<svg");
    for (prefix, uri) in NAMESPACES {
        let colon = if prefix.is_empty() { "" } else { ":" };
        let _ = write!(s, " xmlns{colon}{prefix}=\"{uri}\"");
    }
    let _ = writeln!(
        s,
        " version=\"1.1\" width=\"{sw}\" height=\"{sh}\" viewBox=\"{}\">",
        view_box(w, h, placement)
    );
    let provenance = serde_json::to_string(&drawing.provenance).unwrap_or_default();
    let _ = writeln!(
        s,
        "<metadata id=\"{}\">{}</metadata>",
        names::PROVENANCE_ID,
        escape(&provenance)
    );
    let mark_id = |k: usize, m: &Mark| {
        if m.pass == 0 {
            ids[k].clone()
        } else {
            format!("{}-p{}", ids[k], m.pass + 1)
        }
    };
    if outlines.iter().flatten().any(|(_, p)| p.is_some()) {
        let _ = writeln!(s, "<defs id=\"{}\">", editable::DEFS_ID);
        for (k, ms) in marks.iter().enumerate() {
            for (m, (_, power)) in ms.iter().zip(&outlines[k]) {
                if let Some(p) = power {
                    s.push_str(&editable::effect_element(&mark_id(k, m), p));
                    s.push('\n');
                }
            }
        }
        s.push_str("</defs>\n");
    }

    let page = page_rect(w, h, placement);
    let grain = grain_defs(&mut s, style, page, plan.is_none());
    paper_layer(&mut s, style, page, grain);
    let texture = super::raster::texture_factor(
        style.stroke_texture.as_deref().filter(|_| plan.is_none()),
        style.spec.texture.stroke_strength,
    );

    // source: hidden and locked.
    let _ = write!(
        s,
        "{} sodipodi:insensitive=\"true\" style=\"display:none\">",
        layer_start(Layer::Source)
    );
    if let Some(href) = href {
        let _ = write!(
            s,
            "\n<image id=\"{}\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" \
             preserveAspectRatio=\"none\" xlink:href=\"{href}\"/>\n",
            names::SOURCE_IMAGE_ID
        );
    }
    s.push_str("</g>\n");

    for (layer, visible) in [(Layer::Lines, true), (Layer::Hidden, false)] {
        let label = layer.label();
        if !visible && drawing.strokes.iter().all(|st| st.visible) {
            continue;
        }
        let mask = if visible && grain {
            format!(" mask=\"url(#{})\"", names::GRAIN_MASK_ID)
        } else {
            String::new()
        };
        let _ = writeln!(s, "{}{mask}>", layer_start(layer));
        if let (true, Some(plan)) = (visible, plan) {
            pen_layers(&mut s, plan, &ids, placement);
            s.push_str("</g>\n");
            continue;
        }
        let members: Vec<usize> = (0..drawing.strokes.len())
            .filter(|&k| drawing.strokes[k].visible == visible)
            .collect();
        for (prefix, open, members) in part_groups(parts, label, &members) {
            s.push_str(open.as_deref().unwrap_or(""));
            for (name, members) in by_kind(drawing, &members) {
                let _ = writeln!(s, "<g id=\"{prefix}-{name}\" inkscape:label=\"{name}\">");
                for k in members {
                    let st = &drawing.strokes[k];
                    for (m, (d, power)) in marks[k].iter().zip(&outlines[k]) {
                        let id = mark_id(k, m);
                        let _ = write!(
                            s,
                            "<path id=\"{id}\" d=\"{d}\" fill=\"{}\" fill-opacity=\"{}\"",
                            hex(m.colour),
                            num(m.opacity * texture)
                        );
                        if let Some(p) = power {
                            s.push_str(&editable::path_attributes(&id, p));
                        }
                        if m.pass == 0 {
                            attributes(&mut s, st);
                        }
                        s.push_str("/>\n");
                    }
                }
                s.push_str("</g>\n");
            }
            if parts.is_some() {
                s.push_str("</g>\n");
            }
        }
        s.push_str("</g>\n");
    }

    let _ = writeln!(
        s,
        "{} style=\"display:none\">",
        layer_start(Layer::Centerlines)
    );
    // Exactly the drawn strokes (a style's omissions are left out here
    // too), each with its first mark's colour, width and opacity.
    let drawn: Vec<usize> = (0..drawing.strokes.len())
        .filter(|&k| !marks[k].is_empty())
        .collect();
    let centre_data: Vec<String> = drawn
        .par_iter()
        .map(|&k| path_data(&drawing.strokes[k].curve))
        .collect();
    let centre_of = |k: usize| drawn.binary_search(&k).map(|i| &centre_data[i]);
    let label = Layer::Centerlines.label();
    for (prefix, open, members) in part_groups(parts, label, &drawn) {
        s.push_str(open.as_deref().unwrap_or(""));
        for (name, members) in by_kind(drawing, &members) {
            let _ = writeln!(s, "<g id=\"{prefix}-{name}\" inkscape:label=\"{name}\">");
            for k in members {
                let (Some(m), Ok(d)) = (marks[k].first(), centre_of(k)) else {
                    continue;
                };
                let _ = writeln!(
                    s,
                    "<path id=\"{}-c\" d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" \
                     stroke-opacity=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
                    ids[k],
                    hex(m.colour),
                    num(m.width),
                    num(m.opacity)
                );
            }
            s.push_str("</g>\n");
        }
        if parts.is_some() {
            s.push_str("</g>\n");
        }
    }
    s.push_str("</g>\n");
    guidance_layer(&mut s, &drawing.guides);
    s.push_str("</svg>\n");
    s
}

/// The groups a layer's `members` (stroke indices) are written in: the id
/// prefix of their line-kind groups, the opening tag of a part's sub-layer
/// (which the caller writes and closes), and the members. Without parts:
/// one group, the layer itself. With parts: a sub-layer per part that has
/// members, labelled with the part's name.
fn part_groups(
    parts: Option<&PartLayers>,
    label: &str,
    members: &[usize],
) -> Vec<(String, Option<String>, Vec<usize>)> {
    let Some(parts) = parts else {
        return vec![(label.to_string(), None, members.to_vec())];
    };
    (0..parts.names.len())
        .filter_map(|p| {
            let mine = parts.members_of(p, members);
            if mine.is_empty() {
                return None;
            }
            let id = PartLayers::layer_id(label, p);
            let open = format!(
                "<g id=\"{id}\" inkscape:groupmode=\"layer\" inkscape:label=\"{}\">\n",
                escape(&parts.names[p])
            );
            Some((id, Some(open), mine))
        })
        .collect()
}

/// `members` split by line kind, in [`LineKind::ALL`] order, empty kinds left out.
fn by_kind(drawing: &Drawing, members: &[usize]) -> Vec<(&'static str, Vec<usize>)> {
    LineKind::ALL
        .into_iter()
        .map(|kind| {
            let of: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&k| drawing.strokes[k].kind == kind)
                .collect();
            (kind.name(), of)
        })
        .filter(|(_, of)| !of.is_empty())
        .collect()
}

/// The page in user units (canvas pixels) as (x, y, width, height): the
/// canvas's pixel grid, or on a page the whole page, the canvas lying where
/// the PDF puts it (inside the margin, centred).
fn page_rect(w: u32, h: u32, placement: &Placement) -> [f64; 4] {
    if !placement.physical || (placement.left == 0.0 && placement.top == 0.0) {
        return [0.0, 0.0, w.into(), h.into()];
    }
    placement.page_in_canvas()
}

/// The root viewBox: [`page_rect`], so that user units stay canvas pixels
/// and widths in mm and the margin are the same in SVG and PDF.
fn view_box(w: u32, h: u32, placement: &Placement) -> String {
    page_rect(w, h, placement).map(num).join(" ")
}

/// The start of a layer's `<g>`, open for more attributes.
fn layer_start(layer: Layer) -> String {
    format!(
        "<g id=\"{}\" inkscape:groupmode=\"layer\" inkscape:label=\"{}\"",
        layer.id(),
        layer.label()
    )
}

/// The guidance layer: empty, or with the drawing's guidance curves as the
/// pen tool draws them (ids `guide-0001`…), so that a re-run finds them.
fn guidance_layer(s: &mut String, guides: &[Vec<kurbo::Point>]) {
    let start = layer_start(Layer::Guidance);
    if guides.is_empty() {
        let _ = writeln!(s, "{start}/>");
        return;
    }
    let _ = writeln!(s, "{start}>");
    for (k, curve) in guides.iter().enumerate() {
        let _ = write!(s, "<path id=\"{}\" d=\"", names::guide_id(k + 1));
        for (i, p) in curve.iter().enumerate() {
            let _ = write!(
                s,
                "{}{}{} {}",
                if i == 0 { "" } else { " " },
                if i == 0 { "M" } else { "L" },
                num(p.x),
                num(p.y)
            );
        }
        s.push_str("\" fill=\"none\" stroke=\"#ffcc00\" stroke-width=\"1\"/>\n");
    }
    s.push_str("</g>\n");
}

/// The filled outline of a mark: every piece's outline as subpaths.
pub fn mark_outline(m: &Mark) -> BezPath {
    if m.pieces.len() == 1 {
        return outline(&m.pieces[0], m.width, &m.profile, m.closed, &m.brush);
    }
    let mut out = BezPath::new();
    for piece in &m.pieces {
        out.extend(
            outline(piece, m.width, &[], false, &m.brush)
                .elements()
                .iter()
                .copied(),
        );
    }
    out
}

/// Writes `<defs id="fewlines-defs">` with the paper grain when the style
/// has one (and `textured`: not for a pen plotter); true when it did. The
/// grain texture the PNG uses is embedded once, as a greyscale PNG tiled
/// over the page by a pattern. The mask keeps 1 − strength · (1 − grain)
/// of the strokes, as the PNG does: white under the tiled grain at opacity
/// `strength`.
fn grain_defs(s: &mut String, style: &Style, page: [f64; 4], textured: bool) -> bool {
    let strength = style.spec.texture.grain_strength;
    let Some(grain) = style
        .grain
        .as_deref()
        .filter(|_| textured && strength > 0.0)
    else {
        return false;
    };
    let Ok(png) = super::png::encode_grey(&grain.data, grain.width, grain.height) else {
        return false;
    };
    let data = base64::engine::general_purpose::STANDARD.encode(png);
    let t = num(style.spec.texture.grain_scale);
    let [x, y, w, h] = page.map(num);
    let _ = writeln!(
        s,
        "<defs id=\"{defs}\">\n<pattern id=\"{tile}\" patternUnits=\"userSpaceOnUse\" \
         x=\"0\" y=\"0\" width=\"{t}\" height=\"{t}\">\n<image width=\"{t}\" height=\"{t}\" \
         preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,{data}\"/>\n</pattern>\n\
         <mask id=\"{mask}\" maskUnits=\"userSpaceOnUse\" x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\">\n\
         <rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n\
         <rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"url(#{tile})\" opacity=\"{}\"/>\n\
         </mask>\n</defs>",
        num(strength),
        defs = names::DEFS_ID,
        tile = names::GRAIN_TILE_ID,
        mask = names::GRAIN_MASK_ID
    );
    true
}

/// The `paper` layer, for a style whose paper is not plain white: the page
/// in the paper colour, shaded by the grain (`grain`: its tile is in the
/// defs) multiplied in at [`PAPER_SHADE`] × strength, which is the PNG's
/// paper · (1 − shade · strength · (1 − grain)).
fn paper_layer(s: &mut String, style: &Style, page: [f64; 4], grain: bool) {
    if style.paper == [255; 3] && !grain {
        return;
    }
    let [x, y, w, h] = page.map(num);
    let _ = writeln!(
        s,
        "{} sodipodi:insensitive=\"true\">\n<rect id=\"paper-colour\" x=\"{x}\" y=\"{y}\" \
         width=\"{w}\" height=\"{h}\" fill=\"{}\"/>",
        layer_start(Layer::Paper),
        hex(style.paper)
    );
    if grain {
        let shade = f64::from(PAPER_SHADE) * style.spec.texture.grain_strength;
        let _ = writeln!(
            s,
            "<rect id=\"paper-grain\" x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" \
             fill=\"url(#{})\" opacity=\"{}\" style=\"mix-blend-mode:multiply\"/>",
            names::GRAIN_TILE_ID,
            num(shade)
        );
    }
    s.push_str("</g>\n");
}

/// One sub-layer per pen, each holding its joined paths in drawing order.
fn pen_layers(s: &mut String, plan: &Plan, ids: &[String], placement: &Placement) {
    for (p, pen) in plan.pens.iter().enumerate() {
        let n = p + 1;
        let _ = writeln!(
            s,
            "<g id=\"pen-{n}\" inkscape:groupmode=\"layer\" inkscape:label=\"pen {n} {} {}mm\">",
            hex(pen.colour),
            num(pen.width * placement.mm_per_px)
        );
        for (i, path) in pen.paths.iter().enumerate() {
            let members: Vec<&str> = path.strokes.iter().map(|&k| ids[k].as_str()).collect();
            let _ = writeln!(
                s,
                "<path id=\"pen{n}-{:04}\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" \
                 stroke-linecap=\"round\" stroke-linejoin=\"round\" data-strokes=\"{}\"/>",
                i + 1,
                path_data(&path.curve),
                hex(pen.colour),
                num(pen.width),
                members.join(" ")
            );
        }
        s.push_str("</g>\n");
    }
}

/// Stable ids: the kind's name and the stroke's number within its kind and
/// visibility, e.g. `image-0007` or `silhouette-hidden-0002`.
pub fn stroke_ids(drawing: &Drawing) -> Vec<String> {
    let mut counters = std::collections::HashMap::new();
    drawing
        .strokes
        .iter()
        .map(|st| {
            let n = counters.entry((st.kind, st.visible)).or_insert(0usize);
            *n += 1;
            if st.visible {
                format!("{}-{:04}", st.kind.name(), n)
            } else {
                format!("{}-hidden-{:04}", st.kind.name(), n)
            }
        })
        .collect()
}

fn attributes(s: &mut String, st: &Stroke) {
    let a = &st.attributes;
    if let Some(v) = a.feature_scale {
        let _ = write!(s, " data-feature-scale=\"{}\"", num(f64::from(v)));
    }
    if let Some(v) = a.blurriness {
        let _ = write!(s, " data-blurriness=\"{}\"", num(f64::from(v)));
    }
    if let Some(v) = a.curvature {
        let _ = write!(s, " data-curvature=\"{}\"", num(f64::from(v)));
    }
    if let Some(v) = a.salience {
        let _ = write!(s, " data-salience=\"{}\"", num(f64::from(v)));
    }
}

/// SVG path data with coordinates rounded to 1/1000 of a pixel.
pub fn path_data(path: &BezPath) -> String {
    let mut d = String::with_capacity(path.elements().len() * 24);
    for el in path.elements() {
        if !d.is_empty() {
            d.push(' ');
        }
        let (op, pts): (char, &[kurbo::Point]) = match el {
            PathEl::MoveTo(p) => ('M', std::slice::from_ref(p)),
            PathEl::LineTo(p) => ('L', std::slice::from_ref(p)),
            PathEl::QuadTo(a, p) => ('Q', &[*a, *p]),
            PathEl::CurveTo(a, b, p) => ('C', &[*a, *b, *p]),
            PathEl::ClosePath => ('Z', &[]),
        };
        d.push(op);
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                d.push(' ');
            }
            push_num(&mut d, p.x);
            d.push(' ');
            push_num(&mut d, p.y);
        }
    }
    d
}

/// A number with at most three decimals and no trailing zeros.
pub fn num(v: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, v);
    s
}

/// Appends `v` as [`num`] writes it, without allocating or going through
/// `core::fmt` (number formatting was a fifth of the SVG writer's time).
pub fn push_num(out: &mut String, v: f64) {
    let r = (v * 1000.0).round();
    if !r.is_finite() || r.abs() >= 9.0e15 {
        let _ = write!(out, "{}", if v.is_finite() { v } else { 0.0 });
        return;
    }
    let m = r as i64;
    if m == 0 {
        out.push('0');
        return;
    }
    if m < 0 {
        out.push('-');
    }
    let a = m.unsigned_abs();
    push_digits(out, a / 1000);
    let mut frac = a % 1000;
    if frac != 0 {
        let mut digits = 3;
        while frac.is_multiple_of(10) {
            frac /= 10;
            digits -= 1;
        }
        out.push('.');
        let mut buf = [b'0'; 3];
        for slot in buf[..digits].iter_mut().rev() {
            *slot = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        buf[..digits].iter().for_each(|&b| out.push(char::from(b)));
    }
}

/// Appends the decimal digits of `n`.
fn push_digits(out: &mut String, mut n: u64) {
    let mut buf = [0u8; 20];
    let mut at = buf.len();
    loop {
        at -= 1;
        buf[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    buf[at..].iter().for_each(|&b| out.push(char::from(b)));
}

/// Escapes text for XML character data and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Provenance, StrokeAttributes};
    use kurbo::Point;

    fn drawing() -> Drawing {
        let mut curve = BezPath::new();
        curve.move_to((2.0, 2.0));
        curve.curve_to((5.0, 2.0), (8.0, 3.0), (12.0, 6.0));
        let stroke = Stroke {
            kind: LineKind::Image,
            points: vec![Point::new(2.0, 2.0), Point::new(12.0, 6.0)],
            profile: vec![],
            curve,
            closed: false,
            width: 2.0,
            opacity: 0.75,
            visible: true,
            attributes: StrokeAttributes {
                feature_scale: Some(0.625),
                blurriness: Some(0.25),
                curvature: None,
                salience: None,
                cut_ends: [false; 2],
            },
        };
        Drawing {
            width: 16,
            height: 10,
            strokes: vec![stroke],
            source: SourceImage::None,
            provenance: Provenance {
                generator: "test".into(),
                input_kind: "image".into(),
                source: "a<b>.png".into(),
                parameters: serde_json::json!({"x": 1}),
                output: None,
                seed: 0,
                deleted: Vec::new(),
            },
            guides: Vec::new(),
        }
    }

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(2.12345), "2.123");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-2.05), "-2.05");
        assert_eq!(num(10.0005), "10.001");
        assert_eq!(num(-0.0204), "-0.02");
    }

    #[test]
    fn fast_numbers_match_rounded_formatting() {
        let reference = |v: f64| {
            let r = (v * 1000.0).round() / 1000.0;
            let mut t = format!("{:.3}", if r == 0.0 { 0.0 } else { r });
            while t.ends_with('0') {
                t.pop();
            }
            t.trim_end_matches('.').to_string()
        };
        let mut state = 12345u64;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 5000.0;
            assert_eq!(num(v), reference(v), "{v}");
        }
        for v in [0.0005, -0.0005, 999.9995, 1e6 + 0.25, -7.0] {
            assert_eq!(num(v), reference(v), "{v}");
        }
    }

    #[test]
    fn layers_come_in_contract_order_and_parse_with_usvg() {
        let svg = to_string(&drawing());
        let at = |label: &str| {
            svg.find(&format!("inkscape:label=\"{label}\""))
                .unwrap_or(usize::MAX)
        };
        assert!(at("source") < at("lines"));
        assert!(at("lines") < at("centerlines"));
        assert!(at("centerlines") < at("guidance"));
        assert_eq!(
            at("hidden"),
            usize::MAX,
            "no hidden layer without hidden strokes"
        );
        assert!(svg.contains("id=\"image-0001\""));
        assert!(svg.contains("id=\"image-0001-c\""));
        assert!(svg.contains("data-feature-scale=\"0.625\""));
        assert!(svg.contains("fill-opacity=\"0.75\""));
        assert!(svg.contains("a&lt;b&gt;.png"), "provenance is escaped");
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
        assert_eq!(tree.size().width(), 16.0);
        assert!(tree.root().has_children());
    }

    #[test]
    fn guides_are_written_into_the_guidance_layer_a_reader_finds() {
        let mut d = drawing();
        assert!(to_string(&d).contains(&format!("{}/>", layer_start(Layer::Guidance))));
        d.guides = vec![vec![
            kurbo::Point::new(0.5, 1.0),
            kurbo::Point::new(3.25, 2.0),
        ]];
        let svg = to_string(&d);
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let layer = doc
            .descendants()
            .find(|n| n.attribute("id") == Some(Layer::Guidance.id()))
            .unwrap();
        assert!(crate::guide::curves::is_guidance_layer(&layer));
        let path = layer.children().find(|n| n.is_element()).unwrap();
        assert_eq!(path.attribute("id"), Some("guide-0001"));
        assert_eq!(path.attribute("d"), Some("M0.5 1 L3.25 2"));
    }
}
