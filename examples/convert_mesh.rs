//! Writes a mesh in every input format fewlines reads, for the loading
//! measurements in BENCHMARKS.md (issue 16):
//!
//! ```text
//! cargo run --release --example convert_mesh -- IN.obj OUT_DIR
//! ```
//!
//! OUT_DIR gets NAME.obj (rewritten), NAME-bin.stl, NAME-ascii.stl,
//! NAME-ascii.ply, NAME-le.ply, NAME-be.ply and NAME.glb, all holding the
//! same welded mesh. The writers are the test suite's
//! (`tests/common/mesh_writers.rs`).

#[path = "../tests/common/mesh_writers.rs"]
mod writers;

use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(input), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: convert_mesh IN.obj OUT_DIR");
        std::process::exit(2);
    };
    let (mesh, _) = fewlines::mesh::input::load_file(Path::new(input), false)?;
    let m = writers::Mesh {
        positions: mesh.positions,
        triangles: mesh.triangles,
    };
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out)?;
    let name = Path::new(input)
        .file_stem()
        .map_or("mesh".into(), |s| s.to_string_lossy().into_owned());
    let n = m.triangles.len();
    let nv = m.positions.len();
    let files: Vec<(String, Vec<u8>)> = vec![
        (
            format!("{name}.obj"),
            writers::obj(&[(&name, &m)]).into_bytes(),
        ),
        (format!("{name}-bin.stl"), writers::stl_binary(&m)),
        (
            format!("{name}-ascii.stl"),
            writers::stl_ascii(&[(&name, &m)]).into_bytes(),
        ),
        (
            format!("{name}-ascii.ply"),
            writers::ply(&m, writers::Ply::Ascii, nv, n),
        ),
        (
            format!("{name}-le.ply"),
            writers::ply(&m, writers::Ply::Little, nv, n),
        ),
        (
            format!("{name}-be.ply"),
            writers::ply(&m, writers::Ply::Big, nv, n),
        ),
        (format!("{name}.glb"), writers::glb(&[(&name, &m)])),
    ];
    for (file, bytes) in files {
        let path = out.join(&file);
        std::fs::write(&path, &bytes)?;
        println!("{} ({} bytes)", path.display(), bytes.len());
    }
    Ok(())
}
