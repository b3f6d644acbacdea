//! `fewlines edit` over plain HTTP: the security model (token, Host,
//! Origin, loopback only, body limit), busy ports and bad input, Ctrl-C,
//! and exports byte-identical to the command line's.

mod common;

use common::editor::{request, Editor};
use common::{fewlines, fixture, s, stderr};
use std::process::Command;

#[test]
fn requests_without_the_right_token_are_refused() {
    let e = Editor::start(&fixture("images/disk.png"), &[]);
    let host = e.host();
    let addr = format!("127.0.0.1:{}", e.port);
    for target in [
        "/",
        "/app.js",
        "/api/state",
        "/api/export?format=svg",
        "/nope",
    ] {
        let a = request(&addr, "GET", target, &[("Host", &host)], b"");
        assert_eq!(a.status, 403, "{target}: {}", a.text());
        let wrong = format!(
            "{target}{}token=0000",
            if target.contains('?') { "&" } else { "?" }
        );
        assert_eq!(
            request(&addr, "GET", &wrong, &[("Host", &host)], b"").status,
            403
        );
    }
    let a = e.get("/");
    assert_eq!(a.status, 200);
    assert!(a.text().contains(&format!("app.js?token={}", e.token)));
    assert!(a
        .header("content-security-policy")
        .is_some_and(|v| v.contains("default-src 'self'")));
}

#[test]
fn foreign_hosts_and_origins_are_refused() {
    let e = Editor::start(&fixture("images/disk.png"), &[]);
    let addr = format!("127.0.0.1:{}", e.port);
    let target = e.with_token("/api/state");
    let own = e.host();
    // DNS rebinding: a name that resolves here, but is not ours.
    for host in [
        "evil.example",
        &format!("evil.example:{}", e.port),
        "127.0.0.1:1",
    ] {
        let a = request(&addr, "GET", &target, &[("Host", host)], b"");
        assert_eq!(a.status, 403, "Host {host}");
    }
    assert_eq!(
        request(&addr, "GET", &target, &[], b"").status,
        403,
        "no Host"
    );
    let body = r#"{"options":{},"output":{}}"#.as_bytes();
    let change = e.with_token("/api/change");
    for origin in [
        "http://evil.example",
        "null",
        &format!("http://localhost.evil:{}", e.port),
    ] {
        let a = request(
            &addr,
            "POST",
            &change,
            &[("Host", &own), ("Origin", origin)],
            body,
        );
        assert_eq!(a.status, 403, "Origin {origin}");
    }
    let origin = format!("http://localhost:{}", e.port);
    let host = format!("localhost:{}", e.port);
    let a = request(
        &addr,
        "POST",
        &change,
        &[("Host", &host), ("Origin", &origin)],
        body,
    );
    assert_eq!(a.status, 200, "{}", a.text());
}

#[test]
fn the_server_listens_on_loopback_only() {
    let e = Editor::start(&fixture("images/disk.png"), &[]);
    assert_eq!(e.get("/api/state").status, 200);
    // Another loopback address (Linux routes all of 127/8 to lo).
    if cfg!(target_os = "linux") {
        assert!(std::net::TcpStream::connect(("127.0.0.2", e.port)).is_err());
    }
    // This machine's address on its network, where it has one.
    let probe = std::net::UdpSocket::bind("0.0.0.0:0").and_then(|u| {
        u.connect("192.0.2.1:9")?;
        u.local_addr()
    });
    match probe {
        Ok(a) if !a.ip().is_loopback() && !a.ip().is_unspecified() => {
            let r = std::net::TcpStream::connect_timeout(
                &(a.ip(), e.port).into(),
                std::time::Duration::from_secs(2),
            );
            assert!(r.is_err(), "reachable on {}", a.ip());
        }
        _ => eprintln!("skipped: no non-loopback address on this machine"),
    }
}

#[test]
fn oversized_or_bad_bodies_are_refused() {
    let e = Editor::start(&fixture("images/disk.png"), &[]);
    let big = format!(
        r#"{{"options":{{}},"output":{{}},"pad":"{}"}}"#,
        "x".repeat(5 << 20)
    );
    let a = e.post("/api/change", &big);
    assert_eq!(a.status, 413);
    let a = e.post(
        "/api/change",
        r#"{"options":{"detail":[0.9,0.1]},"output":{}}"#,
    );
    assert_eq!(a.status, 400);
    assert!(a.text().contains("--detail"), "{}", a.text());
    assert_eq!(e.get("/api/export?format=tiff").status, 400);
    let a = request(
        &format!("127.0.0.1:{}", e.port),
        "DELETE",
        &e.with_token("/api/state"),
        &[("Host", &e.host())],
        b"",
    );
    assert_eq!(a.status, 405);
    // Still serving after all that.
    assert_eq!(e.get("/api/state").status, 200);
}

