//! How mesh strokes end (issue 12, item 5): styles taper a stroke only at
//! the line's own ends, never where an occlusion or the canvas edge cuts
//! it, and `--enclosure-gap` opens closed chains with the gap of Fig. 9.

mod common;

use fewlines::mesh::{draw_mesh, MeshOptions, PerKind, View};
use fewlines::style::brush::profile_at;
use fewlines::{Drawing, LineKind};
use kurbo::{ParamCurve, ParamCurveDeriv, PathSeg, Point, Shape};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    common::fixture(&format!("meshes/{name}"))
}

/// Whether the styled outline of stroke `k` (ink) is wide at its start
/// (`end` 0) or end (1): a point half a stroke half-width off the centre
/// line, half a pixel in from the end, lies inside the outline.
fn wide_at(d: &Drawing, marks: &[Vec<fewlines::style::Mark>], k: usize, end: usize) -> bool {
    let m = &marks[k][0];
    let outline = fewlines::style::outline(&m.pieces[0], m.width, &m.profile, m.closed, &m.brush);
    let segs: Vec<PathSeg> = m.pieces[0].segments().collect();
    let (seg, t) = if end == 0 {
        (segs[0], 0.0)
    } else {
        (segs[segs.len() - 1], 1.0)
    };
    let tangent = seg.to_cubic().deriv().eval(t).to_vec2();
    let tangent = tangent / tangent.hypot().max(1e-12);
    let inward = if end == 0 { tangent } else { -tangent };
    let hw = 0.5 * m.width * profile_at(&d.strokes[k].profile, t);
    let p: Point = seg.eval(t) + inward * 0.5 + kurbo::Vec2::new(-inward.y, inward.x) * 0.5 * hw;
    outline.winding(p) != 0
}

/// Every visible stroke's ends, styled in ink: (cut ends seen, real ends
/// seen), asserting cut ends are wide and real ends taper.
fn check_ends(d: &Drawing) -> (usize, usize) {
    let style = fewlines::style::preset("ink").unwrap();
    let marks = fewlines::style::resolve(d, &style, 96.0 / 25.4);
    let (mut cut, mut real) = (0, 0);
    for (k, s) in d.strokes.iter().enumerate() {
        if s.closed || !s.visible || marks[k].is_empty() {
            continue;
        }
        let len = fewlines::style::pathops::length(&s.curve);
        for end in 0..2 {
            if s.attributes.cut_ends[end] {
                assert!(
                    wide_at(d, &marks, k, end),
                    "stroke {k} end {end}: a cut tapers"
                );
                cut += 1;
            } else if len > 40.0 {
                assert!(
                    !wide_at(d, &marks, k, end),
                    "stroke {k} end {end}: no taper"
                );
                real += 1;
            }
        }
    }
    (cut, real)
}

#[test]
fn occlusion_cuts_keep_their_width_and_only_real_ends_taper() {
    // The sphere behind the cube: its outline is cut twice by the cube.
    let opts = MeshOptions {
        view: View {
            azimuth: 0.0,
            elevation: 0.0,
            ..View::default()
        },
        features: vec![LineKind::Silhouette],
        ..MeshOptions::default()
    };
    let d = draw_mesh(&fixture("sphere-behind-cube.obj"), &opts)
        .unwrap()
        .drawing;
    let (cut, _) = check_ends(&d);
    assert!(cut >= 2, "{cut} cut ends");
    // The open bowl, its fin and book: boundaries and silhouettes end for
    // real at the rim and at the fans, and are cut where they pass behind.
    let d = draw_mesh(&fixture("open-fan.obj"), &MeshOptions::default())
        .unwrap()
        .drawing;
    let (cut, real) = check_ends(&d);
    assert!(cut >= 2 && real >= 4, "{cut} cut and {real} real ends");
}

