//! `--source embed|link|none` and what the provenance records of the input:
//! an embedded source is a data URL, a linked one a relative path that
//! `fewlines guide` follows, none leaves the layer empty (and `guide` asks
//! for `--source`); the metadata names the input by its file name only.

mod common;

use common::{fewlines, fixture, s};

fn source_href(svg: &str) -> Option<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let image = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("source-image"))?;
    image
        .attribute(("http://www.w3.org/1999/xlink", "href"))
        .map(str::to_string)
}

fn provenance_source(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let meta = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("fewlines-provenance"))
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(meta.text().unwrap()).unwrap();
    v["source"].as_str().unwrap().to_string()
}

#[test]
fn each_source_mode_writes_what_it_says_and_guide_follows_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let photos = dir.path().join("my photos");
    let drawings = dir.path().join("drawings");
    std::fs::create_dir_all(&photos).unwrap();
    std::fs::create_dir_all(&drawings).unwrap();
    let input = photos.join("disk 1.png");
    std::fs::copy(fixture("images/disk.png"), &input).unwrap();
    let mut sizes = Vec::new();
    for mode in ["embed", "link", "none"] {
        let out = drawings.join(format!("{mode}.svg"));
        let r = fewlines(&["image", s(&input), "-o", s(&out), "--source", mode]);
        assert!(
            r.status.success(),
            "{mode}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let svg = std::fs::read_to_string(&out).unwrap();
        let href = source_href(&svg);
        match mode {
            "embed" => assert!(href.unwrap().starts_with("data:image/png;base64,")),
            "link" => assert_eq!(href.as_deref(), Some("../my%20photos/disk%201.png")),
            _ => assert_eq!(href, None),
        }
        // The file name only: no folder of the maker's machine.
        assert_eq!(provenance_source(&svg), "disk 1.png", "{mode}");
        assert!(
            !svg.contains(s(dir.path())),
            "{mode}: the SVG names the temp folder"
        );
        sizes.push(svg.len());
    }
    assert!(sizes[1] < sizes[0] && sizes[2] < sizes[0], "{sizes:?}");

    // guide re-runs a linked drawing from the file it links...
    let linked = drawings.join("link.svg");
    let r = fewlines(&["guide", s(&linked), "-o", s(&drawings.join("again.svg"))]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    // ...and asks for --source when there is none, in one line, exit 2.
    let r = fewlines(&[
        "guide",
        s(&drawings.join("none.svg")),
        "-o",
        s(&drawings.join("x.svg")),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("none.svg") && err.contains("--source"),
        "{err}"
    );
    assert!(!drawings.join("x.svg").exists());
}

#[test]
fn a_mesh_cannot_link_its_source_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.svg");
    let mesh = fixture("meshes/cube-blender.obj");
    let r = fewlines(&["mesh", s(&mesh), "-o", s(&out), "--source", "link"]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("cube-blender.obj") && err.contains("--source"),
        "{err}"
    );
    assert!(!out.exists());
    let r = fewlines(&["mesh", s(&mesh), "-o", s(&out), "--source", "none"]);
    assert!(r.status.success());
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(source_href(&svg), None);
    assert_eq!(provenance_source(&svg), "cube-blender.obj");
}
