//! Mesh paper ("A Few Good Lines: Suggestive Drawing of 3D Models"): feature
//! edges of a triangle mesh, chained, weighted by curvature, smoothed by
//! B-splines and tested for visibility, as a [`Drawing`].
//!
//! The stages, one module each: [`load`] (OBJ → welded [`TriMesh`]),
//! [`halfedge`] (adjacency and normals), [`curvature`] and [`tensor`]
//! (w_i, §3.1), [`smooth`] and [`threshold`] (curvature at a scale,
//! thresholds as percentiles), [`camera`] (the exact view of
//! docs/ARCHITECTURE.md), [`features`] (edge types, §3.1), [`suggestive`]
//! (DeCarlo et al.'s suggestive contours), [`chain`] (§3.2) and [`prune`],
//! [`zbuffer`] and [`visibility`] (§3.5),
//! [`weight`] (§3.3), the B-spline of [`crate::curve::bspline`] (§3.4) and
//! [`source`] (the shaded `source` layer).
//!
//! ```
//! use fewlines::mesh::{draw_mesh_bytes, MeshOptions};
//! use fewlines::LineKind;
//!
//! // A tetrahedron: its outline is drawn as silhouette strokes.
//! let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
//! let r = draw_mesh_bytes(obj.as_bytes(), "tet.obj", &MeshOptions::default()).unwrap();
//! assert!(r.drawing.strokes_of(LineKind::Silhouette, true).count() >= 1);
//! ```

pub mod camera;
pub mod chain;
pub mod concave;
pub mod curvature;
pub mod features;
pub mod fit;
pub mod halfedge;
pub mod input;
pub mod load;
pub mod obj;
pub mod orient;
pub mod per_kind;
pub mod prune;
pub mod rng;
pub mod sliver;
pub mod smooth;
pub mod soup;
pub mod source;
pub mod suggestive;
pub mod tensor;
pub mod threshold;
pub mod trimesh;
pub mod units;
pub mod vec3;
pub mod visibility;
pub mod weight;
pub mod zbuffer;

pub use camera::{Camera, View};
pub use chain::{Chain, GraphKind};
pub use curvature::Estimator;
pub use input::sniff::Format;
pub use per_kind::{PerKind, PerKindArg};
pub use threshold::Threshold;
pub use trimesh::{LoadReport, Part, TriMesh};
pub use units::{ModelScale, Units};

use crate::curve::bspline::{
    span_count, uniform_bspline, uniform_bspline_closed, uniform_bspline_values,
};
use crate::{
    Drawing, Error, LineKind, PartLayers, Provenance, Result, SourceImage, Stroke, StrokeAttributes,
};
use halfedge::HalfEdgeMesh;
use rayon::prelude::*;
use std::path::Path;
use visibility::{Run, Scene};
use zbuffer::DepthBuffer;

/// The six mesh feature types, in chaining and drawing order.
pub const MESH_KINDS: [LineKind; 6] = [
    LineKind::Silhouette,
    LineKind::Boundary,
    LineKind::Crease,
    LineKind::Cap,
    LineKind::Pit,
    LineKind::Suggestive,
];

/// The floor of a percentile cap or pit threshold, in units of 1/R: a
/// vertex bent less than the bounding sphere is never a cap or pit.
pub const CURVATURE_FLOOR: f32 = 1.0;

