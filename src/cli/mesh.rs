//! `fewlines mesh IN.obj -o OUT.svg`: a suggestive line drawing of a
//! triangle mesh (mesh paper, "A Few Good Lines").

use fewlines::mesh::weight::WeightMode;
use fewlines::mesh::FitMode;
use fewlines::mesh::{
    draw_mesh, per_kind::kind_named, Estimator, GraphKind, MeshOptions, ModelScale, PerKindArg,
    Threshold, Units, MESH_KINDS,
};
use fewlines::style::spec::StyleSpec;
use fewlines::LineKind;
use std::path::PathBuf;

/// Arguments of `fewlines mesh`. Symbols are the paper's; R is the distance
/// from the bounding-box centre to the farthest vertex. Each option is an
/// `Option` laid over `MeshOptions::default()` ([`MeshArgs::options_with_style`]),
/// where the defaults are written.
#[derive(clap::Args, Debug, Clone)]
pub struct MeshArgs {
    /// The mesh to draw: OBJ, STL (binary or ASCII), PLY or glTF/GLB,
    /// recognised by content.
    pub input: PathBuf,
    /// Output file: .svg (layered), .pdf (layered, print-ready) or .png.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The shaded render in the hidden `source` layer: embedded or left
    /// out (`link` needs an image file, which a mesh has not).
    #[arg(long, value_enum, default_value_t = super::source::SourceMode::Embed, value_name = "MODE")]
    pub source: super::source::SourceMode,
    /// Eye direction AZ,EL in degrees: eye = c + d·(cos EL·sin AZ, sin EL,
    /// cos EL·cos AZ); AZ = 0 looks down −Z, EL is clamped to ±89.9.
    #[arg(long, value_name = "AZ,EL", value_parser = parse_pair, allow_hyphen_values = true)]
    pub view: Option<(f64, f64)>,
    /// Vertical field of view in degrees; the eye is at d = 1.05·R / sin(fov/2).
    #[arg(long)]
    pub fov: Option<f64>,
    /// Orthographic view of half-height 1.05·R instead of perspective.
    #[arg(long)]
    pub ortho: bool,
    /// Canvas size in px.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Feature types to draw (§3.1), comma-separated: silhouette, boundary,
    /// crease, cap, pit, suggestive (DeCarlo et al.'s suggestive contours),
    /// or all.
    #[arg(long, value_name = "LIST", value_parser = parse_features)]
    pub features: Option<FeatureList>,
    /// Crease angle range (min, max) in degrees between the normals of two
    /// front faces (§3.1: 0 ≤ min ≤ θ ≤ max ≤ 180).
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_pair)]
    pub crease: Option<(f64, f64)>,
    /// Curvature estimator w_i (§3.1): tensor = principal curvatures from
    /// curvature tensors (Rusinkiewicz 2004; caps and pits on elliptic
    /// regions only), turk = Turk's maximum curvature (m1), nomura =
    /// cotangent mean curvature after Nomura & Hamada (m2).
    #[arg(long, value_enum)]
    pub curvature: Option<CurvatureArg>,
    /// Curvature smoothing σ before thresholding, in units of R (0: none).
    #[arg(long, value_name = "σ")]
    pub smooth: Option<f64>,
    /// Cap threshold τ_cap: a vertex is convex when w > τ_cap (w in units of
    /// 1/R; a sphere has w = 1), or a percentile of the mesh's w such as 97%
    /// (never under 1).
    #[arg(long, value_name = "τ|P%", value_parser = parse_threshold, allow_hyphen_values = true)]
    pub cap_threshold: Option<Threshold>,
    /// Pit threshold τ_pit: a vertex is concave when w < −τ_pit, or a
    /// percentile of −w such as 97% (never under 1).
    #[arg(long, value_name = "τ|P%", value_parser = parse_threshold, allow_hyphen_values = true)]
    pub pit_threshold: Option<Threshold>,
    /// Suggestive-contour threshold t_d on R²·D_w(sin²θ κ_r), or a
    /// percentile of it over the faces a zero of κ_r crosses.
    #[arg(long, value_name = "t|P%", value_parser = parse_threshold)]
    pub suggestive_threshold: Option<Threshold>,
    /// Drop cap, pit and suggestive chains whose extent (bounding-box
    /// diagonal) is under this, in units of R.
    #[arg(long, value_name = "L")]
    pub prune_length: Option<f64>,
    /// Drop cap, pit and suggestive chains whose mean ratio to their
    /// threshold is under this (1: keep all).
    #[arg(long, value_name = "S")]
    pub prune_strength: Option<f32>,
    /// Chaining graphs G (§3.2): undirected (fewer, longer chains) or directed
    /// (random edge directions: more, shorter chains, a looser drawing); for
    /// every kind, or per kind as KIND=G,… (e.g. crease=directed).
    #[arg(long, value_name = "G|KIND=G,…", value_parser = parse_graph)]
    pub graph: Option<PerKindArg<GraphKind>>,
    /// Seed of the random generator behind every chaining choice (§3.2).
    #[arg(long)]
    pub seed: Option<u64>,
    /// B-spline order m (§3.4), 2..6, degree m − 1: higher orders pull the
    /// strokes in at their ends (gaps, enclosures) and drop chains shorter
    /// than m; for every kind, or per kind as KIND=M,… (e.g.
    /// silhouette=4,crease=2).
    #[arg(long, value_name = "M|KIND=M,…", value_parser = parse_order)]
    pub order: Option<PerKindArg<usize>>,
    /// Depth-test offset δ along the vertex normal (§3.5), in units of R.
    #[arg(long)]
    pub offset: Option<f64>,
    /// Keep occluded lines, in the SVG `hidden` layer.
    #[arg(long)]
    pub hidden: bool,
    /// What each stroke's B-spline is fitted to: chain = the whole chain, cut
    /// where visibility changes (occlusions cut cleanly, Fig. 9 gaps only
    /// at chain ends); run = each visible run on its own.
    #[arg(long, value_enum, value_name = "MODE")]
    pub fit: Option<FitArg>,
    /// Draw closed chains as open B-splines, leaving the enclosure gap of
    /// Fig. 9 at the chain's first vertex (none at order 2, wider as m
    /// grows): on or off for every kind, or per kind as KIND=on,… (e.g.
    /// silhouette=on).
    #[arg(long, value_name = "on|off|KIND=on,…", value_parser = parse_enclosure_gap)]
    pub enclosure_gap: Option<Box<PerKindArg<bool>>>,
    /// Line weight (§3.3): screen = width from |w| whatever the line's angle
    /// to the view; ribbon = the paper's ribbon v + |w|N as the camera sees
    /// it (lines facing the viewer thin to ε).
    #[arg(long, value_enum, value_name = "MODE")]
    pub weight: Option<WeightArg>,
    /// Minimum relative line weight ε (§3.3), 0..1.
    #[arg(long)]
    pub min_weight: Option<f64>,
    /// Line width in px at full weight (§3.3 weight scaling).
    #[arg(long)]
    pub weight_scale: Option<f64>,
    /// Z-buffer supersampling per axis (2..4).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=4))]
    pub supersample: Option<u32>,
    /// Print n_c and l_c per feature type (Fig. 11) to stderr.
    #[arg(long)]
    pub stats: bool,
    /// Draw each part (OBJ object or group, glTF node, STL solid) as its own
    /// sub-layer of lines, hidden and centerlines; parts still hide each other.
    #[arg(long)]
    pub parts: bool,
    /// What one model unit is: mm, cm, m or in (default: m for glTF, mm
    /// for the rest). Used by --model-scale.
    #[arg(long, value_name = "UNIT", value_parser = parse_units)]
    pub units: Option<Units>,
    /// Draw to scale A:B (e.g. 1:2 prints the model at half size): the
    /// page follows from the model's size; with --page the drawing is
    /// centred on it. Exact with --ortho; with perspective it holds at the
    /// depth of the centre.
    #[arg(long, value_name = "A:B", value_parser = parse_model_scale, conflicts_with = "width")]
    pub model_scale: Option<ModelScale>,
    /// Refuse a mesh of more triangles than this (after polygons are split).
    #[arg(long, value_name = "N")]
    pub max_triangles: Option<u64>,
    /// Refuse an OBJ or ASCII STL file with a line longer than this, in bytes.
    #[arg(long, value_name = "BYTES")]
    pub max_line_bytes: Option<u64>,
    /// Style, physical size and resolution of the output.
    #[command(flatten)]
    pub out: super::output::OutputArgs,
}

