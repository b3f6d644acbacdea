//! How strokes look: styles loaded from `styles/*.toml` (or a file), resolved
//! per stroke into [`Mark`]s (colour, width, opacity, profile, dashes,
//! passes), and the brush that turns a mark into a filled outline.

pub mod brush;
pub mod pathops;
pub mod power;
pub mod presets;
pub mod resolve;
pub mod spec;
pub mod texture;

pub use brush::{outline, Brush};
pub use presets::{load, preset};
pub use resolve::{resolve, Mark};
pub use spec::StyleSpec;
pub use texture::Texture;

use crate::Result;
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// A loaded style: its file contents plus what they resolve to.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// The preset name or the style file's stem.
    pub name: String,
    /// Everything the style file said.
    pub spec: StyleSpec,
    /// Stroke colour as RGB bytes.
    pub colour: [u8; 3],
    /// Paper colour (PNG background, SVG and PDF paper layer).
    pub paper: [u8; 3],
    /// End shape of the outlines.
    pub brush: Brush,
    /// Texture mapped along strokes in PNG output (SVG and PDF: its mean tone).
    pub stroke_texture: Option<Arc<Texture>>,
    /// Paper grain in page space (PNG; SVG and PDF embed it for the paper
    /// layer and, in the SVG, the mask on the lines).
    pub grain: Option<Arc<Texture>>,
}

impl Style {
    /// Builds a style from a checked spec; texture paths are relative to `base`.
    pub fn from_spec(name: &str, spec: StyleSpec, base: Option<&Path>) -> Result<Style> {
        let colour = spec::parse_colour(&spec.colour).unwrap_or([0, 0, 0]);
        let paper = spec::parse_colour(&spec.texture.paper).unwrap_or([255, 255, 255]);
        let stroke_texture = texture::load(&spec.texture.stroke, base)?;
        let grain = texture::load(&spec.texture.grain, base)?;
        Ok(Style {
            name: name.to_string(),
            brush: Brush {
                taper: spec.taper,
                max_taper_widths: spec.max_taper_widths,
            },
            colour,
            paper,
            stroke_texture,
            grain,
            spec,
        })
    }

    /// True for centre-line (pen plotter) output.
    pub fn plotter(&self) -> bool {
        self.spec.plotter
    }
}

impl Default for Style {
    /// The `ink` preset.
    fn default() -> Self {
        static INK: OnceLock<Style> = OnceLock::new();
        INK.get_or_init(|| {
            preset("ink").unwrap_or_else(|_| Style {
                name: "ink".into(),
                spec: StyleSpec::default(),
                colour: [0x1a; 3],
                paper: [255; 3],
                brush: Brush::default(),
                stroke_texture: None,
                grain: None,
            })
        })
        .clone()
    }
}

/// `#rrggbb` text of a colour.
pub fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}
