//! Output options shared by `fewlines image` and `fewlines mesh`: style,
//! physical size, colour model, plotter mode and raster resolution.

use super::UsageError;
use anyhow::Result;
use fewlines::render::{OutputOptions, PhysicalSize, WriteReport};
use std::path::Path;

/// How the drawing is written (flattened into the drawing commands).
#[derive(clap::Args, Debug, Clone)]
pub struct OutputArgs {
    /// Style: a preset (ink, pastel, crayon, sumi, technical, pen; see
    /// `fewlines styles`) or a .toml style file.
    #[arg(long, default_value = "ink", value_name = "NAME|FILE")]
    pub style: String,
    /// Page size: A4, A3, A5, letter or WxHmm; the drawing is fitted inside
    /// --margin (PDF), and the SVG gets the page size in mm.
    #[arg(long, value_name = "SIZE", conflicts_with = "width")]
    pub page: Option<String>,
    /// Physical width of the drawing (e.g. 120mm, 12cm, 4.5in); the height
    /// follows the canvas's aspect.
    #[arg(long, value_name = "LENGTH")]
    pub width: Option<String>,
    /// Margin in mm around a drawing fitted on --page.
    #[arg(long, default_value_t = 10.0, value_name = "MM")]
    pub margin: f64,
    /// PDF colours in CMYK, black and greys as K only.
    #[arg(long)]
    pub cmyk: bool,
    /// Centre lines only, joined and ordered for a pen plotter, whatever the style.
    #[arg(long)]
    pub plotter: bool,
    /// PNG pixels per canvas pixel.
    #[arg(long, value_name = "S", conflicts_with = "dpi")]
    pub scale: Option<f64>,
    /// PNG resolution in dots per inch of the physical size (96 canvas px per
    /// inch without --page/--width).
    #[arg(long, value_name = "DPI")]
    pub dpi: Option<f64>,
    /// Print pen-down and pen-up lengths (plotter mode) to stderr.
    #[arg(long)]
    pub pen_stats: bool,
}

impl OutputArgs {
    /// The library's output options, checked.
    pub fn options(&self) -> Result<OutputOptions> {
        let style = fewlines::style::load(&self.style)?;
        let size = match (&self.page, &self.width) {
            (Some(p), _) => PhysicalSize::parse_page(p)?,
            (None, Some(w)) => PhysicalSize::parse_width(w)?,
            (None, None) => PhysicalSize::Pixels,
        };
        if !(self.margin.is_finite() && (0.0..=1000.0).contains(&self.margin)) {
            return Err(UsageError("--margin must lie in [0, 1000] mm".into()).into());
        }
        if self
            .scale
            .is_some_and(|s| !(s.is_finite() && s > 0.0 && s <= 64.0))
        {
            return Err(UsageError("--scale must lie in (0, 64]".into()).into());
        }
        if self
            .dpi
            .is_some_and(|d| !(d.is_finite() && d > 0.0 && d <= 9600.0))
        {
            return Err(UsageError("--dpi must lie in (0, 9600]".into()).into());
        }
        Ok(OutputOptions {
            style,
            size,
            margin: self.margin,
            cmyk: self.cmyk,
            plotter: self.plotter,
            scale: self.scale,
            dpi: self.dpi,
        })
    }

    /// Prints what `--pen-stats` asks for about the file just written.
    pub fn report(&self, output: &Path, report: &WriteReport, mm_per_px: f64) {
        if !self.pen_stats {
            return;
        }
        match &report.plot {
            Some(s) => eprintln!(
                "{}: {} pens, {} paths, pen down {:.1} mm, pen up {:.1} mm ({:.3}× drawn)",
                output.display(),
                s.pens,
                s.paths,
                s.pen_down * mm_per_px,
                s.pen_up * mm_per_px,
                s.pen_up / s.pen_down.max(1e-9)
            ),
            None => eprintln!(
                "{}: no pen paths (use --style pen or --plotter)",
                output.display()
            ),
        }
    }
}

/// Runs `fewlines styles`: each preset with its one-line description.
pub fn list_styles() -> Result<()> {
    for name in fewlines::style::presets::names() {
        let style = fewlines::style::preset(name)?;
        println!("{name:<10} {}", style.spec.description);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(clap::Parser)]
    struct Probe {
        #[command(flatten)]
        out: OutputArgs,
    }

    #[test]
    fn options_parse_sizes_and_styles() {
        let p = Probe::parse_from(["x", "--style", "technical", "--page", "a4", "--cmyk"]);
        let o = p.out.options().unwrap();
        assert_eq!(o.size, PhysicalSize::Page(210.0, 297.0));
        assert!(o.cmyk && o.style.name == "technical");
        let p = Probe::parse_from(["x", "--style", "nonesuch"]);
        assert!(p.out.options().is_err());
        assert!(Probe::try_parse_from(["x", "--page", "a4", "--width", "1mm"]).is_err());
    }
}
