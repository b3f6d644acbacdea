//! The one options record of the image pipeline. Its fields carry the
//! command line's option names (kebab-case in serde), its [`Default`] holds
//! the paper's §8 values and is the only place they are written, and it is
//! what the provenance stores, so a re-run (`fewlines guide`) reads back
//! exactly the options a drawing was made with.
//!
//! Each stage takes the part of the record it depends on
//! ([`ImageOptions::field_params`], [`ImageOptions::stroke_params`], …), so
//! a staged caller can tell which stages a change of options invalidates.

use super::colour::GradientKind;
use super::fields::FieldParams;
use super::link::{LinkParams, Linking};
use super::load::ImageLimits;
use super::strokes::StrokeParams;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Where the per-pixel stages run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// The CPU (rayon), the reference. The library's default.
    #[default]
    Cpu,
    /// A GPU, software adapters included; a failure is an error.
    Gpu,
    /// A hardware GPU if there is one, else the CPU; a GPU failure falls
    /// back to the CPU. The command line's default.
    Auto,
}

impl Backend {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
            Backend::Auto => "auto",
        }
    }
}

impl std::str::FromStr for Backend {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Backend, String> {
        match s {
            "cpu" => Ok(Backend::Cpu),
            "gpu" => Ok(Backend::Gpu),
            "auto" => Ok(Backend::Auto),
            _ => Err(format!("'{s}' is not a backend (cpu, gpu, auto)")),
        }
    }
}

/// Every option of the image pipeline, by its command-line name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", default)]
pub struct ImageOptions {
    /// h_d: radius in pixels of the small kernel (§4.3; default 3).
    pub small_kernel: f32,
    /// h_b: radius in pixels of the large kernel (§4.3; default 7); also
    /// the gap-bridging radius and cost threshold (§4.2.1).
    pub large_kernel: f32,
    /// T_h: likelihood a ridge pixel needs to seed a stroke (§4.2.1; 0.1).
    pub ridge_high: f32,
    /// T_l: tracing stops at ridge pixels at or below this (§4.2.1; 0).
    pub ridge_low: f32,
    /// T_c: strokes shorter than this many pixels are removed (§8; 12).
    pub min_length: f32,
    /// (f_l, f_h): below f_l a stroke is omitted, at f_h it gets the
    /// maximum width (§5.2; 0.4, 0.7: the paper's f_l is "usually between
    /// 0.4 to 0.5", and 0.4 keeps the curved outlines of photographs; see
    /// `fields::FEATURE_SCALE_GAIN`).
    pub detail: (f32, f32),
    /// (b_l, b_h): below b_l a stroke is opaque, at b_h transparent (§5.3;
    /// 0.2, 0.8: the b_l, b_h of the paper's Fig. 12; its usual b_h of
    /// 0.5–0.7 removes the out-of-focus outlines people also draw, see
    /// BENCHMARKS.md).
    pub focus: (f32, f32),
    /// Stroke width in pixels at f_l and at f_h (0.6, 2.5).
    pub line_width: (f32, f32),
    /// Draw strokes below f_l at the minimum width instead of omitting them.
    pub keep_details: bool,
    /// How ridge pixels become strokes: contour tracing (the default) or
    /// the paper's clusters (§4.2; see [`super::link`]).
    pub linking: Linking,
    /// What the gradient is taken of: colour (the default) or the paper's
    /// luminance (§4.1; see [`super::colour`]).
    pub gradient: GradientKind,
    /// Radius in pixels of the guidance weights around each guidance curve
    /// (§6, eqs. (12)–(13)); `None` means h_b.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guide_radius: Option<f32>,
    /// Largest image accepted, in pixels (default 100 million). A safety
    /// limit of the machine that runs, not part of the drawing: not stored.
    #[serde(skip)]
    pub max_pixels: u64,
    /// Where the gradient, fields and ridges are computed (the library's
    /// default is the CPU, the command line's `auto`). Not part of the
    /// drawing (both give the same lines): not stored.
    #[serde(skip)]
    pub backend: Backend,
}

impl Default for ImageOptions {
    fn default() -> Self {
        ImageOptions {
            small_kernel: 3.0,
            large_kernel: 7.0,
            ridge_high: 0.1,
            ridge_low: 0.0,
            min_length: 12.0,
            detail: (0.4, 0.7),
            focus: (0.2, 0.8),
            line_width: (0.6, 2.5),
            keep_details: false,
            linking: Linking::Contour,
            gradient: GradientKind::Colour,
            guide_radius: None,
            max_pixels: 100_000_000,
            backend: Backend::Cpu,
        }
    }
}

impl Default for FieldParams {
    fn default() -> Self {
        ImageOptions::default().field_params()
    }
}

impl Default for StrokeParams {
    fn default() -> Self {
        ImageOptions::default().stroke_params()
    }
}

impl Default for ImageLimits {
    fn default() -> Self {
        ImageOptions::default().limits()
    }
}

