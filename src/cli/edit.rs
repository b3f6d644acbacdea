//! `fewlines edit IN`: the live editor in the browser (src/edit/). Opens
//! the file, listens on 127.0.0.1, prints the page's URL as the first line
//! on stdout, opens the browser, and serves until Ctrl-C.

use super::UsageError;
use anyhow::Result;
use clap::Args;
use fewlines::edit::{Editor, Session};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `fewlines edit`.
#[derive(Args, Debug)]
pub struct EditArgs {
    /// The file to edit: an image, a mesh (OBJ, STL, PLY, glTF), or an SVG
    /// fewlines made (its options and guides are restored).
    pub input: PathBuf,
    /// Port on 127.0.0.1 to listen on (default: a free one).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Print the URL but do not open a browser.
    #[arg(long)]
    pub no_open: bool,
}

/// Runs `fewlines edit`.
pub fn run(args: &EditArgs) -> Result<()> {
    let mut session = Session::open(&args.input)?;
    // Draw once before listening, so the first page load is quick and a
    // file that cannot be drawn fails here, with its one line.
    session.state()?;
    session.preview(std::time::Instant::now())?;
    let mut editor = Editor::bind(session, args.port)
        .map_err(|e| UsageError(format!("127.0.0.1:{}: cannot listen: {e}", args.port)))?;
    let url = editor.url();
    let mut stdout = std::io::stdout();
    writeln!(stdout, "{url}")?;
    stdout.flush()?;
    eprintln!("fewlines: editing {}; Ctrl-C stops", args.input.display());
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .map_err(|e| anyhow::anyhow!("cannot catch Ctrl-C: {e}"))?;
    if !args.no_open {
        open_browser(&url);
    }
    editor.serve(&stop);
    eprintln!("fewlines: editor stopped");
    Ok(())
}

/// Opens `url` with the desktop's opener; a failure is only a warning (the
/// URL is on stdout).
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    let spawned = std::process::Command::new(opener)
        .arg(url)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn();
    if let Err(e) = spawned {
        eprintln!("fewlines: warning: cannot open a browser ({opener}: {e}); open the URL above");
    }
}
