//! The names fewlines' own SVG is made of, in one place: the layers (ids,
//! Inkscape labels, order, visibility), the namespaces, and the ids of the
//! elements fewlines generates. The SVG writer and the PDF writer write
//! them and the reader and splicer of an edited drawing ([`crate::guide`])
//! look for them, parsing the document; nobody matches the bytes another
//! part happens to write. See docs/ARCHITECTURE.md, "SVG".

/// The SVG namespace.
pub const SVG_NS: &str = "http://www.w3.org/2000/svg";
/// The XLink namespace of `xlink:href`.
pub const XLINK_NS: &str = "http://www.w3.org/1999/xlink";
/// The Inkscape namespace, for layer labels and group modes.
pub const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";
/// The Sodipodi namespace, for locked (`sodipodi:insensitive`) layers.
pub const SODIPODI_NS: &str = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd";

/// The namespaces fewlines' elements use: (prefix, "" for the default; URI).
pub const NAMESPACES: [(&str, &str); 4] = [
    ("", SVG_NS),
    ("xlink", XLINK_NS),
    ("inkscape", INKSCAPE_NS),
    ("sodipodi", SODIPODI_NS),
];

/// Every element whose id starts with this is fewlines' own (provenance,
/// style definitions) and is replaced on a re-run.
pub const GENERATED_PREFIX: &str = "fewlines-";
/// The id of the `<metadata>` element holding the provenance JSON.
pub const PROVENANCE_ID: &str = "fewlines-provenance";
/// The id of the style's `<defs>`.
pub const DEFS_ID: &str = "fewlines-defs";
/// The id of the paper-grain mask of textured styles.
pub const GRAIN_MASK_ID: &str = "fewlines-grain";
/// The id of the pattern that tiles the paper-grain texture over the page.
pub const GRAIN_TILE_ID: &str = "fewlines-grain-tile";
/// The id of the embedded source `<image>`.
pub const SOURCE_IMAGE_ID: &str = "source-image";

/// The Inkscape layers of a drawing, in document order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// The style's paper: its colour and grain (only for styles with
    /// either); locked.
    Paper,
    /// The input image (or a mesh's shaded render): hidden and locked.
    Source,
    /// One filled path per stroke, a sub-group per line kind.
    Lines,
    /// Occluded mesh lines (only when there are any).
    Hidden,
    /// Hidden; the strokes as single stroked centre lines.
    Centerlines,
    /// Where the user draws guidance curves.
    Guidance,
}

impl Layer {
    /// Every layer, in document order.
    pub const ALL: [Layer; 6] = [
        Layer::Paper,
        Layer::Source,
        Layer::Lines,
        Layer::Hidden,
        Layer::Centerlines,
        Layer::Guidance,
    ];

    /// The `inkscape:label` (also the PDF layer's name).
    pub const fn label(self) -> &'static str {
        match self {
            Layer::Paper => "paper",
            Layer::Source => "source",
            Layer::Lines => "lines",
            Layer::Hidden => "hidden",
            Layer::Centerlines => "centerlines",
            Layer::Guidance => "guidance",
        }
    }

    /// The element id.
    pub const fn id(self) -> &'static str {
        match self {
            Layer::Paper => "layer-paper",
            Layer::Source => "layer-source",
            Layer::Lines => "layer-lines",
            Layer::Hidden => "layer-hidden",
            Layer::Centerlines => "layer-centerlines",
            Layer::Guidance => "layer-guidance",
        }
    }

    /// Whether a viewer shows it when the document opens.
    pub fn visible(self) -> bool {
        !matches!(self, Layer::Source | Layer::Centerlines)
    }

    /// Whether a re-run replaces it: the layers fewlines draws. The source
    /// is replaced only for a new source, the guidance layer never.
    pub fn regenerated(self) -> bool {
        matches!(
            self,
            Layer::Paper | Layer::Lines | Layer::Hidden | Layer::Centerlines
        )
    }
}

/// The id of guidance curve `n` (from 1) as `fewlines image --guide` writes it.
pub fn guide_id(n: usize) -> String {
    format!("guide-{n:04}")
}

/// Whether the element `id` is one a re-run replaces: a regenerated layer,
/// an element of fewlines' own, and with `replace_source` the source layer.
pub fn is_generated(id: &str, replace_source: bool) -> bool {
    Layer::ALL.iter().any(|l| l.regenerated() && l.id() == id)
        || id.starts_with(GENERATED_PREFIX)
        || (replace_source && id == Layer::Source.id())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_and_labels_are_distinct_and_generated_ones_known() {
        for (i, a) in Layer::ALL.iter().enumerate() {
            for b in &Layer::ALL[i + 1..] {
                assert!(a.id() != b.id() && a.label() != b.label());
            }
            assert_eq!(a.id(), format!("layer-{}", a.label()));
        }
        assert!(is_generated("layer-lines", false) && is_generated(PROVENANCE_ID, false));
        assert!(!is_generated("layer-source", false) && is_generated("layer-source", true));
        assert!(!is_generated("layer-guidance", true) && !is_generated("mine", true));
        assert_eq!(guide_id(3), "guide-0003");
    }
}
