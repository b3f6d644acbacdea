//! Bad input and safety for `fewlines guide` (issue 5): one clear line, exit
//! code 2 and nothing written for broken input; a warning for missing or
//! odd guidance; and nothing outside the SVG is ever read. "Not read" is
//! shown two ways: a file whose text would appear in the output or the
//! errors, and a FIFO, on which any open() for reading would block the run
//! until the test gives up on it.

mod common;

use common::{s, stderr, BIN, GUIDE_FIXTURE as FIXTURE, GUIDE_SOURCE as SOURCE};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const MARKER: &str = "FEWLINES-SECRET-7f3a";

/// Runs fewlines in `dir` (so that relative links resolve to the test's
/// files whichever base a reader used), failing the test if it has not
/// finished after 60 s (it would be stuck opening a FIFO).
fn fewlines_in(dir: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("fewlines {args:?} hung: it opened a file it must not read");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

struct Setup {
    dir: tempfile::TempDir,
    /// A file holding [`MARKER`].
    secret: PathBuf,
    /// A FIFO with no writer, if `mkfifo` exists.
    fifo: Option<PathBuf>,
}

fn setup() -> Setup {
    let dir = tempfile::tempdir().unwrap();
    let secret = dir.path().join("secret.txt");
    std::fs::write(&secret, MARKER).unwrap();
    let fifo = dir.path().join("pipe.png");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    Setup {
        dir,
        secret,
        fifo: made.then_some(fifo),
    }
}

fn fixture() -> String {
    std::fs::read_to_string(FIXTURE).unwrap()
}

/// The fixture with `extra` added to the user's layer "notes".
fn with_notes(extra: &str) -> String {
    let text = fixture();
    let at = text.find("id=\"layer-notes\"").unwrap();
    let close = at + text[at..].find('>').unwrap() + 1;
    format!("{}{extra}{}", &text[..close], &text[close..])
}

/// The fixture with `extra` added to the guidance layer.
fn with_guides(extra: &str) -> String {
    let text = fixture();
    let at = text.find("inkscape:label=\"guidance\"").unwrap();
    let close = at + text[at..].find('>').unwrap() + 1;
    format!("{}{extra}{}", &text[..close], &text[close..])
}

/// Writes `text` as `name` in the setup's directory and runs `guide` on it
/// with `args`; returns the output path and the run.
fn guide(st: &Setup, name: &str, text: &str, args: &[&str]) -> (PathBuf, Output) {
    let input = st.dir.path().join(name);
    std::fs::write(&input, text).unwrap();
    let out = st.dir.path().join(format!("{name}.out.svg"));
    let run = fewlines_in(
        st.dir.path(),
        &[&["guide", s(&input), "-o", s(&out)], args].concat(),
    );
    (out, run)
}

/// Exit code 2, one line naming `name`, no output file.
fn refused(out: &Path, run: &Output, name: &str, cause: &str) {
    let err = stderr(run);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains(name) && err.contains(cause), "{err}");
    assert!(!out.exists(), "nothing may be written");
}

#[test]
fn external_entities_are_never_read() {
    let st = setup();
    let mut targets = vec![st.secret.clone()];
    targets.extend(st.fifo.clone());
    for target in targets {
        let text = fixture().replacen(
            "<svg",
            &format!(
                "<!DOCTYPE svg [<!ENTITY leak SYSTEM \"file://{}\">]>\n<svg",
                target.display()
            ),
            1,
        );
        let text = text.replace("</svg>", "<text id=\"t\">&leak;</text></svg>");
        let (out, run) = guide(&st, "entity.svg", &text, &[]);
        refused(&out, &run, "entity.svg", "entities");
        assert!(!stderr(&run).contains(MARKER));
        // `image --guide` reads the SVG the same way.
        let svg = st.dir.path().join("entity.svg");
        let png = st.dir.path().join("entity-image.svg");
        let run = fewlines_in(
            st.dir.path(),
            &["image", SOURCE, "--guide", s(&svg), "-o", s(&png)],
        );
        refused(&png, &run, "entity.svg", "entities");
    }
    // An internal entity is not expanded either (billion laughs and friends).
    let lol = fixture().replacen(
        "<svg",
        "<!DOCTYPE svg [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;\">]>\n<svg",
        1,
    );
    let (out, run) = guide(&st, "lol.svg", &lol, &[]);
    refused(&out, &run, "lol.svg", "entities");
}

