// Unit directions and magnitudes normalised by the maximum magnitude
// (`gradient::from_vectors`); ranges[0].hi holds that maximum.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> raw: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> norm: array<f32>;
@group(0) @binding(3) var<storage, read> ranges: array<Range>;
@group(0) @binding(4) var<storage, read_write> dir: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> mag: array<f32>;

@compute @workgroup_size(16, 16)
fn split(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    let max_norm = ranges[0].hi;
    var scale = 0.0;
    if (max_norm > 0.0) {
        scale = 1.0 / max_norm;
    }
    let n = norm[i];
    if (n > 0.0) {
        dir[i] = raw[i] / n;
    } else {
        dir[i] = vec2<f32>(0.0, 0.0);
    }
    mag[i] = n * scale;
}
