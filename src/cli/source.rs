//! `--source embed|link|none`: how a drawing's `source` layer holds the
//! input (embedded as a data URL, linked by a path relative to the SVG, or
//! left out), for file size and privacy.

use super::UsageError;
use fewlines::{Drawing, SourceImage};
use std::path::{Component, Path, PathBuf};

/// How the source image goes into the output.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SourceMode {
    /// Embedded in the SVG and PDF (what `fewlines guide` re-runs from).
    #[default]
    Embed,
    /// An SVG `<image>` linking the input by its path relative to the SVG
    /// (PDF and PNG leave it out); `fewlines guide` follows the link.
    Link,
    /// Left out: a smaller file; `fewlines guide` then needs `--source IMAGE`.
    None,
}

impl SourceMode {
    /// Puts the source of `input` into `drawing` as this mode says, for the
    /// file `output`. `linkable` is false where the source is made, not read
    /// (a mesh's shaded render): there is no file to link.
    pub fn apply(
        self,
        drawing: &mut Drawing,
        input: &Path,
        output: &Path,
        linkable: bool,
    ) -> anyhow::Result<()> {
        match self {
            SourceMode::Embed => {}
            SourceMode::None => drawing.source = SourceImage::None,
            SourceMode::Link if !linkable => {
                return Err(UsageError(format!(
                    "{}: --source link needs an image file to link; a mesh's source layer is a \
                     shaded render (use --source embed or none)",
                    input.display()
                ))
                .into())
            }
            SourceMode::Link => {
                drawing.source = SourceImage::Linked {
                    href: link_href(input, output)?,
                };
            }
        }
        Ok(())
    }
}

/// The link from `output` to `input`: the relative path between their
/// folders (both resolved), percent-encoded ([`fewlines::percent::encode`]).
fn link_href(input: &Path, output: &Path) -> anyhow::Result<String> {
    let resolve = |p: &Path| {
        std::fs::canonicalize(p).map_err(|e| {
            UsageError(format!(
                "{}: cannot resolve for --source link: {e}",
                p.display()
            ))
        })
    };
    let target = resolve(input)?;
    let dir = match output.parent() {
        Some(d) if !d.as_os_str().is_empty() => resolve(d)?,
        _ => resolve(Path::new("."))?,
    };
    let rel = relative(&target, &dir);
    Ok(fewlines::percent::encode(
        &rel.to_string_lossy().replace('\\', "/"),
    ))
}

/// `target` relative to the folder `base` (both absolute and resolved).
fn relative(target: &Path, base: &Path) -> PathBuf {
    let t: Vec<Component> = target.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_are_relative_and_encoded() {
        let r = relative(Path::new("/a/b/in.png"), Path::new("/a/c/d"));
        assert_eq!(r, PathBuf::from("../../b/in.png"));
        assert_eq!(
            relative(Path::new("/a/in.png"), Path::new("/a")),
            PathBuf::from("in.png")
        );
    }
}