/// Every option of the mesh pipeline, the one record of them: serde names
/// are the `fewlines mesh` option names, [`Default`] holds the defaults
/// (the only place they are written), [`MeshOptions::validate`] the ranges,
/// and the provenance stores it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", default)]
pub struct MeshOptions {
    /// Camera and canvas (`view`, `fov`, `ortho`, `size`).
    #[serde(flatten)]
    pub view: View,
    /// Which feature types to draw (default: all six).
    pub features: Vec<LineKind>,
    /// Crease angle range (min, max) in degrees (default 45, 180).
    pub crease: (f64, f64),
    /// Curvature estimator for caps, pits and weights (default tensor).
    pub curvature: Estimator,
    /// σ of the curvature smoothing, in units of R (default 0.03; 0: none).
    pub smooth: f64,
    /// τ_cap: convex when w > τ_cap (w in units of 1/R), or a percentile
    /// of the mesh's w, never under [`CURVATURE_FLOOR`] (default 97%).
    pub cap_threshold: Threshold,
    /// τ_pit: concave when w < −τ_pit, or a percentile of −w (default 97%).
    pub pit_threshold: Threshold,
    /// t_d of suggestive contours: the least R²·D_w(sin²θ κ_r), or a
    /// percentile of it over the faces a zero crosses, never under
    /// [`suggestive::STRENGTH_FLOOR`] (default 50%).
    pub suggestive_threshold: Threshold,
    /// Cap, pit and suggestive chains whose extent (bounding-box diagonal)
    /// is under this, in units of R, or that are tangled
    /// ([`prune::MAX_TANGLE`]), are dropped (default 0.07).
    pub prune_length: f64,
    /// Cap, pit and suggestive chains whose mean ratio to their threshold
    /// is under this are dropped (default 1.1).
    pub prune_strength: f32,
    /// Undirected or directed chaining graphs, per kind (default
    /// undirected for all).
    pub graph: PerKind<GraphKind>,
    /// Seed of the one random generator (default 0).
    pub seed: u64,
    /// B-spline order m, 2..=6, per kind (default 3 for all).
    pub order: PerKind<usize>,
    /// §3.5 depth-test offset δ along the vertex normal, in units of R
    /// (default 0.005).
    pub offset: f64,
    /// Keep occluded runs as hidden strokes (default false).
    pub hidden: bool,
    /// Fit each stroke's B-spline to its whole chain and cut it where
    /// visibility changes, or to each visible run on its own (default
    /// chain; see [`fit`]).
    pub fit: FitMode,
    /// Draw closed chains as open B-splines, per kind, leaving the Fig. 9
    /// enclosure gap at the chain's first vertex (default off for all; see
    /// [`fit::pieces`]).
    pub enclosure_gap: PerKind<bool>,
    /// Screen-space width or the paper's ribbon seen by the camera
    /// (default screen).
    pub weight: weight::WeightMode,
    /// ε: the smallest relative weight (default 0.25).
    pub min_weight: f64,
    /// Stroke width in px at relative weight 1 (default 3).
    pub weight_scale: f64,
    /// Z-buffer samples per pixel along each axis, 2..=4 (default 2).
    pub supersample: u32,
    /// Keep the parts of an assembly apart: weld within a part only, and
    /// draw each part as its own sub-layer (default off).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub parts: bool,
    /// What a model unit is (default: metres for glTF, else millimetres).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    /// Draw to scale A:B: the page size follows from the model's size
    /// (default none: the page is the canvas at 96 px an inch).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_scale: Option<ModelScale>,
    /// Largest mesh drawn, in triangles (default 20 million). A safety
    /// limit of the machine that runs, not part of the drawing: not stored.
    #[serde(skip)]
    pub max_triangles: u64,
    /// Longest line of an OBJ or ASCII STL file, in bytes (default 1 MiB).
    /// A safety limit: not stored.
    #[serde(skip)]
    pub max_line_bytes: u64,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            view: View::default(),
            features: MESH_KINDS.to_vec(),
            crease: (45.0, 180.0),
            curvature: Estimator::Tensor,
            smooth: 0.03,
            cap_threshold: Threshold::Percentile(97.0),
            pit_threshold: Threshold::Percentile(97.0),
            suggestive_threshold: Threshold::Percentile(50.0),
            prune_length: 0.07,
            prune_strength: 1.1,
            graph: PerKind::uniform(GraphKind::Undirected),
            seed: 0,
            order: PerKind::uniform(3),
            offset: 0.005,
            hidden: false,
            fit: FitMode::Chain,
            enclosure_gap: PerKind::uniform(false),
            weight: weight::WeightMode::Screen,
            min_weight: 0.25,
            weight_scale: 3.0,
            supersample: 2,
            parts: false,
            units: None,
            model_scale: None,
            max_triangles: input::limits::DEFAULT_MAX_TRIANGLES,
            max_line_bytes: input::limits::DEFAULT_MAX_LINE_BYTES,
        }
    }
}

