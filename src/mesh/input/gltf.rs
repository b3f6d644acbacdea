//! glTF 2.0 (`.gltf` JSON and `.glb`) read into a [`Soup`]: the triangles of
//! every mesh in the default scene, placed by their nodes' transforms, one
//! part per node that has a mesh.
//!
//! The `gltf` crate (without its `import` feature, which reads any URI)
//! parses and validates the JSON document. The GLB container, the buffers
//! and the accessors are read here: the crate's GLB reader panics on a
//! header length under 12 in debug builds, and its accessor reader trusts
//! strides and counts; here every length is checked and an error is one
//! line. Buffer URIs go through [`super::uri::check`] before any is read.

use super::uri::{check, BufferUri};
use crate::mesh::soup::Soup;
use crate::{Error, Result};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;
use std::path::Path;

type Mat = [[f64; 4]; 4];

/// Reads glTF from `bytes` (GLB when `glb`); `dir` is the folder external
/// buffers are looked up in (`None`: refuse them).
pub fn read(bytes: &[u8], path: &Path, glb: bool, dir: Option<&Path>) -> Result<Soup> {
    let bad = |cause: String| Error::bad_input(path, cause);
    let (json, bin) = if glb {
        split_glb(bytes).map_err(bad)?
    } else {
        (bytes, None)
    };
    let doc = document(json).map_err(bad)?;
    let buffers = load_buffers(&doc, bin, dir).map_err(bad)?;
    let mut soup = Soup::default();
    place_nodes(&doc, &buffers, &mut soup).map_err(bad)?;
    Ok(soup)
}

/// The validated document. Every check of the `gltf` crate holds (the
/// indices between objects above all, which its accessors trust) except
/// one: a POSITION accessor without `min`/`max`, which the specification
/// asks for but many exporters leave out and nothing here reads.
fn document(json: &[u8]) -> std::result::Result<gltf::Document, String> {
    use gltf::json::validation::{Error as Invalid, Validate};
    let root: gltf::json::Root = gltf::json::deserialize::from_slice(json)
        .map_err(|e| format!("invalid glTF JSON ({})", one_line(&e.to_string())))?;
    // The crate's own check of a primitive indexes `accessors` with the
    // POSITION index before any index is checked, and panics on one out of
    // range (found by fuzzing): that index is checked here first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let position = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
            if let Some(i) = prim.attributes.get(&position) {
                if i.value() >= root.accessors.len() {
                    return Err(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION: \
                         accessor {} of the {} there are",
                        i.value(),
                        root.accessors.len()
                    ));
                }
            }
        }
    }
    let mut problems = Vec::new();
    root.validate(&root, gltf::json::Path::new, &mut |path, e| {
        let at = path().0;
        let bounds = at.ends_with(".min") || at.ends_with(".max");
        if !(bounds && e == Invalid::Missing) {
            problems.push(format!("{at}: {e}"));
        }
    });
    if let Some(first) = problems.first() {
        return Err(format!("invalid glTF: {first}"));
    }
    Ok(gltf::Document::from_json_without_validation(root))
}

