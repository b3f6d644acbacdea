//! The style file format: `styles/*.toml`, read with serde. Every field has a
//! default (the `ink` look), unknown keys are errors, and an error names the
//! file, the line and the key.

use serde::Deserialize;
use std::collections::BTreeMap;

/// A length unit of a style file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    /// Canvas pixels (the input's pixel grid).
    #[default]
    Px,
    /// Millimetres on the printed page (96 dpi when no physical size is asked for).
    Mm,
}

/// What sets a stroke's width.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WidthDriver {
    /// The width the pipeline gave the stroke (feature scale for images, §5.2;
    /// curvature weight for meshes, §3.3), times `scale`.
    #[default]
    Stroke,
    /// The stroke's feature scale, normalised over the drawing, mapped onto `min..max`.
    FeatureScale,
    /// The stroke's curvature measure, normalised over the drawing, onto `min..max`.
    Curvature,
    /// Always `max`.
    Constant,
}

/// What sets a stroke's opacity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OpacityDriver {
    /// The pipeline's opacity (blurriness for images, §5.3), raised to
    /// `gamma` and mapped onto `min..max`.
    #[default]
    Stroke,
    /// The stroke's blurriness, normalised over the drawing: sharp is `max`,
    /// blurred is `min`.
    Blurriness,
    /// Always `max`.
    Constant,
}

/// `[width]`: the width range, its unit and its driver.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WidthSpec {
    /// What drives the width.
    pub driver: WidthDriver,
    /// Width at the low end of the driver.
    pub min: f64,
    /// Width at the high end (and the constant width).
    pub max: f64,
    /// Unit of `min`, `max`, `jitter` and `dash`.
    pub unit: Unit,
    /// Factor on the pipeline's width (driver `stroke`).
    pub scale: f64,
}

impl Default for WidthSpec {
    fn default() -> Self {
        WidthSpec {
            driver: WidthDriver::Stroke,
            min: 0.5,
            max: 2.5,
            unit: Unit::Px,
            scale: 1.0,
        }
    }
}

/// `[opacity]`: the opacity mapping.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OpacitySpec {
    /// What drives the opacity.
    pub driver: OpacityDriver,
    /// Opacity at the faint end.
    pub min: f64,
    /// Opacity at the strong end.
    pub max: f64,
    /// Exponent on the driver value before mapping (above 1 widens the
    /// range of darkness towards faint lines).
    pub gamma: f64,
}

impl Default for OpacitySpec {
    fn default() -> Self {
        OpacitySpec {
            driver: OpacityDriver::Stroke,
            min: 0.0,
            max: 1.0,
            gamma: 1.0,
        }
    }
}

/// `[texture]`: paper, grain and stroke texture. The PNG draws them all; SVG
/// and PDF carry the paper, the grain and the stroke texture's mean tone
/// (docs/styles.md).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TextureSpec {
    /// Stroke texture, mapped along the stroke: a name from
    /// `styles/textures/` (without `.png`), a PNG path relative to the style
    /// file, or `none`.
    pub stroke: String,
    /// How much the stroke texture modulates coverage, 0..1.
    pub stroke_strength: f64,
    /// Stroke-texture repeat length along the stroke, in stroke widths.
    pub stroke_repeat: f64,
    /// Paper grain in page space: a texture name, a PNG path, or `none`.
    pub grain: String,
    /// How much the grain removes from strokes in its valleys, 0..1.
    pub grain_strength: f64,
    /// Grain tile size in canvas pixels.
    pub grain_scale: f64,
    /// Paper colour (PNG background; SVG and PDF paper layer).
    pub paper: String,
}

impl Default for TextureSpec {
    fn default() -> Self {
        TextureSpec {
            stroke: "none".into(),
            stroke_strength: 0.0,
            stroke_repeat: 8.0,
            grain: "none".into(),
            grain_strength: 0.0,
            grain_scale: 256.0,
            paper: "#ffffff".into(),
        }
    }
}

