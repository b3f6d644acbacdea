//! `fewlines image IN... -o OUT`: photographs into line drawings, one or a
//! batch in parallel.

use super::UsageError;
use anyhow::Result;
use clap::Args;
use fewlines::raster::backend::Backend;
use fewlines::raster::colour::GradientKind;
use fewlines::raster::link::Linking;
use fewlines::raster::{debug::write_debug_images, draw_image_file, ImageOptions};
use fewlines::render::{Format, OutputOptions};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `fewlines image`.
#[derive(Args, Debug)]
pub struct ImageArgs {
    /// Input images (PNG, JPEG, WebP, TIFF, GIF).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output file (.svg or .png), or a directory ending in '/' for a batch.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Format of batch outputs written into a directory.
    #[arg(long, default_value = "svg", value_parser = ["svg", "pdf", "png"])]
    pub format: String,
    /// Style, physical size and resolution of the output.
    #[command(flatten)]
    pub out: super::output::OutputArgs,
    /// Guide the lines with the curves drawn in this SVG's `guidance` layer
    /// (its viewBox must be the image's pixel grid; §6).
    #[arg(long, value_name = "GUIDE.svg")]
    pub guide: Option<PathBuf>,
    /// The pipeline's options.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Write the fields (gradient, errors, likelihood, blurriness, feature
    /// scale, ridges, clusters) as PNGs into this directory.
    #[arg(long, value_name = "DIR")]
    pub debug_dir: Option<PathBuf>,
}

