// Sobel gradient with the border replicated (`gradient::sobel`), then the
// split into unit directions and magnitudes divided by their maximum
// (`gradient::from_vectors`). The maximum comes from reduce.wgsl in between.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> lum: array<f32>;
@group(0) @binding(2) var<storage, read_write> raw: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> norm: array<f32>;

fn at(x: i32, y: i32) -> f32 {
    let cx = clamp(x, 0, i32(p.width) - 1);
    let cy = clamp(y, 0, i32(p.height) - 1);
    return lum[u32(cy) * p.width + u32(cx)];
}

@compute @workgroup_size(16, 16)
fn sobel(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let x = i32(id.x);
    let y = i32(id.y);
    let gx = (at(x + 1, y - 1) + 2.0 * at(x + 1, y) + at(x + 1, y + 1))
        - (at(x - 1, y - 1) + 2.0 * at(x - 1, y) + at(x - 1, y + 1));
    let gy = (at(x - 1, y + 1) + 2.0 * at(x, y + 1) + at(x + 1, y + 1))
        - (at(x - 1, y - 1) + 2.0 * at(x, y - 1) + at(x + 1, y - 1));
    let g = vec2<f32>(gx / 8.0, gy / 8.0);
    let i = id.y * p.width + id.x;
    raw[i] = g;
    norm[i] = length(g);
}