impl MeshOptions {
    /// Checks every range; a [`Error::BadParameter`] names the option.
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::BadParameter(s));
        let v = &self.view;
        if !(v.azimuth.is_finite() && v.elevation.is_finite()) {
            return bad("--view: azimuth and elevation must be finite".into());
        }
        if !(v.fov > 0.0 && v.fov < 180.0) {
            return bad(format!("--fov {}: must lie in (0, 180) degrees", v.fov));
        }
        if v.width == 0 || v.height == 0 || v.width > 16384 || v.height > 16384 {
            return bad(format!(
                "--size {}x{}: each side must be 1..=16384",
                v.width, v.height
            ));
        }
        let (lo, hi) = self.crease;
        if !(0.0 <= lo && lo <= hi && hi <= 180.0) {
            return bad(format!("--crease {lo},{hi}: need 0 <= min <= max <= 180"));
        }
        if let Some(m) = self.order.values().find(|m| !(2..=6).contains(m)) {
            return bad(format!("--order {m}: must be 2..=6"));
        }
        for (name, t) in [
            ("cap-threshold", self.cap_threshold),
            ("pit-threshold", self.pit_threshold),
            ("suggestive-threshold", self.suggestive_threshold),
        ] {
            if !t.is_valid() {
                return bad(format!(
                    "--{name} {t}: must be a finite number or a percentile 0%..=100%"
                ));
            }
        }
        if !(self.smooth.is_finite() && (0.0..=1.0).contains(&self.smooth)) {
            return bad(format!(
                "--smooth {}: must be 0..=1 (units of R)",
                self.smooth
            ));
        }
        if !(self.prune_length.is_finite() && self.prune_length >= 0.0) {
            return bad(format!(
                "--prune-length {}: must be >= 0",
                self.prune_length
            ));
        }
        if !(self.prune_strength.is_finite() && self.prune_strength >= 0.0) {
            return bad(format!(
                "--prune-strength {}: must be >= 0",
                self.prune_strength
            ));
        }
        if !(self.offset.is_finite() && self.offset >= 0.0) {
            return bad(format!("--offset {}: must be >= 0", self.offset));
        }
        if !(0.0..=1.0).contains(&self.min_weight) {
            return bad(format!("--min-weight {}: must be 0..=1", self.min_weight));
        }
        if !(self.weight_scale.is_finite() && self.weight_scale > 0.0) {
            return bad(format!("--weight-scale {}: must be > 0", self.weight_scale));
        }
        if !(2..=4).contains(&self.supersample) {
            return bad(format!("supersample {}: must be 2..=4", self.supersample));
        }
        if let Some(s) = self.model_scale {
            s.validate()?;
        }
        if self.max_triangles == 0 || self.max_line_bytes == 0 {
            return bad("--max-triangles and --max-line-bytes must be at least 1".into());
        }
        Ok(())
    }

    /// The limits on the mesh file (`max-triangles`, `max-line-bytes`).
    pub fn load_limits(&self) -> input::LoadLimits {
        input::LoadLimits {
            max_triangles: self.max_triangles,
            max_line_bytes: self.max_line_bytes,
        }
    }
}

/// What a stroke's B-spline is fitted to (`--fit`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FitMode {
    /// The whole chain, cut where visibility changes ([`fit`]).
    Chain,
    /// Each visible run on its own: every occlusion gets Fig. 9 end gaps,
    /// and runs shorter than m vanish.
    Run,
}

/// n_c and l_c of one feature type (Fig. 11), before visibility.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeStats {
    /// The feature type.
    pub kind: LineKind,
    /// Feature edges of this type.
    pub edges: usize,
    /// n_c: chains built.
    pub chains: usize,
    /// l_c: mean chain length in vertices.
    pub mean_length: f64,
    /// Strokes drawn (visible, plus hidden when asked).
    pub strokes: usize,
    /// Chains dropped by length or strength ([`prune`]).
    pub pruned: usize,
}

/// A drawing plus what the caller should report.
#[derive(Clone, Debug)]
pub struct MeshResult {
    /// The drawing.
    pub drawing: Drawing,
    /// Per-type statistics, in [`MESH_KINDS`] order (selected types only).
    pub stats: Vec<TypeStats>,
    /// Repairs and oddities worth a warning (degenerate faces dropped,
    /// non-manifold edges, mesh out of view).
    pub warnings: Vec<String>,
    /// What loading merged and dropped.
    pub load: LoadReport,
    /// The part of each stroke, with `--parts` (`None` otherwise).
    pub parts: Option<PartLayers>,
    /// Millimetres on paper per canvas pixel under `--model-scale`, at the
    /// depth of the centre c (exact throughout with `--ortho`).
    pub mm_per_px: Option<f64>,
}

