//! Output options shared by `fewlines image` and `fewlines mesh`: style,
//! physical size, colour model, plotter mode and raster resolution.

use anyhow::Result;
use fewlines::render::{Format, OutputOptions, OutputSettings, WriteReport};
use std::path::Path;

/// How the drawing is written (flattened into the drawing commands). Each
/// option is laid over a record ([`OutputArgs::overlay`]): the defaults of
/// `fewlines::render::OutputSettings`, or for `guide` the stored ones.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct OutputArgs {
    /// Style: a preset (ink, pastel, crayon, sumi, technical, pen; see
    /// `fewlines styles`) or a .toml style file.
    #[arg(long, value_name = "NAME|FILE")]
    pub style: Option<String>,
    /// Page size: A4, A3, A5, letter or WxHmm; the drawing is fitted inside
    /// --margin (PDF), and the SVG gets the page size in mm.
    #[arg(long, value_name = "SIZE", conflicts_with = "width")]
    pub page: Option<String>,
    /// Physical width of the drawing (e.g. 120mm, 12cm, 4.5in); the height
    /// follows the canvas's aspect.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub width: Option<String>,
    /// Margin in mm around a drawing fitted on --page.
    #[arg(long, value_name = "MM", allow_hyphen_values = true)]
    pub margin: Option<f64>,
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
    /// SVG: each stroke also as an Inkscape Power Stroke, so that its width
    /// and centre line can be edited in Inkscape (other programs draw the
    /// same outline as without it).
    #[arg(long)]
    pub editable_strokes: bool,
    /// Print pen-down and pen-up lengths (plotter mode) to stderr.
    #[arg(long)]
    pub pen_stats: bool,
}

impl OutputArgs {
    /// `base` with every option given here put in its place. `--page` and
    /// `--width` replace the size together, as `--scale` and `--dpi` do the
    /// resolution.
    pub fn overlay(&self, base: OutputSettings) -> OutputSettings {
        let mut o = base;
        if let Some(s) = &self.style {
            o.style = s.clone();
        }
        if self.page.is_some() || self.width.is_some() {
            o.page = self.page.clone();
            o.width = self.width.clone();
        }
        if let Some(m) = self.margin {
            o.margin = m;
        }
        o.cmyk |= self.cmyk;
        o.plotter |= self.plotter;
        o.editable_strokes |= self.editable_strokes;
        if self.scale.is_some() || self.dpi.is_some() {
            o.scale = self.scale;
            o.dpi = self.dpi;
        }
        o
    }

    /// What the command line asked for that `format` does not use, one
    /// sentence each (the caller prints them as warnings).
    pub fn inapplicable(&self, format: Format) -> Vec<String> {
        let mut out = Vec::new();
        let mut unused = |given: bool, option: &str, applies: &str| {
            if given {
                out.push(format!("{option} applies to {applies} only; ignored"));
            }
        };
        unused(self.cmyk && format != Format::Pdf, "--cmyk", "PDF");
        unused(
            self.scale.is_some() && format != Format::Png,
            "--scale",
            "PNG",
        );
        unused(self.dpi.is_some() && format != Format::Png, "--dpi", "PNG");
        unused(
            self.editable_strokes && format != Format::Svg,
            "--editable-strokes",
            "SVG",
        );
        unused(
            self.margin.is_some() && self.page.is_none(),
            "--margin",
            "a drawing on --page",
        );
        out
    }

    /// The settings these arguments ask for over the defaults.
    pub fn settings(&self) -> OutputSettings {
        self.overlay(OutputSettings::default())
    }

    /// What the writers read for `settings`, checked.
    pub fn resolve(settings: &OutputSettings) -> Result<OutputOptions> {
        Ok(OutputOptions::resolve(settings)?)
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
    use fewlines::render::PhysicalSize;

    #[derive(clap::Parser)]
    struct Probe {
        #[command(flatten)]
        out: OutputArgs,
    }

    #[test]
    fn options_parse_sizes_and_styles() {
        let p = Probe::parse_from(["x", "--style", "technical", "--page", "a4", "--cmyk"]);
        let o = OutputArgs::resolve(&p.out.settings()).unwrap();
        assert_eq!(o.size, PhysicalSize::Page(210.0, 297.0));
        assert!(o.cmyk && o.style.name == "technical");
        let p = Probe::parse_from(["x", "--style", "nonesuch"]);
        assert!(OutputArgs::resolve(&p.out.settings()).is_err());
        assert!(Probe::try_parse_from(["x", "--page", "a4", "--width", "1mm"]).is_err());
        // A stored page gives way to a --width given now; the style stays.
        let stored = OutputSettings {
            style: "sumi".into(),
            page: Some("A5".into()),
            ..OutputSettings::default()
        };
        let p = Probe::parse_from(["x", "--width", "80mm"]);
        let o = p.out.overlay(stored);
        assert_eq!(
            (o.page, o.width.as_deref(), o.style.as_str()),
            (None, Some("80mm"), "sumi")
        );
    }
}
