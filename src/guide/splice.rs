//! Writing a re-run back into the user's document: only the generated
//! elements are replaced, as text, so every other byte of the edited SVG
//! (attribute order, namespace declarations, ids, comments, Inkscape's
//! `sodipodi:namedview`, the user's layers and the guidance layer) stays as
//! it was.
//!
//! Generated are the elements [`crate::vocabulary::is_generated`] names: the
//! layers `lines`, `hidden` and `centerlines`, and every element whose id
//! starts with `fewlines-` (the provenance `<metadata>`, style `<defs>`);
//! the `source` layer only when the source is replaced (`--source`). Both
//! documents are parsed and elements found by id and position, never by
//! the bytes the writer happens to emit. A generated element of the new
//! drawing that the document lacks is inserted after the nearest generated
//! element before it in the new drawing's order, or before `</svg>`.

use super::curves::is_guidance_layer;
use crate::vocabulary::{is_generated, Layer, NAMESPACES, SVG_NS};
use crate::{Error, Result};
use std::ops::Range;

/// The id of the embedded source's layer.
const SOURCE_LAYER: &str = Layer::Source.id();

/// The id of the guidance layer fewlines writes.
const GUIDANCE_LAYER: &str = Layer::Guidance.id();

/// The generated elements of a document, outermost only, as (id, range).
fn generated<'a>(
    doc: &'a roxmltree::Document,
    replace_source: bool,
) -> Vec<(&'a str, Range<usize>)> {
    let mut out: Vec<(&str, Range<usize>)> = Vec::new();
    for n in doc.root_element().descendants().skip(1) {
        let Some(id) = n.attribute("id") else {
            continue;
        };
        if !n.is_element() || !is_generated(id, replace_source) {
            continue;
        }
        let r = n.range();
        if out
            .iter()
            .any(|(_, o)| o.start <= r.start && r.end <= o.end)
        {
            continue;
        }
        if out.iter().any(|(i, _)| *i == id) {
            continue; // a duplicated id: the first one is ours
        }
        out.push((id, r));
    }
    out
}

/// `original` (parsed as `doc`) with its generated elements replaced by
/// those of `fresh`, the SVG fewlines writes for the new drawing. With
/// `replace_source` the source layer is replaced too. A document without a
/// guidance layer gets fresh's empty one.
pub fn splice(
    original: &str,
    doc: &roxmltree::Document,
    fresh: &str,
    replace_source: bool,
) -> Result<String> {
    let fresh_doc = roxmltree::Document::parse(fresh)
        .map_err(|e| Error::Internal(format!("the new SVG does not parse: {e}")))?;
    let mut new_parts: Vec<(&str, Range<usize>)> = generated(&fresh_doc, true)
        .into_iter()
        .filter(|(id, _)| {
            replace_source || *id != SOURCE_LAYER || by_id(doc, SOURCE_LAYER).is_none()
        })
        .collect();
    if !doc.descendants().any(|n| is_guidance_layer(&n)) {
        if let Some(g) = fresh_doc
            .descendants()
            .find(|n| n.attribute("id") == Some(GUIDANCE_LAYER))
        {
            new_parts.push((GUIDANCE_LAYER, g.range()));
        }
    }
    let old_parts = generated(doc, replace_source);
    let prefixes = missing_namespaces(doc);
    let text_of = |r: &Range<usize>| add_namespaces(&fresh[r.clone()], &prefixes);

    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    for (id, range) in &old_parts {
        match new_parts.iter().find(|(n, _)| n == id) {
            Some((_, r)) => edits.push((range.clone(), text_of(r))),
            None => {
                // Gone from the new drawing (e.g. no hidden lines now): drop
                // it and the line break after it.
                let mut end = range.end;
                if original[end..].starts_with('\n') {
                    end += 1;
                }
                edits.push((range.start..end, String::new()));
            }
        }
    }
    let mut anchors = old_parts.clone();
    if let Some(src) = by_id(doc, SOURCE_LAYER) {
        if !anchors.iter().any(|(id, _)| *id == SOURCE_LAYER) {
            anchors.push((SOURCE_LAYER, src.range()));
        }
    }
    // The fresh order has the source layer before the lines even when it is
    // not replaced.
    let order: Vec<&str> = generated(&fresh_doc, true)
        .iter()
        .map(|(id, _)| *id)
        .collect();
    let (end_at, end_nl, close_tag) = root_content_end(original, doc);
    if close_tag.is_some() {
        edits.push((end_at - 2..end_at, ">".to_string()));
    }
    for (id, r) in &new_parts {
        if old_parts.iter().any(|(o, _)| o == id) {
            continue;
        }
        // After the nearest earlier part the document has (its source layer
        // counts, replaced or not), else at the end of the root.
        // A new guidance layer goes on top, where the user draws.
        let idx = order.iter().position(|o| o == id).unwrap_or(0);
        let at = order[..idx]
            .iter()
            .rev()
            .find_map(|prev| anchors.iter().find(|(o, _)| o == prev))
            .map(|(_, range)| range.end);
        match at {
            Some(pos) => edits.push((pos..pos, format!("\n{}", text_of(r)))),
            None => edits.push((end_at..end_at, format!("{end_nl}{}\n", text_of(r)))),
        }
    }
    if let Some(tag) = close_tag {
        edits.push((end_at..end_at, tag));
    }
    // Insertions at one position keep their order; replacements never overlap.
    edits.sort_by_key(|(r, _)| (r.start, r.end));
    let mut out = String::with_capacity(original.len() + fresh.len());
    let mut pos = 0;
    for (r, text) in &edits {
        out.push_str(&original[pos..r.start]);
        out.push_str(text);
        pos = r.end;
    }
    out.push_str(&original[pos..]);
    Ok(out)
}