/// `--curvature` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurvatureArg {
    /// Turk's approximate maximum curvature.
    Turk,
    /// Mean curvature (Nomura & Hamada).
    Nomura,
    /// Principal curvatures from curvature tensors (Rusinkiewicz).
    Tensor,
}

/// `--fit` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitArg {
    /// The whole chain, cut to each run.
    Chain,
    /// Each run on its own.
    Run,
}

/// `--weight` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WeightArg {
    /// Screen-space width.
    Screen,
    /// The paper's ribbon seen through the camera.
    Ribbon,
}

/// A parsed `--features` list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FeatureList(pub Vec<LineKind>);

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("`{s}`: expected two numbers A,B"))?;
    let num = |x: &str| {
        x.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{x}` is not a finite number"))
    };
    Ok((num(a)?, num(b)?))
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (a, b) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}`: expected WxH, e.g. 1024x768"))?;
    let num = |x: &str| {
        x.trim()
            .parse::<u32>()
            .ok()
            .filter(|&v| (1..=16384).contains(&v))
            .ok_or_else(|| format!("`{x}`: a side must be 1..=16384"))
    };
    Ok((num(a)?, num(b)?))
}

fn parse_order(s: &str) -> Result<PerKindArg<usize>, String> {
    PerKindArg::parse(s, |v| {
        v.parse::<usize>()
            .ok()
            .filter(|m| (2..=6).contains(m))
            .ok_or_else(|| format!("`{v}`: an order is 2..=6"))
    })
}

