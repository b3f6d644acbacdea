//! The image pipeline's options on the command line, shared by `fewlines
//! image` and `fewlines guide`. Each is an `Option`: what was given is laid
//! over a record ([`PipelineArgs::overlay`]) — the library's defaults for
//! `image`, the drawing's stored options for `guide` — and the library
//! checks the result. No default is written here.

use clap::Args;
use fewlines::pipeline::backend::Backend;
use fewlines::raster::colour::GradientKind;
use fewlines::raster::link::Linking;
use fewlines::raster::ImageOptions;

/// The image pipeline's options (defaults: `fewlines::raster::ImageOptions`).
#[derive(Args, Debug, Clone, Default)]
pub struct PipelineArgs {
    /// Radius in pixels of the small line-fitting kernel: the finest detail
    /// seen (paper: h_d, §4.3).
    #[arg(long, value_name = "PX")]
    pub small_kernel: Option<f32>,
    /// Radius in pixels of the large kernel, which judges blur and feature
    /// size; also how far gaps are bridged (paper: h_b, §4.3).
    #[arg(long, value_name = "PX")]
    pub large_kernel: Option<f32>,
    /// Level of detail: the least salience a stroke needs; lower gives a
    /// denser drawing, higher a sparser one (paper: T_h; with --linking
    /// paper the likelihood a ridge pixel needs to seed a cluster, §4.2.1).
    #[arg(long, value_name = "T_H")]
    pub ridge_high: Option<f32>,
    /// Ridge pixels at or below this likelihood are never linked into
    /// strokes (paper: T_l, §4.2.1).
    #[arg(long, value_name = "T_L")]
    pub ridge_low: Option<f32>,
    /// Strokes shorter than this many pixels are removed (paper: T_c, §8).
    #[arg(long, value_name = "PX")]
    pub min_length: Option<f32>,
    /// Small-detail thresholds on feature scale: strokes of finer features
    /// than the first are left out, from the second on they get the widest
    /// line (paper: f_l,f_h, §5.2).
    #[arg(long, value_name = "F_L,F_H", value_parser = pair)]
    pub detail: Option<(f32, f32)>,
    /// Blur thresholds: sharper than the first, a stroke is opaque; as blurry
    /// as the second, transparent (paper: b_l,b_h, §5.3).
    #[arg(long, value_name = "B_L,B_H", value_parser = pair)]
    pub focus: Option<(f32, f32)>,
    /// Stroke width in pixels for the finest and the coarsest features
    /// (at f_l and f_h).
    #[arg(long, value_name = "MIN,MAX", value_parser = pair)]
    pub line_width: Option<(f32, f32)>,
    /// Draw the finest details at the narrowest width instead of leaving
    /// them out (paper: below f_l, §5.2).
    #[arg(long)]
    pub keep_details: bool,
    /// How ridge pixels become strokes: contour (chains that each follow one
    /// contour, kept by salience ≥ T_h) or paper (§4.2 as written: one
    /// stroke per hysteresis cluster).
    #[arg(long, value_name = "contour|paper")]
    pub linking: Option<Linking>,
    /// What the gradient is taken of: colour (CIELAB structure tensor, sees
    /// edges between colours of like brightness) or luminance (the paper's,
    /// §4.1).
    #[arg(long, value_name = "colour|luminance")]
    pub gradient: Option<GradientKind>,
    /// Largest image accepted, in pixels.
    #[arg(long, value_name = "N")]
    pub max_pixels: Option<u64>,
    /// Where the gradient, fields and ridges are computed: auto (a hardware
    /// GPU if there is one, else the CPU), gpu (any adapter, software ones
    /// included; an error if none works) or cpu [default: auto].
    #[arg(long, value_name = "auto|gpu|cpu")]
    pub backend: Option<Backend>,
    /// How far, in pixels, a guidance curve bends the lines around it
    /// (paper: §6, eqs. (12)–(13)).
    #[arg(long, value_name = "PX")]
    pub guide_radius: Option<f32>,
}

/// Parses "A,B" into two numbers.
fn pair(text: &str) -> Result<(f32, f32), String> {
    let (a, b) = text
        .split_once(',')
        .ok_or_else(|| format!("expected two numbers A,B, got '{text}'"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{s}' is not a number"))
    };
    Ok((parse(a)?, parse(b)?))
}

impl PipelineArgs {
    /// `base` with every option given here put in its place (a flag given
    /// turns its option on). `backend` is `auto` unless given: it says
    /// where this run computes, not what the drawing is.
    pub fn overlay(&self, base: ImageOptions) -> ImageOptions {
        let mut o = base;
        overlay_given!(self, o;
            small_kernel,
            large_kernel,
            ridge_high,
            ridge_low,
            min_length,
            detail,
            focus,
            line_width,
            max_pixels,
            linking,
            gradient
        );
        o.keep_details |= self.keep_details;
        if self.guide_radius.is_some() {
            o.guide_radius = self.guide_radius;
        }
        o.backend = self.backend.unwrap_or(Backend::Auto);
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Probe {
        #[command(flatten)]
        p: PipelineArgs,
    }

    #[test]
    fn only_given_options_replace_the_base() {
        let base = ImageOptions {
            ridge_high: 0.3,
            keep_details: true,
            ..ImageOptions::default()
        };
        let p = Probe::parse_from(["x", "--detail", "0.1,0.9", "--linking", "paper"]).p;
        let o = p.overlay(base.clone());
        assert_eq!(o.detail, (0.1, 0.9));
        assert!(o.linking == Linking::Paper && o.keep_details);
        assert_eq!(o.ridge_high, 0.3);
        assert_eq!(o.backend, Backend::Auto);
        let none = Probe::parse_from(["x"]).p.overlay(base.clone());
        assert_eq!(
            none,
            ImageOptions {
                backend: Backend::Auto,
                ..base
            }
        );
        assert!(Probe::try_parse_from(["x", "--focus", "1"]).is_err());
    }
}
