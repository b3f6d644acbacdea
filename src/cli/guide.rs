//! `fewlines guide EDITED.svg -o NEW.svg`: re-run a drawing with the curves
//! the user drew in its `guidance` layer (image paper §6), keeping every
//! other part of the document as it was; `--watch` re-runs on every save.

use super::image::PipelineArgs;
use super::UsageError;
use anyhow::Result;
use clap::parser::ValueSource;
use clap::{Args, CommandFactory};
use fewlines::guide::{self, read};
use fewlines::raster::{ImageOptions, Stages};
use fewlines::render::{
    encode, write_atomic, write_drawing_with, Format, OutputOptions, WriteReport,
};
use fewlines::{Drawing, Error};
use kurbo::Point;
use serde_json::Value;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// How often `--watch` looks at the file.
const POLL: Duration = Duration::from_millis(200);
/// How long the file must stay unchanged before a re-run (an editor may
/// write it in several steps).
const DEBOUNCE: Duration = Duration::from_millis(250);

/// Arguments of `fewlines guide`.
#[derive(Args, Debug)]
pub struct GuideArgs {
    /// The edited SVG: a drawing fewlines wrote, with curves drawn in its
    /// `guidance` layer.
    pub input: PathBuf,
    /// The new SVG. May name INPUT only with --in-place.
    #[arg(short, long, required_unless_present = "in_place")]
    pub output: Option<PathBuf>,
    /// Write the result over INPUT, after copying INPUT to INPUT.bak.
    #[arg(long)]
    pub in_place: bool,
    /// Keep running: re-run whenever INPUT changes on disk.
    #[arg(long)]
    pub watch: bool,
    /// With --watch, stop after this many runs (for tests).
    #[arg(long, hide = true, value_name = "N")]
    pub watch_iterations: Option<u64>,
    /// The source image, for an SVG fewlines did not write (or to replace
    /// the embedded one); it must have the viewBox's size.
    #[arg(long, value_name = "IMAGE")]
    pub source: Option<PathBuf>,
    /// The pipeline's options; each one given here overrides the stored one.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Style and physical size of the new layers.
    #[command(flatten)]
    pub out: super::output::OutputArgs,
}

impl PipelineArgs {
    /// The guidance kernel radius: `--guide-radius`, or h_b.
    pub fn guide_radius(&self, opts: &ImageOptions) -> Result<f32> {
        let r = self.guide_radius.unwrap_or(opts.fields.large_kernel);
        if r.is_finite() && (1.0..=64.0).contains(&r) {
            Ok(r)
        } else {
            Err(UsageError("--guide-radius must lie in [1, 64]".into()).into())
        }
    }

    /// These arguments with every one that was not `explicit` (given on the
    /// command line) taken from the stored `params` of a drawing.
    pub fn merged(
        &self,
        params: Option<&Value>,
        explicit: &HashSet<String>,
        file: &Path,
    ) -> Result<PipelineArgs, Error> {
        let mut a = self.clone();
        let Some(params) = params else {
            return Ok(a);
        };
        let take = |id: &str| !explicit.contains(id);
        let bad =
            |key: &str| Error::bad_input(file, format!("stored parameter \"{key}\" is not valid"));
        let num = |key: &str| -> Result<Option<f32>, Error> {
            match params.get(key) {
                None | Some(Value::Null) => Ok(None),
                Some(v) => v.as_f64().map(|x| Some(x as f32)).ok_or_else(|| bad(key)),
            }
        };
        let pair = |key: &str| -> Result<Option<(f32, f32)>, Error> {
            match params.get(key) {
                None | Some(Value::Null) => Ok(None),
                Some(Value::Array(v)) if v.len() == 2 => match (v[0].as_f64(), v[1].as_f64()) {
                    (Some(x), Some(y)) => Ok(Some((x as f32, y as f32))),
                    _ => Err(bad(key)),
                },
                Some(_) => Err(bad(key)),
            }
        };
        let flag = |key: &str| -> Result<Option<bool>, Error> {
            match params.get(key) {
                None | Some(Value::Null) => Ok(None),
                Some(v) => v.as_bool().map(Some).ok_or_else(|| bad(key)),
            }
        };
        macro_rules! set {
            ($field:ident, $key:literal, $get:ident) => {
                if take(stringify!($field)) {
                    if let Some(v) = $get($key)? {
                        a.$field = v;
                    }
                }
            };
        }
        set!(small_kernel, "small-kernel", num);
        set!(large_kernel, "large-kernel", num);
        set!(ridge_high, "ridge-high", num);
        set!(ridge_low, "ridge-low", num);
        set!(min_length, "min-length", num);
        set!(detail, "detail", pair);
        set!(focus, "focus", pair);
        set!(line_width, "line-width", pair);
        set!(keep_details, "keep-details", flag);
        if take("gradient") {
            match params.get("gradient") {
                None | Some(Value::Null) => {}
                Some(Value::String(v)) => a.gradient = v.parse().map_err(|_| bad("gradient"))?,
                Some(_) => return Err(bad("gradient")),
            }
        }
        if take("linking") {
            match params.get("linking") {
                None | Some(Value::Null) => {}
                Some(Value::String(v)) => a.linking = v.parse().map_err(|_| bad("linking"))?,
                Some(_) => return Err(bad("linking")),
            }
        }
        if take("guide_radius") {
            if let Some(r) = num("guide-radius")? {
                a.guide_radius = Some(r);
            }
        }
        Ok(a)
    }
}

