//! `fewlines guide` and `fewlines image --guide` end to end on the fixture
//! saved by Inkscape 1.2: what the user made survives a re-run byte for
//! byte, `--in-place` keeps a backup, `--watch` re-runs on a save.

mod common;

use common::{element_text, fewlines, s, BIN, GUIDE_FIXTURE as FIXTURE, GUIDE_SOURCE as SOURCE};
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// A temporary directory holding a copy of the fixture as `edited.svg`.
fn workspace() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("edited.svg");
    std::fs::copy(FIXTURE, &input).unwrap();
    (dir, input)
}

/// The ids fewlines replaces on a re-run.
fn generated(id: &str) -> bool {
    ["layer-lines", "layer-hidden", "layer-centerlines"].contains(&id)
        || id.starts_with("fewlines-")
}

/// The document's text with every generated element cut out.
fn user_part(text: &str) -> String {
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut cuts: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("id").is_some_and(generated))
        .map(|n| n.range())
        .collect();
    cuts.sort_by_key(|r| std::cmp::Reverse(r.start));
    let mut out = text.to_string();
    for r in cuts {
        out.replace_range(r, "");
    }
    out
}

#[test]
fn a_rerun_keeps_every_byte_the_user_made() {
    let (dir, input) = workspace();
    let out = dir.path().join("new.svg");
    let run = fewlines(&["guide", s(&input), "-o", s(&out)]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (before, after) = (
        std::fs::read_to_string(&input).unwrap(),
        std::fs::read_to_string(&out).unwrap(),
    );
    // Everything but the generated elements is identical text: the user's
    // layer "notes" with the path Inkscape moved, the guidance layer,
    // sodipodi:namedview, defs, the root's namespaces and attribute order.
    assert_eq!(user_part(&before), user_part(&after));
    for id in [
        "layer-notes",
        "user-path",
        "layer-guidance",
        "namedview34",
        "layer-source",
    ] {
        assert_eq!(element_text(&before, id), element_text(&after, id), "#{id}");
    }
    assert!(after.contains("d=\"m 10,146 c 30,-20 70,0 110,-10\""));
    // The lines changed (the fixture's lines were drawn without guidance),
    // and the guide curves are not among them.
    assert_ne!(
        element_text(&before, "layer-lines"),
        element_text(&after, "layer-lines")
    );
    let lines = element_text(&after, "layer-lines");
    assert!(!lines.contains("guide-") && !lines.contains("#ffcc00"));
    // Provenance: the stored parameters, the source as first given, the radius.
    let meta = element_text(&after, "fewlines-provenance");
    assert!(
        meta.contains("source&quot;:&quot;source.png&quot;"),
        "{meta}"
    );
    assert!(meta.contains("guide-radius&quot;:7.0"), "{meta}");
    assert!(meta.contains("keep-details&quot;:true"), "{meta}");
    // The same input gives the same bytes, and a re-run of the result
    // changes nothing more.
    let again = dir.path().join("again.svg");
    assert!(fewlines(&["guide", s(&input), "-o", s(&again)])
        .status
        .success());
    assert_eq!(std::fs::read(&again).unwrap(), after.as_bytes());
    let twice = dir.path().join("twice.svg");
    assert!(fewlines(&["guide", s(&out), "-o", s(&twice)])
        .status
        .success());
    assert_eq!(std::fs::read_to_string(&twice).unwrap(), after);
}

#[test]
fn options_given_override_the_stored_ones() {
    let (dir, input) = workspace();
    let out = dir.path().join("new.svg");
    let run = fewlines(&[
        "guide",
        s(&input),
        "-o",
        s(&out),
        "--min-length",
        "30",
        "--guide-radius",
        "5",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let meta = element_text(&text, "fewlines-provenance");
    assert!(meta.contains("min-length&quot;:30.0"), "{meta}");
    assert!(meta.contains("guide-radius&quot;:5.0"), "{meta}");
    assert!(
        meta.contains("keep-details&quot;:true"),
        "the stored flag stays: {meta}"
    );
}

#[test]
fn the_input_is_overwritten_only_in_place_and_after_a_backup() {
    let (dir, input) = workspace();
    let original = std::fs::read(&input).unwrap();
    let refused = fewlines(&["guide", s(&input), "-o", s(&input)]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--in-place"));
    assert_eq!(std::fs::read(&input).unwrap(), original);
    let bak = dir.path().join("edited.svg.bak");
    assert!(!bak.exists());

    let run = fewlines(&["guide", s(&input), "--in-place"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(std::fs::read(&bak).unwrap(), original);
    assert_ne!(std::fs::read(&input).unwrap(), original);
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "no temporary files left: {names:?}");
}

/// CPU time (user + system) of a running process in clock ticks, on Linux.
fn cpu_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    Some(fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?)
}

#[test]
fn watch_reruns_when_the_input_is_saved_and_sleeps_in_between() {
    let (dir, input) = workspace();
    let out = dir.path().join("new.svg");
    let mut child = Command::new(BIN)
        .args([
            "guide",
            s(&input),
            "-o",
            s(&out),
            "--watch",
            "--watch-iterations",
            "2",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !out.exists() {
        assert!(Instant::now() < deadline, "no first run");
        std::thread::sleep(Duration::from_millis(50));
    }
    let first = std::fs::read_to_string(&out).unwrap();
    // Idle: it polls with sleeps, it does not spin.
    std::thread::sleep(Duration::from_millis(300));
    if let Some(t0) = cpu_ticks(child.id()) {
        std::thread::sleep(Duration::from_millis(1500));
        let t1 = cpu_ticks(child.id()).unwrap();
        assert!(t1 - t0 < 30, "{} ticks of CPU in 1.5 s idle", t1 - t0);
    }
    // Save a version without the gap guide: the watcher re-runs and exits.
    let text = std::fs::read_to_string(&input).unwrap();
    let r = {
        let doc = roxmltree::Document::parse(&text).unwrap();
        let n = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("guide-gap"))
            .unwrap();
        n.range()
    };
    let mut edited = text.clone();
    edited.replace_range(r, "");
    std::fs::write(&input, &edited).unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success());
            break;
        }
        assert!(Instant::now() < deadline, "the watcher did not re-run");
        std::thread::sleep(Duration::from_millis(50));
    }
    let second = std::fs::read_to_string(&out).unwrap();
    assert_ne!(first, second);
    let direct = dir.path().join("direct.svg");
    assert!(fewlines(&["guide", s(&input), "-o", s(&direct)])
        .status
        .success());
    assert_eq!(std::fs::read_to_string(&direct).unwrap(), second);
}

/// How many centre lines of the document run along y ≈ `y` for 100 px.
fn centre_lines_along(text: &str, y: f64) -> usize {
    use kurbo::ParamCurve;
    let doc = roxmltree::Document::parse(text).unwrap();
    let layer = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("layer-centerlines"))
        .unwrap();
    layer
        .descendants()
        .filter_map(|n| n.attribute("d"))
        .filter(|d| {
            let path = kurbo::BezPath::from_svg(d).unwrap();
            let xs: Vec<f64> = path
                .segments()
                .flat_map(|seg| (0..=20).map(move |k| seg.eval(f64::from(k) / 20.0)))
                .filter(|p| (p.y - y).abs() < 3.0)
                .map(|p| p.x)
                .collect();
            let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            hi - lo > 100.0
        })
        .count()
}

#[test]
fn image_takes_guidance_from_any_svg_on_its_pixel_grid() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, guided) = (dir.path().join("plain.svg"), dir.path().join("guided.svg"));
    // T_h between the weak step's salience without guides (about 0.08) and
    // with them (about 0.16).
    let base = [
        "image",
        SOURCE,
        "--keep-details",
        "--ridge-high",
        "0.12",
        "-o",
    ];
    assert!(fewlines(&[&base[..], &[s(&plain)]].concat())
        .status
        .success());
    let run = fewlines(&[&base[..], &[s(&guided), "--guide", FIXTURE]].concat());
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (a, b) = (
        std::fs::read_to_string(&plain).unwrap(),
        std::fs::read_to_string(&guided).unwrap(),
    );
    // The weak step at y = 90 gets its stroke only with the guides (Fig. 8).
    assert_eq!(centre_lines_along(&a, 90.0), 0);
    assert_eq!(centre_lines_along(&b, 90.0), 1);
    assert!(element_text(&b, "fewlines-provenance").contains("guide-radius"));
    // The guides travel in the result's guidance layer, so `guide` on it
    // re-runs with them.
    assert_eq!(
        element_text(&b, "layer-guidance").matches("<path").count(),
        3
    );
    let rerun = dir.path().join("rerun.svg");
    let run = fewlines(&["guide", s(&guided), "-o", s(&rerun)]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let c = std::fs::read_to_string(&rerun).unwrap();
    assert_eq!(centre_lines_along(&c, 90.0), 1);
    let count = |t: &str| element_text(t, "layer-lines").matches("<path").count();
    assert_eq!(count(&b), count(&c));
    // Another pixel grid is refused before anything is written.
    let other = dir.path().join("other.svg");
    let disk = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/images/disk.png");
    let run = fewlines(&["image", disk, "--guide", FIXTURE, "-o", s(&other)]);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("edited-inkscape.svg") && err.contains("pixel grid"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!other.exists());
}