/// The image pipeline's options, shared by `fewlines image` and `fewlines guide`.
#[derive(Args, Debug, Clone)]
pub struct PipelineArgs {
    /// h_d: radius in pixels of the small kernel (§4.3).
    #[arg(long, default_value_t = 3.0, value_name = "PX")]
    pub small_kernel: f32,
    /// h_b: radius in pixels of the large kernel (§4.3); also the gap-bridging radius.
    #[arg(long, default_value_t = 7.0, value_name = "PX")]
    pub large_kernel: f32,
    /// T_h: likelihood a ridge pixel needs to seed a stroke (§4.2.1).
    #[arg(long, default_value_t = 0.1, value_name = "T_H")]
    pub ridge_high: f32,
    /// T_l: tracing stops at ridge pixels at or below this likelihood (§4.2.1).
    #[arg(long, default_value_t = 0.0, value_name = "T_L")]
    pub ridge_low: f32,
    /// T_c: strokes shorter than this many pixels are removed (§8).
    #[arg(long, default_value_t = 12.0, value_name = "PX")]
    pub min_length: f32,
    /// f_l,f_h: feature-scale thresholds; below f_l a stroke is omitted, at f_h it gets the maximum width (§5.2).
    #[arg(long, default_value = "0.45,0.7", value_name = "F_L,F_H", value_parser = pair)]
    pub detail: (f32, f32),
    /// b_l,b_h: blurriness thresholds; below b_l a stroke is opaque, at b_h transparent (§5.3).
    #[arg(long, default_value = "0.2,0.6", value_name = "B_L,B_H", value_parser = pair)]
    pub focus: (f32, f32),
    /// Stroke width in pixels at f_l and at f_h.
    #[arg(long, default_value = "0.6,2.5", value_name = "MIN,MAX", value_parser = pair)]
    pub line_width: (f32, f32),
    /// Draw strokes below f_l at the minimum width instead of omitting them (§5.2).
    #[arg(long)]
    pub keep_details: bool,
    /// How ridge pixels become strokes: contour (chains that follow one
    /// contour each, kept by salience ≥ T_h) or paper (§4.2 as written: one
    /// stroke per hysteresis cluster).
    #[arg(long, default_value = "contour", value_name = "contour|paper")]
    pub linking: Linking,
    /// What the gradient is taken of: colour (the CIELAB structure tensor,
    /// which sees edges between colours of like brightness) or luminance
    /// (the paper's, §4.1).
    #[arg(long, default_value = "colour", value_name = "colour|luminance")]
    pub gradient: GradientKind,
    /// Largest image accepted, in pixels.
    #[arg(long, default_value_t = 100_000_000, value_name = "N")]
    pub max_pixels: u64,
    /// Where the gradient, fields and ridges are computed: auto (a hardware
    /// GPU if there is one, else the CPU), gpu (any adapter, software ones
    /// included; an error if none works) or cpu.
    #[arg(long, default_value = "auto", value_name = "auto|gpu|cpu")]
    pub backend: Backend,
    /// Radius in pixels of the guidance weights around each guidance curve
    /// (§6, eqs. (12)–(13); default h_b).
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
    /// The library options these arguments ask for, checked.
    pub fn options(&self) -> Result<ImageOptions> {
        let mut o = ImageOptions::default();
        let check = |ok: bool, what: &str| -> Result<()> {
            if ok {
                Ok(())
            } else {
                Err(UsageError(what.to_string()).into())
            }
        };
        check(
            self.small_kernel >= 1.0 && self.small_kernel <= 32.0,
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
        o.fields.small_kernel = self.small_kernel;
        o.fields.large_kernel = self.large_kernel;
        o.ridge_high = self.ridge_high;
        o.ridge_low = self.ridge_low;
        o.strokes.min_length = self.min_length;
        (o.strokes.detail_low, o.strokes.detail_high) = self.detail;
        (o.strokes.focus_low, o.strokes.focus_high) = self.focus;
        (o.strokes.min_width, o.strokes.max_width) = self.line_width;
        o.strokes.keep_details = self.keep_details;
        o.linking = self.linking;
        o.gradient = self.gradient;
        o.limits.max_pixels = self.max_pixels;
        o.backend = self.backend;
        Ok(o)
    }
}

/// Runs `fewlines image`.
pub fn run(args: &ImageArgs) -> Result<()> {
    let opts = args.pipeline.options()?;
    let radius = args.pipeline.guide_radius(&opts)?;
    let guide = args.guide.as_deref().map(|g| (g, radius));
    let writing = args.out.options()?;
    let batch = args.inputs.len() > 1 || is_dir_target(&args.output);
    if !batch {
        Format::from_path(&args.output)?;
        refuse_overwriting_inputs(&args.inputs, &args.output)?;
        return draw_one(
            &args.inputs[0],
            &args.output,
            &opts,
            args.debug_dir.as_deref(),
            (&args.out, &writing),
            guide,
        );
    }
    std::fs::create_dir_all(&args.output).map_err(|e| {
        UsageError(format!(
            "{}: cannot create directory: {e}",
            args.output.display()
        ))
    })?;
    let jobs: Vec<(PathBuf, PathBuf)> = args
        .inputs
        .iter()
        .map(|input| {
            let stem = input.file_stem().unwrap_or_default().to_string_lossy();
            (
                input.clone(),
                args.output.join(format!("{stem}.{}", args.format)),
            )
        })
        .collect();
    let mut targets: Vec<&PathBuf> = jobs.iter().map(|j| &j.1).collect();
    targets.sort();
    if let Some(w) = targets.windows(2).find(|w| w[0] == w[1]) {
        return Err(UsageError(format!("two inputs would both write {}", w[0].display())).into());
    }
    for (_, out) in &jobs {
        refuse_overwriting_inputs(&args.inputs, out)?;
    }
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(jobs.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {wide_msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let failures: Vec<(u8, String)> = jobs
        .par_iter()
        .filter_map(|(input, out)| {
            let debug = args
                .debug_dir
                .as_ref()
                .map(|d| d.join(input.file_stem().unwrap_or_default()));
            let result = draw_one(
                input,
                out,
                &opts,
                debug.as_deref(),
                (&args.out, &writing),
                guide,
            );
            if let Some(bar) = &bar {
                bar.inc(1);
                bar.set_message(input.display().to_string());
            }
            result
                .err()
                .map(|e| (super::exit_code(&e), super::one_line(&e)))
        })
        .collect();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if failures.is_empty() {
        return Ok(());
    }
    for (_, line) in &failures[..failures.len() - 1] {
        eprintln!("fewlines: {line}");
    }
    let (code, last) = failures.last().cloned().unwrap_or_default();
    let summary = format!(
        "{last} ({} of {} inputs failed)",
        failures.len(),
        jobs.len()
    );
    if code == 2 {
        Err(UsageError(summary).into())
    } else {
        Err(anyhow::anyhow!(summary))
    }
}

fn draw_one(
    input: &Path,
    output: &Path,
    opts: &ImageOptions,
    debug: Option<&Path>,
    (out_args, out): (&super::output::OutputArgs, &OutputOptions),
    guide: Option<(&Path, f32)>,
) -> Result<()> {
    let (drawing, stages, guides) = match guide {
        Some((g, radius)) => super::guide::draw_with_guide(input, g, opts, radius)?,
        None => {
            let (drawing, stages) = draw_image_file(input, opts)?;
            (drawing, stages, Vec::new())
        }
    };
    if let Some(w) = stages.backend.warning().filter(|_| guide.is_none()) {
        // Once a process: a batch falls back for the same reason each time.
        // (A guided run warns with the guidance's warnings.)
        static WARNED: std::sync::Once = std::sync::Once::new();
        WARNED.call_once(|| eprintln!("fewlines: warning: {w}"));
    }
    if let Some(dir) = debug {
        write_debug_images(&stages, dir)?;
    }
    let report = super::guide::write_with_guides(&drawing, output, out, &guides)?;
    out_args.report(output, &report, out.placement(&drawing)?.mm_per_px);
    Ok(())
}

fn is_dir_target(path: &Path) -> bool {
    path.as_os_str().to_string_lossy().ends_with('/') || path.is_dir()
}

/// Refuses an output that is one of the inputs (by path or by file identity).
fn refuse_overwriting_inputs(inputs: &[PathBuf], output: &Path) -> Result<()> {
    let out = std::fs::canonicalize(output).ok();
    for input in inputs {
        let same = input == output || (out.is_some() && std::fs::canonicalize(input).ok() == out);
        if same {
            return Err(UsageError(format!(
                "{}: output is the same file as an input; refusing to overwrite it",
                output.display()
            ))
            .into());
        }
    }
    Ok(())
}
