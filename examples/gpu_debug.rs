#![allow(missing_docs)]
use fewlines::raster::{self, backend::Backend, load, ImageLimits, ImageOptions};
fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let img = load::load_image(&path, &ImageLimits::default())
        .unwrap()
        .image;
    let (w, h) = (img.width() as usize, img.height() as usize);
    for b in [Backend::Cpu, Backend::Gpu] {
        let o = ImageOptions {
            backend: b,
            ..Default::default()
        };
        let s = raster::run_stages(load::luminance(&img), w, h, &o).unwrap();
        let d = raster::drawing_from_stages(&s, &o);
        println!(
            "{b:?}: clusters {} paths {}",
            s.clusters.len(),
            s.paths.len()
        );
        for st in &d.strokes {
            println!(
                "  closed {} n {} first {:?} last {:?}",
                st.closed,
                st.points.len(),
                st.points.first(),
                st.points.last()
            );
        }
        let mut best = (0.0f32, 0usize);
        for (i, &v) in s.fields.likelihood.iter().enumerate() {
            if v > best.0 {
                best = (v, i);
            }
        }
        println!("  max L at {:?}", (best.1 % w, best.1 / w));
    }
}