/// `[kinds.NAME]`: overrides for one line kind (`image`, `silhouette`,
/// `boundary`, `crease`, `cap`, `pit`, `suggestive`) or for every `hidden`
/// line.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KindSpec {
    /// Factor on the width.
    pub width_scale: Option<f64>,
    /// A constant width instead, in the style's unit.
    pub width: Option<f64>,
    /// Factor on the opacity.
    pub opacity_scale: Option<f64>,
    /// Another colour.
    pub colour: Option<String>,
    /// Another dash pattern.
    pub dash: Option<Vec<f64>>,
    /// Mesh kinds only: the B-spline order m, 2..=6 (`--order KIND=M`).
    pub order: Option<u8>,
    /// Mesh kinds only: the chaining graph, `directed` or `undirected`
    /// (`--graph KIND=G`).
    pub graph: Option<String>,
    /// Mesh kinds only: closed chains drawn with the Fig. 9 enclosure gap
    /// (`--enclosure-gap KIND=on`).
    pub enclosure_gap: Option<bool>,
}

/// A whole style file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StyleSpec {
    /// One line for `fewlines styles`.
    pub description: String,
    /// Stroke colour, `#rrggbb`.
    pub colour: String,
    /// Width range and driver.
    pub width: WidthSpec,
    /// Opacity mapping.
    pub opacity: OpacitySpec,
    /// Fraction of a stroke's length over which each end tapers to a point;
    /// 0 gives round caps.
    pub taper: f64,
    /// Longest taper in stroke widths.
    pub max_taper_widths: f64,
    /// Relative width (pressure) at evenly spaced points along the stroke,
    /// multiplied into the stroke's own profile; empty means 1.
    pub pressure: Vec<f64>,
    /// Largest sideways wobble of the centre line per pass, in the width unit.
    pub jitter: f64,
    /// Number of passes over each stroke (pastel, crayon).
    pub passes: u32,
    /// Opacity factor of each pass.
    pub pass_opacity: f64,
    /// Dash pattern, alternating on and off lengths in the width unit; empty
    /// means solid.
    pub dash: Vec<f64>,
    /// Strokes shorter than this many canvas pixels are left out (small details).
    pub min_length: f64,
    /// Image strokes below this feature scale (0..1) are left out.
    pub min_feature_scale: f64,
    /// Centre lines only, stroked at constant width, joined and ordered for
    /// a pen plotter.
    pub plotter: bool,
    /// Seed of the jitter.
    pub seed: u64,
    /// Raster textures.
    pub texture: TextureSpec,
    /// Per line kind (and `hidden`) overrides.
    pub kinds: BTreeMap<String, KindSpec>,
}

impl Default for StyleSpec {
    fn default() -> Self {
        StyleSpec {
            description: String::new(),
            colour: "#1a1a1a".into(),
            width: WidthSpec::default(),
            opacity: OpacitySpec::default(),
            taper: 0.25,
            max_taper_widths: 8.0,
            pressure: Vec::new(),
            jitter: 0.0,
            passes: 1,
            pass_opacity: 1.0,
            dash: Vec::new(),
            min_length: 0.0,
            min_feature_scale: 0.0,
            plotter: false,
            seed: 1,
            texture: TextureSpec::default(),
            kinds: BTreeMap::new(),
        }
    }
}

/// The kind names `[kinds.*]` accepts.
pub const KIND_KEYS: [&str; 8] = [
    "image",
    "silhouette",
    "boundary",
    "crease",
    "cap",
    "pit",
    "suggestive",
    "hidden",
];

/// A style-file problem: the 1-based line and the dotted key it concerns.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecError {
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// Dotted key such as `width.min`, empty when unknown.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}, key `{}`: {}",
            self.line, self.key, self.message
        )
    }
}