fn parse_graph_kind(v: &str) -> Result<GraphKind, String> {
    match v {
        "undirected" => Ok(GraphKind::Undirected),
        "directed" => Ok(GraphKind::Directed),
        _ => Err(format!("`{v}`: use directed or undirected")),
    }
}

/// `--enclosure-gap` (boxed: the one `MeshArgs` field that would make the
/// `mesh` command's arguments much larger than the others).
fn parse_enclosure_gap(s: &str) -> Result<Box<PerKindArg<bool>>, String> {
    PerKindArg::parse(s, |v| match v {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("`{v}`: use on or off")),
    })
    .map(Box::new)
}

fn parse_graph(s: &str) -> Result<PerKindArg<GraphKind>, String> {
    PerKindArg::parse(s, parse_graph_kind)
}

fn parse_threshold(s: &str) -> Result<Threshold, String> {
    Threshold::parse(s)
}

fn parse_units(s: &str) -> Result<Units, String> {
    Units::parse(s).map_err(|e| e.to_string())
}

fn parse_model_scale(s: &str) -> Result<ModelScale, String> {
    ModelScale::parse(s).map_err(|e| e.to_string())
}

fn parse_features(s: &str) -> Result<FeatureList, String> {
    let mut kinds = Vec::new();
    for w in s.split(',').map(str::trim) {
        if w == "all" {
            kinds.extend(MESH_KINDS);
            continue;
        }
        let k = MESH_KINDS
            .into_iter()
            .find(|k| k.name() == w)
            .ok_or_else(|| {
                format!("`{w}`: use silhouette, boundary, crease, cap, pit, suggestive or all")
            })?;
        kinds.push(k);
    }
    kinds.sort();
    kinds.dedup();
    Ok(FeatureList(kinds))
}

impl MeshArgs {
    /// The library options these arguments stand for: the defaults, then
    /// the style's per-kind `order`, `graph` and `enclosure_gap`
    /// (`[kinds.KIND]`), then every
    /// option given (checked by the library). The command line's `KIND=`
    /// entries win over the style's; a bare value sets the kinds neither
    /// names.
    pub fn options_with_style(&self, style: &StyleSpec) -> MeshOptions {
        let mut o = MeshOptions::default();
        for (name, k) in &style.kinds {
            let Some(kind) = kind_named(name) else {
                continue;
            };
            if let Some(m) = k.order {
                o.order.kinds.insert(kind, usize::from(m));
            }
            if let Some(g) = k.graph.as_deref().and_then(|g| parse_graph_kind(g).ok()) {
                o.graph.kinds.insert(kind, g);
            }
            if let Some(e) = k.enclosure_gap {
                o.enclosure_gap.kinds.insert(kind, e);
            }
        }
        self.options_over(o)
    }

