//! A minimal W3C WebDriver client over plain HTTP JSON, enough to drive
//! headless Chromium through chromedriver: a session, navigation, scripts
//! and pointer actions. Written here rather than taken from a crate
//! (fantoccini brings tokio and hyper) because the editor's tests need five
//! endpoints and already have an HTTP client (`super::editor::request`).
#![allow(dead_code)] // each test file uses a part

use super::editor::request;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The path of `name` on PATH.
fn on_path(name: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    })
}

/// Chromium and chromedriver, or None (with a message) when either is
/// absent and `FEWLINES_REQUIRE_TOOLS` is unset; CI sets it, so there a
/// missing browser fails the test.
pub fn browser() -> Option<(PathBuf, PathBuf)> {
    let chromium = on_path("chromium").or_else(|| on_path("chromium-browser"));
    let driver = on_path("chromedriver");
    match (chromium, driver) {
        (Some(c), Some(d)) => Some((c, d)),
        _ => {
            assert!(
                std::env::var_os("FEWLINES_REQUIRE_TOOLS").is_none(),
                "chromium and chromedriver are required (FEWLINES_REQUIRE_TOOLS is set): \
                 apt-get install chromium chromium-driver"
            );
            eprintln!("skipping: chromium or chromedriver is not installed");
            None
        }
    }
}

/// A chromedriver process with one headless browser session; both end
/// when dropped.
pub struct Driver {
    child: Child,
    addr: String,
    session: String,
}

impl Driver {
    /// Starts chromedriver on a free port and opens a headless session of
    /// `chromium` with a `width`×`height` window.
    pub fn start(chromium: &PathBuf, driver: &PathBuf, width: u32, height: u32) -> Driver {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let child = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start chromedriver");
        let addr = format!("127.0.0.1:{port}");
        let started = Instant::now();
        while std::net::TcpStream::connect(&addr).is_err() {
            assert!(
                started.elapsed() < Duration::from_secs(20),
                "chromedriver did not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        let mut d = Driver {
            child,
            addr,
            session: String::new(),
        };
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu",
                         "--disable-dev-shm-usage", format!("--window-size={width},{height}")]
            }
        }}});
        let v = d.call("POST", "/session", Some(caps));
        d.session = v["sessionId"].as_str().expect("a session id").to_string();
        d
    }

    /// One WebDriver command; its `value`, or a panic with the error.
    pub fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let body = body.map(|b| b.to_string()).unwrap_or_default();
        let host = self.addr.clone();
        let a = request(
            &self.addr,
            method,
            path,
            &[("Host", &host), ("Content-Type", "application/json")],
            body.as_bytes(),
        );
        let v = a.json();
        assert!(a.status == 200, "{method} {path}: {} {v}", a.status);
        v["value"].clone()
    }

    fn at(&self, path: &str) -> String {
        format!("/session/{}{path}", self.session)
    }

    /// Navigates to `url`.
    pub fn goto(&self, url: &str) {
        self.call("POST", &self.at("/url"), Some(json!({ "url": url })));
    }

    /// Runs `script` (a function body; `arguments` are `args`) in the page.
    pub fn script(&self, script: &str, args: Value) -> Value {
        self.call(
            "POST",
            &self.at("/execute/sync"),
            Some(json!({"script": script, "args": args})),
        )
    }

    /// Runs an asynchronous `script`: it ends by calling the last argument.
    pub fn script_async(&self, script: &str, args: Value) -> Value {
        self.call(
            "POST",
            &self.at("/execute/async"),
            Some(json!({"script": script, "args": args})),
        )
    }

    /// Presses the mouse at the first of `points` (viewport pixels), moves
    /// through the others and releases it at the last.
    pub fn drag(&self, points: &[(f64, f64)]) {
        let mut actions = vec![];
        for (k, (x, y)) in points.iter().enumerate() {
            actions.push(
                json!({"type": "pointerMove", "duration": 0, "origin": "viewport",
                                "x": x.round() as i64, "y": y.round() as i64}),
            );
            if k == 0 {
                actions.push(json!({"type": "pointerDown", "button": 0}));
            }
        }
        actions.push(json!({"type": "pointerUp", "button": 0}));
        let body = json!({"actions": [{"type": "pointer", "id": "mouse",
            "parameters": {"pointerType": "mouse"}, "actions": actions}]});
        self.call("POST", &self.at("/actions"), Some(body));
    }

    /// Waits until `condition` (a script returning a boolean) holds.
    pub fn wait_for(&self, condition: &str, what: &str) {
        let started = Instant::now();
        while self.script(condition, json!([])) != json!(true) {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "timed out waiting for {what}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let host = self.addr.clone();
            let path = format!("/session/{}", self.session);
            let _ = std::panic::catch_unwind(|| {
                request(&self.addr, "DELETE", &path, &[("Host", &host)], b"")
            });
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
