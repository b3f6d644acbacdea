//! Writers of small meshes in every input format fewlines reads, for the
//! format tests (`tests/mesh_formats.rs`) and the loading benchmark
//! (`examples/convert_mesh.rs` includes this file). Written for fewlines
//! from the format specifications; each writes exactly the positions and
//! triangles it is given, so every format holds the same mesh.
#![allow(dead_code)] // each user takes a part

use std::fmt::Write as _;

/// A triangle mesh as the writers take it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Counter-clockwise triangles.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The same mesh moved by `d`.
    pub fn moved(&self, d: [f32; 3]) -> Mesh {
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|p| [p[0] + d[0], p[1] + d[1], p[2] + d[2]])
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// The same mesh with its positions renumbered in order of first use
    /// by the triangles, which is the order welding a triangle soup (STL)
    /// gives them: meshes in this order read back identically from every
    /// format.
    pub fn in_first_use_order(&self) -> Mesh {
        let mut new = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::new();
        let triangles = self
            .triangles
            .iter()
            .map(|t| {
                t.map(|v| {
                    if new[v as usize] == u32::MAX {
                        new[v as usize] = positions.len() as u32;
                        positions.push(self.positions[v as usize]);
                    }
                    new[v as usize]
                })
            })
            .collect();
        Mesh {
            positions,
            triangles,
        }
    }
}

/// The cube [−h, h]³, faces counter-clockwise seen from outside, in
/// first-use order.
pub fn cube(h: f32) -> Mesh {
    let c = |i: u32| {
        [
            if i & 1 == 0 { -h } else { h },
            if i & 2 == 0 { -h } else { h },
            if i & 4 == 0 { -h } else { h },
        ]
    };
    let quads: [[u32; 4]; 6] = [
        [0, 2, 3, 1], // z = −h
        [4, 5, 7, 6], // z = +h
        [0, 1, 5, 4], // y = −h
        [2, 6, 7, 3], // y = +h
        [0, 4, 6, 2], // x = −h
        [1, 3, 7, 5], // x = +h
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    Mesh {
        positions: (0..8).map(c).collect(),
        triangles,
    }
    .in_first_use_order()
}

/// OBJ text with an `o NAME` line before each part.
pub fn obj(parts: &[(&str, &Mesh)]) -> String {
    let mut s = String::new();
    let mut base = 1;
    for (name, m) in parts {
        let _ = writeln!(s, "o {name}");
        for p in &m.positions {
            let _ = writeln!(s, "v {} {} {}", p[0], p[1], p[2]);
        }
        for t in &m.triangles {
            let _ = writeln!(s, "f {} {} {}", t[0] + base, t[1] + base, t[2] + base);
        }
        base += m.positions.len() as u32;
    }
    s
}

/// A binary STL of one solid.
pub fn stl_binary(m: &Mesh) -> Vec<u8> {
    let mut b = b"binary STL written by fewlines' tests".to_vec();
    b.resize(80, b' ');
    b.extend((m.triangles.len() as u32).to_le_bytes());
    for t in &m.triangles {
        b.extend([0u8; 12]);
        for &v in t {
            m.positions[v as usize]
                .iter()
                .for_each(|c| b.extend(c.to_le_bytes()));
        }
        b.extend([0u8; 2]);
    }
    b
}

/// An ASCII STL with one `solid NAME` per part.
pub fn stl_ascii(parts: &[(&str, &Mesh)]) -> String {
    let mut s = String::new();
    for (name, m) in parts {
        let _ = writeln!(s, "solid {name}");
        for t in &m.triangles {
            s.push_str("  facet normal 0 0 0\n    outer loop\n");
            for &v in t {
                let p = m.positions[v as usize];
                let _ = writeln!(s, "      vertex {:e} {:e} {:e}", p[0], p[1], p[2]);
            }
            s.push_str("    endloop\n  endfacet\n");
        }
        let _ = writeln!(s, "endsolid {name}");
    }
    s
}

/// PLY encodings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ply {
    /// `format ascii 1.0`.
    Ascii,
    /// `format binary_little_endian 1.0`.
    Little,
    /// `format binary_big_endian 1.0`.
    Big,
}

