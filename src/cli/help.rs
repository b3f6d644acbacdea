//! `--help` shows each option's default, read from the library's options
//! records (their `Default`, through serde) rather than written again in
//! the clap attributes, which hold no defaults: a given option is an
//! `Option` laid over a record.

use clap::Command;
use fewlines::mesh::MeshOptions;
use fewlines::raster::ImageOptions;
use fewlines::render::OutputSettings;
use serde_json::{Map, Value};

/// `cli` with `[default: …]` added to the help of every `image` and `mesh`
/// option that has a default in its record, and of `guide`'s limits.
pub fn with_defaults(cli: Command) -> Command {
    let output = record(&OutputSettings::default());
    let mut image = record(&ImageOptions::default());
    image.insert(
        "max-pixels".into(),
        ImageOptions::default().max_pixels.into(),
    );
    image.extend(output.clone());
    let mut mesh = record(&MeshOptions::default());
    mesh.extend(output);
    let limits = MeshOptions::default().load_limits();
    mesh.insert("max-triangles".into(), limits.max_triangles.into());
    mesh.insert("max-line-bytes".into(), limits.max_line_bytes.into());
    let svg = fewlines::guide::read::SvgLimits::default();
    let guide = Map::from_iter([
        ("max-svg-bytes".to_string(), svg.max_bytes.into()),
        ("max-svg-nodes".to_string(), svg.max_nodes.into()),
    ]);
    cli.mut_subcommand("image", |c| annotate(c, &image))
        .mut_subcommand("mesh", |c| annotate(c, &mesh))
        .mut_subcommand("guide", |c| annotate(c, &guide))
}

fn record(value: &impl serde::Serialize) -> Map<String, Value> {
    match serde_json::to_value(value) {
        Ok(Value::Object(m)) => m,
        _ => Map::new(),
    }
}

fn annotate(mut cmd: Command, defaults: &Map<String, Value>) -> Command {
    let ids: Vec<String> = cmd
        .get_arguments()
        .map(|a| a.get_id().to_string())
        .collect();
    for id in ids {
        let key = id.replace('_', "-");
        let Some(text) = defaults.get(&key).and_then(|v| shown(&key, v)) else {
            continue;
        };
        cmd = cmd.mut_arg(id.as_str(), |a| {
            let note = |h: Option<&clap::builder::StyledStr>| {
                format!(
                    "{} [default: {text}]",
                    h.map(|h| h.to_string()).unwrap_or_default()
                )
            };
            let long = a.get_long_help().map(|h| note(Some(h)));
            let short = note(a.get_help());
            let a = a.help(short);
            match long {
                Some(l) => a.long_help(l),
                None => a,
            }
        });
    }
    cmd
}

/// A default as the command line writes it; `None` for flags (off).
fn shown(key: &str, v: &Value) -> Option<String> {
    let one = |v: &Value| match v {
        // f32 fields widen on their way to JSON: print the short form.
        Value::Number(n) if n.is_f64() => n.as_f64().map(|x| (x as f32).to_string()),
        Value::Number(n) => Some(n.to_string()),
        Value::String(s) => Some(s.clone()),
        _ => None,
    };
    match v {
        Value::Bool(_) | Value::Null => None,
        Value::Array(items) => {
            let parts: Option<Vec<String>> = items.iter().map(one).collect();
            Some(parts?.join(if key == "size" { "x" } else { "," }))
        }
        _ => one(v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn help_shows_the_records_defaults() {
        let mut cmd = with_defaults(crate::cli::Cli::command());
        let image = cmd.find_subcommand_mut("image").unwrap();
        let help = image.render_help().to_string();
        assert!(help.contains("[default: 0.4,0.7]"), "{help}");
        assert!(help.contains("[default: 3]") && help.contains("[default: ink]"));
        assert!(help.contains("[default: colour]"), "{help}");
        assert!(
            !help.contains("] [default:"),
            "a default written twice: {help}"
        );
        let mesh = cmd.find_subcommand_mut("mesh").unwrap();
        let help = mesh.render_help().to_string();
        assert!(help.contains("[default: 1024x1024]"), "{help}");
        assert!(help.contains("[default: 30,20]"));
    }
}
