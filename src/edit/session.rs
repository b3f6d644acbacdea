//! One editing session: the file named on the command line, opened once,
//! and the answers to the page's requests as JSON. Nothing here knows
//! HTTP (see [`super::server`]).

use super::controls;
use super::image::ImageSession;
use super::mesh::MeshSession;
use crate::mesh::MeshOptions;
use crate::raster::ImageOptions;
use crate::render::{Format, OutputSettings};
use crate::{Error, Result};
use kurbo::Point;
use serde::Deserialize;
use serde_json::{json, Value};
use std::path::Path;
use std::time::Instant;

/// The answer to a change: a line of JSON (stroke count, stage runs,
/// command line, settled guides, time) and the SVG. Sent as the JSON, a
/// newline, then the SVG as it is, so a drawing of megabytes is neither
/// escaped into JSON by the server nor parsed as JSON by the page.
pub struct Reply {
    /// Everything but the drawing.
    pub meta: Value,
    /// The preview SVG.
    pub svg: String,
}

impl Reply {
    /// The bytes sent: the JSON on one line, a newline, the SVG.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = self.meta.to_string().into_bytes();
        out.push(b'\n');
        out.extend_from_slice(self.svg.as_bytes());
        out
    }
}

/// What is being edited.
pub enum Session {
    /// A photograph, or a drawing made from one.
    Image(ImageSession),
    /// A triangle mesh.
    Mesh(MeshSession),
}

/// A change the page asks for: the whole options record and output
/// settings as the page holds them, and the guides when they changed.
#[derive(Deserialize)]
struct Change {
    options: Value,
    output: OutputSettings,
    #[serde(default)]
    guides: Option<Vec<Vec<[f64; 2]>>>,
}

impl Session {
    /// Opens `path`: an SVG as a drawing to re-run (its stored options and
    /// guides restored), a file with an image extension as a photograph,
    /// anything else as a mesh (its format told by content).
    pub fn open(path: &Path) -> Result<Session> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if ext.as_deref() == Some("svg") {
            return Ok(Session::Image(ImageSession::open_drawing(path)?));
        }
        if image::ImageFormat::from_path(path).is_ok() {
            return Ok(Session::Image(ImageSession::open_image(path)?));
        }
        Ok(Session::Mesh(MeshSession::open(path)?))
    }

    /// Everything the page needs to build itself: the kind, the controls,
    /// the options and settings with their defaults, the guides.
    pub fn state(&mut self) -> Result<Value> {
        let style = controls::style();
        let formats = [Format::Svg, Format::Pdf, Format::Png];
        Ok(match self {
            Session::Image(s) => {
                let (w, h) = s.size();
                let names: Vec<String> = formats.iter().map(|f| s.export_name(*f)).collect();
                json!({
                    "kind": "image",
                    "name": s.name(),
                    "width": w,
                    "height": h,
                    "controls": controls::image(),
                    "style": style,
                    "options": s.options(),
                    "defaults": ImageOptions::default(),
                    "output": s.settings(),
                    "guides": points_out(s.guides()),
                    "exports": names,
                    "has-source": s.source().is_some(),
                    "warnings": s.warnings,
                })
            }
            Session::Mesh(s) => {
                let names: Vec<String> = formats.iter().map(|f| s.export_name(*f)).collect();
                let v = s.options().view;
                json!({
                    "kind": "mesh",
                    "name": s.name(),
                    "width": v.width,
                    "height": v.height,
                    "controls": controls::mesh(),
                    "style": style,
                    "options": s.options(),
                    "defaults": MeshOptions::default(),
                    "output": s.settings(),
                    "guides": [],
                    "exports": names,
                    "has-source": true,
                    "triangles": s.triangles(),
                    "warnings": s.warnings(),
                })
            }
        })
    }

    /// Applies the change in the JSON `body` and answers with the new
    /// preview ([`Session::preview`]).
    pub fn change(&mut self, body: &[u8]) -> Result<Reply> {
        let started = Instant::now();
        let change: Change = serde_json::from_slice(body)
            .map_err(|e| Error::BadParameter(format!("the page sent a bad change: {e}")))?;
        let bad = |e: serde_json::Error| Error::BadParameter(format!("bad options: {e}"));
        match self {
            Session::Image(s) => {
                let options = ImageOptions::from_stored(&change.options).map_err(bad)?;
                s.set_options(options, change.output)?;
                if let Some(g) = change.guides {
                    s.set_guides(points_in(&g))?;
                }
            }
            Session::Mesh(s) => {
                let options = MeshOptions::deserialize(change.options).map_err(bad)?;
                s.set_options(options, change.output)?;
            }
        }
        self.preview(started)
    }

    /// The preview SVG, the stroke count, the stage runs, the command line
    /// and the guides as settled, with the time since `started`.
    pub fn preview(&mut self, started: Instant) -> Result<Reply> {
        let (svg, paths, runs, guides, command) = match self {
            Session::Image(s) => {
                let (svg, n) = s.preview()?;
                let r = s.runs();
                let runs = json!({"fields": r.fields, "ridges": r.ridges, "linking": r.linking, "cut": r.cut, "strokes": r.strokes});
                (svg, n, runs, points_out(s.guides()), s.command())
            }
            Session::Mesh(s) => {
                let (svg, n) = s.preview()?;
                (svg, n, Value::Null, Value::Array(Vec::new()), s.command())
            }
        };
        let meta = json!({
            "paths": paths,
            "runs": runs,
            "guides": guides,
            "command": command,
            "ms": started.elapsed().as_secs_f64() * 1000.0,
        });
        Ok(Reply { meta, svg })
    }

    /// The export in `format` and the file name to offer.
    pub fn export(&mut self, format: Format) -> Result<(Vec<u8>, String)> {
        match self {
            Session::Image(s) => Ok((s.export(format)?, s.export_name(format))),
            Session::Mesh(s) => Ok((s.export(format)?, s.export_name(format))),
        }
    }

    /// The source to lay under the drawing: the photograph, or the mesh's
    /// shaded render, with its MIME type.
    pub fn source(&mut self) -> Option<(&'static str, Vec<u8>)> {
        match self {
            Session::Image(s) => s.source().map(|(m, b)| (m, b.to_vec())),
            Session::Mesh(s) => s.source().map(|b| ("image/png", b)),
        }
    }
}

fn points_in(curves: &[Vec<[f64; 2]>]) -> Vec<Vec<Point>> {
    curves
        .iter()
        .map(|c| c.iter().map(|p| Point::new(p[0], p[1])).collect())
        .collect()
}

fn points_out(curves: &[Vec<Point>]) -> Value {
    curves
        .iter()
        .map(|c| c.iter().map(|p| json!([p.x, p.y])).collect::<Vec<_>>())
        .collect()
}
