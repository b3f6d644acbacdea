//! "Copy command": the `fewlines` command line that reproduces the editor's
//! state. It is made from the options records as serde writes them: every
//! option whose value differs from the record's default becomes
//! `--name VALUE`, so a new option needs no code here.

use serde::Serialize;
use serde_json::Value;

/// `--name VALUE` for each field of `record` that differs from `default`,
/// by name in alphabetical order, each already quoted for a POSIX shell.
pub fn options_differing(record: impl Serialize, default: impl Serialize) -> Vec<String> {
    let (Ok(Value::Object(now)), Ok(Value::Object(base))) =
        (serde_json::to_value(record), serde_json::to_value(default))
    else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (key, value) in &now {
        if base.get(key) == Some(value) {
            continue;
        }
        match value {
            Value::Bool(true) => out.push(format!("--{key}")),
            Value::Bool(false) | Value::Null => {}
            v => out.push(format!("--{key} {}", shell_quote(&argument(key, v)))),
        }
    }
    out
}

/// The command-line text of one option's value: numbers in their
/// shortest form, pairs `A,B` (the canvas size `WxH`, a scale `A:B`), lists joined
/// by commas.
fn argument(key: &str, v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            // An f32 option widened to f64 by serde: its shortest f32 text
            // (0.2, not 0.20000000298023224), which parses back the same.
            Some(v) if !n.is_i64() && !n.is_u64() && f64::from(v as f32) == v => {
                (v as f32).to_string()
            }
            _ => n.to_string(),
        },
        Value::Array(items) => {
            let parts: Vec<String> = items.iter().map(|i| argument(key, i)).collect();
            let sep = match key {
                "size" => "x",
                "model-scale" => ":",
                _ => ",",
            };
            parts.join(sep)
        }
        other => other.to_string(),
    }
}

/// `text` as one word for a POSIX shell: bare when it holds only safe
/// characters, else in single quotes.
pub fn shell_quote(text: &str) -> String {
    let safe = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,:/+=@%".contains(c));
    if safe {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::MeshOptions;
    use crate::raster::ImageOptions;
    use crate::render::OutputSettings;

    #[test]
    fn only_changed_options_are_written_in_cli_form() {
        let o = ImageOptions {
            ridge_high: 0.2,
            detail: (0.3, 0.8),
            keep_details: true,
            ..ImageOptions::default()
        };
        assert_eq!(
            options_differing(&o, ImageOptions::default()),
            ["--detail 0.3,0.8", "--keep-details", "--ridge-high 0.2"]
        );
        let mut m = MeshOptions::default();
        m.view.width = 640;
        m.view.azimuth = -40.0;
        m.features = vec![crate::LineKind::Silhouette, crate::LineKind::Crease];
        assert_eq!(
            options_differing(&m, MeshOptions::default()),
            [
                "--features silhouette,crease",
                "--size 640x1024",
                "--view -40,20"
            ]
        );
        let s = OutputSettings {
            style: "my style.toml".into(),
            page: Some("A4".into()),
            ..OutputSettings::default()
        };
        assert_eq!(
            options_differing(&s, OutputSettings::default()),
            ["--page A4", "--style 'my style.toml'"]
        );
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
    }
}