#[test]
fn images_and_files_outside_the_svg_are_never_opened() {
    let st = setup();
    let mut hrefs = vec![
        format!("file://{}", st.secret.display()),
        st.secret.display().to_string(),
        "secret.txt".to_string(),
    ];
    if let Some(fifo) = &st.fifo {
        hrefs.push(format!("file://{}", fifo.display()));
        hrefs.push(fifo.display().to_string());
        hrefs.push("pipe.png".to_string());
    }
    let images: String = hrefs
        .iter()
        .enumerate()
        .map(|(k, h)| {
            format!(
                "<image id=\"outside-{k}\" x=\"0\" y=\"0\" width=\"50\" height=\"50\" xlink:href=\"{h}\" href=\"{h}\"/>"
            )
        })
        .collect();
    // In a visible user layer, and inside the guidance layer itself, as
    // <image>, <use> and a CSS url().
    let text = with_notes(&images).replace(
        "id=\"guide-gap\" />",
        &format!(
            "id=\"guide-gap\" />{images}<use xlink:href=\"secret.txt#x\"/><rect x=\"1\" y=\"1\" width=\"3\" height=\"3\" style=\"fill:url(secret.txt#g)\"/>"
        ),
    );
    let (out, run) = guide(&st, "images.svg", &text, &[]);
    assert!(run.status.success(), "{}", stderr(&run));
    let result = std::fs::read_to_string(&out).unwrap();
    assert!(!result.contains(MARKER) && !stderr(&run).contains(MARKER));
    for k in 0..hrefs.len() {
        assert!(
            result.contains(&format!("id=\"outside-{k}\"")),
            "kept as it was"
        );
    }
    // The embedded source itself can't point outside: a file: URL there is
    // "no embedded source", not a read.
    let redirected = fixture().replacen(
        "xlink:href=\"data:image/png;base64,",
        &format!("xlink:href=\"file://{}\" data-old=\"", st.secret.display()),
        1,
    );
    let (out, run) = guide(&st, "redirected.svg", &redirected, &[]);
    refused(&out, &run, "redirected.svg", "no source image");
    assert!(!stderr(&run).contains(MARKER));
    // A relative link (what `--source link` writes) is followed, but only
    // to a regular file, which must decode as an image; nothing of it is
    // echoed.
    let mut links = vec![("secret.txt", "not an image")];
    if st.fifo.is_some() {
        links.push(("pipe.png", "not a readable regular file"));
    }
    for (href, cause) in links {
        let linked = fixture().replacen(
            "xlink:href=\"data:image/png;base64,",
            &format!("xlink:href=\"{href}\" data-old=\""),
            1,
        );
        let (out, run) = guide(&st, "linked.svg", &linked, &[]);
        refused(&out, &run, "linked.svg", cause);
        assert!(!stderr(&run).contains(MARKER));
    }
}

