//! The editor's session over a triangle mesh: the mesh is read once and
//! kept, each change of view or option redraws it from the loaded mesh
//! (the image-space stages and the object-space ones that depend on the
//! camera), and an export goes through the writers as `fewlines mesh`.

use super::command::{options_differing, shell_quote};
use super::image::extension;
use crate::export::finish_mesh;
use crate::mesh::halfedge::HalfEdgeMesh;
use crate::mesh::{
    analyse_with_camera, camera, input, render as draw, Camera, LoadReport, MeshOptions,
    MeshResult, TriMesh,
};
use crate::render::{self, Format, OutputOptions, OutputSettings};
use crate::{Error, Result, SourceImage};
use std::path::{Path, PathBuf};

/// A mesh being edited.
pub struct MeshSession {
    path: PathBuf,
    mesh: TriMesh,
    report: LoadReport,
    /// The adjacency and the bounds, which no option but `parts` changes:
    /// built once, not on every step of an orbit.
    adjacency: (HalfEdgeMesh, ([f64; 3], f64)),
    /// The input's file name (provenance, command line).
    name: String,
    stem: String,
    options: MeshOptions,
    settings: OutputSettings,
    writing: OutputOptions,
    last: Option<MeshResult>,
}

impl MeshSession {
    /// Reads the mesh `path` with the default options.
    pub fn open(path: &Path) -> Result<MeshSession> {
        let options = MeshOptions::default();
        let (mesh, report) = input::load_file_with(path, options.parts, &options.load_limits())?;
        let settings = OutputSettings::default();
        Ok(MeshSession {
            path: path.to_path_buf(),
            adjacency: adjacency(&mesh),
            mesh,
            report,
            name: crate::drawing::recorded_name(path),
            stem: path
                .file_stem()
                .map_or("mesh".into(), |s| s.to_string_lossy().into_owned()),
            writing: OutputOptions::resolve(&settings)?,
            options,
            settings,
            last: None,
        })
    }

    /// The input's file name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The options record in use.
    pub fn options(&self) -> &MeshOptions {
        &self.options
    }

    /// The output settings in use.
    pub fn settings(&self) -> &OutputSettings {
        &self.settings
    }

    /// Triangles in the mesh.
    pub fn triangles(&self) -> usize {
        self.mesh.triangles.len()
    }

    /// Takes new options (checked; the safety limits kept) and settings.
    /// Turning `parts` on or off reads the same file again, since parts
    /// are welded apart.
    pub fn set_options(
        &mut self,
        mut options: MeshOptions,
        settings: OutputSettings,
    ) -> Result<()> {
        options.max_triangles = self.options.max_triangles;
        options.max_line_bytes = self.options.max_line_bytes;
        options.validate()?;
        if settings != self.settings {
            self.writing = OutputOptions::resolve(&settings)?;
            self.settings = settings;
        }
        if options.parts != self.options.parts {
            let (mesh, report) =
                input::load_file_with(&self.path, options.parts, &options.load_limits())?;
            self.adjacency = adjacency(&mesh);
            (self.mesh, self.report) = (mesh, report);
        }
        if options != self.options {
            self.last = None;
        }
        self.options = options;
        Ok(())
    }

    /// The drawing of the current state, drawn once per change: the
    /// stages of [`crate::mesh::draw_trimesh`] on the kept adjacency (the
    /// same drawing: the tests compare the export with the CLI's).
    fn result(&mut self) -> Result<&MeshResult> {
        if self.last.is_none() {
            let (he, bounds) = &self.adjacency;
            let cam = Camera::frame(bounds.0, bounds.1, &self.options.view);
            let a = analyse_with_camera(&self.mesh, he.clone(), *bounds, cam, &self.options);
            let r = draw(
                &self.mesh,
                a,
                self.report.clone(),
                &self.name,
                &self.options,
            );
            self.last = Some(r);
        }
        self.last
            .as_ref()
            .ok_or_else(|| Error::Internal("no mesh drawing".into()))
    }

    /// The warnings of the last drawing (out of view, repairs).
    pub fn warnings(&mut self) -> Vec<String> {
        self.result()
            .map(|r| r.warnings.clone())
            .unwrap_or_default()
    }

    /// The shaded render (PNG) of the last drawing, for the faded backdrop.
    pub fn source(&mut self) -> Option<Vec<u8>> {
        match &self.result().ok()?.drawing.source {
            SourceImage::Encoded { bytes, .. } => Some(bytes.clone()),
            _ => None,
        }
    }

    /// The SVG the page shows (on the canvas's pixel grid, without the
    /// shaded source) and the number of strokes.
    pub fn preview(&mut self) -> Result<(String, usize)> {
        let mut grid = self.writing.clone();
        grid.size = Default::default();
        self.result()?;
        let r = self
            .last
            .as_mut()
            .ok_or_else(|| Error::Internal("no mesh drawing".into()))?;
        // The source left out for the preview, and put back, rather than
        // the whole drawing copied.
        let source = std::mem::replace(&mut r.drawing.source, SourceImage::None);
        let encoded = render::encode_parts(&r.drawing, r.parts.as_ref(), Format::Svg, &grid);
        r.drawing.source = source;
        let svg = String::from_utf8(encoded?.0)
            .map_err(|e| Error::Internal(format!("the preview SVG is not UTF-8: {e}")))?;
        Ok((svg, r.drawing.strokes.len()))
    }

    /// The bytes `fewlines mesh` writes for this state in `format`.
    pub fn export(&mut self, format: Format) -> Result<Vec<u8>> {
        let settings = self.settings.clone();
        self.result()?;
        let mut r = self
            .last
            .clone()
            .ok_or_else(|| Error::Internal("no mesh drawing".into()))?;
        let out = finish_mesh(&mut r, &settings, self.writing.clone());
        Ok(render::encode_parts(&r.drawing, r.parts.as_ref(), format, &out)?.0)
    }

    /// The file name exports are offered under.
    pub fn export_name(&self, format: Format) -> String {
        format!("{}.{}", self.stem, extension(format))
    }

    /// The command line that writes what [`MeshSession::export`] gives.
    pub fn command(&self) -> String {
        let mut words = vec![
            format!("fewlines mesh {}", shell_quote(&self.name)),
            format!("-o {}", shell_quote(&self.export_name(Format::Svg))),
        ];
        words.extend(options_differing(&self.options, MeshOptions::default()));
        words.extend(options_differing(&self.settings, OutputSettings::default()));
        words.join(" ")
    }
}

/// The adjacency and bounds of `mesh`, as [`crate::mesh::analyse`] builds them.
fn adjacency(mesh: &TriMesh) -> (HalfEdgeMesh, ([f64; 3], f64)) {
    (HalfEdgeMesh::build(mesh), camera::bounds(mesh))
}
