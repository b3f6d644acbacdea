//! The one middle form: every input becomes a [`Drawing`] of [`Stroke`]s, and
//! every writer reads only that.

use crate::render::settings::OutputSettings;
use kurbo::{BezPath, Point};
use serde::{Deserialize, Serialize};

/// What kind of feature a stroke depicts. Each kind gets its own sub-group in
/// the SVG `lines` layer, in the order of [`LineKind::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LineKind {
    /// A ridge of the image likelihood function (image paper §4).
    Image,
    /// Mesh edge between a front- and a back-facing triangle (mesh paper §3.1).
    Silhouette,
    /// Mesh edge with only one incident triangle.
    Boundary,
    /// Mesh edge between two front faces whose normals meet at an angle in range.
    Crease,
    /// Mesh edge whose two vertices are both convex.
    Cap,
    /// Mesh edge whose two vertices are both concave.
    Pit,
    /// Zero of the radial curvature on front faces, curving away from the
    /// viewer (DeCarlo et al. 2003; docs/ARCHITECTURE.md, "Mesh curvature").
    Suggestive,
}

impl LineKind {
    /// Every kind, in layer order.
    pub const ALL: [LineKind; 7] = [
        LineKind::Image,
        LineKind::Silhouette,
        LineKind::Boundary,
        LineKind::Crease,
        LineKind::Cap,
        LineKind::Pit,
        LineKind::Suggestive,
    ];

    /// The lower-case name used for SVG group labels and ids.
    pub fn name(self) -> &'static str {
        match self {
            LineKind::Image => "image",
            LineKind::Silhouette => "silhouette",
            LineKind::Boundary => "boundary",
            LineKind::Crease => "crease",
            LineKind::Cap => "cap",
            LineKind::Pit => "pit",
            LineKind::Suggestive => "suggestive",
        }
    }
}

/// The attributes a stroke was judged by, written as `data-*` attributes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeAttributes {
    /// Mean normalised feature scale over the stroke's points (image paper §5.2).
    pub feature_scale: Option<f32>,
    /// Mean normalised blurriness over the stroke's points (image paper §5.3).
    pub blurriness: Option<f32>,
    /// Mean curvature measure |w| over the chain (mesh paper §3.3).
    pub curvature: Option<f32>,
    /// How much an image stroke stands out (its mean likelihood, discounted
    /// when short); what T_h selects by (`raster::link::salience`).
    pub salience: Option<f32>,
    /// Which ends (start, end) of a mesh stroke are cuts where the line
    /// goes on out of sight (an occlusion, the canvas edge) rather than
    /// the line's own ends: styles taper only the others (issue 12, item
    /// 5). Not written to the SVG.
    pub cut_ends: [bool; 2],
}

/// One line of the drawing: a smooth centre curve with a width and opacity.
#[derive(Clone, Debug)]
pub struct Stroke {
    /// What the stroke depicts.
    pub kind: LineKind,
    /// The points the stroke was extracted along, in canvas coordinates
    /// (pixel (i, j) covers [i, i+1]×[j, j+1]).
    pub points: Vec<Point>,
    /// Relative width 0..1 along the curve (the brush's pressure profile):
    /// `profile[k]` holds at curve parameter u = k / (len − 1), where u runs
    /// uniformly over the Bézier segments of `curve` (segment index + local t,
    /// divided by the segment count). Empty means 1 everywhere.
    pub profile: Vec<f32>,
    /// The smooth centre line (Catmull-Rom or B-spline) as cubic Béziers.
    pub curve: BezPath,
    /// Whether the centre line is a closed loop.
    pub closed: bool,
    /// Full stroke width in canvas units at weight 1.
    pub width: f64,
    /// Opacity 0..1 of the whole stroke.
    pub opacity: f64,
    /// False for occluded mesh lines (drawn only in the `hidden` layer).
    pub visible: bool,
    /// What the stroke was judged by.
    pub attributes: StrokeAttributes,
}

/// Where a drawing came from and every option that made it, so a written
/// SVG can be re-run exactly. Written as JSON into the SVG `<metadata>` and
/// read back (`fewlines guide`) with serde.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Provenance {
    /// The program and version that made the drawing.
    #[serde(default)]
    pub generator: String,
    /// "image" or "mesh".
    #[serde(default)]
    pub input_kind: String,
    /// The input file as given on the command line.
    #[serde(default)]
    pub source: String,
    /// The pipeline's options record ([`crate::raster::ImageOptions`] or
    /// [`crate::mesh::MeshOptions`]) as serde writes it, by option name,
    /// with what the run found (the backend used, the camera).
    #[serde(default)]
    pub parameters: serde_json::Value,
    /// The writer's options record, where the drawing was written by a
    /// caller that knows it (the command line does).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<OutputSettings>,
    /// The random seed (mesh chaining); 0 where nothing is random.
    #[serde(default)]
    pub seed: u64,
    /// Strokes the user deleted from the drawing, which re-runs leave out
    /// (`fewlines guide`; see [`crate::guide::edits`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub deleted: Vec<DeletedStroke>,
}

/// A stroke the user deleted: enough to know it again on a re-run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeletedStroke {
    /// Its line kind's name.
    pub kind: String,
    /// False for a hidden line.
    pub visible: bool,
    /// Its centre line, sampled, in canvas pixels.
    pub centre: Vec<[f32; 2]>,
}

impl DeletedStroke {
    /// The centre line's samples as points.
    pub fn points(&self) -> Vec<kurbo::Point> {
        self.centre
            .iter()
            .map(|p| kurbo::Point::new(f64::from(p[0]), f64::from(p[1])))
            .collect()
    }
}

/// The background the `source` layer shows for tracing and re-runs.
#[derive(Clone, Debug)]
pub enum SourceImage {
    /// An encoded image file, embedded as a data URL.
    Encoded {
        /// MIME type, `image/png` or `image/jpeg`.
        mime: &'static str,
        /// The encoded bytes.
        bytes: Vec<u8>,
    },
    /// A link to the image file, `href` relative to the SVG's folder
    /// (`--source link`); the PDF and PNG leave it out.
    Linked {
        /// The link as written in `xlink:href`.
        href: String,
    },
    /// No source to embed.
    None,
}

/// What the provenance records of an input: its file name only, never the
/// folders it was read from (an absolute path says who and where).
pub fn recorded_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// A whole line drawing on a canvas of `width`×`height` pixels.
#[derive(Clone, Debug)]
pub struct Drawing {
    /// Canvas width in pixels.
    pub width: u32,
    /// Canvas height in pixels.
    pub height: u32,
    /// Every stroke, in drawing order.
    pub strokes: Vec<Stroke>,
    /// The image shown in the hidden `source` layer.
    pub source: SourceImage,
    /// How the drawing was made.
    pub provenance: Provenance,
    /// Guidance curves (polylines in canvas coordinates) the drawing was
    /// guided by, written into the SVG `guidance` layer so that a re-run
    /// finds them; empty for most drawings.
    pub guides: Vec<Vec<Point>>,
}

impl Drawing {
    /// Strokes of one kind, visible or not, in drawing order.
    pub fn strokes_of(&self, kind: LineKind, visible: bool) -> impl Iterator<Item = &Stroke> {
        self.strokes
            .iter()
            .filter(move |s| s.kind == kind && s.visible == visible)
    }
}
