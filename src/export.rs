//! The last steps from a pipeline's drawing to a written file, shared by the
//! command line (`image`, `mesh`) and the editor (`fewlines edit`), so that
//! an export from the editor is byte for byte what the command line writes
//! with the same options (docs/ARCHITECTURE.md, "The editor").

use crate::mesh::MeshResult;
use crate::render::{OutputOptions, OutputSettings, PhysicalSize};
use crate::Drawing;
use kurbo::Point;

/// Completes an image drawing the way `fewlines image` does: the name of
/// the guide file (`--guide`) in the provenance when guided, the output
/// settings record, and the guidance `curves` for the SVG `guidance` layer.
pub fn finish_image(
    drawing: &mut Drawing,
    guide: Option<&str>,
    curves: Vec<Vec<Point>>,
    settings: &OutputSettings,
) {
    if let Some(name) = guide {
        drawing.provenance.parameters["guide"] = name.into();
    }
    drawing.provenance.output = Some(settings.clone());
    drawing.guides = curves;
}

/// Completes a mesh drawing the way `fewlines mesh` does and gives what the
/// writers read: `out` (`settings` resolved) with the size following the
/// model under `--model-scale`, and the settings record in the provenance.
pub fn finish_mesh(
    result: &mut MeshResult,
    settings: &OutputSettings,
    mut out: OutputOptions,
) -> OutputOptions {
    if let Some(s) = result.mm_per_px {
        out.size = match out.size {
            PhysicalSize::Page(w, h) => PhysicalSize::PageAtScale(w, h, s),
            _ => PhysicalSize::Scale(s),
        };
    }
    result.drawing.provenance.output = Some(settings.clone());
    out
}
