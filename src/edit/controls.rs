//! What the editor's page shows as controls. The options themselves, their
//! names and their current values come from the options records
//! ([`ImageOptions`], [`MeshOptions`], [`OutputSettings`]) as serde writes
//! them; this table adds what a record does not say: the symbol, a range
//! and a step for a slider, the choices of a menu. A test checks that every
//! field a record serialises has a control or is named as left out.

use crate::mesh::MeshOptions;
use crate::raster::ImageOptions;
use serde::Serialize;

/// How a control edits its option.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Widget {
    /// A number between `min` and `max`.
    Range {
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
        /// Slider step.
        step: f64,
    },
    /// Two numbers `[low, high]`, each on its own slider.
    Pair {
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
        /// Slider step.
        step: f64,
    },
    /// On or off.
    Flag,
    /// One of `choices`.
    Choice {
        /// The values, as serde names them.
        choices: Vec<String>,
    },
    /// Any subset of `choices` (a list).
    Set {
        /// The values, as serde names them.
        choices: Vec<String>,
    },
    /// A percentile of the mesh's own values, written `"97%"` (a
    /// threshold given as a plain number on the command line shows as the
    /// slider's top).
    Percent {
        /// Smallest percentile.
        min: f64,
        /// Largest percentile.
        max: f64,
        /// Slider step.
        step: f64,
    },
    /// An optional number: absent means the record's default rule.
    Optional {
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
        /// Slider step.
        step: f64,
    },
}

/// One control: the option's record name (the CLI's, without `--`), its
/// label and its widget.
#[derive(Clone, Debug, Serialize)]
pub struct Control {
    /// The option's name in the record (kebab-case).
    pub key: &'static str,
    /// What the page shows beside it (with the paper's symbol).
    pub label: &'static str,
    /// How it is edited.
    pub widget: Widget,
}

fn range(min: f64, max: f64, step: f64) -> Widget {
    Widget::Range { min, max, step }
}

fn pair(min: f64, max: f64, step: f64) -> Widget {
    Widget::Pair { min, max, step }
}

fn choice(c: &[&str]) -> Widget {
    Widget::Choice {
        choices: c.iter().map(|s| s.to_string()).collect(),
    }
}

fn percent() -> Widget {
    Widget::Percent {
        min: 50.0,
        max: 100.0,
        step: 0.5,
    }
}

fn control(key: &'static str, label: &'static str, widget: Widget) -> Control {
    Control { key, label, widget }
}

/// The controls of the image pipeline's options, in the order of the
/// stages they re-run (fields, ridges, linking, strokes).
pub fn image() -> Vec<Control> {
    vec![
        control(
            "small-kernel",
            "h_d small kernel (px)",
            range(1.0, 12.0, 0.5),
        ),
        control(
            "large-kernel",
            "h_b large kernel (px)",
            range(1.0, 24.0, 0.5),
        ),
        control("gradient", "gradient", choice(&["colour", "luminance"])),
        control(
            "guide-radius",
            "guide radius (px; off = h_b)",
            Widget::Optional {
                min: 1.0,
                max: 64.0,
                step: 1.0,
            },
        ),
        control("ridge-low", "T_l ridge low", range(0.0, 0.5, 0.01)),
        control("ridge-high", "T_h level of detail", range(0.0, 1.0, 0.01)),
        control("linking", "linking", choice(&["contour", "paper"])),
        control("min-length", "T_c min length (px)", range(0.0, 100.0, 1.0)),
        control("detail", "f_l, f_h detail", pair(0.0, 1.0, 0.01)),
        control("focus", "b_l, b_h focus", pair(0.0, 1.0, 0.01)),
        control("line-width", "line width (px)", pair(0.0, 8.0, 0.1)),
        control("keep-details", "keep details below f_l", Widget::Flag),
    ]
}