/// The JSON and BIN chunks of a GLB, with every length checked.
fn split_glb(b: &[u8]) -> std::result::Result<(&[u8], Option<&[u8]>), String> {
    let u32_at = |at: usize| {
        b.get(at..at + 4)
            .map(|x| u32::from_le_bytes([x[0], x[1], x[2], x[3]]))
    };
    let (Some(version), Some(length)) = (u32_at(4), u32_at(8)) else {
        return Err(format!(
            "truncated GLB: {} bytes, shorter than its 12-byte header",
            b.len()
        ));
    };
    if version != 2 {
        return Err(format!("GLB version {version} (only glTF 2.0 is read)"));
    }
    if length as usize != b.len() {
        return Err(format!(
            "GLB header says {length} bytes but the file has {}",
            b.len()
        ));
    }
    let mut at = 12;
    let mut chunks: Vec<(&[u8], [u8; 4])> = Vec::new();
    while at < b.len() {
        let (Some(len), Some(kind)) = (u32_at(at), b.get(at + 4..at + 8)) else {
            return Err(format!("GLB chunk {} has a truncated header", chunks.len()));
        };
        let start = at + 8;
        let end = start as u64 + u64::from(len);
        if end > b.len() as u64 {
            return Err(format!(
                "GLB chunk {} claims {len} bytes but only {} remain",
                chunks.len(),
                b.len() - start
            ));
        }
        chunks.push((
            &b[start..end as usize],
            [kind[0], kind[1], kind[2], kind[3]],
        ));
        at = end as usize;
    }
    match chunks.first() {
        Some((json, [b'J', b'S', b'O', b'N'])) => {
            let bin = chunks
                .get(1)
                .filter(|(_, k)| k == b"BIN\0")
                .map(|(d, _)| *d);
            Ok((json, bin))
        }
        _ => Err("GLB does not begin with a JSON chunk".into()),
    }
}

