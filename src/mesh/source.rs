//! The light flat-shaded render for the SVG `source` layer, from the same
//! camera and Z-buffer as the visibility test.
//!
//! Each triangle gets one grey g = 205 + 45·|n·l| (flat shading; |·| so that
//! open meshes seen from behind are shaded too), with l the unit direction
//! toward a light over the viewer's left shoulder,
//! l ∝ −f + 0.5·u − 0.5·r. Background samples are white (255). Each output
//! pixel averages its s×s samples ([`super::zbuffer::DepthBuffer::render`]). Encoded as an 8-bit grey PNG with a fixed
//! filter and compression level, so the bytes are deterministic.

use super::camera::Camera;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::ImageEncoder;
use rayon::prelude::*;

/// The grey of each triangle.
pub fn face_greys(normals: &[[f32; 3]], camera: &Camera) -> Vec<u8> {
    let l = [0, 1, 2].map(|i| -camera.forward[i] + 0.5 * camera.up[i] - 0.5 * camera.right[i]);
    let len = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
    let l = l.map(|c| (c / len) as f32);
    normals
        .par_iter()
        .map(|n| {
            let d = (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]).abs();
            (205.0 + 45.0 * d).round() as u8
        })
        .collect()
}

/// PNG bytes of a grey image.
pub fn encode_png(grey: &[u8], width: u32, height: u32) -> Vec<u8> {
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Sub)
        .write_image(grey, width, height, image::ExtendedColorType::L8)
        .expect("encoding into memory cannot fail for a correctly sized buffer");
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::camera::View;

    #[test]
    fn greys_are_light_and_the_png_is_deterministic() {
        let cam = Camera::frame([0.0; 3], 1.0, &View::default());
        let greys = face_greys(&[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]], &cam);
        assert!(greys.iter().all(|g| (205..=250).contains(g)));
        assert_eq!(greys[0], greys[1]);
        let img: Vec<u8> = (0..64)
            .map(|i| if i < 30 { greys[0] } else { 255 })
            .collect();
        let a = encode_png(&img, 8, 8);
        assert_eq!(a, encode_png(&img, 8, 8));
        assert_eq!(&a[1..4], b"PNG");
    }
}