/// The object-space stages (§3.1–3.2): adjacency, camera, curvature, edge
/// types and chains, for tests and tools that want them without drawing.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// Adjacency and normals.
    pub halfedge: HalfEdgeMesh,
    /// Bounding-box centre c and radius R.
    pub bounds: ([f64; 3], f64),
    /// The camera.
    pub camera: Camera,
    /// w_i per vertex (units of 1/R): what caps and pits are selected by.
    pub curvature: Vec<f32>,
    /// The line-weight measure per vertex (units of 1/R; §3.3): w_i, or
    /// for `--curvature tensor` the larger |κ| ([`tensor::weight_measure`]).
    pub weights: Vec<f32>,
    /// Principal curvatures and directions, when the estimator or
    /// suggestive contours needed them.
    pub tensors: Option<tensor::Tensors>,
    /// The suggestive contours' points and segments, when selected. Their
    /// chain vertices are numbered after the mesh's vertices.
    pub suggestive: Option<suggestive::Suggestive>,
    /// The thresholds used: τ_cap, τ_pit (units of 1/R) and t_d.
    pub thresholds: [f32; 3],
    /// The type of each edge of `halfedge.edges`.
    pub edge_kinds: Vec<Option<LineKind>>,
    /// Chains of each selected type, in [`MESH_KINDS`] order.
    pub chains: Vec<(LineKind, Vec<Chain>)>,
    /// Chains pruned of each selected type, in the order of `chains`.
    pub pruned: Vec<usize>,
}

impl Analysis {
    /// The position of chain vertex `v` (a mesh vertex, or past the mesh's
    /// vertices a suggestive-contour point).
    pub fn position(&self, mesh: &TriMesh, v: u32) -> [f32; 3] {
        let nv = mesh.positions.len();
        match &self.suggestive {
            Some(s) if v as usize >= nv => s.positions[v as usize - nv],
            _ => mesh.positions[v as usize],
        }
    }
}

/// Classifies and chains the edges of `mesh` under `opts`.
pub fn analyse(mesh: &TriMesh, opts: &MeshOptions) -> Result<Analysis> {
    opts.validate()?;
    let he = HalfEdgeMesh::build(mesh);
    let (centre, radius) = camera::bounds(mesh);
    let cam = Camera::frame(centre, radius, &opts.view);
    Ok(analyse_with_camera(mesh, he, (centre, radius), cam, opts))
}

