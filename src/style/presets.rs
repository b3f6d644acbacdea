//! The built-in styles (`styles/*.toml`, embedded in the binary) and loading
//! a style by name or from a file.

use super::spec::StyleSpec;
use super::Style;
use crate::{Error, Result};
use std::path::Path;

/// The presets: name and TOML text, `ink` first (the default).
pub const PRESETS: [(&str, &str); 6] = [
    ("ink", include_str!("../../styles/ink.toml")),
    ("pastel", include_str!("../../styles/pastel.toml")),
    ("crayon", include_str!("../../styles/crayon.toml")),
    ("sumi", include_str!("../../styles/sumi.toml")),
    ("technical", include_str!("../../styles/technical.toml")),
    ("pen", include_str!("../../styles/pen.toml")),
];

/// The preset names, in listing order.
pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.0).collect()
}

/// A built-in style by name, or a [`Error::BadParameter`] listing the names.
pub fn preset(name: &str) -> Result<Style> {
    let Some((_, text)) = PRESETS.iter().find(|p| p.0 == name) else {
        return Err(Error::BadParameter(format!(
            "unknown style `{name}` (available: {}; or give a .toml file)",
            names().join(", ")
        )));
    };
    let spec = StyleSpec::parse(text)
        .map_err(|e| Error::BadParameter(format!("built-in style {name}: {e}")))?;
    Style::from_spec(name, spec, None)
}

/// A style by preset name, or from a TOML file when `name_or_path` ends in
/// `.toml` or names an existing file. Errors name the file, line and key.
pub fn load(name_or_path: &str) -> Result<Style> {
    let path = Path::new(name_or_path);
    let looks_like_file = name_or_path.ends_with(".toml") || name_or_path.contains('/');
    if !looks_like_file && !path.is_file() {
        return preset(name_or_path);
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::bad_input(path, e))?;
    let spec = StyleSpec::parse(&text).map_err(|e| Error::bad_input(path, e))?;
    let name = path
        .file_stem()
        .map_or_else(|| "style".into(), |s| s.to_string_lossy().into_owned());
    Style::from_spec(&name, spec, path.parent())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_parses_and_describes_itself() {
        for name in names() {
            let s = preset(name).unwrap();
            assert!(!s.spec.description.is_empty(), "{name}");
        }
        assert!(preset("pen").unwrap().spec.plotter);
    }

    #[test]
    fn unknown_names_list_the_presets() {
        let e = load("charcoal").unwrap_err().to_string();
        assert!(
            e.contains("charcoal") && e.contains("ink, pastel, crayon"),
            "{e}"
        );
        assert!(!e.contains('\n'));
    }

    #[test]
    fn style_files_load_and_name_their_errors() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("mine.toml");
        std::fs::write(
            &good,
            "colour = \"#ff0000\"\n[texture]\ngrain = \"paper\"\n",
        )
        .unwrap();
        let s = load(good.to_str().unwrap()).unwrap();
        assert_eq!(s.colour, [255, 0, 0]);
        assert!(s.grain.is_some());
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, "colour = \"#ff0000\"\n\n[width]\nmax = \"wide\"\n").unwrap();
        let e = load(bad.to_str().unwrap()).unwrap_err();
        assert!(e.is_bad_input());
        let e = e.to_string();
        assert!(
            e.contains("bad.toml") && e.contains("line 4") && e.contains("width.max"),
            "{e}"
        );
    }
}