#[test]
fn a_busy_port_and_a_bad_file_give_one_line_and_exit_2() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let disk = fixture("images/disk.png");
    let o = fewlines(&["edit", s(&disk), "--no-open", "--port", &port]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("fewlines: 127.0.0.1:") && err.contains("cannot listen"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
    let o = fewlines(&["edit", "no-such-photo.png", "--no-open"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no-such-photo.png"), "{err}");
}

#[test]
fn ctrl_c_stops_the_editor_cleanly() {
    let mut e = Editor::start(&fixture("images/disk.png"), &[]);
    assert_eq!(e.get("/api/state").status, 200);
    let sent = Command::new("kill")
        .args(["-INT", &e.child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let status = e.child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    assert!(std::net::TcpStream::connect(("127.0.0.1", e.port)).is_err());
}

/// Runs the CLI in `dir` and returns the bytes of `out` there.
fn cli_bytes(dir: &std::path::Path, args: &[&str], out: &str) -> Vec<u8> {
    let o = Command::new(common::BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    std::fs::read(dir.join(out)).unwrap()
}

#[test]
fn image_exports_are_the_command_lines_bytes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture("images/disk.png"), dir.path().join("disk.png")).unwrap();
    let e = Editor::start(&dir.path().join("disk.png"), &[]);
    let change = r#"{"options":{"ridge-high":0.2,"detail":[0.3,0.7]},"output":{"style":"sumi","page":"A5"}}"#;
    let a = e.post("/api/change", change);
    assert_eq!(a.status, 200, "{}", a.text());
    let command = a.preview().0["command"].as_str().unwrap().to_string();
    assert_eq!(
        command,
        "fewlines image disk.png -o disk.svg --detail 0.3,0.7 --ridge-high 0.2 --page A5 --style sumi"
    );
    let args: Vec<&str> = command.split(' ').skip(1).collect();
    for (format, out) in [
        ("svg", "disk.svg"),
        ("pdf", "disk.pdf"),
        ("png", "disk.png.png"),
    ] {
        let a = e.get(&format!("/api/export?format={format}"));
        assert_eq!(a.status, 200);
        assert!(a
            .header("content-disposition")
            .is_some_and(|d| d.contains("attachment")));
        let mut line = args.clone();
        line[3] = out;
        assert!(
            a.body == cli_bytes(dir.path(), &line, out),
            "{format} differs from the CLI's"
        );
    }
}

#[test]
fn guided_exports_are_what_image_guide_writes_from_them() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture("images/disk.png"), dir.path().join("disk.png")).unwrap();
    let e = Editor::start(&dir.path().join("disk.png"), &[]);
    let change = r#"{"options":{},"output":{},"guides":[[[10.3,20.1],[30.77,25.5],[50,60],[50.2,60.1]],[[5,5]]]}"#;
    let a = e.post("/api/change", change);
    assert_eq!(a.status, 200, "{}", a.text());
    let (v, svg) = a.preview();
    assert!(svg.starts_with("<?xml"), "{svg}");
    assert_eq!(
        v["guides"].as_array().unwrap().len(),
        1,
        "a one-point guide is dropped"
    );
    assert!(
        v["runs"]["fields"].as_u64() == Some(2),
        "guidance re-ran the fields"
    );
    let command = v["command"].as_str().unwrap();
    assert_eq!(
        command,
        "fewlines image disk.png --guide disk.svg -o disk-redrawn.svg"
    );
    let svg = e.get("/api/export?format=svg").body;
    std::fs::write(dir.path().join("disk.svg"), &svg).unwrap();
    let args: Vec<&str> = command.split(' ').skip(1).collect();
    assert!(svg == cli_bytes(dir.path(), &args, "disk-redrawn.svg"));
    // And the editor reopens its own export with the same guides.
    let again = Editor::start(&dir.path().join("disk.svg"), &[]);
    let state = again.get("/api/state").json();
    assert_eq!(state["guides"], v["guides"]);
    assert_eq!(state["output"]["style"], "ink");
}

#[test]
fn a_drawing_reopens_with_its_stored_options_and_guides() {
    let e = Editor::start(std::path::Path::new(common::GUIDE_FIXTURE), &[]);
    let state = e.get("/api/state").json();
    assert_eq!(state["kind"], "image");
    assert!(
        !state["guides"].as_array().unwrap().is_empty(),
        "guides restored"
    );
    let a = e.post(
        "/api/change",
        &serde_json::json!({"options": state["options"], "output": state["output"]}).to_string(),
    );
    let v = a.preview().0;
    assert!(v["command"]
        .as_str()
        .unwrap()
        .starts_with("fewlines guide edited-inkscape-edited.svg"));
    assert!(v["paths"].as_u64().unwrap() > 0);
}

#[test]
fn mesh_exports_are_the_command_lines_bytes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        fixture("meshes/cube-blender.obj"),
        dir.path().join("cube.obj"),
    )
    .unwrap();
    let e = Editor::start(&dir.path().join("cube.obj"), &[]);
    let state = e.get("/api/state").json();
    assert_eq!(state["kind"], "mesh");
    let mut options = state["options"].clone();
    options["view"] = serde_json::json!([-40.5, 25.0]);
    options["fov"] = serde_json::json!(40.0);
    options["hidden"] = serde_json::json!(true);
    let change = serde_json::json!({"options": options, "output": {"style": "technical"}});
    let a = e.post("/api/change", &change.to_string());
    assert_eq!(a.status, 200, "{}", a.text());
    let command = a.preview().0["command"].as_str().unwrap().to_string();
    assert_eq!(
        command,
        "fewlines mesh cube.obj -o cube.svg --fov 40 --hidden --view -40.5,25 --style technical"
    );
    let args: Vec<&str> = command.split(' ').skip(1).collect();
    for (format, out) in [("svg", "cube.svg"), ("pdf", "cube.pdf")] {
        let a = e.get(&format!("/api/export?format={format}"));
        let mut line = args.clone();
        line[3] = out;
        assert!(
            a.body == cli_bytes(dir.path(), &line, out),
            "{format} differs"
        );
    }
    assert_eq!(
        e.get("/api/source").header("content-type"),
        Some("image/png")
    );
}