/// [`analyse`] with a camera of the caller's choosing.
pub fn analyse_with_camera(
    mesh: &TriMesh,
    he: HalfEdgeMesh,
    bounds: ([f64; 3], f64),
    cam: Camera,
    opts: &MeshOptions,
) -> Analysis {
    let radius = if bounds.1 > 0.0 { bounds.1 } else { 1.0 };
    let r = radius as f32;
    let steps = smooth::steps_for(opts.smooth * radius, smooth::mean_edge_length(mesh, &he));
    let want_suggestive = opts.features.contains(&LineKind::Suggestive);
    let tensors = (opts.curvature == Estimator::Tensor || want_suggestive)
        .then(|| tensor::principal(mesh, &he, steps));
    let (w, weights) = match (&tensors, opts.curvature) {
        (Some(t), Estimator::Tensor) => {
            (tensor::elliptic_measure(t, r), tensor::weight_measure(t, r))
        }
        _ => {
            let w = curvature::vertex_curvature(mesh, &he, opts.curvature, r);
            let w = if steps > 0 {
                let one: Vec<[f32; 1]> = w.iter().map(|&x| [x]).collect();
                let area = tensor::vertex_areas(mesh);
                smooth::diffuse(&one, &area, &he, steps)
                    .into_iter()
                    .map(|[x]| x)
                    .collect()
            } else {
                w
            };
            (w.clone(), w)
        }
    };
    let front = features::front_faces(mesh, &he, &cam);
    let params = features::FeatureParams {
        crease: opts.crease,
        cap_threshold: opts
            .cap_threshold
            .resolve(w.iter().copied(), CURVATURE_FLOOR),
        pit_threshold: opts
            .pit_threshold
            .resolve(w.iter().map(|x| -x), CURVATURE_FLOOR),
    };
    let kinds = features::classify_edges(&he, &front, &w, &params);
    let concave = concave::concave_silhouettes(mesh, &he, &kinds);
    let sugg = match (&tensors, want_suggestive) {
        (Some(t), true) => Some(suggestive::find(
            mesh,
            &he,
            t,
            &front,
            &cam,
            &weights,
            opts.suggestive_threshold,
            r,
        )),
        _ => None,
    };
    let mut rng = rng::SplitMix64::new(opts.seed);
    let mut chains = Vec::new();
    let mut pruned = Vec::new();
    let nv = mesh.positions.len();
    let pos = |v: u32| match &sugg {
        Some(s) if v as usize >= nv => s.positions[v as usize - nv],
        _ => mesh.positions[v as usize],
    };
    let ratio = |x: f32, t: f32| if t > 0.0 { x / t } else { f32::INFINITY };
    for kind in MESH_KINDS {
        if !opts.features.contains(&kind) {
            continue;
        }
        let edges: Vec<[u32; 2]> = match (kind, &sugg) {
            (LineKind::Suggestive, Some(s)) => s.segments.clone(),
            _ => he
                .edges
                .iter()
                .zip(&kinds)
                .filter(|(_, &k)| k == Some(kind))
                .map(|(e, _)| e.v)
                .collect(),
        };
        let built = chain::build_all_chains(&edges, opts.graph.get(kind), &mut rng);
        let built = match kind {
            LineKind::Silhouette => concave::trim_hidden_ends(built, &concave),
            _ => built,
        };
        let (kept, dropped) = match kind {
            LineKind::Cap => prune::prune(
                built,
                pos,
                |v| ratio(w[v as usize], params.cap_threshold),
                opts.prune_length * radius,
                opts.prune_strength,
            ),
            LineKind::Pit => prune::prune(
                built,
                pos,
                |v| ratio(-w[v as usize], params.pit_threshold),
                opts.prune_length * radius,
                opts.prune_strength,
            ),
            LineKind::Suggestive => prune::prune(
                built,
                pos,
                |v| sugg.as_ref().map_or(1.0, |s| s.strength[v as usize - nv]),
                opts.prune_length * radius,
                opts.prune_strength,
            ),
            _ => (built, 0),
        };
        chains.push((kind, kept));
        pruned.push(dropped);
    }
    let thresholds = [
        params.cap_threshold,
        params.pit_threshold,
        sugg.as_ref().map_or(0.0, |s| s.threshold),
    ];
    Analysis {
        halfedge: he,
        bounds,
        camera: cam,
        curvature: w,
        weights,
        tensors,
        suggestive: sugg,
        thresholds,
        edge_kinds: kinds,
        chains,
        pruned,
    }
}

/// Reads the mesh at `path` (OBJ, STL, PLY, glTF, by content) and draws it.
pub fn draw_mesh(path: &Path, opts: &MeshOptions) -> Result<MeshResult> {
    opts.validate()?;
    let (mesh, report) = input::load_file_with(path, opts.parts, &opts.load_limits())?;
    draw_trimesh(&mesh, report, &crate::drawing::recorded_name(path), opts)
}

/// Draws a mesh file held in memory (any format, by content); `name` names
/// it in errors and provenance. A glTF's external buffers are refused.
pub fn draw_mesh_bytes(bytes: &[u8], name: &str, opts: &MeshOptions) -> Result<MeshResult> {
    opts.validate()?;
    let limits = opts.load_limits();
    let (mesh, report) = input::load_bytes_with(bytes, Path::new(name), opts.parts, None, &limits)?;
    draw_trimesh(&mesh, report, name, opts)
}

/// Draws a loaded mesh with the framed camera of docs/ARCHITECTURE.md.
pub fn draw_trimesh(
    mesh: &TriMesh,
    report: LoadReport,
    name: &str,
    opts: &MeshOptions,
) -> Result<MeshResult> {
    let a = analyse(mesh, opts)?;
    Ok(render(mesh, a, report, name, opts))
}