/// Every buffer's bytes. All URIs are checked before the first is read.
fn load_buffers(
    doc: &gltf::Document,
    bin: Option<&[u8]>,
    dir: Option<&Path>,
) -> std::result::Result<Vec<Vec<u8>>, String> {
    let mut sources = Vec::new();
    for b in doc.buffers() {
        sources.push(match b.source() {
            gltf::buffer::Source::Bin => None,
            gltf::buffer::Source::Uri(u) => {
                Some(check(u).map_err(|why| format!("buffer {}: {why}", b.index()))?)
            }
        });
    }
    let mut out = Vec::new();
    for (b, source) in doc.buffers().zip(sources) {
        let data = match source {
            None => bin
                .ok_or(format!(
                    "buffer {} is the GLB's BIN chunk, which is missing",
                    b.index()
                ))?
                .to_vec(),
            Some(BufferUri::Data(d)) => d,
            Some(BufferUri::File(rel)) => read_beside(dir, &rel)
                .map_err(|why| format!("buffer {} (`{}`): {why}", b.index(), rel.display()))?,
        };
        if data.len() < b.length() {
            return Err(format!(
                "buffer {} has {} bytes, fewer than the {} it declares",
                b.index(),
                data.len(),
                b.length()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Reads `rel` in `dir` after making sure that, links resolved, it still
/// lies inside `dir`.
fn read_beside(dir: Option<&Path>, rel: &Path) -> std::result::Result<Vec<u8>, String> {
    let dir = dir.ok_or("external buffers need the glTF to be a file")?;
    let root = dir.canonicalize().map_err(|e| e.to_string())?;
    let full = root.join(rel).canonicalize().map_err(|e| e.to_string())?;
    if !full.starts_with(&root) {
        return Err("resolves outside the glTF's folder".into());
    }
    let meta = std::fs::metadata(&full).map_err(|e| e.to_string())?;
    if !meta.is_file() || meta.len() > crate::mesh::load::MAX_FILE_BYTES {
        return Err("not a regular file under the 1 GiB limit".into());
    }
    std::fs::read(&full).map_err(|e| e.to_string())
}

/// Walks the default scene (else the first, else every root node) and puts
/// each node's mesh, transformed, into `soup` as a part of its own.
fn place_nodes(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    soup: &mut Soup,
) -> std::result::Result<(), String> {
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut child = vec![false; doc.nodes().len()];
            doc.nodes()
                .flat_map(|n| n.children())
                .for_each(|c| child[c.index()] = true);
            doc.nodes().filter(|n| !child[n.index()]).collect()
        }
    };
    let mut seen = vec![false; doc.nodes().len()];
    let mut stack: Vec<(gltf::Node, Mat)> =
        roots.into_iter().rev().map(|n| (n, IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[node.index()], true) {
            return Err(format!(
                "node {} is reached twice (a cycle, or two parents)",
                node.index()
            ));
        }
        let world = mul(&parent, &to_f64(node.transform().matrix()));
        if let Some(mesh) = node.mesh() {
            let name = node.name().or(mesh.name()).unwrap_or("");
            let part = soup.begin_part(name);
            for prim in mesh.primitives() {
                add_primitive(&prim, &world, buffers, soup, part).map_err(|why| {
                    format!("mesh {} primitive {}: {why}", mesh.index(), prim.index())
                })?;
            }
        }
        let children: Vec<gltf::Node> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
    }
    Ok(())
}

/// Adds one primitive's triangles (lists, strips and fans; points and
/// lines are skipped), with its positions transformed by `m`. A transform
/// that mirrors (negative determinant) reverses the winding, as the
/// specification says, so corners are swapped back.
fn add_primitive(
    prim: &gltf::Primitive,
    m: &Mat,
    buffers: &[Vec<u8>],
    soup: &mut Soup,
    part: u32,
) -> std::result::Result<(), String> {
    let mode = prim.mode();
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        return Ok(());
    }
    let pos = prim
        .get(&gltf::Semantic::Positions)
        .ok_or("no POSITION attribute")?;
    if pos.dimensions() != Dimensions::Vec3 || pos.data_type() != DataType::F32 || pos.normalized()
    {
        return Err("POSITION must be a float VEC3 accessor".into());
    }
    let count = pos.count();
    let base = soup.positions.len() as u32;
    let bytes = accessor_bytes(&pos, buffers)?;
    soup.positions.reserve(count);
    for (stride_at, i) in bytes.iter().zip(0..) {
        let f = |k: usize| {
            f64::from(f32::from_le_bytes([
                stride_at[k],
                stride_at[k + 1],
                stride_at[k + 2],
                stride_at[k + 3],
            ]))
        };
        let p = [f(0), f(4), f(8)];
        let q =
            [0, 1, 2].map(|r| (m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r]) as f32);
        if !q.iter().all(|c| c.is_finite()) {
            return Err(format!(
                "position {i} is NaN or infinite (after its transform)"
            ));
        }
        soup.positions.push(q);
    }
    let indices: Vec<u32> = match prim.indices() {
        None => (0..count as u32).collect(),
        Some(acc) => {
            let size = match (acc.dimensions(), acc.data_type()) {
                (Dimensions::Scalar, DataType::U8) => 1,
                (Dimensions::Scalar, DataType::U16) => 2,
                (Dimensions::Scalar, DataType::U32) => 4,
                _ => return Err("indices must be unsigned byte, short or int scalars".into()),
            };
            let raw = accessor_bytes(&acc, buffers)?;
            let mut out = Vec::with_capacity(acc.count());
            for e in raw {
                let mut a = [0u8; 4];
                a[..size].copy_from_slice(&e[..size]);
                let v = u32::from_le_bytes(a);
                if v as usize >= count {
                    return Err(format!("index {v} is out of range (0..{count})"));
                }
                out.push(base + v);
            }
            out
        }
    };
    let flip = det3(m) < 0.0;
    let mut push = |a: u32, b: u32, c: u32| {
        soup.push(if flip { [a, c, b] } else { [a, b, c] }, part);
    };
    match mode {
        Mode::Triangles => {
            if !indices.len().is_multiple_of(3) {
                return Err(format!(
                    "{} triangle corners, not a multiple of 3",
                    indices.len()
                ));
            }
            indices.chunks_exact(3).for_each(|t| push(t[0], t[1], t[2]));
        }
        Mode::TriangleStrip => {
            for i in 0..indices.len().saturating_sub(2) {
                let (a, b, c) = (indices[i], indices[i + 1], indices[i + 2]);
                if i % 2 == 0 {
                    push(a, b, c);
                } else {
                    push(b, a, c);
                }
            }
        }
        _ => {
            for i in 1..indices.len().saturating_sub(1) {
                push(indices[0], indices[i], indices[i + 1]);
            }
        }
    }
    Ok(())
}

/// The bytes of each element of `acc`, every range checked: the view lies
/// in its buffer, the stride holds an element, the last element ends in
/// the view. Sparse accessors are refused.
fn accessor_bytes<'b>(
    acc: &gltf::Accessor,
    buffers: &'b [Vec<u8>],
) -> std::result::Result<Vec<&'b [u8]>, String> {
    if acc.sparse().is_some() {
        return Err(format!(
            "accessor {} is sparse (not supported)",
            acc.index()
        ));
    }
    let view = acc
        .view()
        .ok_or(format!("accessor {} has no buffer view", acc.index()))?;
    let buffer = &buffers[view.buffer().index()];
    let (vo, vl) = (view.offset() as u64, view.length() as u64);
    if vo + vl > buffer.len() as u64 {
        return Err(format!(
            "buffer view {} ends at byte {} of a {}-byte buffer",
            view.index(),
            vo + vl,
            buffer.len()
        ));
    }
    let data = &buffer[vo as usize..(vo + vl) as usize];
    let size = acc.size();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!(
            "buffer view {} has a stride under its element size",
            view.index()
        ));
    }
    let n = acc.count() as u64;
    if n == 0 {
        return Ok(Vec::new());
    }
    let end = acc.offset() as u64 + stride as u64 * (n - 1) + size as u64;
    if end > vl {
        return Err(format!(
            "accessor {} needs {end} bytes of a {vl}-byte buffer view",
            acc.index()
        ));
    }
    Ok((0..n as usize)
        .map(|i| {
            let at = acc.offset() + i * stride;
            &data[at..at + size]
        })
        .collect())
}