/// A PLY file: float x, y, z (and an extra `confidence` property that
/// readers must skip), faces as `uchar`-counted `int` lists. The header
/// declares `vertex_count` vertices and `face_count` faces, which a
/// truthful file sets to the mesh's counts.
pub fn ply(m: &Mesh, enc: Ply, vertex_count: usize, face_count: usize) -> Vec<u8> {
    let format = match enc {
        Ply::Ascii => "ascii",
        Ply::Little => "binary_little_endian",
        Ply::Big => "binary_big_endian",
    };
    let mut b = format!(
        "ply\nformat {format} 1.0\ncomment written by fewlines' tests\n\
         element vertex {vertex_count}\nproperty float x\nproperty float y\nproperty float z\n\
         property uchar confidence\nelement face {face_count}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    let f = |v: f32| match enc {
        Ply::Big => v.to_be_bytes(),
        _ => v.to_le_bytes(),
    };
    let i = |v: u32| match enc {
        Ply::Big => (v as i32).to_be_bytes(),
        _ => (v as i32).to_le_bytes(),
    };
    for p in &m.positions {
        match enc {
            Ply::Ascii => b.extend(format!("{} {} {} 255\n", p[0], p[1], p[2]).bytes()),
            _ => {
                p.iter().for_each(|&c| b.extend(f(c)));
                b.push(255);
            }
        }
    }
    for t in &m.triangles {
        match enc {
            Ply::Ascii => b.extend(format!("3 {} {} {}\n", t[0], t[1], t[2]).bytes()),
            _ => {
                b.push(3);
                t.iter().for_each(|&v| b.extend(i(v)));
            }
        }
    }
    b
}

/// The JSON and binary buffer of a glTF with one node per part, each with
/// its own mesh, under a root node; `uri` is the buffer's URI (`None`: the
/// GLB's BIN chunk).
pub fn gltf_parts(parts: &[(&str, &Mesh)], uri: Option<&str>) -> (String, Vec<u8>) {
    let mut bin = Vec::new();
    let (mut nodes, mut meshes, mut accessors, mut views) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, (name, m)) in parts.iter().enumerate() {
        let start = bin.len();
        for p in &m.positions {
            p.iter().for_each(|c| bin.extend(c.to_le_bytes()));
        }
        let pos_len = bin.len() - start;
        let istart = bin.len();
        for t in &m.triangles {
            t.iter().for_each(|v| bin.extend(v.to_le_bytes()));
        }
        let ilen = bin.len() - istart;
        let (lo, hi) = bounds(m);
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{start},"byteLength":{pos_len}}}"#
        ));
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{istart},"byteLength":{ilen}}}"#
        ));
        accessors.push(format!(
            r#"{{"bufferView":{},"componentType":5126,"count":{},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
            2 * k,
            m.positions.len(),
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        ));
        accessors.push(format!(
            r#"{{"bufferView":{},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
            2 * k + 1,
            3 * m.triangles.len()
        ));
        meshes.push(format!(
            r#"{{"primitives":[{{"attributes":{{"POSITION":{}}},"indices":{}}}]}}"#,
            2 * k,
            2 * k + 1
        ));
        nodes.push(format!(r#"{{"name":"{name}","mesh":{k}}}"#));
    }
    let children: Vec<String> = (1..=parts.len()).map(|k| k.to_string()).collect();
    nodes.insert(
        0,
        format!(
            r#"{{"name":"assembly","children":[{}]}}"#,
            children.join(",")
        ),
    );
    let uri = uri.map_or(String::new(), |u| format!(r#","uri":"{u}""#));
    let json = format!(
        r#"{{"asset":{{"version":"2.0","generator":"fewlines tests"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{}],"meshes":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{}{uri}}}]}}"#,
        nodes.join(","),
        meshes.join(","),
        accessors.join(","),
        views.join(","),
        bin.len()
    );
    (json, bin)
}

/// A GLB of [`gltf_parts`].
pub fn glb(parts: &[(&str, &Mesh)]) -> Vec<u8> {
    let (json, bin) = gltf_parts(parts, None);
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut bin = bin;
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut b = b"glTF".to_vec();
    b.extend(2u32.to_le_bytes());
    b.extend((total as u32).to_le_bytes());
    b.extend((j.len() as u32).to_le_bytes());
    b.extend(b"JSON");
    b.extend(j);
    b.extend((bin.len() as u32).to_le_bytes());
    b.extend(b"BIN\0");
    b.extend(bin);
    b
}

fn bounds(m: &Mesh) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in &m.positions {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo, hi)
}
