// User guidance (§6, `guidance::apply`): eq. (12) turns each direction
// towards d_i, eq. (13) strengthens the magnitude up to ĝ_max. The weights
// w_i and directions d_i come from the CPU (`guidance::field`, a sparse
// geometric step over the curves); ranges[4].hi holds ĝ_max.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> gw: array<f32>;
@group(0) @binding(2) var<storage, read> gd: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read> ranges: array<Range>;
@group(0) @binding(4) var<storage, read_write> dir: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> mag: array<f32>;

@compute @workgroup_size(16, 16)
fn guide(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    let w = gw[i];
    let m = mag[i];
    if (w <= 0.0 || m <= 0.0) {
        return;
    }
    let g = dir[i];
    let d = gd[i];
    let dot_gd = g.x * d.x + g.y * d.y;
    var s = 1.0;
    if (dot_gd < 0.0) {
        s = -1.0;
    }
    let v = g * (1.0 - w) + s * d * w; // eq. (12)
    let len = length(v);
    if (len > 0.0) {
        dir[i] = v / len;
    }
    mag[i] = min(m * (1.0 + w), ranges[4].hi); // eq. (13)
}