/// `text` as Inkscape 1.2 saves it ("Inkscape SVG"): every start tag's
/// attributes on lines of their own, a `sodipodi:namedview`, and a new
/// `inkscape:version` on the root, as in fixtures/guide/edited-inkscape.svg.
fn resave_like_inkscape(text: &str) -> String {
    let doc = roxmltree::Document::parse(text).unwrap();
    let root = doc.root_element().range();
    let meta = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("fewlines-provenance"))
        .unwrap()
        .range();
    let mut out = text.to_string();
    let body = &text[meta.clone()];
    let spread = body.replacen(
        "<metadata id=\"fewlines-provenance\">",
        "<metadata\n     id=\"fewlines-provenance\">",
        1,
    );
    out.replace_range(
        meta,
        &format!(
            "<sodipodi:namedview id=\"namedview1\" pagecolor=\"#ffffff\" inkscape:zoom=\"2\"/>\n  {spread}"
        ),
    );
    let open_end = text[root.clone()].find('>').unwrap() + root.start;
    out.insert_str(
        open_end,
        "\n   inkscape:version=\"1.2.2 (b0a8486541, 2022-12-01)\"",
    );
    out
}

#[test]
fn style_and_page_come_back_from_a_drawing_inkscape_saved() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("sumi.svg");
    let run = fewlines(&[
        "image",
        SOURCE,
        "-o",
        s(&first),
        "--style",
        "sumi",
        "--page",
        "A5",
    ]);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let made = std::fs::read_to_string(&first).unwrap();
    let resaved = dir.path().join("resaved.svg");
    std::fs::write(&resaved, resave_like_inkscape(&made)).unwrap();
    let again = dir.path().join("again.svg");
    // No --style, no --page: both come from the provenance.
    let run = fewlines(&["guide", s(&resaved), "-o", s(&again)]);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let text = std::fs::read_to_string(&again).unwrap();
    // The same sumi strokes at the same A5 scale as the first drawing, and
    // not the ink ones a default run gives.
    let lines = element_text(&text, "layer-lines");
    assert_eq!(lines, element_text(&made, "layer-lines"));
    assert!(lines.contains("fewlines-grain"), "sumi's paper grain");
    let ink = dir.path().join("ink.svg");
    let run = fewlines(&["guide", s(&resaved), "-o", s(&ink), "--style", "ink"]);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let ink = std::fs::read_to_string(&ink).unwrap();
    assert_ne!(
        element_text(&ink, "layer-lines"),
        lines,
        "--style given wins"
    );
    let meta = element_text(&text, "fewlines-provenance");
    assert!(
        meta.contains("&quot;style&quot;:&quot;sumi&quot;"),
        "{meta}"
    );
    assert!(meta.contains("&quot;page&quot;:&quot;A5&quot;"), "{meta}");
}
