//! `fewlines edit` in a real browser: headless Chromium driven through
//! chromedriver (tests/common/webdriver.rs). A slider changes the path
//! count, a guide drawn with pointer events changes the strokes near it,
//! the polyline, eraser and undo do what they say, the SVG export is the
//! command line's bytes, and dragging orbits a mesh.
//! Skipped without chromium and chromedriver, unless FEWLINES_REQUIRE_TOOLS.

mod common;

use base64::Engine;
use common::editor::Editor;
use common::webdriver::{browser, Driver};
use common::{fixture, stderr};
use serde_json::{json, Value};

/// True once the page has had `n` answers and waits for none.
fn settled(n: u64) -> String {
    format!(
        "const s = document.getElementById('status'); \
         return s.dataset.busy === '0' && Number(s.dataset.changes) >= {n};"
    )
}

fn changes(d: &Driver) -> u64 {
    d.script(
        "return Number(document.getElementById('status').dataset.changes);",
        json!([]),
    )
    .as_u64()
    .unwrap()
}

fn path_count(d: &Driver) -> u64 {
    d.script(
        "return document.querySelectorAll('#drawing [id=\"layer-lines\"] path').length;",
        json!([]),
    )
    .as_u64()
    .unwrap()
}

/// The `d` of every drawn path whose box comes within `reach` canvas pixels
/// of the box `[x0, y0, x1, y1]`.
fn paths_near(d: &Driver, area: [f64; 4], reach: f64) -> Vec<String> {
    let v = d.script(
        "const [a, reach] = arguments; const out = []; \
         for (const p of document.querySelectorAll('#drawing [id=\"layer-lines\"] path')) { \
           const b = p.getBBox(); \
           if (b.x <= a[2] + reach && b.x + b.width >= a[0] - reach && \
               b.y <= a[3] + reach && b.y + b.height >= a[1] - reach) out.push(p.getAttribute('d')); } \
         return out;",
        json!([area, reach]),
    );
    serde_json::from_value(v).unwrap()
}