/// The image-space stages (§3.3–3.5) on an [`Analysis`]: Z-buffer,
/// visibility runs, weights, B-splines, shaded source and provenance.
pub fn render(
    mesh: &TriMesh,
    a: Analysis,
    report: LoadReport,
    name: &str,
    opts: &MeshOptions,
) -> MeshResult {
    let cam = &a.camera;
    let (w, h) = (cam.width, cam.height);
    let mut warnings = report.notes.clone();
    if report.degenerate > 0 {
        warnings.push(format!(
            "dropped {} degenerate triangles",
            report.degenerate
        ));
    }
    if report.reoriented > 0 {
        warnings.push(format!(
            "{} triangles turned over to agree with the orientation of their neighbours",
            report.reoriented
        ));
    }
    if a.halfedge.non_manifold > 0 {
        warnings.push(format!(
            "{} non-manifold edges (more than two triangles): each an outline only where all its triangles lie on one side of it",
            a.halfedge.non_manifold
        ));
    }
    if a.halfedge.inconsistent > 0 {
        warnings.push(format!(
            "{} edges between triangles whose orientation could not be made to agree (a non-orientable surface): each an outline only where both triangles lie on one side of it",
            a.halfedge.inconsistent
        ));
    }
    let screen: Vec<[f32; 3]> = mesh
        .positions
        .par_iter()
        .map(|p| match cam.project(p.map(f64::from)) {
            Some(q) => q.map(|c| c as f32),
            None => [f32::NAN; 3],
        })
        .collect();
    let in_view = mesh.triangles.par_iter().any(|t| {
        t.iter().any(|&v| {
            let q = screen[v as usize];
            q[0] >= 0.0 && q[0] <= w as f32 && q[1] >= 0.0 && q[1] <= h as f32
        })
    });
    let greys = source::face_greys(&a.halfedge.face_normals, cam);
    let (zb, grey) = DepthBuffer::render(
        &screen,
        &mesh.triangles,
        w,
        h,
        opts.supersample,
        cam.ortho,
        &greys,
    );
    let png = source::encode_png(&grey, w, h);
    // Suggestive-contour points follow the mesh's vertices.
    let extended = a
        .suggestive
        .as_ref()
        .filter(|s| !s.positions.is_empty())
        .map(|s| {
            (
                [mesh.positions.as_slice(), &s.positions].concat(),
                [a.halfedge.vertex_normals.as_slice(), &s.normals].concat(),
                [a.weights.as_slice(), &s.weights].concat(),
            )
        });
    let (positions, normals, weights) = match &extended {
        Some((p, n, w)) => (p.as_slice(), n.as_slice(), w.as_slice()),
        None => (
            mesh.positions.as_slice(),
            a.halfedge.vertex_normals.as_slice(),
            a.weights.as_slice(),
        ),
    };
    let scene = Scene {
        positions,
        normals,
        curvature: weights,
        camera: cam,
        zbuffer: &zb,
        offset: opts.offset * a.bounds.1,
        ref_depth: cam.to_camera(a.bounds.0)[2],
    };
    let vertex_parts = if opts.parts {
        mesh.vertex_parts()
    } else {
        None
    };
    let nv = mesh.positions.len();
    let part_of = |c: &Chain| {
        let v = c.vertices[0] as usize;
        let v = match &a.suggestive {
            Some(s) if v >= nv => s.anchors[v - nv] as usize,
            _ => v,
        };
        vertex_parts.as_ref().map_or(0, |of| of[v])
    };
    let runs: Vec<(LineKind, Vec<PartRun>)> = if in_view {
        a.chains
            .iter()
            .map(|(kind, chains)| {
                let r = chains
                    .par_iter()
                    .enumerate()
                    .flat_map_iter(|(i, c)| {
                        let p = part_of(c);
                        let toward_eye = *kind == LineKind::Boundary;
                        visibility::split_runs(c, &scene, opts.hidden, toward_eye)
                            .into_iter()
                            .filter(|r| !sliver::is_sliver(r))
                            .map(move |r| (p, i, r))
                    })
                    .collect();
                (*kind, r)
            })
            .collect()
    } else {
        warnings.push("the mesh lies wholly outside the view: nothing to draw".into());
        a.chains.iter().map(|(k, _)| (*k, Vec::new())).collect()
    };
    let all_w: Vec<f32> = runs
        .iter()
        .flat_map(|(_, r)| r.iter().flat_map(|(_, _, r)| r.weights.iter().copied()))
        .collect();
    let w_ref = weight::reference(&all_w);
    let mut strokes = Vec::new();
    let mut stroke_parts = Vec::new();
    let mut stats = Vec::new();
    for (((kind, chains), (_, runs)), &pruned) in a.chains.iter().zip(&runs).zip(&a.pruned) {
        let (made, parts): (Vec<Stroke>, Vec<u32>) = runs
            .par_iter()
            .flat_map_iter(|(p, i, r)| {
                make_strokes(*kind, &chains[*i], r, &scene, w_ref, opts)
                    .into_iter()
                    .map(move |s| (s, *p))
            })
            .unzip();
        stroke_parts.extend(parts);
        let (n_c, l_c) = chain::chain_stats(chains);
        let edges = match (kind, &a.suggestive) {
            (LineKind::Suggestive, Some(s)) => s.segments.len(),
            _ => a.edge_kinds.iter().filter(|&&k| k == Some(*kind)).count(),
        };
        stats.push(TypeStats {
            kind: *kind,
            edges,
            chains: n_c,
            mean_length: l_c,
            strokes: made.len(),
            pruned,
        });
        strokes.extend(made);
    }
    crate::curve::junction::close_stroke_junctions(&mut strokes);
    let units = opts
        .units
        .or(report.format.map(Format::default_units))
        .unwrap_or(Units::Mm);
    let mut parameters = parameters(opts, &a, w_ref);
    if opts.model_scale.is_some() {
        parameters["model-units"] = serde_json::to_value(units).unwrap_or_default();
    }
    let provenance = Provenance {
        generator: format!("fewlines {}", env!("CARGO_PKG_VERSION")),
        input_kind: "mesh".into(),
        source: name.into(),
        parameters,
        output: None,
        seed: opts.seed,
        deleted: Vec::new(),
    };
    let parts = opts.parts.then(|| PartLayers {
        names: if mesh.parts.is_empty() {
            vec![String::new()]
        } else {
            mesh.parts.iter().map(|p| p.name.clone()).collect()
        },
        of_stroke: stroke_parts,
    });
    let mm_per_px = opts
        .model_scale
        .map(|s| units.mm() * s.ratio() / cam.px_per_unit_at(a.bounds.0));
    MeshResult {
        drawing: Drawing {
            width: w,
            height: h,
            strokes,
            source: SourceImage::Encoded {
                mime: "image/png",
                bytes: png,
            },
            provenance,
            guides: Vec::new(),
        },
        stats,
        warnings,
        load: report,
        parts,
        mm_per_px,
    }
}