/// The silhouette strokes of the UV sphere (one closed chain, all seen)
/// with `gap` and order `m`.
fn sphere_outline(gap: PerKind<bool>, m: usize) -> Vec<fewlines::Stroke> {
    let opts = MeshOptions {
        features: vec![LineKind::Silhouette, LineKind::Boundary],
        enclosure_gap: gap,
        order: PerKind::uniform(m),
        ..MeshOptions::default()
    };
    let d = draw_mesh(&fixture("uvsphere-blender.obj"), &opts)
        .unwrap()
        .drawing;
    d.strokes
        .into_iter()
        .filter(|s| s.kind == LineKind::Silhouette)
        .collect()
}

fn ends_apart(s: &fewlines::Stroke) -> f64 {
    let segs: Vec<PathSeg> = s.curve.segments().collect();
    segs[0].eval(0.0).distance(segs[segs.len() - 1].eval(1.0))
}

#[test]
fn the_enclosure_gap_opens_a_closed_chain_by_the_order_and_per_kind() {
    let off = sphere_outline(PerKind::uniform(false), 4);
    assert_eq!(off.len(), 1);
    assert!(off[0].closed, "without the option a loop stays closed");
    let on = sphere_outline(PerKind::uniform(true), 4);
    assert_eq!(on.len(), 1);
    assert!(!on[0].closed);
    assert_eq!(
        on[0].attributes.cut_ends,
        [false, false],
        "the gap's ends are real"
    );
    // The curve of v0 … v0 leaves out (m − 2)/2 segments at each end:
    // two segments at order 4, one at order 3, none at order 2.
    let g4 = ends_apart(&on[0]);
    let g3 = ends_apart(&sphere_outline(PerKind::uniform(true), 3)[0]);
    let g2 = ends_apart(&sphere_outline(PerKind::uniform(true), 2)[0]);
    assert!(g3 > 5.0 && g4 > 1.5 * g3, "gaps {g4} and {g3} px");
    assert!(g2 < 1e-6, "order 2 gap {g2} px");
    // Per kind: on for boundaries only leaves the silhouette closed.
    let mut boundary_only = PerKind::uniform(false);
    boundary_only.kinds.insert(LineKind::Boundary, true);
    assert!(sphere_outline(boundary_only, 4)[0].closed);
    // Fitted per run, a loop seen whole opens the same way.
    let opts = MeshOptions {
        features: vec![LineKind::Silhouette],
        enclosure_gap: PerKind::uniform(true),
        order: PerKind::uniform(4),
        fit: fewlines::mesh::FitMode::Run,
        ..MeshOptions::default()
    };
    let d = draw_mesh(&fixture("uvsphere-blender.obj"), &opts)
        .unwrap()
        .drawing;
    assert_eq!(d.strokes.len(), 1);
    assert!(!d.strokes[0].closed && ends_apart(&d.strokes[0]) > 5.0);
}

#[test]
fn a_style_file_asks_for_the_gap_per_kind_and_the_command_line_wins() {
    let dir = tempfile::tempdir().unwrap();
    let style = dir.path().join("gap.toml");
    std::fs::write(&style, "[kinds.silhouette]\nenclosure_gap = true\n").unwrap();
    let input = fixture("uvsphere-blender.obj");
    let closed = |extra: &[&str]| {
        let out = dir.path().join("s.svg");
        let mut args = vec![
            "mesh",
            common::s(&input),
            "-o",
            common::s(&out),
            "--features",
            "silhouette",
            "--order",
            "4",
            "--style",
            common::s(&style),
        ];
        args.extend_from_slice(extra);
        let run = common::fewlines(&args);
        assert!(run.status.success(), "{}", common::stderr(&run));
        let svg = std::fs::read_to_string(&out).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let d = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("silhouette-0001-c"))
            .and_then(|n| n.attribute("d"))
            .expect("one silhouette centre line")
            .to_string();
        d.trim_end().ends_with(['Z', 'z'])
    };
    assert!(!closed(&[]), "the style's enclosure gap opens the loop");
    assert!(closed(&["--enclosure-gap", "silhouette=off"]));
    let bad = common::fewlines(&[
        "mesh",
        common::s(&input),
        "-o",
        "x.svg",
        "--enclosure-gap",
        "maybe",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        common::stderr(&bad).contains("use on or off"),
        "{}",
        common::stderr(&bad)
    );
}
