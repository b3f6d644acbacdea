//! Reading an edited SVG safely: the XML (roxmltree, no entity expansion,
//! nothing outside the file loaded), the provenance and the embedded source
//! that fewlines wrote, and the viewBox.

use crate::{Error, Provenance, Result};
use base64::Engine;
use std::path::Path;

pub use crate::vocabulary::{INKSCAPE_NS, PROVENANCE_ID, SOURCE_IMAGE_ID, SVG_NS, XLINK_NS};
/// Largest SVG file read, in bytes (1 GiB): the default of `--max-svg-bytes`.
pub const MAX_FILE_BYTES: u64 = 1 << 30;
/// Largest number of XML nodes parsed: the default of `--max-svg-nodes`.
pub const MAX_NODES: u32 = 20_000_000;

/// How large an edited SVG may be (`fewlines guide --max-svg-bytes`,
/// `--max-svg-nodes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SvgLimits {
    /// Most bytes in the file.
    pub max_bytes: u64,
    /// Most XML nodes (elements, text runs, comments, attributes' owners
    /// all count, as roxmltree counts them).
    pub max_nodes: u32,
}

impl Default for SvgLimits {
    fn default() -> Self {
        SvgLimits {
            max_bytes: MAX_FILE_BYTES,
            max_nodes: MAX_NODES,
        }
    }
}

impl SvgLimits {
    /// The defaults with each limit given put in its place.
    pub fn given(max_bytes: Option<u64>, max_nodes: Option<u32>) -> SvgLimits {
        let d = SvgLimits::default();
        SvgLimits {
            max_bytes: max_bytes.unwrap_or(d.max_bytes),
            max_nodes: max_nodes.unwrap_or(d.max_nodes),
        }
    }

    fn check_len(&self, path: &Path, len: u64) -> Result<()> {
        if len > self.max_bytes {
            return Err(Error::bad_input(
                path,
                format!(
                    "file is {len} bytes, over the limit of {} (see --max-svg-bytes)",
                    self.max_bytes
                ),
            ));
        }
        Ok(())
    }
}

/// Reads `path` as UTF-8 text, refusing files over [`MAX_FILE_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    read_text_with(path, &SvgLimits::default())
}

/// Reads `path` as UTF-8 text, refusing files over `limits.max_bytes`
/// before reading them.
pub fn read_text_with(path: &Path, limits: &SvgLimits) -> Result<String> {
    let bad = |cause: String| Error::bad_input(path, cause);
    let meta = std::fs::metadata(path).map_err(|e| Error::unreadable(path, &e))?;
    if meta.is_dir() {
        return Err(bad("is a directory".into()));
    }
    limits.check_len(path, meta.len())?;
    let bytes = std::fs::read(path).map_err(|e| Error::unreadable(path, &e))?;
    String::from_utf8(bytes).map_err(|_| bad("not UTF-8 text (is it an SVG?)".into()))
}

/// Parses `text` as XML with an `<svg>` root. A DOCTYPE is allowed, but an
/// entity declaration (`<!ENTITY`) is refused, so no entity is ever expanded;
/// external entities are never fetched (roxmltree has no resolver here and
/// does no I/O).
pub fn parse<'a>(path: &Path, text: &'a str) -> Result<roxmltree::Document<'a>> {
    parse_with(path, text, &SvgLimits::default())
}

/// [`parse`] within `limits`: longer text, or more nodes, are refused.
pub fn parse_with<'a>(
    path: &Path,
    text: &'a str,
    limits: &SvgLimits,
) -> Result<roxmltree::Document<'a>> {
    limits.check_len(path, text.len() as u64)?;
    let refuse = || {
        Error::bad_input(
            path,
            "the DOCTYPE declares XML entities, which fewlines does not expand; remove them",
        )
    };
    if declares_entities(text) {
        return Err(refuse());
    }
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        nodes_limit: limits.max_nodes,
        entity_resolver: None,
    };
    let doc = roxmltree::Document::parse_with_options(text, opts).map_err(|e| match e {
        roxmltree::Error::NodesLimitReached => Error::bad_input(
            path,
            format!(
                "more than {} XML nodes, over the limit (see --max-svg-nodes)",
                limits.max_nodes
            ),
        ),
        e => Error::bad_input(path, format!("malformed SVG: {e}")),
    })?;
    let root = doc.root_element();
    if text[..root.range().start].contains("<!ENTITY") {
        return Err(refuse());
    }
    if root.tag_name().name() != "svg" || root.tag_name().namespace() != Some(SVG_NS) {
        return Err(Error::bad_input(path, "not an SVG (the root is not <svg>)"));
    }
    Ok(doc)
}