/// A visible (or hidden) run with its part and the index of its chain.
type PartRun = (u32, usize, Run);

/// One run as strokes: B-spline centre lines of order m and the same
/// B-spline applied to the relative weights as the width profile, fitted
/// to the whole chain and cut to the run ([`fit`]; two strokes when an
/// enclosure gap falls inside the run) or to the run alone.
fn make_strokes(
    kind: LineKind,
    chain: &Chain,
    run: &Run,
    scene: &Scene,
    w_ref: f32,
    opts: &MeshOptions,
) -> Vec<Stroke> {
    let m = opts.order.get(kind);
    let gap = chain.closed && opts.enclosure_gap.get(kind);
    let rel = |w: &[f32], f: &[f32]| -> Vec<f64> {
        w.iter()
            .zip(f)
            .map(|(&x, &f)| match opts.weight {
                weight::WeightMode::Screen => weight::relative(x, w_ref, opts.min_weight),
                weight::WeightMode::Ribbon => weight::ribbon(x, f, w_ref, opts.min_weight),
            })
            .collect()
    };
    let stroke = |curve: kurbo::BezPath,
                  profile: Vec<f64>,
                  points: Vec<kurbo::Point>,
                  closed: bool,
                  cut_ends: [bool; 2],
                  weights: &[f32]|
     -> Option<Stroke> {
        if curve.is_empty() {
            return None;
        }
        let mean = weights.iter().sum::<f32>() / weights.len().max(1) as f32;
        let profile: Vec<f32> = profile.into_iter().map(|x| x as f32).collect();
        let (curve, profile) =
            crate::curve::refit(&curve, &profile, crate::curve::refit::MESH_TOLERANCE);
        Some(Stroke {
            kind,
            points,
            profile,
            curve,
            closed,
            width: opts.weight_scale,
            opacity: 1.0,
            visible: run.visible,
            attributes: StrokeAttributes {
                curvature: Some(mean),
                cut_ends,
                ..StrokeAttributes::default()
            },
        })
    };
    let Some((mut pts, mut w, mut f)) = (match opts.fit {
        FitMode::Chain => visibility::chain_points(chain, scene),
        FitMode::Run => None,
    }) else {
        // --fit run: each run on its own, every end a curve end.
        let (mut pts, mut w, mut f) = (run.points.clone(), run.weights.clone(), run.facing.clone());
        let closed = run.closed && !gap;
        if run.closed && gap {
            pts.push(pts[0]);
            w.push(w[0]);
            f.push(f[0]);
        }
        let path = if closed {
            uniform_bspline_closed(&pts, m)
        } else {
            uniform_bspline(&pts, m)
        };
        let values = uniform_bspline_values(&rel(&w, &f), m, closed, 2);
        return stroke(path, values, pts, closed, [false; 2], &w)
            .into_iter()
            .collect();
    };
    let n = chain.vertices.len();
    if gap {
        pts.push(pts[0]);
        w.push(w[0]);
        f.push(f[0]);
    }
    let closed = chain.closed && !gap;
    let spans = span_count(pts.len(), m, closed);
    if spans == 0 {
        return Vec::new();
    }
    let path = if closed {
        uniform_bspline_closed(&pts, m)
    } else {
        uniform_bspline(&pts, m)
    };
    let values = uniform_bspline_values(&rel(&w, &f), m, closed, 2);
    let whole = fit::WholeCurve::new(&path, m, spans, closed);
    let pieces = fit::pieces(run.span, run.closed, n, chain.closed, gap);
    let single = pieces.len() == 1;
    pieces
        .into_iter()
        .filter_map(|pc| {
            if pc.closed {
                return stroke(
                    path.clone(),
                    values.clone(),
                    run.points.clone(),
                    true,
                    [false; 2],
                    &run.weights,
                );
            }
            let (piece, ranges) = whole.cut(pc.span.0, pc.span.1)?;
            let at = |s: f64| fit::profile_at(&values, spans, closed, s);
            let mut p: Vec<f64> = ranges
                .iter()
                .flat_map(|&(a, b)| [at(a), at(0.5 * (a + b))])
                .collect();
            p.push(at(ranges[ranges.len() - 1].1));
            let (points, weights) = if run.closed {
                (pts.clone(), w.clone())
            } else if single {
                (run.points.clone(), run.weights.clone())
            } else {
                let (q, w, _) = visibility::run_points(chain, scene, pc.span.0, pc.span.1)?;
                (q, w)
            };
            stroke(piece, p, points, false, pc.cut_ends, &weights)
        })
        .collect()
}

