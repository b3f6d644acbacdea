//! The one options record of the writers: style, physical size, margin,
//! colour model, plotter mode and raster resolution, by their command-line
//! names. Its [`Default`] is the only place the defaults are written; the
//! provenance stores it, so `fewlines guide` redraws a drawing in the style
//! and on the page it was made with. [`super::OutputOptions::resolve`]
//! turns it into what the writers read (the style loaded, the size parsed).

use super::page::PhysicalSize;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// How a drawing is written, by option name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", default)]
pub struct OutputSettings {
    /// A preset (ink, pastel, crayon, sumi, technical, pen) or a .toml
    /// style file (default ink).
    pub style: String,
    /// Page size: A4, A3, A5, letter or WxHmm; the drawing is fitted inside
    /// the margin. Excludes `width`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub page: Option<String>,
    /// Physical width of the drawing (120mm, 12cm, 4.5in). Excludes `page`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<String>,
    /// Margin in mm around a drawing fitted on a page (default 10).
    pub margin: f64,
    /// PDF colours in CMYK, black and greys as K only.
    pub cmyk: bool,
    /// Centre lines only, joined and ordered for a pen plotter.
    pub plotter: bool,
    /// PNG pixels per canvas pixel. Excludes `dpi`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// PNG resolution in dots per inch of the physical size. Excludes `scale`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dpi: Option<f64>,
    /// SVG strokes also as Inkscape Power Stroke path effects, so that
    /// their width and centre line stay editable in Inkscape.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub editable_strokes: bool,
}

impl Default for OutputSettings {
    fn default() -> Self {
        OutputSettings {
            style: "ink".into(),
            page: None,
            width: None,
            margin: 10.0,
            cmyk: false,
            plotter: false,
            scale: None,
            dpi: None,
            editable_strokes: false,
        }
    }
}

impl OutputSettings {
    /// Checks every range and parses the size (the style is checked when it
    /// is loaded); the [`Error::BadParameter`] names the option.
    pub fn validate(&self) -> Result<()> {
        self.size()?;
        if self.page.is_some() && self.width.is_some() {
            return Err(Error::BadParameter(
                "--page and --width exclude each other".into(),
            ));
        }
        if self.scale.is_some() && self.dpi.is_some() {
            return Err(Error::BadParameter(
                "--scale and --dpi exclude each other".into(),
            ));
        }
        if !(self.margin.is_finite() && (0.0..=1000.0).contains(&self.margin)) {
            return Err(Error::BadParameter(
                "--margin must lie in [0, 1000] mm".into(),
            ));
        }
        if self
            .scale
            .is_some_and(|s| !(s.is_finite() && s > 0.0 && s <= 64.0))
        {
            return Err(Error::BadParameter("--scale must lie in (0, 64]".into()));
        }
        if self
            .dpi
            .is_some_and(|d| !(d.is_finite() && d > 0.0 && d <= 9600.0))
        {
            return Err(Error::BadParameter("--dpi must lie in (0, 9600]".into()));
        }
        Ok(())
    }

    /// The physical size `page` or `width` asks for.
    pub fn size(&self) -> Result<PhysicalSize> {
        match (&self.page, &self.width) {
            (Some(p), _) => PhysicalSize::parse_page(p),
            (None, Some(w)) => PhysicalSize::parse_width(w),
            (None, None) => Ok(PhysicalSize::Pixels),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_round_trip_by_option_names_and_are_checked() {
        let s = OutputSettings {
            style: "sumi".into(),
            page: Some("A5".into()),
            ..OutputSettings::default()
        };
        let v = serde_json::to_value(&s).unwrap();
        assert_eq!(v["style"], "sumi");
        assert_eq!(v["page"], "A5");
        assert!(v.get("width").is_none());
        assert_eq!(serde_json::from_value::<OutputSettings>(v).unwrap(), s);
        assert!(s.validate().is_ok());
        assert_eq!(s.size().unwrap(), PhysicalSize::Page(148.0, 210.0));
        let bad = OutputSettings {
            margin: -1.0,
            ..OutputSettings::default()
        };
        assert!(matches!(bad.validate(), Err(Error::BadParameter(m)) if m.contains("--margin")));
        let both = OutputSettings {
            width: Some("1mm".into()),
            ..s
        };
        assert!(both.validate().is_err());
    }
}