/// The ids of the `guide` arguments given on this process's command line
/// (clap's derive does not tell a default from a value given).
fn explicit_arguments() -> HashSet<String> {
    let Ok(m) = super::Cli::command().try_get_matches_from(std::env::args_os()) else {
        return HashSet::new();
    };
    let Some(("guide", sub)) = m.subcommand() else {
        return HashSet::new();
    };
    sub.ids()
        .filter(|id| sub.value_source(id.as_str()) == Some(ValueSource::CommandLine))
        .map(|id| id.to_string())
        .collect()
}

/// Runs `fewlines guide`.
pub fn run(args: &GuideArgs) -> Result<()> {
    let output = target(args)?;
    let explicit = explicit_arguments();
    if !args.watch {
        return once(args, &output, &explicit);
    }
    watch(args, &output, &explicit)
}

/// The output path, checked: SVG, and the input itself only with --in-place.
fn target(args: &GuideArgs) -> Result<PathBuf> {
    let output = match (&args.output, args.in_place) {
        (Some(o), false) => o.clone(),
        (None, true) => args.input.clone(),
        (Some(o), true) if same_file(o, &args.input) => o.clone(),
        (Some(_), true) => {
            return Err(
                UsageError("--in-place writes INPUT; leave out -o or make it INPUT".into()).into(),
            )
        }
        (None, false) => return Err(UsageError("-o NEW.svg or --in-place is needed".into()).into()),
    };
    let is_svg = output
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !is_svg {
        return Err(UsageError(format!(
            "{}: guide writes SVG; give -o a .svg name",
            output.display()
        ))
        .into());
    }
    if !args.in_place && same_file(&output, &args.input) {
        return Err(UsageError(format!(
            "{}: output is the input; use --in-place to overwrite it (a .bak copy is kept)",
            output.display()
        ))
        .into());
    }
    if let Some(src) = &args.source {
        if same_file(&output, src) {
            return Err(
                UsageError(format!("{}: output is the source image", output.display())).into(),
            );
        }
    }
    Ok(output)
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
}

/// One re-run: read, guide, splice, write (the backup first with --in-place).
fn once(args: &GuideArgs, output: &Path, explicit: &HashSet<String>) -> Result<()> {
    let text = read::read_text(&args.input)?;
    let choose = |params: Option<&Value>| -> fewlines::Result<(ImageOptions, f32)> {
        let merged = args.pipeline.merged(params, explicit, &args.input)?;
        let opts = merged
            .options()
            .map_err(|e| Error::BadParameter(super::one_line(&e)))?;
        let radius = merged
            .guide_radius(&opts)
            .map_err(|e| Error::BadParameter(super::one_line(&e)))?;
        Ok((opts, radius))
    };
    let writing = args.out.options()?;
    let result = guide::rerun(
        &args.input,
        &text,
        args.source.as_deref(),
        &choose,
        &writing,
    )?;
    for w in &result.warnings {
        eprintln!("fewlines: warning: {w}");
    }
    if args.in_place {
        let bak = PathBuf::from(format!("{}.bak", args.input.display()));
        write_atomic(&bak, text.as_bytes())?;
    }
    write_atomic(output, result.svg.as_bytes())?;
    if args.watch {
        eprintln!(
            "fewlines: wrote {} ({} strokes)",
            output.display(),
            result.drawing.strokes.len()
        );
    }
    Ok(())
}

/// The file's modification time and length, to notice a save.
fn stamp(path: &Path) -> Option<(SystemTime, u64)> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

/// Re-runs whenever the input changes: polls its stamp every [`POLL`]
/// (sleeping in between, so no core spins) and waits until it has been
/// still for [`DEBOUNCE`]. A failed run is reported and the watch goes on.
fn watch(args: &GuideArgs, output: &Path, explicit: &HashSet<String>) -> Result<()> {
    let mut runs = 0u64;
    let mut last = stamp(&args.input);
    loop {
        let result = once(args, output, explicit);
        runs += 1;
        if args.watch_iterations.is_some_and(|n| runs >= n) {
            return result;
        }
        if let Err(e) = &result {
            eprintln!("fewlines: {}", super::one_line(e));
        }
        if args.in_place {
            last = stamp(&args.input); // our own write is not a change
        }
        loop {
            std::thread::sleep(POLL);
            let mut now = stamp(&args.input);
            if now.is_none() || now == last {
                continue;
            }
            loop {
                std::thread::sleep(DEBOUNCE);
                let again = stamp(&args.input);
                if again == now {
                    break;
                }
                now = again;
            }
            last = now;
            break;
        }
    }
}

/// `fewlines image IN --guide GUIDE.svg`: the image drawn with the guidance
/// curves of GUIDE.svg, and those curves; warnings are printed.
pub fn draw_with_guide(
    input: &Path,
    guide_svg: &Path,
    opts: &ImageOptions,
    radius: f32,
) -> Result<(Drawing, Stages, Vec<Vec<Point>>)> {
    let (drawing, stages, guidance) = guide::draw_guided_file(input, guide_svg, opts, radius)?;
    for w in &guidance.warnings {
        eprintln!("fewlines: warning: {w}");
    }
    Ok((drawing, stages, guidance.curves))
}

/// Writes `drawing` like `fewlines image` does; an SVG gets `guides` in its
/// guidance layer, so that `fewlines guide` on it re-runs with them.
pub fn write_with_guides(
    drawing: &Drawing,
    path: &Path,
    options: &OutputOptions,
    guides: &[Vec<Point>],
) -> Result<WriteReport> {
    if guides.is_empty() || Format::from_path(path)? != Format::Svg {
        return Ok(write_drawing_with(drawing, path, options)?);
    }
    let (bytes, report) = encode(drawing, Format::Svg, options)?;
    let text = String::from_utf8_lossy(&bytes);
    write_atomic(path, guide::splice::with_guides(&text, guides).as_bytes())?;
    Ok(report)
}