/// Every option, the camera and the reference curvature, by long option name.
fn parameters(opts: &MeshOptions, a: &Analysis, w_ref: f32) -> serde_json::Value {
    let mut record = serde_json::to_value(opts).unwrap_or_default();
    record["reference-curvature"] = w_ref.into();
    record["thresholds"] = serde_json::json!({
        "cap": a.thresholds[0],
        "pit": a.thresholds[1],
        "suggestive": a.thresholds[2],
    });
    record["camera"] = serde_json::json!({
        "centre": a.bounds.0,
        "radius": a.bounds.1,
        "eye": a.camera.eye,
        "right": a.camera.right,
        "up": a.camera.up,
        "forward": a.camera.forward,
        "k": a.camera.k,
    });
    record
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_options_record_uses_the_option_names_and_round_trips() {
        let mut o = MeshOptions::default();
        o.view.azimuth = -45.0;
        o.view.width = 640;
        o.features = vec![LineKind::Silhouette, LineKind::Pit];
        o.graph = PerKind::uniform(GraphKind::Directed);
        let v = serde_json::to_value(&o).unwrap();
        assert_eq!(v["view"], serde_json::json!([-45.0, 20.0]));
        assert_eq!(v["size"], serde_json::json!([640, 1024]));
        assert_eq!(v["features"], serde_json::json!(["silhouette", "pit"]));
        assert_eq!(v["graph"], "directed");
        assert_eq!(v["cap-threshold"], "97%");
        o.pit_threshold = Threshold::Value(8.0);
        let v = serde_json::to_value(&o).unwrap();
        assert_eq!(v["pit-threshold"], 8.0);
        assert_eq!(serde_json::from_value::<MeshOptions>(v).unwrap(), o);
        let partial: MeshOptions =
            serde_json::from_value(serde_json::json!({"fov": 50.0})).unwrap();
        assert_eq!(partial.view.fov, 50.0);
        assert_eq!(partial.view.width, 1024);
        assert_eq!(partial.order, PerKind::uniform(3));
        o.order.kinds.insert(LineKind::Silhouette, 4);
        let v = serde_json::to_value(&o).unwrap();
        assert_eq!(
            v["order"],
            serde_json::json!({"default": 3, "silhouette": 4})
        );
        assert_eq!(serde_json::from_value::<MeshOptions>(v).unwrap(), o);
    }
}