fn by_id<'a, 'i>(doc: &'a roxmltree::Document<'i>, id: &str) -> Option<roxmltree::Node<'a, 'i>> {
    super::read::by_id(doc, id)
}

/// Where content can be appended to the root: just before `</svg>`, with
/// the line break to put before an insertion. For a self-closing root
/// `<svg …/>`, the end of the tag, and the edits that turn it into
/// `<svg …>…</svg>`: its `/>` becomes `>` and the close tag follows.
fn root_content_end(
    original: &str,
    doc: &roxmltree::Document,
) -> (usize, &'static str, Option<String>) {
    let root = doc.root_element();
    let r = root.range();
    let tag = &original[r.clone()];
    if tag.ends_with("/>") && !tag.contains("</") {
        let qname = match root.lookup_prefix(SVG_NS) {
            Some(p) if !p.is_empty() => format!("{p}:svg"),
            _ => "svg".to_string(),
        };
        return (r.end, "", Some(format!("</{qname}>")));
    }
    let close = tag.rfind("</").map_or(r.end, |i| r.start + i);
    let nl = if original[..close].ends_with('\n') {
        ""
    } else {
        "\n"
    };
    (close, nl, None)
}

/// Namespace declarations fewlines' elements need that the document's root
/// does not make: (prefix or "" for the default, URI).
fn missing_namespaces(doc: &roxmltree::Document) -> Vec<(&'static str, &'static str)> {
    let root = doc.root_element();
    NAMESPACES
        .into_iter()
        .filter(|(p, uri)| root.lookup_namespace_uri((!p.is_empty()).then_some(*p)) != Some(*uri))
        .collect()
}

