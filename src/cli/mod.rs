//! The command line: argument parsing and the commands. The only part of
//! fewlines that prints.

/// `overlay_given!(self, o; a, b, …)`: for each named field that the
/// command line gave (`Some`), put its value into the options record `o`.
/// Defined before the modules so that every one of them can use it.
macro_rules! overlay_given {
    ($args:ident, $o:ident; $($field:ident),* $(,)?) => {
        $(if let Some(v) = $args.$field {
            $o.$field = v;
        })*
    };
}

pub mod edit;
pub mod guide;
pub mod help;
pub mod image;
pub mod mesh;
pub mod output;
pub mod pipeline_args;
pub mod source;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// Photographs and 3D meshes into editable, layered line drawings.
#[derive(Parser, Debug)]
#[command(name = "fewlines", version, about, long_about = None)]
pub struct Cli {
    /// What to draw.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Draw photographs: likelihood-function lines (image paper).
    #[command(after_help = IMAGE_EXAMPLES)]
    Image(image::ImageArgs),
    /// Draw a triangle mesh (OBJ, STL, PLY, glTF): suggestive feature lines (mesh paper).
    #[command(after_help = MESH_EXAMPLES)]
    Mesh(mesh::MeshArgs),
    /// List the built-in styles with a one-line description each.
    Styles,
    /// Re-run an edited drawing with the curves drawn in its guidance layer (image paper §6).
    #[command(after_help = GUIDE_EXAMPLES)]
    Guide(guide::GuideArgs),
    /// Edit a photograph, a mesh or a drawing live in the browser: sliders,
    /// guides drawn with the mouse, orbiting, export.
    #[command(after_help = EDIT_EXAMPLES)]
    Edit(edit::EditArgs),
}

const IMAGE_EXAMPLES: &str = "Examples:
  fewlines image photo.jpg -o photo.svg                        layered SVG for Inkscape or Illustrator
  fewlines image photo.jpg -o photo.pdf --style sumi --page A4  print-ready PDF, centred in a 10 mm margin
  fewlines image photo.jpg -o photo.png --style pastel --scale 2
  fewlines image photo.jpg -o sparse.svg --ridge-high 0.25      fewer, stronger lines
  fewlines image *.jpg -o drawings/ --format pdf               a batch into a folder
  fewlines image photo.jpg -o small.svg --source none          leave the photograph out of the file";

const MESH_EXAMPLES: &str = "Examples:
  fewlines mesh bunny.obj -o bunny.svg
  fewlines mesh part.stl -o part.pdf --style technical --hidden --page A4
  fewlines mesh bunny.obj -o bunny.png --view 30,20 --size 800x800 --stats
  fewlines mesh part.stl -o half.pdf --model-scale 1:2 --ortho";

const GUIDE_EXAMPLES: &str = "Examples:
  fewlines guide edited.svg -o redrawn.svg                     re-run with the guides drawn in Inkscape
  fewlines guide edited.svg --in-place --watch                 redraw on every save (keeps edited.svg.bak)
  fewlines guide traced.svg -o out.svg --source photo.jpg      an SVG fewlines did not write";

const EDIT_EXAMPLES: &str = "Examples:
  fewlines edit photo.jpg                                      opens the editor in the browser
  fewlines edit bunny.obj --port 8080 --no-open                prints the URL only
  fewlines edit drawing.svg                                    its options and guides restored";

/// Parses the arguments, runs the command and returns the exit code:
/// 0 on success, 1 on a failure while working, 2 on bad usage or input.
pub fn main() -> ExitCode {
    quiet_headless_vulkan();
    let parsed = help::with_defaults(Cli::command())
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            // A usage error: one line, the same prefix as every other message.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("bad usage");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("fewlines: {first} (see --help)");
            return ExitCode::from(2);
        }
        Err(e) => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    let result = match &cli.command {
        Command::Image(args) => image::run(args),
        Command::Mesh(args) => mesh::run(args),
        Command::Styles => output::list_styles(),
        Command::Guide(args) => guide::run(args),
        Command::Edit(args) => edit::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fewlines: {}", one_line(&e));
            ExitCode::from(exit_code(&e))
        }
    }
}

/// Mesa's lavapipe opens a Wayland connection while it enumerates, and
/// libwayland prints "error: XDG_RUNTIME_DIR is invalid or not set" to
/// stderr twice when that variable is unset (a headless machine, CI). With
/// it set to a directory that holds no socket the connection fails quietly,
/// which is all a compute-only process wants. Done first thing in `main`,
/// while the process has one thread, and only where it is unset.
fn quiet_headless_vulkan() {
    #[cfg(all(feature = "gpu", target_os = "linux"))]
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
}

/// The exit code for an error: 2 when the input or the usage is to blame.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    match e.downcast_ref::<fewlines::Error>() {
        Some(err) if err.is_bad_input() => 2,
        Some(_) => 1,
        None if e.downcast_ref::<UsageError>().is_some() => 2,
        None => 1,
    }
}

/// An error in how the command was called (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// The error and its causes on one line.
pub fn one_line(e: &anyhow::Error) -> String {
    let text = e
        .chain()
        .map(|c| c.to_string())
        .collect::<Vec<_>>()
        .join(": ");
    text.replace('\n', " ")
}

/// Prints `--stats`'s centre-line figures of a drawing on stderr, one line.
fn print_line_stats(input: &std::path::Path, drawing: &fewlines::Drawing) {
    let s = fewlines::line_stats::line_stats(drawing);
    eprintln!(
        "{}: {} strokes, {:.2} segments and {:.1}° turning per 100 px, {:.3} of ends open, {:.3} under 20 px, {:.3} under 12 px, median {:.1} px",
        input.display(),
        s.strokes,
        s.segments_per_100px,
        s.turning_per_100px,
        s.open_junction_share,
        s.share_under_20px,
        s.share_under_12px,
        s.median_length
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_help_example_parses() {
        let mut count = 0;
        for examples in [IMAGE_EXAMPLES, MESH_EXAMPLES, GUIDE_EXAMPLES, EDIT_EXAMPLES] {
            for line in examples.lines().filter(|l| l.starts_with("  fewlines")) {
                // The command, then two or more spaces before its comment.
                let command = line.trim().split("   ").next().unwrap_or("");
                let args: Vec<&str> = command.split_whitespace().collect();
                let parsed = Cli::try_parse_from(&args);
                assert!(parsed.is_ok(), "{command}: {:?}", parsed.err());
                count += 1;
            }
        }
        assert!(count >= 13, "{count} examples");
    }
}