const IDENTITY: Mat = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn to_f64(m: [[f32; 4]; 4]) -> Mat {
    m.map(|c| c.map(f64::from))
}

/// The product a·b of column-major matrices.
fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut out = [[0.0; 4]; 4];
    for (c, col) in out.iter_mut().enumerate() {
        for (r, v) in col.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[k][r] * b[c][k]).sum();
        }
    }
    out
}

/// The determinant of the upper-left 3×3 block.
fn det3(m: &Mat) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2])
        - m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2])
        + m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2])
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-triangle glTF with its buffer as a data URI, under `nodes`.
    fn triangle(nodes: &str) -> String {
        use base64::Engine;
        let mut bin = Vec::new();
        for v in [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            bin.extend(v.to_le_bytes());
        }
        let data = base64::engine::general_purpose::STANDARD.encode(&bin);
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],{nodes},
            "meshes":[{{"name":"tri","primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}}],
            "bufferViews":[{{"buffer":0,"byteLength":36}}],
            "buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{data}"}}]}}"#
        )
    }

    fn load(text: &str) -> std::result::Result<Soup, String> {
        read(text.as_bytes(), Path::new("t.gltf"), false, None).map_err(|e| e.to_string())
    }

    #[test]
    fn node_transforms_place_and_mirror_the_mesh() {
        let s = load(&triangle(
            r#""nodes":[{"name":"holder","children":[1],"translation":[10,0,0]},{"mesh":0,"scale":[-1,1,1]}]"#,
        ))
        .unwrap();
        assert_eq!(
            s.positions,
            [[10.0, 0.0, 0.0], [9.0, 0.0, 0.0], [10.0, 1.0, 0.0]]
        );
        assert_eq!(s.triangles, [[0, 2, 1]], "a mirror reverses the winding");
        assert_eq!(
            s.part_names,
            ["tri"],
            "an unnamed node takes its mesh's name"
        );
    }

    #[test]
    fn cycles_and_bad_glb_framing_are_refused() {
        let e = load(&triangle(r#""nodes":[{"mesh":0,"children":[0]}]"#)).unwrap_err();
        assert!(e.contains("reached twice"), "{e}");
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(24u32.to_le_bytes());
        glb.extend(100u32.to_le_bytes());
        glb.extend(b"JSON{}  ");
        let e = read(&glb, Path::new("b.glb"), true, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("chunk 0 claims 100 bytes"), "{e}");
        let e = read(&glb[..10], Path::new("b.glb"), true, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("truncated GLB"), "{e}");
    }
}
