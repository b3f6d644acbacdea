//! Writes the built-in textures, `styles/textures/*.png`, from their
//! procedural definitions in `fewlines::style::texture::generate`.
//!
//! `cargo run --release --example make_textures`

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("styles/textures");
    std::fs::create_dir_all(&dir)?;
    for name in fewlines::style::texture::BUILTIN {
        if let Some(t) = fewlines::style::texture::generate(name) {
            let path = dir.join(format!("{name}.png"));
            std::fs::write(&path, fewlines::style::texture::to_png(&t))?;
            println!("{}", path.display());
        }
    }
    Ok(())
}
