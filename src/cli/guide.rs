//! `fewlines guide EDITED.svg -o NEW.svg`: re-run a drawing with the curves
//! the user drew in its `guidance` layer (image paper §6), keeping every
//! other part of the document as it was; `--watch` re-runs on every save.

use super::output::OutputArgs;
use super::pipeline_args::PipelineArgs;
use super::UsageError;
use anyhow::Result;
use clap::Args;
use fewlines::guide::{read, Edited};
use fewlines::render::write_atomic;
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
    /// Refuse an INPUT larger than this, in bytes.
    #[arg(long, value_name = "BYTES")]
    pub max_svg_bytes: Option<u64>,
    /// Refuse an INPUT of more XML nodes (elements, text, comments) than this.
    #[arg(long, value_name = "N")]
    pub max_svg_nodes: Option<u32>,
    /// The pipeline's options; each one given here overrides the stored one.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Style and physical size of the new layers.
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Runs `fewlines guide`.
pub fn run(args: &GuideArgs) -> Result<()> {
    let output = target(args)?;
    if !args.watch {
        return once(args, &output);
    }
    watch(args, &output)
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

/// One re-run: read, lay the options given over the stored ones, guide,
/// splice, write (the backup first with --in-place).
fn once(args: &GuideArgs, output: &Path) -> Result<()> {
    let limits = read::SvgLimits::given(args.max_svg_bytes, args.max_svg_nodes);
    let text = read::read_text_with(&args.input, &limits)?;
    let edited = Edited::parse_with(&args.input, &text, args.source.as_deref(), &limits)?;
    let options = args.pipeline.overlay(edited.stored_options()?);
    let writing = args.out.overlay(edited.stored_output());
    let result = edited.rerun(&options, &writing)?;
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
fn watch(args: &GuideArgs, output: &Path) -> Result<()> {
    let mut runs = 0u64;
    let mut last = stamp(&args.input);
    loop {
        let result = once(args, output);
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