impl ImageOptions {
    /// Checks every range; the [`Error::BadParameter`] names the option.
    pub fn validate(&self) -> Result<()> {
        let check = |ok: bool, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(Error::BadParameter(what.to_string()))
            }
        };
        let finite = [
            self.small_kernel,
            self.large_kernel,
            self.ridge_high,
            self.ridge_low,
            self.min_length,
            self.detail.0,
            self.detail.1,
            self.focus.0,
            self.focus.1,
            self.line_width.0,
            self.line_width.1,
        ];
        check(
            finite.iter().all(|v| v.is_finite()),
            "image options must be finite numbers",
        )?;
        check(
            (1.0..=32.0).contains(&self.small_kernel),
            "--small-kernel must lie in [1, 32]",
        )?;
        check(
            self.large_kernel >= self.small_kernel && self.large_kernel <= 64.0,
            "--large-kernel must lie in [--small-kernel, 64]",
        )?;
        check(self.detail.0 <= self.detail.1, "--detail needs f_l ≤ f_h")?;
        check(self.focus.0 <= self.focus.1, "--focus needs b_l ≤ b_h")?;
        check(
            self.line_width.0 >= 0.0 && self.line_width.0 <= self.line_width.1,
            "--line-width needs 0 ≤ MIN ≤ MAX",
        )?;
        check(self.min_length >= 0.0, "--min-length must not be negative")?;
        let radius = self.guide_radius_or_default();
        check(
            radius.is_finite() && (1.0..=64.0).contains(&radius),
            "--guide-radius must lie in [1, 64]",
        )?;
        Ok(())
    }

    /// The options stored in a drawing's provenance (its `parameters`),
    /// read with serde; keys it does not know are left alone (drawings
    /// from before contour linking stored `branches`, which no longer
    /// means anything), and a missing key keeps its default.
    pub fn from_stored(parameters: &serde_json::Value) -> serde_json::Result<ImageOptions> {
        ImageOptions::deserialize(parameters.clone())
    }

    /// The guidance kernel radius: `guide-radius`, or h_b.
    pub fn guide_radius_or_default(&self) -> f32 {
        self.guide_radius.unwrap_or(self.large_kernel)
    }

    /// What the fields stage depends on: the two kernel radii.
    pub fn field_params(&self) -> FieldParams {
        FieldParams {
            small_kernel: self.small_kernel,
            large_kernel: self.large_kernel,
        }
    }

    /// What stroke selection depends on: length, detail, focus, width.
    pub fn stroke_params(&self) -> StrokeParams {
        StrokeParams {
            min_length: self.min_length,
            detail_low: self.detail.0,
            detail_high: self.detail.1,
            focus_low: self.focus.0,
            focus_high: self.focus.1,
            min_width: self.line_width.0,
            max_width: self.line_width.1,
            keep_details: self.keep_details,
        }
    }

    /// What linking depends on: the way, T_h, T_l and h_b.
    pub fn link_params(&self) -> LinkParams {
        LinkParams {
            linking: self.linking,
            high: self.ridge_high,
            low: self.ridge_low,
            bridge: self.large_kernel,
        }
    }

    /// The size limits for decoding an input.
    pub fn limits(&self) -> ImageLimits {
        ImageLimits {
            max_side: 16384,
            max_pixels: self.max_pixels,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_record_round_trips_by_option_names() {
        let o = ImageOptions {
            detail: (0.3, 0.8),
            keep_details: true,
            guide_radius: Some(5.0),
            ..ImageOptions::default()
        };
        let v = serde_json::to_value(&o).unwrap();
        assert_eq!(v["small-kernel"], 3.0);
        assert_eq!(v["detail"], serde_json::json!([0.3f32, 0.8f32]));
        assert_eq!(v["keep-details"], true);
        assert!(v.get("backend").is_none() && v.get("max-pixels").is_none());
        assert_eq!(ImageOptions::from_stored(&v).unwrap(), o);
        // Missing keys keep their defaults; unknown ones are left alone.
        let old = serde_json::json!({"branches": false, "ridge-high": 0.2, "linking": "paper"});
        let read = ImageOptions::from_stored(&old).unwrap();
        assert!(read.linking == Linking::Paper && read.ridge_high == 0.2);
        assert_eq!(read.gradient, GradientKind::Colour);
        let lum = serde_json::json!({"gradient": "luminance"});
        assert_eq!(
            ImageOptions::from_stored(&lum).unwrap().gradient,
            GradientKind::Luminance
        );
        assert!(ImageOptions::from_stored(&serde_json::json!({"detail": 1})).is_err());
    }

    #[test]
    fn validate_names_the_option() {
        assert!(ImageOptions::default().validate().is_ok());
        let bad = ImageOptions {
            small_kernel: 0.5,
            ..ImageOptions::default()
        };
        let e = bad.validate().unwrap_err();
        assert!(matches!(&e, Error::BadParameter(m) if m.contains("--small-kernel")));
        let bad = ImageOptions {
            guide_radius: Some(100.0),
            ..ImageOptions::default()
        };
        assert!(bad.validate().is_err());
    }
}
