//! Renders an SVG to PNG with resvg at a scale, for looking at strokes up
//! close: `cargo run --release --example render_svg -- IN.svg OUT.png 4`.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, output, scale] = &args[..] else {
        eprintln!("usage: render_svg IN.svg OUT.png SCALE");
        std::process::exit(2);
    };
    let svg = std::fs::read_to_string(input).expect("read SVG");
    let scale: f32 = scale.parse().expect("scale");
    let pixmap = fewlines::render::png::rasterise(&svg, scale).expect("render");
    let img = image::RgbaImage::from_raw(pixmap.width(), pixmap.height(), pixmap.data().to_vec())
        .expect("size");
    img.save(output).expect("write PNG");
}
