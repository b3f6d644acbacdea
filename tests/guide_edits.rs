//! A user's edits to the generated lines survive `fewlines guide`:
//! `fixtures/guide/edited-paint.svg` is a drawing of `source.png` in which
//! Inkscape 1.2.2 repainted `image-0003` (red fill, blue 0.5 px stroke, as
//! its Fill and Stroke dialog writes them: a `style` attribute) and deleted
//! `image-0006`'s path.

mod common;

use common::{fewlines, fixture, s};
use kurbo::BezPath;

const RED: &str = "fill:#c83737";

/// (id, style) of every stroke path in the `lines` layer.
fn line_paths(svg: &str) -> Vec<(String, Option<String>)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let lines = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("layer-lines"))
        .unwrap();
    lines
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .map(|n| {
            (
                n.attribute("id").unwrap().to_string(),
                n.attribute("style").map(str::to_string),
            )
        })
        .collect()
}

/// The centre line of stroke `id` (its `-c` path), sampled.
fn centre(svg: &str, id: &str) -> Option<Vec<kurbo::Point>> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let n = doc
        .descendants()
        .find(|n| n.attribute("id") == Some(&format!("{id}-c")))?;
    Some(fewlines::guide::edits::sample(
        &BezPath::from_svg(n.attribute("d")?).unwrap(),
    ))
}

fn guide(input: &std::path::Path, output: &std::path::Path) -> String {
    let r = fewlines(&["guide", s(input), "-o", s(output)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    std::fs::read_to_string(output).unwrap()
}

#[test]
fn repainted_strokes_keep_their_paint_and_deleted_ones_stay_deleted() {
    let edited_path = fixture("guide/edited-paint.svg");
    let edited = std::fs::read_to_string(&edited_path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let once = guide(&edited_path, &dir.path().join("once.svg"));
    let paths = line_paths(&once);
    let red: Vec<&String> = paths
        .iter()
        .filter(|(_, st)| st.as_deref().is_some_and(|st| st.contains(RED)))
        .map(|(id, _)| id)
        .collect();
    assert_eq!(red, ["image-0003"], "the repainted stroke, and only it");
    let deleted = centre(&edited, "image-0006").expect("the deleted stroke's centre line");
    let again_there = |svg: &str| {
        line_paths(svg).iter().any(|(id, _)| {
            centre(svg, id)
                .is_some_and(|c| fewlines::guide::edits::mean_distance(&deleted, &c) < 3.0)
        })
    };
    assert!(!again_there(&once), "image-0006 came back");
    assert!(
        once.contains("&quot;deleted&quot;:[{&quot;kind&quot;:&quot;image&quot;"),
        "recorded in the metadata"
    );
    // A second re-run no longer has the old centre line to go by: the
    // metadata keeps the stroke deleted.
    let twice = guide(&dir.path().join("once.svg"), &dir.path().join("twice.svg"));
    assert!(
        !again_there(&twice),
        "image-0006 came back on the second run"
    );
    assert_eq!(
        line_paths(&twice)
            .iter()
            .filter(|(_, st)| st.is_some())
            .count(),
        1
    );
}

#[test]
fn a_repaint_follows_its_stroke_when_ids_shift() {
    // Swap the ids of strokes 3 and 4 in the edited file, as if the run that
    // made it had numbered them the other way: the red paint now sits on
    // `image-0004`, whose centre line is the new run's `image-0003`.
    let edited = std::fs::read_to_string(fixture("guide/edited-paint.svg")).unwrap();
    let swapped = edited
        .replace("\"image-0003", "\"image-000X")
        .replace("\"image-0004", "\"image-0003")
        .replace("\"image-000X", "\"image-0004");
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("swapped.svg");
    std::fs::write(&input, swapped).unwrap();
    let out = guide(&input, &dir.path().join("out.svg"));
    let red: Vec<String> = line_paths(&out)
        .into_iter()
        .filter(|(_, st)| st.as_deref().is_some_and(|st| st.contains(RED)))
        .map(|(id, _)| id)
        .collect();
    assert_eq!(red, ["image-0003"], "matched by position, not by id");
}