/// The controls of the mesh pipeline's options (the view is also orbited
/// by dragging and zoomed by the wheel).
pub fn mesh() -> Vec<Control> {
    let kinds = crate::mesh::MESH_KINDS.iter().map(|k| k.name().to_string());
    vec![
        control("view", "AZ, EL view (°)", pair(-180.0, 180.0, 1.0)),
        control("fov", "field of view (°)", range(5.0, 120.0, 1.0)),
        control("ortho", "orthographic", Widget::Flag),
        control(
            "features",
            "feature kinds",
            Widget::Set {
                choices: kinds.collect(),
            },
        ),
        control("crease", "crease angles (°)", pair(0.0, 180.0, 1.0)),
        control(
            "curvature",
            "curvature",
            choice(&["tensor", "turk", "nomura"]),
        ),
        control("smooth", "curvature smoothing (R)", range(0.0, 0.2, 0.005)),
        control("cap-threshold", "τ_cap (percentile)", percent()),
        control("pit-threshold", "τ_pit (percentile)", percent()),
        control(
            "suggestive-threshold",
            "suggestive strength (percentile)",
            percent(),
        ),
        control(
            "prune-length",
            "prune below length (R)",
            range(0.0, 0.5, 0.01),
        ),
        control(
            "prune-strength",
            "prune below strength",
            range(0.0, 5.0, 0.1),
        ),
        control("fit", "fit strokes on", choice(&["chain", "run"])),
        control("enclosure-gap", "enclosure gap (Fig. 9)", Widget::Flag),
        control("weight", "weight", choice(&["screen", "ribbon"])),
        control("graph", "graph", choice(&["undirected", "directed"])),
        control("seed", "seed", range(0.0, 1000.0, 1.0)),
        control("order", "B-spline order m", range(2.0, 6.0, 1.0)),
        control("hidden", "hidden lines", Widget::Flag),
        control("offset", "δ depth offset (R)", range(0.0, 0.05, 0.001)),
        control("min-weight", "ε min weight", range(0.0, 1.0, 0.01)),
        control(
            "weight-scale",
            "width at weight 1 (px)",
            range(0.1, 10.0, 0.1),
        ),
        control(
            "supersample",
            "Z-buffer supersampling",
            range(2.0, 4.0, 1.0),
        ),
        control("parts", "parts as layers", Widget::Flag),
    ]
}

/// The style control (the presets by name).
pub fn style() -> Control {
    let presets = crate::style::presets::names();
    control("style", "style", choice(&presets))
}

/// Record fields with no control: safety limits are not serialised; the
/// canvas size, units and model scale are set on the command line.
pub const MESH_LEFT_OUT: [&str; 3] = ["size", "units", "model-scale"];

/// Keys of the JSON object `value` serialises to.
fn keys(value: impl Serialize) -> Vec<String> {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// Record fields without a control (empty when the table is complete).
pub fn uncovered() -> Vec<String> {
    let image: Vec<&str> = image().iter().map(|c| c.key).collect();
    let mesh: Vec<&str> = mesh().iter().map(|c| c.key).collect();
    let mut out = Vec::new();
    let with_radius = ImageOptions {
        guide_radius: Some(7.0),
        ..ImageOptions::default()
    };
    for k in keys(with_radius) {
        if !image.contains(&k.as_str()) {
            out.push(k);
        }
    }
    for k in keys(MeshOptions::default()) {
        if !mesh.contains(&k.as_str()) && !MESH_LEFT_OUT.contains(&k.as_str()) {
            out.push(k);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_serialised_option_has_a_control() {
        assert_eq!(uncovered(), Vec::<String>::new());
        // And every control names a real option.
        let names = keys(ImageOptions {
            guide_radius: Some(7.0),
            ..ImageOptions::default()
        });
        assert!(image().iter().all(|c| names.iter().any(|k| k == c.key)));
        let mesh = keys(MeshOptions {
            parts: true,
            ..MeshOptions::default()
        });
        assert!(super::mesh()
            .iter()
            .all(|c| mesh.iter().any(|k| k == c.key)));
        let style = serde_json::to_value(style()).unwrap();
        assert!(style["widget"]["choices"].as_array().unwrap().len() >= 6);
    }
}