#[test]
fn sliders_guides_and_export_work_in_the_browser() {
    let Some((chromium, driver)) = browser() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture("images/camera.png"), dir.path().join("camera.png")).unwrap();
    let editor = Editor::start(&dir.path().join("camera.png"), &[]);
    let d = Driver::start(&chromium, &driver, 1200, 900);
    d.goto(&editor.url);
    d.wait_for(&settled(1), "the first drawing");
    let before = path_count(&d);
    assert!(before > 10, "{before} paths");

    // Move the T_h slider: fewer, stronger lines.
    d.script(
        "const s = document.querySelector('.control[data-key=\"ridge-high\"] input[type=range]'); \
         s.value = 0.3; s.dispatchEvent(new Event('input', {bubbles: true}));",
        json!([]),
    );
    d.wait_for(&settled(2), "the redraw after T_h");
    let sparse = path_count(&d);
    assert!(
        sparse < before,
        "T_h 0.3 gave {sparse} paths, 0.1 gave {before}"
    );

    // Draw a guide with the pen: pointer events over the canvas.
    let rect: Vec<f64> = serde_json::from_value(d.script(
        "const r = document.getElementById('overlay').getBoundingClientRect(); \
         return [r.left, r.top, r.width / 512, r.height / 512];",
        json!([]),
    ))
    .unwrap();
    let guide: Vec<(f64, f64)> = (0..=20)
        .map(|k| (120.0 + 12.0 * k as f64, 180.0 + 8.0 * k as f64))
        .collect();
    let area = [120.0, 180.0, 360.0, 340.0];
    let near_before = paths_near(&d, area, 10.0);
    let n = changes(&d);
    let screen: Vec<(f64, f64)> = guide
        .iter()
        .map(|(x, y)| (rect[0] + x * rect[2], rect[1] + y * rect[3]))
        .collect();
    d.drag(&screen);
    d.wait_for(&settled(n + 1), "the redraw after the guide");
    let guides = d.script("return window.fewlines.guides;", json!([]));
    assert_eq!(guides.as_array().map(Vec::len), Some(1), "{guides}");
    let near_after = paths_near(&d, area, 10.0);
    assert_ne!(
        near_before, near_after,
        "the strokes near the guide did not change"
    );

    // A polyline placed by clicks and ended with Enter, the eraser drawn
    // over the pen's guide, and undo.
    let to_screen = |x: f64, y: f64| (rect[0] + x * rect[2], rect[1] + y * rect[3]);
    let guide_count = |d: &Driver| {
        d.script("return window.fewlines.guides.length;", json!([]))
            .as_u64()
            .unwrap()
    };
    d.script(
        "document.getElementById('tool-polyline').click();",
        json!([]),
    );
    for (x, y) in [(100.0, 420.0), (250.0, 450.0), (400.0, 430.0)] {
        d.drag(&[to_screen(x, y)]);
    }
    let n = changes(&d);
    d.script(
        "document.dispatchEvent(new KeyboardEvent('keydown', {key: 'Enter'}));",
        json!([]),
    );
    d.wait_for(&settled(n + 1), "the redraw after the polyline");
    assert_eq!(guide_count(&d), 2);
    let polyline = d.script("return window.fewlines.guides[1];", json!([]));
    d.script("document.getElementById('tool-eraser').click();", json!([]));
    let n = changes(&d);
    d.drag(&screen[8..12]);
    d.wait_for(&settled(n + 1), "the redraw after erasing");
    assert_eq!(
        guide_count(&d),
        1,
        "the eraser removes the guide it touches"
    );
    assert_eq!(
        d.script("return window.fewlines.guides[0];", json!([])),
        polyline
    );
    let n = changes(&d);
    d.script("document.getElementById('undo').click();", json!([]));
    d.wait_for(&settled(n + 1), "the redraw after undo");
    assert_eq!(guide_count(&d), 2, "undo brings the erased guide back");

    // Export the SVG as the page's link does, and run the copied command.
    let command = d
        .script(
            "return document.getElementById('command').value;",
            json!([]),
        )
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        command.starts_with("fewlines image camera.png --guide camera.svg -o camera-redrawn.svg")
    );
    let b64 = d.script_async(
        "const done = arguments[arguments.length - 1]; \
         fetch(document.getElementById('export-svg').href).then(r => r.arrayBuffer()).then(b => { \
           const u = new Uint8Array(b); let s = ''; \
           for (let i = 0; i < u.length; i += 0x8000) s += String.fromCharCode.apply(null, u.subarray(i, i + 0x8000)); \
           done(btoa(s)); });",
        json!([]),
    );
    let exported = base64::engine::general_purpose::STANDARD
        .decode(b64.as_str().unwrap())
        .unwrap();
    assert_eq!(
        d.script(
            "return document.getElementById('export-svg').download;",
            json!([])
        ),
        Value::from("camera.svg")
    );
    std::fs::write(dir.path().join("camera.svg"), &exported).unwrap();
    let args: Vec<&str> = command.split(' ').skip(1).collect();
    let o = std::process::Command::new(common::BIN)
        .current_dir(dir.path())
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let cli = std::fs::read(dir.path().join("camera-redrawn.svg")).unwrap();
    assert!(
        exported == cli,
        "the editor's SVG differs from `{command}`'s"
    );
}

#[test]
fn dragging_orbits_a_mesh() {
    let Some((chromium, driver)) = browser() else {
        return;
    };
    let editor = Editor::start(&fixture("meshes/cube-blender.obj"), &[]);
    let d = Driver::start(&chromium, &driver, 1000, 800);
    d.goto(&editor.url);
    d.wait_for(&settled(1), "the first drawing");
    let first = d.script(
        "return document.getElementById('drawing').innerHTML;",
        json!([]),
    );
    let rect: Vec<f64> = serde_json::from_value(d.script(
        "const r = document.getElementById('overlay').getBoundingClientRect(); \
         return [r.left + r.width / 2, r.top + r.height / 2];",
        json!([]),
    ))
    .unwrap();
    let n = changes(&d);
    d.drag(&[
        (rect[0], rect[1]),
        (rect[0] + 60.0, rect[1] + 10.0),
        (rect[0] + 120.0, rect[1] + 20.0),
    ]);
    d.wait_for(&settled(n + 1), "the redraw after orbiting");
    let view = d.script("return window.fewlines.options.view;", json!([]));
    assert_ne!(view, json!([30.0, 20.0]), "the view did not move");
    let after = d.script(
        "return document.getElementById('drawing').innerHTML;",
        json!([]),
    );
    assert_ne!(first, after, "the drawing did not change");
}
