//! Seed inputs for every target, generated (so that no binary seed need be
//! committed): small pictures in each image format, a tetrahedron in each
//! mesh format, a guided drawing fewlines wrote, the style presets and two
//! provenance records. `examples/fuzz_seeds.rs` writes them as corpus
//! files; `tests/hostile_fuzz.rs` mutates them with the fixtures.

use super::small_drawing;
use crate::mesh::{draw_mesh_bytes, MeshOptions};
use crate::pipeline::ImagePipeline;
use crate::raster::load::{decode_image, ImageLimits};
use crate::raster::ImageOptions;
use crate::style::presets::PRESETS;
use image::{DynamicImage, ImageFormat};
use std::io::Cursor;
use std::path::Path;

/// A 24×20 picture with an edge in each direction (a disk and a bar).
pub fn picture() -> DynamicImage {
    let img = image::RgbImage::from_fn(24, 20, |x, y| {
        let (dx, dy) = (x as f32 - 9.0, y as f32 - 10.0);
        let disk = dx * dx + dy * dy < 30.0;
        let bar = (17..20).contains(&x) && (3..17).contains(&y);
        image::Rgb(if disk || bar {
            [30, 20, 90]
        } else {
            [230, 220, 200]
        })
    });
    DynamicImage::ImageRgb8(img)
}

/// [`picture`] encoded as PNG (8 and 16 bits, grey and colour), JPEG, GIF,
/// TIFF and WebP.
pub fn images() -> Vec<Vec<u8>> {
    let pic = picture();
    let variants = [
        (pic.clone(), ImageFormat::Png),
        (DynamicImage::ImageLuma8(pic.to_luma8()), ImageFormat::Png),
        (DynamicImage::ImageRgba16(pic.to_rgba16()), ImageFormat::Png),
        (pic.clone(), ImageFormat::Jpeg),
        (pic.clone(), ImageFormat::Gif),
        (pic.clone(), ImageFormat::Tiff),
        (DynamicImage::ImageRgba8(pic.to_rgba8()), ImageFormat::WebP),
    ];
    variants
        .into_iter()
        .filter_map(|(img, format)| {
            let mut out = Vec::new();
            img.write_to(&mut Cursor::new(&mut out), format).ok()?;
            Some(out)
        })
        .collect()
}

const TETRA: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];

/// A tetrahedron as OBJ (with a quad, groups and a negative index), ASCII
/// and binary STL, and ASCII and binary PLY.
pub fn meshes() -> Vec<Vec<u8>> {
    let obj = "# tetra\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nf 1 3 2\nf 1 2 4\n\
               g b\nf 2 3 4\nf 3 1 -2\nf 2 5 3 4\n"
        .as_bytes()
        .to_vec();
    let mut ascii = String::from("solid t\n");
    for f in FACES {
        ascii.push_str("facet normal 0 0 0\nouter loop\n");
        for v in f {
            let p = TETRA[v];
            ascii.push_str(&format!("vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        ascii.push_str("endloop\nendfacet\n");
    }
    ascii.push_str("endsolid t\n");
    let mut binary = vec![0u8; 80];
    binary.extend((FACES.len() as u32).to_le_bytes());
    for f in FACES {
        binary.extend([0u8; 12]);
        for v in f {
            binary.extend(TETRA[v].iter().flat_map(|c| c.to_le_bytes()));
        }
        binary.extend([0u8; 2]);
    }
    let header = |format: &str| {
        format!(
            "ply\nformat {format} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
        )
    };
    let mut ply = header("ascii");
    for p in TETRA {
        ply.push_str(&format!("{} {} {}\n", p[0], p[1], p[2]));
    }
    for f in FACES {
        ply.push_str(&format!("3 {} {} {}\n", f[0], f[1], f[2]));
    }
    let mut ply_bin = header("binary_little_endian").into_bytes();
    for p in TETRA {
        ply_bin.extend(p.iter().flat_map(|c| c.to_le_bytes()));
    }
    for f in FACES {
        ply_bin.push(3);
        ply_bin.extend(f.iter().flat_map(|&i| (i as i32).to_le_bytes()));
    }
    vec![obj, ascii.into_bytes(), binary, ply.into_bytes(), ply_bin]
}

/// A drawing fewlines wrote of [`picture`], its source embedded, with two
/// guidance curves in its guidance layer.
pub fn guides() -> Vec<Vec<u8>> {
    let mut png = Vec::new();
    if picture()
        .write_to(&mut Cursor::new(&mut png), ImageFormat::Png)
        .is_err()
    {
        return Vec::new();
    }
    let limits = ImageLimits {
        max_side: 64,
        max_pixels: super::MAX_PIXELS,
    };
    let Ok(loaded) = decode_image(Path::new("seed.png"), png, &limits) else {
        return Vec::new();
    };
    let mut pipeline = ImagePipeline::from_loaded(loaded, "seed.png", ImageOptions::default());
    let Ok(mut drawing) = pipeline.drawing() else {
        return Vec::new();
    };
    let unguided = crate::render::svg::to_string(&drawing);
    drawing.guides = vec![
        vec![(2.0, 18.0).into(), (12.0, 15.0).into(), (22.0, 18.0).into()],
        vec![(15.0, 2.0).into(), (15.0, 18.0).into()],
    ];
    vec![
        crate::render::svg::to_string(&drawing).into_bytes(),
        unguided.into_bytes(),
    ]
}

/// The text of every style preset.
pub fn styles() -> Vec<Vec<u8>> {
    PRESETS.iter().map(|(_, t)| t.as_bytes().to_vec()).collect()
}

/// The provenance JSON of an image drawing (with output settings) and of
/// a mesh drawing.
pub fn provenances() -> Vec<Vec<u8>> {
    let mut image = small_drawing().provenance.clone();
    image.output = Some(crate::render::OutputSettings {
        page: Some("A5".into()),
        ..Default::default()
    });
    let mut out = vec![serde_json::to_vec(&image).unwrap_or_default()];
    let obj = &meshes()[0];
    if let Ok(r) = draw_mesh_bytes(obj, "seed.obj", &MeshOptions::default()) {
        out.push(serde_json::to_vec(&r.drawing.provenance).unwrap_or_default());
    }
    out
}

/// The seeds of the target `name` (`image`, `mesh`, `guide`, `style`,
/// `provenance`); none for another name.
pub fn of(name: &str) -> Vec<Vec<u8>> {
    match name {
        "image" => images(),
        "mesh" => meshes(),
        "guide" => guides(),
        "style" => styles(),
        "provenance" => provenances(),
        _ => Vec::new(),
    }
}