impl StyleSpec {
    /// Parses and checks style-file text.
    pub fn parse(text: &str) -> Result<StyleSpec, SpecError> {
        let spec: StyleSpec = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start);
            let (line, key) = locate(text, at);
            let message = e.message().lines().next().unwrap_or("").to_string();
            SpecError { line, key, message }
        })?;
        spec.check().map_err(|(key, message)| SpecError {
            line: line_of_key(text, &key),
            key,
            message,
        })?;
        Ok(spec)
    }

    /// Range checks that serde cannot express: (dotted key, message).
    fn check(&self) -> Result<(), (String, String)> {
        let bad = |k: &str, m: &str| Err((k.to_string(), m.to_string()));
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if parse_colour(&self.colour).is_none() {
            return bad("colour", "expected a colour #rrggbb");
        }
        if parse_colour(&self.texture.paper).is_none() {
            return bad("texture.paper", "expected a colour #rrggbb");
        }
        let w = &self.width;
        if !(finite_nonneg(w.min) && w.min <= w.max && w.max <= MAX_WIDTH) {
            return bad("width.max", "width needs 0 ≤ min ≤ max ≤ 1000");
        }
        if !(finite_nonneg(w.scale) && w.scale <= 100.0) {
            return bad("width.scale", "expected a factor in [0, 100]");
        }
        let o = &self.opacity;
        if !((0.0..=1.0).contains(&o.min) && (0.0..=1.0).contains(&o.max)) {
            return bad("opacity.max", "opacity needs 0 ≤ min, max ≤ 1");
        }
        if !(o.gamma > 0.0 && o.gamma <= 10.0) {
            return bad("opacity.gamma", "expected a number in (0, 10]");
        }
        if !(0.0..=0.5).contains(&self.taper) {
            return bad("taper", "expected a fraction in [0, 0.5]");
        }
        if !finite_nonneg(self.max_taper_widths) {
            return bad("max_taper_widths", "expected a number ≥ 0");
        }
        if self.pressure.iter().any(|&p| !(0.0..=1.0).contains(&p)) {
            return bad("pressure", "relative widths must lie in [0, 1]");
        }
        if !(finite_nonneg(self.jitter) && self.jitter <= 100.0) {
            return bad("jitter", "expected a length in [0, 100]");
        }
        if !(1..=8).contains(&self.passes) {
            return bad("passes", "expected 1 to 8 passes");
        }
        if !(0.0..=1.0).contains(&self.pass_opacity) {
            return bad("pass_opacity", "expected a factor in [0, 1]");
        }
        check_dash(&self.dash).map_err(|m| ("dash".to_string(), m))?;
        if !finite_nonneg(self.min_length) {
            return bad("min_length", "expected a length ≥ 0");
        }
        if !(0.0..=1.0).contains(&self.min_feature_scale) {
            return bad("min_feature_scale", "expected a value in [0, 1]");
        }
        let t = &self.texture;
        for (k, v) in [
            ("texture.stroke_strength", t.stroke_strength),
            ("texture.grain_strength", t.grain_strength),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return bad(k, "expected a value in [0, 1]");
            }
        }
        if !(t.stroke_repeat >= 0.5 && t.stroke_repeat <= 1000.0) {
            return bad("texture.stroke_repeat", "expected a number in [0.5, 1000]");
        }
        if !(t.grain_scale >= 4.0 && t.grain_scale <= 100_000.0) {
            return bad("texture.grain_scale", "expected a size in [4, 100000]");
        }
        for (name, k) in &self.kinds {
            let key = |f: &str| format!("kinds.{name}.{f}");
            if !KIND_KEYS.contains(&name.as_str()) {
                return Err((
                    format!("kinds.{name}"),
                    format!("unknown line kind (use {})", KIND_KEYS.join(", ")),
                ));
            }
            for (f, v) in [
                ("width_scale", k.width_scale),
                ("width", k.width),
                ("opacity_scale", k.opacity_scale),
            ] {
                if v.is_some_and(|v| !(finite_nonneg(v) && v <= 100.0)) {
                    return Err((key(f), "expected a number in [0, 100]".into()));
                }
            }
            if k.colour
                .as_deref()
                .is_some_and(|c| parse_colour(c).is_none())
            {
                return Err((key("colour"), "expected a colour #rrggbb".into()));
            }
            if let Some(d) = &k.dash {
                check_dash(d).map_err(|m| (key("dash"), m))?;
            }
            if k.order.is_some_and(|m| !(2..=6).contains(&m)) {
                return Err((key("order"), "expected a B-spline order 2..=6".into()));
            }
            if k.graph
                .as_deref()
                .is_some_and(|g| g != "directed" && g != "undirected")
            {
                return Err((key("graph"), "expected directed or undirected".into()));
            }
        }
        Ok(())
    }
}

/// The widest stroke a style may ask for, in its unit (1000 px or 1 m):
/// far wider than any drawing, and small enough that outline geometry
/// stays finite (fuzzing found a width of 3e30 mm making NaN outlines).
const MAX_WIDTH: f64 = 1000.0;

