//! The editor's HTTP server: `tiny_http` on 127.0.0.1 only, one request at
//! a time on one thread (one user, one pipeline: no locks), every request
//! checked by the [`Guard`] first. Routes:
//!
//! | route | answer |
//! |---|---|
//! | `GET /` , `/app.js`, `/style.css` | the page, embedded in the binary |
//! | `GET /api/state` | the session's kind, controls, options, guides |
//! | `POST /api/change` | apply options/guides; a JSON line, then the preview SVG |
//! | `GET /api/source` | the photograph or the mesh's shaded render |
//! | `GET /api/export?format=svg\|pdf\|png` | the file the CLI would write |

use super::guard::{query_value, Guard};
use super::page;
use super::session::Session;
use crate::render::Format;
use crate::Error;
use std::io::Read;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use tiny_http::{Header, Method, Request, Response, Server};

/// The largest request body taken (a change with its guides), in bytes;
/// a larger one is answered 413.
pub const MAX_BODY: usize = 4 << 20;

/// How often the serving loop looks at the stop flag.
const POLL: Duration = Duration::from_millis(100);

/// A bound editor, ready to serve.
pub struct Editor {
    server: Server,
    guard: Guard,
    session: Session,
}

impl Editor {
    /// Listens on 127.0.0.1:`port` (0: a free port the system picks) for
    /// `session`, with a fresh random token. The error is the listener's
    /// (a busy port).
    pub fn bind(session: Session, port: u16) -> std::io::Result<Editor> {
        let server = Server::http(("127.0.0.1", port)).map_err(std::io::Error::other)?;
        let port = server
            .server_addr()
            .to_ip()
            .map(|a| a.port())
            .ok_or_else(|| std::io::Error::other("not a TCP listener"))?;
        let token = super::guard::new_token()?;
        Ok(Editor {
            server,
            guard: Guard::new(token, port),
            session,
        })
    }

    /// The page's URL, with the token.
    pub fn url(&self) -> String {
        self.guard.url()
    }

    /// Answers requests until `stop` is set.
    pub fn serve(&mut self, stop: &AtomicBool) {
        while !stop.load(Ordering::SeqCst) {
            match self.server.recv_timeout(POLL) {
                Ok(Some(request)) => self.handle(request),
                Ok(None) => {}
                Err(_) => std::thread::sleep(POLL),
            }
        }
    }

    /// Checks one request, answers it, and ignores a client that went away.
    fn handle(&mut self, mut request: Request) {
        let started = Instant::now();
        let host = header(&request, "Host");
        let origin = header(&request, "Origin");
        if let Err(refusal) = self
            .guard
            .check(request.url(), host.as_deref(), origin.as_deref())
        {
            let _ = request.respond(text(403, refusal.reason()));
            return;
        }
        let url = request.url().to_string();
        let path = url.split('?').next().unwrap_or("");
        let answer = match (request.method(), path) {
            (Method::Get, "/") => {
                let html = page::INDEX.replace("__TOKEN__", self.guard.token());
                bytes(200, "text/html; charset=utf-8", html.into_bytes())
            }
            (Method::Get, "/app.js") => {
                bytes(200, "text/javascript; charset=utf-8", page::APP.into())
            }
            (Method::Get, "/style.css") => {
                bytes(200, "text/css; charset=utf-8", page::STYLE.into())
            }
            (Method::Get, "/api/state") => json_answer(self.session.state()),
            (Method::Get, "/api/source") => match self.session.source() {
                Some((mime, data)) => bytes(200, mime, data),
                None => text(404, "no source image"),
            },
            (Method::Get, "/api/export") => self.export(&url),
            (Method::Post, "/api/change") => match read_body(&mut request) {
                Ok(body) => match self.session.change(&body) {
                    Ok(mut reply) => {
                        reply.meta["ms"] = (started.elapsed().as_secs_f64() * 1000.0).into();
                        bytes(200, "text/plain; charset=utf-8", reply.to_bytes())
                    }
                    Err(e) => error_answer(&e),
                },
                Err(answer) => answer,
            },
            (
                _,
                "/" | "/app.js" | "/style.css" | "/api/state" | "/api/source" | "/api/export"
                | "/api/change",
            ) => text(405, "method not allowed"),
            _ => text(404, "not found"),
        };
        let _ = request.respond(answer);
    }

    fn export(&mut self, url: &str) -> Answer {
        let format = match query_value(url, "format") {
            Some("svg") => Format::Svg,
            Some("pdf") => Format::Pdf,
            Some("png") => Format::Png,
            _ => return text(400, "format must be svg, pdf or png"),
        };
        match self.session.export(format) {
            Ok((data, name)) => {
                let mime = match format {
                    Format::Svg => "image/svg+xml",
                    Format::Pdf => "application/pdf",
                    Format::Png => "image/png",
                };
                let disposition = format!("attachment; filename=\"{}\"", name.replace('"', ""));
                bytes(200, mime, data).with_header(head("Content-Disposition", &disposition))
            }
            Err(e) => error_answer(&e),
        }
    }
}

type Answer = Response<std::io::Cursor<Vec<u8>>>;

fn head(name: &str, value: &str) -> Header {
    Header::from_bytes(name.as_bytes(), value.as_bytes()).unwrap_or_else(|_| {
        Header::from_bytes(&b"X-Bad-Header"[..], &b"1"[..]).expect("a valid header")
    })
}

/// An answer with the headers every answer has: no caching, no sniffing,
/// no framing, and a policy that lets the page reach only this server.
fn bytes(status: u16, mime: &str, data: Vec<u8>) -> Answer {
    Response::from_data(data)
        .with_status_code(status)
        .with_header(head("Content-Type", mime))
        .with_header(head("Cache-Control", "no-store"))
        .with_header(head("X-Content-Type-Options", "nosniff"))
        .with_header(head("Referrer-Policy", "no-referrer"))
        .with_header(head(
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; \
             connect-src 'self'; frame-ancestors 'none'; form-action 'none'",
        ))
}

fn text(status: u16, message: &str) -> Answer {
    bytes(
        status,
        "text/plain; charset=utf-8",
        message.as_bytes().to_vec(),
    )
}

fn json_answer(result: crate::Result<serde_json::Value>) -> Answer {
    match result {
        Ok(v) => bytes(200, "application/json", v.to_string().into_bytes()),
        Err(e) => error_answer(&e),
    }
}

/// Bad options are the page's to fix (400, with the reason); anything
/// else is a fault here (500).
fn error_answer(e: &Error) -> Answer {
    let status = if e.is_bad_input() { 400 } else { 500 };
    text(status, &e.to_string())
}

fn header(request: &Request, name: &'static str) -> Option<String> {
    request
        .headers()
        .iter()
        .find(|h| h.field.equiv(name))
        .map(|h| h.value.as_str().to_string())
}

/// The body, at most [`MAX_BODY`] bytes (413 beyond, whether or not the
/// length was announced).
fn read_body(request: &mut Request) -> Result<Vec<u8>, Answer> {
    let too_large = || text(413, "request body too large");
    if request.body_length().is_some_and(|n| n > MAX_BODY) {
        return Err(too_large());
    }
    let mut body = Vec::new();
    let read = request
        .as_reader()
        .take(MAX_BODY as u64 + 1)
        .read_to_end(&mut body);
    match read {
        Err(_) => Err(text(400, "cannot read the request body")),
        Ok(_) if body.len() > MAX_BODY => Err(too_large()),
        Ok(_) => Ok(body),
    }
}