#[test]
fn broken_input_is_one_line_exit_2_and_nothing_written() {
    let st = setup();
    let text = fixture();
    let (out, run) = guide(&st, "cut.svg", &text[..text.len() / 2], &[]);
    refused(&out, &run, "cut.svg", "malformed SVG");

    let start = text.find("<metadata").unwrap();
    let end = text.find("</metadata>").unwrap() + "</metadata>".len();
    let foreign = format!("{}{}", &text[..start], &text[end..]);
    let (out, run) = guide(&st, "foreign.svg", &foreign, &[]);
    refused(&out, &run, "foreign.svg", "--source");
    // With --source it runs, and the result carries provenance from then on.
    let (out, run) = guide(&st, "foreign.svg", &foreign, &["--source", SOURCE]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .contains("id=\"fewlines-provenance\""));

    let disk = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/images/disk.png");
    let (out, run) = guide(&st, "other-size.svg", &text, &["--source", disk]);
    refused(&out, &run, "other-size.svg", "pixel grid");
    let missing = st.dir.path().join("missing.png");
    let (out, run) = guide(&st, "missing.svg", &text, &["--source", s(&missing)]);
    refused(&out, &run, "missing.png", "no such file");

    let img = text.find("<image").unwrap();
    let img_end = img + text[img..].find("/>").unwrap() + 2;
    let sourceless = format!("{}{}", &text[..img], &text[img_end..]);
    let (out, run) = guide(&st, "sourceless.svg", &sourceless, &[]);
    refused(&out, &run, "sourceless.svg", "no source image");

    let mesh = text.replacen(
        "input_kind&quot;:&quot;image",
        "input_kind&quot;:&quot;mesh",
        1,
    );
    let (out, run) = guide(&st, "mesh.svg", &mesh, &[]);
    refused(&out, &run, "mesh.svg", "image drawings only");

    let bad_json = text.replacen("{&quot;generator", "{generator", 1);
    let (out, run) = guide(&st, "json.svg", &bad_json, &[]);
    refused(&out, &run, "json.svg", "not valid JSON");

    let garbage = st.dir.path().join("garbage.svg");
    std::fs::write(&garbage, [0xff, 0xfe, 0x00, 0x01]).unwrap();
    let out = st.dir.path().join("garbage.out.svg");
    let run = fewlines_in(st.dir.path(), &["guide", s(&garbage), "-o", s(&out)]);
    refused(&out, &run, "garbage.svg", "UTF-8");
}

#[test]
fn missing_empty_or_odd_guidance_warns_and_reruns() {
    let st = setup();
    let text = fixture();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let layer = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("layer-guidance"))
        .unwrap()
        .range();
    let without_layer = format!("{}{}", &text[..layer.start], &text[layer.end..]);
    let (out, run) = guide(&st, "nolayer.svg", &without_layer, &[]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stderr(&run).contains("warning") && stderr(&run).contains("no layer"));
    // A guidance layer is added for next time.
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .contains("inkscape:label=\"guidance\""));

    let empty = format!(
        "{}<g id=\"layer-guidance\" inkscape:groupmode=\"layer\" inkscape:label=\"guidance\"/>{}",
        &text[..layer.start],
        &text[layer.end..]
    );
    let (_, run) = guide(&st, "empty.svg", &empty, &[]);
    assert!(run.status.success());
    assert!(stderr(&run).contains("empty"), "{}", stderr(&run));

    // NaN and infinite coordinates, and a million points: skipped and
    // simplified with warnings, not fatal.
    let mut d = String::from("M 2,30");
    for k in 0..1_000_000 {
        let t = f64::from(k) / 1e6;
        d.push_str(&format!(
            " L {:.4},{:.4}",
            2.0 + 180.0 * t,
            30.0 + (t * 4000.0).sin()
        ));
    }
    let odd = with_guides(&format!(
        "<path style=\"fill:none;stroke:#000\" d=\"M 10,10 L NaN,20 L 30,30\"/>\
         <polyline style=\"fill:none;stroke:#000\" points=\"1,1 1e39,2 3,3\"/>\
         <path style=\"fill:none;stroke:#000\" d=\"{d}\"/>"
    ));
    let (out, run) = guide(&st, "odd.svg", &odd, &[]);
    let err = stderr(&run);
    assert!(run.status.success(), "{err}");
    assert!(err.contains("NaN") && err.contains("simplified"), "{err}");
    assert!(out.exists());
}
