//! Prints the wall time of each phase of `fewlines mesh` for one file, for
//! finding where a whole-process run spends its time:
//! `cargo run --release --example mesh_phases -- MESH [REPEATS]`.

use fewlines::mesh::{
    analyse, camera, features, halfedge::HalfEdgeMesh, input, render, smooth, suggestive, tensor,
    Camera, MeshOptions,
};
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: mesh_phases MESH [REPEATS]");
    let repeats: usize = std::env::args()
        .nth(2)
        .map_or(1, |r| r.parse().expect("repeats"));
    let opts = MeshOptions::default();
    for _ in 0..repeats {
        let t = Instant::now();
        let mut last = 0.0;
        let mut lap = |name: &str| {
            let now = t.elapsed().as_secs_f64() * 1e3;
            print!("{name} {:.1}  ", now - last);
            last = now;
        };
        let (mesh, report) =
            input::load_file_with(path.as_ref(), false, &opts.load_limits()).expect("load");
        lap("load");
        let he = HalfEdgeMesh::build(&mesh);
        lap("halfedge");
        let (c, r) = camera::bounds(&mesh);
        let steps = smooth::steps_for(opts.smooth * r, smooth::mean_edge_length(&mesh, &he));
        let _ = tensor::principal(&mesh, &he, 0);
        lap("tensor(unsmoothed)");
        let t3 = tensor::principal(&mesh, &he, steps);
        lap(&format!("tensor({steps} steps)"));
        let cam = Camera::frame(c, r, &opts.view);
        let front = features::front_faces(&mesh, &he, &cam);
        let w = tensor::weight_measure(&t3, r as f32);
        let s = suggestive::find(
            &mesh,
            &he,
            &t3,
            &front,
            &cam,
            &w,
            opts.suggestive_threshold,
            r as f32,
        );
        lap(&format!("suggestive({})", s.segments.len()));
        let a = analyse(&mesh, &opts).expect("analyse");
        lap("analyse");
        let res = render(&mesh, a, report, "", &opts);
        lap("render");
        let svg = fewlines::render::svg::to_string(&res.drawing);
        lap("svg");
        println!("{} strokes, {} bytes", res.drawing.strokes.len(), svg.len());
    }
}
