//! `fewlines image IN... -o OUT`: photographs into line drawings, one or a
//! batch in parallel.

use super::output::OutputArgs;
use super::pipeline_args::PipelineArgs;
use super::source::SourceMode;
use super::UsageError;
use anyhow::Result;
use clap::Args;
use fewlines::guide;
use fewlines::pipeline::ImagePipeline;
use fewlines::raster::{debug::write_debug_images, ImageOptions};
use fewlines::render::{write_drawing_with, Format, OutputOptions, OutputSettings};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `fewlines image`.
#[derive(Args, Debug)]
pub struct ImageArgs {
    /// Input images (PNG, JPEG, WebP, TIFF, GIF).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output file (.svg, .pdf or .png), or a directory ending in '/' for a batch.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Format of batch outputs written into a directory.
    #[arg(long, default_value = "svg", value_parser = ["svg", "pdf", "png"])]
    pub format: String,
    /// Style, physical size and resolution of the output.
    #[command(flatten)]
    pub out: OutputArgs,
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
    /// The input in the hidden `source` layer: embedded, linked by a path
    /// relative to the SVG, or left out (smaller files, nothing of the
    /// photograph inside).
    #[arg(long, value_enum, default_value_t = SourceMode::Embed, value_name = "MODE")]
    pub source: SourceMode,
    /// Print the centre lines' figures on stderr: strokes, segments and
    /// turning per 100 px, the share of ends stopping short of a line,
    /// short strokes, the median length.
    #[arg(long)]
    pub stats: bool,
}

/// Runs `fewlines image`.
pub fn run(args: &ImageArgs) -> Result<()> {
    let opts = args.pipeline.overlay(ImageOptions::default());
    opts.validate()?;
    let settings = args.out.settings();
    let writing = OutputArgs::resolve(&settings)?;
    let guide = args.guide.as_deref();
    let writer = Out {
        args: &args.out,
        settings: &settings,
        options: &writing,
        source: args.source,
        stats: args.stats,
    };
    let batch = args.inputs.len() > 1 || is_dir_target(&args.output);
    let format = if batch {
        Some(match args.format.as_str() {
            "pdf" => Format::Pdf,
            "png" => Format::Png,
            _ => Format::Svg,
        })
    } else {
        Format::from_path(&args.output).ok()
    };
    for w in format.map(|f| args.out.inapplicable(f)).unwrap_or_default() {
        eprintln!("fewlines: warning: {}: {w}", args.output.display());
    }
    if args.source == SourceMode::Link && format.is_some_and(|f| f != Format::Svg) {
        eprintln!(
            "fewlines: warning: {}: --source link applies to SVG; the PDF and PNG leave the source out",
            args.output.display()
        );
    }
    if !batch {
        Format::from_path(&args.output)?;
        refuse_overwriting_inputs(&args.inputs, &args.output)?;
        return draw_one(
            &args.inputs[0],
            &args.output,
            &opts,
            args.debug_dir.as_deref(),
            &writer,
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
    let started = std::time::Instant::now();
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
            let result = draw_one(input, out, &opts, debug.as_deref(), &writer, guide);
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
    // Each failure on its own line, then one summary line.
    for (_, line) in &failures {
        eprintln!("fewlines: {line}");
    }
    let summary = format!(
        "{} drawn, {} failed, {:.1} s",
        jobs.len() - failures.len(),
        failures.len(),
        started.elapsed().as_secs_f64()
    );
    if failures.is_empty() {
        eprintln!("fewlines: {summary}");
        Ok(())
    } else if failures.iter().any(|f| f.0 == 1) {
        // A fault while working (exit 1) outweighs bad input (exit 2).
        Err(anyhow::anyhow!(summary))
    } else {
        Err(UsageError(summary).into())
    }
}

/// How the outputs are written: the arguments (for `--pen-stats`), the
/// settings record (stored in the provenance) and what it resolved to.
struct Out<'a> {
    args: &'a OutputArgs,
    settings: &'a OutputSettings,
    options: &'a OutputOptions,
    source: SourceMode,
    /// Print the centre lines' figures (`--stats`).
    stats: bool,
}

/// Draws one input through the staged pipeline, guided by the curves of
/// `guide` where given, and writes it.
fn draw_one(
    input: &Path,
    output: &Path,
    opts: &ImageOptions,
    debug: Option<&Path>,
    out: &Out,
    guide: Option<&Path>,
) -> Result<()> {
    let mut pipeline = ImagePipeline::open(input, opts.clone())?;
    let mut curves = Vec::new();
    if let Some(g) = guide {
        let (w, h) = pipeline.size();
        let guidance = guide::read_guidance_file(g, w as u32, h as u32)?;
        for w in &guidance.warnings {
            eprintln!("fewlines: warning: {w}");
        }
        curves = guidance.curves;
        pipeline.set_guidance(Some(curves.clone()));
    }
    let mut drawing = pipeline.drawing()?;
    if out.stats {
        super::print_line_stats(input, &drawing);
    }
    if let Some(w) = pipeline.backend_report().warning() {
        // Once a process: a batch falls back for the same reason each time.
        static WARNED: std::sync::Once = std::sync::Once::new();
        WARNED.call_once(|| eprintln!("fewlines: warning: {w}"));
    }
    if let Some(dir) = debug {
        if let Some(stages) = pipeline.stages() {
            write_debug_images(&stages, dir)?;
        }
    }
    // An SVG carries the guides in its guidance layer, so that `fewlines
    // guide` on it re-runs with them.
    let guide_name = guide.map(fewlines::drawing::recorded_name);
    fewlines::export::finish_image(&mut drawing, guide_name.as_deref(), curves, out.settings);
    out.source.apply(&mut drawing, input, output, true)?;
    let report = write_drawing_with(&drawing, output, out.options)?;
    out.args
        .report(output, &report, out.options.placement(&drawing)?.mm_per_px);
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