    fn options_over(&self, mut o: MeshOptions) -> MeshOptions {
        if let Some((az, el)) = self.view {
            (o.view.azimuth, o.view.elevation) = (az, el);
        }
        if let Some(fov) = self.fov {
            o.view.fov = fov;
        }
        o.view.ortho |= self.ortho;
        if let Some((w, h)) = self.size {
            (o.view.width, o.view.height) = (w, h);
        }
        if let Some(f) = &self.features {
            o.features = f.0.clone();
        }
        if let Some(c) = self.curvature {
            o.curvature = match c {
                CurvatureArg::Turk => Estimator::Turk,
                CurvatureArg::Nomura => Estimator::Nomura,
                CurvatureArg::Tensor => Estimator::Tensor,
            };
        }
        if let Some(f) = self.fit {
            o.fit = match f {
                FitArg::Chain => FitMode::Chain,
                FitArg::Run => FitMode::Run,
            };
        }
        if let Some(w) = self.weight {
            o.weight = match w {
                WeightArg::Screen => WeightMode::Screen,
                WeightArg::Ribbon => WeightMode::Ribbon,
            };
        }
        if let Some(g) = &self.graph {
            g.apply(&mut o.graph);
        }
        if let Some(m) = &self.order {
            m.apply(&mut o.order);
        }
        if let Some(e) = &self.enclosure_gap {
            e.apply(&mut o.enclosure_gap);
        }
        overlay_given!(self, o;
            crease,
            smooth,
            cap_threshold,
            pit_threshold,
            suggestive_threshold,
            prune_length,
            prune_strength,
            seed,
            offset,
            min_weight,
            weight_scale,
            supersample,
            max_triangles,
            max_line_bytes
        );
        o.hidden |= self.hidden;
        o.parts |= self.parts;
        o.units = self.units.or(o.units);
        o.model_scale = self.model_scale.or(o.model_scale);
        o
    }
}

/// Runs `fewlines mesh`: draws the mesh, reports warnings (and `--stats`) on
/// stderr, and writes the drawing atomically.
pub fn run(args: &MeshArgs) -> anyhow::Result<()> {
    let settings = args.out.settings();
    // The style's per-kind order and graph take part in the drawing.
    let resolved = super::output::OutputArgs::resolve(&settings)?;
    let mut result = draw_mesh(&args.input, &args.options_with_style(&resolved.style.spec))?;
    let out = fewlines::export::finish_mesh(&mut result, &settings, resolved);
    if let Ok(format) = fewlines::render::Format::from_path(&args.output) {
        for w in args.out.inapplicable(format) {
            eprintln!("fewlines: warning: {}: {w}", args.output.display());
        }
    }
    args.source
        .apply(&mut result.drawing, &args.input, &args.output, false)?;
    for w in &result.warnings {
        eprintln!("fewlines: warning: {}: {w}", args.input.display());
    }
    if args.stats {
        super::print_line_stats(&args.input, &result.drawing);
        eprintln!(
            "{}: {} vertices welded, {} degenerate faces dropped",
            args.input.display(),
            result.load.welded,
            result.load.degenerate
        );
        eprintln!(
            "{:<11} {:>7} {:>6} {:>8} {:>8} {:>7}",
            "type", "edges", "n_c", "l_c", "strokes", "pruned"
        );
        for s in &result.stats {
            eprintln!(
                "{:<11} {:>7} {:>6} {:>8.1} {:>8} {:>7}",
                s.kind.name(),
                s.edges,
                s.chains,
                s.mean_length,
                s.strokes,
                s.pruned
            );
        }
    }
    let report = fewlines::render::write_drawing_parts(
        &result.drawing,
        result.parts.as_ref(),
        &args.output,
        &out,
    )?;
    let mm_per_px = out.placement(&result.drawing)?.mm_per_px;
    args.out.report(&args.output, &report, mm_per_px);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_parsers_accept_the_documented_forms() {
        assert_eq!(parse_pair("30,-20").unwrap(), (30.0, -20.0));
        assert!(parse_pair("30").is_err() && parse_pair("a,1").is_err());
        assert_eq!(parse_size("640x480").unwrap(), (640, 480));
        assert!(parse_size("0x10").is_err());
        assert_eq!(
            parse_features("pit,silhouette").unwrap().0,
            vec![LineKind::Silhouette, LineKind::Pit]
        );
        assert_eq!(parse_features("all").unwrap().0.len(), 6);
        assert_eq!(
            parse_features("suggestive").unwrap().0,
            vec![LineKind::Suggestive]
        );
        assert_eq!(parse_threshold("97%").unwrap(), Threshold::Percentile(97.0));
        let o = parse_order("silhouette=4,crease=2").unwrap();
        assert_eq!(o.kinds[&LineKind::Silhouette], 4);
        assert!(parse_order("7").is_err() && parse_order("cap=1").is_err());
        let g = parse_graph("crease=directed").unwrap();
        assert_eq!(g.kinds[&LineKind::Crease], GraphKind::Directed);
        assert!(parse_graph("crease=sideways").is_err());
        let e = parse_enclosure_gap("off,silhouette=on").unwrap();
        assert_eq!(
            (e.default, e.kinds[&LineKind::Silhouette]),
            (Some(false), true)
        );
        assert!(parse_enclosure_gap("yes").is_err());
        assert!(parse_features("ridge").is_err());
    }
}
