//! A running `fewlines edit` for the editor's tests, and a plain HTTP/1.1
//! client over a TCP socket (every header as the test sets it: the point
//! is to send what a browser would refuse to).
#![allow(dead_code)] // each test file uses a part

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// `fewlines edit` serving one file; killed when dropped.
pub struct Editor {
    /// The process.
    pub child: Child,
    /// The page's URL (the first line of stdout).
    pub url: String,
    /// The port it listens on.
    pub port: u16,
    /// The session's token.
    pub token: String,
}

/// An HTTP answer.
pub struct Answer {
    /// The status code.
    pub status: u16,
    /// Header lines, `name: value`, names in lower case.
    pub headers: Vec<(String, String)>,
    /// The body.
    pub body: Vec<u8>,
}

impl Answer {
    /// The body as text.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    /// The body as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.text()))
    }

    /// The answer to a change: its JSON line and the SVG after it.
    pub fn preview(&self) -> (serde_json::Value, String) {
        let text = self.text();
        let (meta, svg) = text
            .split_once('\n')
            .unwrap_or_else(|| panic!("not a preview: {text}"));
        (
            serde_json::from_str(meta).expect("a JSON line"),
            svg.to_string(),
        )
    }

    /// The value of header `name` (lower case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

impl Editor {
    /// Starts `fewlines edit INPUT --no-open` (and `extra`) and reads its URL.
    pub fn start(input: &Path, extra: &[&str]) -> Editor {
        let mut child = Command::new(super::BIN)
            .arg("edit")
            .arg(input)
            .arg("--no-open")
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start fewlines edit");
        let mut line = String::new();
        let stdout = child.stdout.take().expect("stdout");
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("read the URL");
        let url = line.trim().to_string();
        assert!(url.starts_with("http://127.0.0.1:"), "first line: {url:?}");
        let rest = &url["http://127.0.0.1:".len()..];
        let (port, query) = rest.split_once("/?token=").expect("a token in the URL");
        Editor {
            child,
            port: port.parse().expect("a port"),
            token: query.to_string(),
            url,
        }
    }

    /// `Host` as the page's own.
    pub fn host(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    /// `path` with the token added.
    pub fn with_token(&self, path: &str) -> String {
        let sep = if path.contains('?') { '&' } else { '?' };
        format!("{path}{sep}token={}", self.token)
    }

    /// A GET of `path` (token added) with the page's own Host.
    pub fn get(&self, path: &str) -> Answer {
        request(
            &format!("127.0.0.1:{}", self.port),
            "GET",
            &self.with_token(path),
            &[("Host", &self.host())],
            b"",
        )
    }

    /// A POST of `body` to `path` (token added) with the page's Host and
    /// Origin.
    pub fn post(&self, path: &str, body: &str) -> Answer {
        let origin = format!("http://{}", self.host());
        request(
            &format!("127.0.0.1:{}", self.port),
            "POST",
            &self.with_token(path),
            &[
                ("Host", &self.host()),
                ("Origin", &origin),
                ("Content-Type", "application/json"),
            ],
            body.as_bytes(),
        )
    }
}

impl Drop for Editor {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Sends one request to `addr` and reads the whole answer (the connection
/// is closed after it). A `Content-Length` is added for a body.
pub fn request(
    addr: &str,
    method: &str,
    target: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> Answer {
    let mut head = format!("{method} {target} HTTP/1.1\r\nConnection: close\r\n");
    for (n, v) in headers {
        head.push_str(&format!("{n}: {v}\r\n"));
    }
    if !body.is_empty() || method == "POST" {
        head.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    head.push_str("\r\n");
    let mut s = TcpStream::connect(addr).expect("connect to the editor");
    s.write_all(head.as_bytes()).expect("send");
    s.write_all(body).expect("send the body");
    read_answer(&mut s)
}

/// Reads one HTTP/1.1 answer: the header block, then a body of its
/// `Content-Length`, or chunked, or to the end of the connection.
pub fn read_answer(s: &mut TcpStream) -> Answer {
    let mut raw = Vec::new();
    let mut buf = [0u8; 65536];
    let split = loop {
        if let Some(at) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
            break at;
        }
        let n = s.read(&mut buf).expect("read the answer");
        assert!(n > 0, "the connection closed before the headers");
        raw.extend_from_slice(&buf[..n]);
    };
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.lines();
    let status = lines
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|c| c.parse().ok())
        .expect("a status line");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let find = |name: &str| {
        headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
    };
    let mut rest = raw[split + 4..].to_vec();
    let body = if let Some(len) = find("content-length").and_then(|v| v.parse::<usize>().ok()) {
        while rest.len() < len {
            let n = s.read(&mut buf).expect("read the body");
            assert!(n > 0, "the connection closed inside the body");
            rest.extend_from_slice(&buf[..n]);
        }
        rest.truncate(len);
        rest
    } else if find("transfer-encoding").is_some_and(|v| v.contains("chunked")) {
        while !rest.ends_with(b"0\r\n\r\n") {
            let n = s.read(&mut buf).expect("read the chunks");
            assert!(n > 0, "the connection closed inside the chunks");
            rest.extend_from_slice(&buf[..n]);
        }
        unchunk(&rest)
    } else {
        s.read_to_end(&mut rest).expect("read the body");
        rest
    };
    Answer {
        status,
        headers,
        body,
    }
}

/// The body of a chunked transfer: each chunk's hex length line, then its
/// bytes, until the chunk of length 0.
fn unchunk(mut raw: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let eol = raw
            .windows(2)
            .position(|w| w == b"\r\n")
            .expect("a chunk size line");
        let size_text = String::from_utf8_lossy(&raw[..eol]);
        let size = usize::from_str_radix(size_text.split(';').next().unwrap_or("").trim(), 16)
            .expect("a hex chunk size");
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&raw[eol + 2..eol + 2 + size]);
        raw = &raw[eol + 2 + size + 2..];
    }
}