/// `element` (fewlines' own text) with `prefixes` declared on its start tag.
fn add_namespaces(element: &str, prefixes: &[(&str, &str)]) -> String {
    if prefixes.is_empty() {
        return element.to_string();
    }
    let name_end = element[1..]
        .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
        .map_or(element.len(), |i| i + 1);
    let mut decl = String::new();
    for (p, uri) in prefixes {
        if p.is_empty() {
            decl.push_str(&format!(" xmlns=\"{uri}\""));
        } else {
            decl.push_str(&format!(" xmlns:{p}=\"{uri}\""));
        }
    }
    format!("{}{}{}", &element[..name_end], decl, &element[name_end..])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocabulary::INKSCAPE_NS;

    const FRESH: &str = "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" viewBox=\"0 0 4 4\">\n\
<metadata id=\"fewlines-provenance\">NEW</metadata>\n\
<g id=\"layer-source\" inkscape:groupmode=\"layer\" inkscape:label=\"source\"/>\n\
<g id=\"layer-lines\" inkscape:groupmode=\"layer\" inkscape:label=\"lines\"><path id=\"image-0001\" d=\"M0 0L4 4\"/></g>\n\
<g id=\"layer-centerlines\" inkscape:groupmode=\"layer\" inkscape:label=\"centerlines\"/>\n\
<g id=\"layer-guidance\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\"/>\n</svg>\n";

    fn run(original: &str, replace_source: bool) -> String {
        let doc = roxmltree::Document::parse(original).unwrap();
        splice(original, &doc, FRESH, replace_source).unwrap()
    }

    #[test]
    fn only_generated_layers_change() {
        let original = "<?xml version=\"1.0\"?>\n<!-- mine -->\n<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" viewBox=\"0 0 4 4\" data-z='1'>\n\
<metadata id=\"fewlines-provenance\">OLD</metadata>\n\
<g id=\"layer-source\" inkscape:label=\"source\"><image id=\"source-image\"/></g>\n\
<g id=\"layer-lines\" inkscape:label=\"lines\"><path id=\"image-0001\" d=\"M9 9\"/></g>\n\
<g id=\"layer-hidden\"><path/></g>\n\
<g id=\"layer-centerlines\"/>\n\
<g id=\"mine\"  class='a'><path d=\"M1 1\"/></g>\n\
<g id=\"layer-guidance\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\"><path d=\"M0 2 L4 2\"/></g>\n</svg>\n";
        let out = run(original, false);
        assert!(out.starts_with("<?xml version=\"1.0\"?>\n<!-- mine -->\n<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" viewBox=\"0 0 4 4\" data-z='1'>\n"));
        assert!(out.contains("NEW") && !out.contains("OLD"));
        assert!(out.contains("<image id=\"source-image\"/>"), "source kept");
        assert!(out.contains("d=\"M0 0L4 4\"") && !out.contains("M9 9"));
        assert!(!out.contains("layer-hidden"));
        assert!(out.contains("<g id=\"mine\"  class='a'><path d=\"M1 1\"/></g>\n"));
        assert!(out.contains("<path d=\"M0 2 L4 2\"/></g>\n</svg>\n"));
        assert_eq!(out.matches("layer-guidance").count(), 1);
        assert!(roxmltree::Document::parse(&out).is_ok());
        // A second run changes nothing more.
        assert_eq!(run(&out, false), out);
        // With a new source, the source layer is replaced too.
        assert!(!run(original, true).contains("source-image"));
    }

    #[test]
    fn a_deleted_lines_layer_comes_back_after_the_source() {
        let original = "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" viewBox=\"0 0 4 4\">\n\
<metadata id=\"fewlines-provenance\">OLD</metadata>\n\
<g id=\"layer-source\"><image id=\"source-image\"/></g>\n\
<g id=\"mine\"/>\n</svg>\n";
        let out = run(original, false);
        let at = |needle: &str| out.find(needle).unwrap();
        assert!(at("id=\"layer-source\"") < at("id=\"layer-lines\""));
        assert!(at("id=\"layer-lines\"") < at("id=\"layer-centerlines\""));
        assert!(at("id=\"layer-centerlines\"") < at("id=\"mine\""));
        assert!(at("id=\"mine\"") < at("id=\"layer-guidance\""));
    }

    #[test]
    fn a_foreign_svg_gets_every_layer_and_the_namespaces_it_needs() {
        let original = "<svg:svg xmlns:svg=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 4 4\"><svg:rect width=\"1\" height=\"1\"/></svg:svg>";
        let out = run(original, true);
        let doc = roxmltree::Document::parse(&out).unwrap();
        let lines = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("layer-lines"))
            .unwrap();
        assert_eq!(lines.tag_name().namespace(), Some(SVG_NS));
        assert_eq!(lines.attribute((INKSCAPE_NS, "label")), Some("lines"));
        assert!(out.starts_with("<svg:svg xmlns:svg=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 4 4\"><svg:rect width=\"1\" height=\"1\"/>"));
        assert!(out.trim_end().ends_with("</svg:svg>"));
        let closed = run(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 4 4\"/>",
            true,
        );
        let doc = roxmltree::Document::parse(&closed).unwrap();
        assert!(doc
            .descendants()
            .any(|n| n.attribute("id") == Some("layer-guidance")));
    }
}