/// True when a DOCTYPE's internal subset declares an entity. Checked
/// before parsing, so that a reference to an external entity is refused as
/// such rather than reported as an unknown entity.
fn declares_entities(text: &str) -> bool {
    let Some(at) = text.find("<!DOCTYPE") else {
        return false;
    };
    let rest = &text[at..];
    let end = match (rest.find('['), rest.find('>')) {
        (Some(open), Some(close)) if open < close => rest.find("]>").map_or(rest.len(), |e| e + 2),
        (_, Some(close)) => close,
        _ => rest.len(),
    };
    rest[..end].contains("<!ENTITY")
}

/// The element with `id`, anywhere in the document.
pub fn by_id<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    id: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    doc.descendants()
        .find(|n| n.is_element() && n.attribute("id") == Some(id))
}

/// The provenance fewlines wrote as JSON into `<metadata
/// id="fewlines-provenance">`, read with serde; `Ok(None)` when there is
/// none, and an error when it is there but broken.
pub fn provenance(path: &Path, doc: &roxmltree::Document) -> Result<Option<Provenance>> {
    let Some(meta) = by_id(doc, PROVENANCE_ID) else {
        return Ok(None);
    };
    let text: String = meta
        .descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect();
    let value: serde_json::Value = serde_json::from_str(text.trim()).map_err(|e| {
        Error::bad_input(
            path,
            format!("the provenance metadata is not valid JSON: {e}"),
        )
    })?;
    if !value.is_object() {
        return Err(Error::bad_input(
            path,
            "the provenance metadata is not a JSON object",
        ));
    }
    serde_json::from_value(value)
        .map(Some)
        .map_err(|e| Error::bad_input(path, format!("the provenance metadata is not valid: {e}")))
}

/// The bytes of the source image embedded as a `data:` URL in
/// `<image id="source-image">`, or `None` when there is none. Nothing
/// outside the file is read: any other kind of link counts as none.
pub fn embedded_source(path: &Path, doc: &roxmltree::Document) -> Result<Option<Vec<u8>>> {
    let Some(img) = by_id(doc, SOURCE_IMAGE_ID) else {
        return Ok(None);
    };
    let href = img
        .attribute((XLINK_NS, "href"))
        .or_else(|| img.attribute("href"))
        .unwrap_or("");
    let Some(rest) = href.trim_start().strip_prefix("data:") else {
        return Ok(None);
    };
    let Some((header, data)) = rest.split_once(',') else {
        return Err(Error::bad_input(
            path,
            "the embedded source is not a valid data: URL",
        ));
    };
    if !header.ends_with(";base64") {
        return Err(Error::bad_input(
            path,
            "the embedded source is not base64-encoded",
        ));
    }
    let clean: Vec<u8> = data.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    base64::engine::general_purpose::STANDARD
        .decode(clean)
        .map(Some)
        .map_err(|e| {
            Error::bad_input(
                path,
                format!("the embedded source is not valid base64: {e}"),
            )
        })
}

/// The file a `--source link` drawing links in `<image id="source-image">`:
/// a relative path (percent-encoded), resolved against the SVG's folder.
/// Absolute paths and URLs with a scheme are not followed (`None`): a
/// drawing passed around says nothing of where its maker keeps files, and
/// a re-run reads only what sits beside it.
pub fn linked_source(path: &Path, doc: &roxmltree::Document) -> Option<std::path::PathBuf> {
    let img = by_id(doc, SOURCE_IMAGE_ID)?;
    let href = img
        .attribute((XLINK_NS, "href"))
        .or_else(|| img.attribute("href"))?
        .trim();
    let scheme = href.split_once(':').is_some_and(|(s, _)| !s.contains('/'));
    if href.is_empty() || scheme || href.starts_with('/') || href.starts_with('\\') {
        return None;
    }
    let decoded = crate::percent::decode(href)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(dir.join(decoded))
}

