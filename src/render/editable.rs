//! `--editable-strokes`: each stroke's outline also as an Inkscape Power
//! Stroke path effect (docs/ARCHITECTURE.md, "Editable strokes"). The path
//! keeps its baked outline in `d`, which every renderer draws; Inkscape
//! recomputes `d` from `inkscape:original-d` (the centre line) and the
//! effect's width knots whenever the user edits either.

use super::svg::{num, path_data};
use crate::style::power::PowerStroke;
use crate::style::Mark;
use std::fmt::Write;

/// The id of the `<defs>` that holds the path effects.
pub const DEFS_ID: &str = "fewlines-power-strokes";

/// The power stroke of a mark that can carry one: a solid mark (a dashed
/// one is many outlines in one path, which one effect cannot describe).
pub fn of_mark(m: &Mark) -> Option<PowerStroke> {
    match m.pieces.as_slice() {
        [piece] => {
            crate::style::power::power_stroke(piece, m.width, &m.profile, m.closed, &m.brush)
        }
        _ => None,
    }
}

/// The id of the effect of the path `path_id`.
pub fn effect_id(path_id: &str) -> String {
    format!("{path_id}-power")
}

/// The `<inkscape:path-effect>` element for the path `path_id`. The knots
/// interpolate as [`crate::style::power::ease`] assumes (Johan's cubic
/// with β = 1/3), so that Inkscape's first recomputation does not move
/// the outline.
pub fn effect_element(path_id: &str, p: &PowerStroke) -> String {
    let mut points = String::new();
    for (i, (t, w)) in p.knots.iter().enumerate() {
        if i > 0 {
            points.push_str(" | ");
        }
        let _ = write!(points, "{},{}", num(*t), num(*w));
    }
    let cap = if p.tapered { "zerowidth" } else { "round" };
    format!(
        "<inkscape:path-effect id=\"{}\" effect=\"powerstroke\" is_visible=\"true\" \
         lpeversion=\"1\" offset_points=\"{points}\" not_jump=\"true\" sort_points=\"true\" \
         interpolator_type=\"CubicBezierJohan\" interpolator_beta=\"0.3333333\" scale_width=\"1\" \
         start_linecap_type=\"{cap}\" end_linecap_type=\"{cap}\" linejoin_type=\"round\" \
         miter_limit=\"4\"/>",
        effect_id(path_id)
    )
}

/// The attributes that tie the path `path_id` to its effect, with a
/// leading space.
pub fn path_attributes(path_id: &str, p: &PowerStroke) -> String {
    format!(
        " inkscape:path-effect=\"#{}\" inkscape:original-d=\"{}\"",
        effect_id(path_id),
        path_data(&p.centre)
    )
}