fn check_dash(dash: &[f64]) -> Result<(), String> {
    if dash.is_empty() {
        return Ok(());
    }
    if !dash.len().is_multiple_of(2) || dash.len() > 16 {
        return Err("expected an even number (up to 16) of on/off lengths".into());
    }
    if dash.iter().any(|&d| !(d.is_finite() && d > 0.0)) {
        return Err("dash lengths must be positive".into());
    }
    Ok(())
}

/// `#rrggbb` as three bytes.
pub fn parse_colour(text: &str) -> Option<[u8; 3]> {
    let hex = text.strip_prefix('#')?;
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    Some([byte(0)?, byte(2)?, byte(4)?])
}

/// The 1-based line of byte offset `at`, and the dotted key there: the
/// current `[table]` header joined with the key left of `=` on that line.
fn locate(text: &str, at: usize) -> (usize, String) {
    let at = at.min(text.len());
    let line_no = text[..at].matches('\n').count() + 1;
    let mut table = String::new();
    let mut key = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[') {
            let h = h.trim_start_matches('[');
            table = h.split(']').next().unwrap_or("").trim().to_string();
            key.clear();
        } else if let Some((k, _)) = t.split_once('=') {
            key = k.trim().trim_matches('"').to_string();
        }
        if i + 1 == line_no {
            if t.starts_with('[') {
                return (line_no, table);
            }
            break;
        }
    }
    let dotted = match (table.is_empty(), key.is_empty()) {
        (true, _) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    };
    (line_no, dotted)
}

/// The 1-based line where dotted `key` is set, or 0.
fn line_of_key(text: &str, key: &str) -> usize {
    let mut table = String::new();
    let (want_table, want_key) = key.rsplit_once('.').unwrap_or(("", key));
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('[') {
            table = h.split(']').next().unwrap_or("").trim().to_string();
            if table == key {
                return i + 1;
            }
        } else if let Some((k, _)) = t.split_once('=') {
            if table == want_table && k.trim() == want_key {
                return i + 1;
            }
        }
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_text_is_the_default_style() {
        assert_eq!(StyleSpec::parse("").unwrap(), StyleSpec::default());
    }

    #[test]
    fn unknown_keys_name_line_and_key() {
        let e = StyleSpec::parse("colour = \"#000000\"\n[width]\nmni = 1\n").unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (3, "width.mni"), "{e}");
        assert!(e.message.contains("unknown field"), "{e}");
    }

    #[test]
    fn a_width_wider_than_any_drawing_is_refused() {
        // Found by fuzzing: 3e30 mm made the PNG outline's joins NaN.
        let text = "plotter = true\n[width]\nunit = \"mm\"\nmax = 3e30\n";
        let e = StyleSpec::parse(text).unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (4, "width.max"), "{e}");
        assert!(e.message.contains("≤ 1000"), "{e}");
        assert!(StyleSpec::parse("[width]\nmax = 1000\n").is_ok());
    }

    #[test]
    fn wrong_types_and_ranges_name_line_and_key() {
        let e = StyleSpec::parse("\n[opacity]\ngamma = \"x\"\n").unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (3, "opacity.gamma"), "{e}");
        let e = StyleSpec::parse("passes = 3\njitter = -1\n").unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (2, "jitter"), "{e}");
        let e = StyleSpec::parse("[kinds.crease]\norder = 9\n").unwrap_err();
        assert_eq!(e.key, "kinds.crease.order");
        let e = StyleSpec::parse("[kinds.crease]\ngraph = \"loose\"\n").unwrap_err();
        assert_eq!(e.key, "kinds.crease.graph");
        let ok = StyleSpec::parse("[kinds.silhouette]\norder = 4\ngraph = \"directed\"\n").unwrap();
        assert_eq!(ok.kinds["silhouette"].order, Some(4));
        let e = StyleSpec::parse("[kinds.crease]\ncolour = \"red\"\n").unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (2, "kinds.crease.colour"), "{e}");
        let e = StyleSpec::parse("[kinds.ridge]\nwidth = 1\n").unwrap_err();
        assert_eq!((e.line, e.key.as_str()), (1, "kinds.ridge"), "{e}");
    }

    #[test]
    fn colours_parse() {
        assert_eq!(parse_colour("#ff8000"), Some([255, 128, 0]));
        assert_eq!(parse_colour("ff8000"), None);
        assert_eq!(parse_colour("#ff80"), None);
    }
}
