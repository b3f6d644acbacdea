//! `fewlines mesh IN.obj -o OUT.svg`: a suggestive line drawing of a
//! triangle mesh (mesh paper, "A Few Good Lines").

use fewlines::mesh::{draw_mesh, Estimator, GraphKind, MeshOptions, View, MESH_KINDS};
use fewlines::LineKind;
use std::path::PathBuf;

/// Arguments of `fewlines mesh`. Symbols are the paper's; R is the distance
/// from the bounding-box centre to the farthest vertex.
#[derive(clap::Args, Debug, Clone)]
pub struct MeshArgs {
    /// The OBJ file to draw (triangles or polygons; v/vt/vn indices).
    pub input: PathBuf,
    /// Output file: .svg (layered) or .png.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Eye direction AZ,EL in degrees: eye = c + d·(cos EL·sin AZ, sin EL,
    /// cos EL·cos AZ); AZ = 0 looks down −Z, EL is clamped to ±89.9.
    #[arg(long, value_name = "AZ,EL", default_value = "30,20", value_parser = parse_pair, allow_hyphen_values = true)]
    pub view: (f64, f64),
    /// Vertical field of view in degrees; the eye is at d = 1.05·R / sin(fov/2).
    #[arg(long, default_value_t = 30.0)]
    pub fov: f64,
    /// Orthographic view of half-height 1.05·R instead of perspective.
    #[arg(long)]
    pub ortho: bool,
    /// Canvas size in px.
    #[arg(long, value_name = "WxH", default_value = "1024x1024", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Feature types to draw (§3.1), comma-separated: silhouette, boundary,
    /// crease, cap, pit, or all.
    #[arg(long, value_name = "LIST", default_value = "all", value_parser = parse_features)]
    pub features: FeatureList,
    /// Crease angle range (min, max) in degrees between the normals of two
    /// front faces (§3.1: 0 ≤ min ≤ θ ≤ max ≤ 180).
    #[arg(long, value_name = "MIN,MAX", default_value = "45,180", value_parser = parse_pair)]
    pub crease: (f64, f64),
    /// Curvature estimator w_i (§3.1): turk = Turk's maximum curvature (m1),
    /// nomura = cotangent mean curvature after Nomura & Hamada (m2).
    #[arg(long, value_enum, default_value_t = CurvatureArg::Turk)]
    pub curvature: CurvatureArg,
    /// Cap threshold τ_cap: a vertex is convex when w > τ_cap (w in units of 1/R;
    /// a sphere has w = 1).
    #[arg(long, default_value_t = 4.0)]
    pub cap_threshold: f32,
    /// Pit threshold τ_pit: a vertex is concave when w < −τ_pit.
    #[arg(long, default_value_t = 8.0)]
    pub pit_threshold: f32,
    /// Chaining graphs G (§3.2): undirected (fewer, longer chains) or directed
    /// (random edge directions: more, shorter chains, a looser drawing).
    #[arg(long, value_enum, default_value_t = GraphArg::Undirected)]
    pub graph: GraphArg,
    /// Seed of the random generator behind every chaining choice (§3.2).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// B-spline order m (§3.4), degree m − 1: higher orders pull the strokes
    /// in at their ends (gaps, enclosures) and drop chains shorter than m.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u8).range(2..=6))]
    pub order: u8,
    /// Depth-test offset δ along the vertex normal (§3.5), in units of R.
    #[arg(long, default_value_t = 0.005)]
    pub offset: f64,
    /// Keep occluded lines, in the SVG `hidden` layer.
    #[arg(long)]
    pub hidden: bool,
    /// Minimum relative line weight ε (§3.3), 0..1.
    #[arg(long, default_value_t = 0.25)]
    pub min_weight: f64,
    /// Line width in px at full weight (§3.3 weight scaling).
    #[arg(long, default_value_t = 3.0)]
    pub weight_scale: f64,
    /// Z-buffer supersampling per axis (2..4).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=4))]
    pub supersample: u32,
    /// Print n_c and l_c per feature type (Fig. 11) to stderr.
    #[arg(long)]
    pub stats: bool,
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
}

/// `--graph` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GraphArg {
    /// Undirected graphs.
    Undirected,
    /// Directed graphs with random edge directions.
    Directed,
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
            .ok_or_else(|| format!("`{w}`: use silhouette, boundary, crease, cap, pit or all"))?;
        kinds.push(k);
    }
    kinds.sort();
    kinds.dedup();
    Ok(FeatureList(kinds))
}

impl MeshArgs {
    /// The library options these arguments stand for.
    pub fn options(&self) -> MeshOptions {
        MeshOptions {
            view: View {
                azimuth: self.view.0,
                elevation: self.view.1,
                fov: self.fov,
                ortho: self.ortho,
                width: self.size.0,
                height: self.size.1,
            },
            features: self.features.0.clone(),
            crease: self.crease,
            curvature: match self.curvature {
                CurvatureArg::Turk => Estimator::Turk,
                CurvatureArg::Nomura => Estimator::Nomura,
            },
            cap_threshold: self.cap_threshold,
            pit_threshold: self.pit_threshold,
            graph: match self.graph {
                GraphArg::Undirected => GraphKind::Undirected,
                GraphArg::Directed => GraphKind::Directed,
            },
            seed: self.seed,
            order: usize::from(self.order),
            offset: self.offset,
            hidden: self.hidden,
            min_weight: self.min_weight,
            weight_scale: self.weight_scale,
            supersample: self.supersample,
        }
    }
}

/// Runs `fewlines mesh`: draws the mesh, reports warnings (and `--stats`) on
/// stderr, and writes the drawing atomically.
pub fn run(args: &MeshArgs) -> anyhow::Result<()> {
    let settings = args.out.settings();
    let out = super::output::OutputArgs::resolve(&settings)?;
    let mut result = draw_mesh(&args.input, &args.options())?;
    result.drawing.provenance.output = Some(settings);
    for w in &result.warnings {
        eprintln!("warning: {}: {w}", args.input.display());
    }
    if args.stats {
        eprintln!(
            "{}: {} vertices welded, {} degenerate faces dropped",
            args.input.display(),
            result.load.welded,
            result.load.degenerate
        );
        eprintln!(
            "{:<11} {:>7} {:>6} {:>8} {:>8}",
            "type", "edges", "n_c", "l_c", "strokes"
        );
        for s in &result.stats {
            eprintln!(
                "{:<11} {:>7} {:>6} {:>8.1} {:>8}",
                s.kind.name(),
                s.edges,
                s.chains,
                s.mean_length,
                s.strokes
            );
        }
    }
    let report = fewlines::render::write_drawing_with(&result.drawing, &args.output, &out)?;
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
        assert_eq!(parse_features("all").unwrap().0.len(), 5);
        assert!(parse_features("ridge").is_err());
    }
}