/// The root's viewBox (x, y, width, height), or (0, 0, width, height) from
/// plain `width`/`height` when there is no viewBox; `None` if neither reads.
pub fn view_box(doc: &roxmltree::Document) -> Option<[f64; 4]> {
    let root = doc.root_element();
    if let Some(vb) = root.attribute("viewBox") {
        let v: Vec<f64> = vb
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>().unwrap_or(f64::NAN))
            .collect();
        return (v.len() == 4 && v.iter().all(|x| x.is_finite()) && v[2] > 0.0 && v[3] > 0.0)
            .then(|| [v[0], v[1], v[2], v[3]]);
    }
    let len = |name: &str| {
        root.attribute(name)
            .map(|s| s.trim().trim_end_matches("px"))
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|v| v.is_finite() && *v > 0.0)
    };
    Some([0.0, 0.0, len("width")?, len("height")?])
}

/// Checks that the document's viewBox is the pixel grid of a
/// `width`×`height` image, (0, 0, width, height), or a page around that
/// grid with the grid centred on it (what fewlines writes for `--page`):
/// either way one user unit is one image pixel.
pub fn check_grid(path: &Path, doc: &roxmltree::Document, width: u32, height: u32) -> Result<()> {
    let Some(vb) = view_box(doc) else {
        return Err(Error::bad_input(
            path,
            "the SVG has no usable viewBox or width/height",
        ));
    };
    let (w, h) = (f64::from(width), f64::from(height));
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-3 * b.abs().max(1.0);
    let grid = same(vb[0], 0.0) && same(vb[1], 0.0) && same(vb[2], w) && same(vb[3], h);
    let page = vb[0] <= 1e-3
        && vb[1] <= 1e-3
        && vb[2] >= w - 1e-3
        && vb[3] >= h - 1e-3
        && same(vb[0] + vb[2] / 2.0, w / 2.0)
        && same(vb[1] + vb[3] / 2.0, h / 2.0);
    if grid || page {
        Ok(())
    } else {
        Err(Error::bad_input(
            path,
            format!(
                "viewBox \"{} {} {} {}\" is neither the source image's pixel grid \"0 0 {width} {height}\" nor a page centred on it",
                vb[0], vb[1], vb[2], vb[3]
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" viewBox=\"0 0 8 6\" width=\"8\" height=\"6\">";

    #[test]
    fn entity_declarations_are_refused_and_malformed_xml_is_bad_input() {
        let p = Path::new("e.svg");
        let text = format!(
            "<?xml version=\"1.0\"?>\n<!DOCTYPE svg [<!ENTITY x SYSTEM \"file:///etc/hostname\">]>\n{HEAD}<text>&x;</text></svg>"
        );
        let err = parse(p, &text).unwrap_err();
        assert!(
            err.is_bad_input() && err.to_string().starts_with("e.svg: "),
            "{err}"
        );
        let internal = format!("<!DOCTYPE svg [<!ENTITY y \"yy\">]>{HEAD}</svg>");
        assert!(parse(p, &internal)
            .unwrap_err()
            .to_string()
            .contains("entities"));
        let plain = format!("<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">{HEAD}</svg>");
        assert!(parse(p, &plain).is_ok());
        assert!(parse(p, "<svg")
            .unwrap_err()
            .to_string()
            .contains("malformed"));
        assert!(parse(p, "<html/>")
            .unwrap_err()
            .to_string()
            .contains("not an SVG"));
    }

    #[test]
    fn provenance_source_and_grid_are_read() {
        let p = Path::new("a.svg");
        let text = format!(
            "{HEAD}<metadata id=\"fewlines-provenance\">{{&quot;seed&quot;:0,\"parameters\":{{}}}}</metadata>\
             <image id=\"source-image\" xlink:href=\"data:image/png;base64,aGVs\nbG8=\"/></svg>"
        );
        let doc = parse(p, &text).unwrap();
        let prov = provenance(p, &doc).unwrap().unwrap();
        assert_eq!(prov.seed, 0);
        assert!(prov.output.is_none());
        assert_eq!(embedded_source(p, &doc).unwrap().unwrap(), b"hello");
        assert!(check_grid(p, &doc, 8, 6).is_ok());
        let err = check_grid(p, &doc, 16, 12).unwrap_err().to_string();
        assert!(err.contains("0 0 16 12"), "{err}");
        let outside =
            format!("{HEAD}<image id=\"source-image\" xlink:href=\"file:///etc/hostname\"/></svg>");
        let doc = parse(p, &outside).unwrap();
        assert!(embedded_source(p, &doc).unwrap().is_none());
        assert!(provenance(p, &doc).unwrap().is_none());
    }
}
