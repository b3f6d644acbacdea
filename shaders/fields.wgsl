// From the fixed-point accumulator and the two fitting errors to the raw
// fields: the global likelihood L of eq. (9), blurriness b of eq. (6) and
// feature scale f of eq. (10), before normalisation (`fields::compute_fields`).

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> acc: array<u32>;
@group(0) @binding(2) var<storage, read> e_small: array<f32>;
@group(0) @binding(3) var<storage, read> e_large: array<f32>;
@group(0) @binding(4) var<storage, read_write> likelihood: array<f32>;
@group(0) @binding(5) var<storage, read_write> blur: array<f32>;
@group(0) @binding(6) var<storage, read_write> scale: array<f32>;

@compute @workgroup_size(16, 16)
fn resolve(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    likelihood[i] = f32(acc[i]) * p.acc_step;
    let ed = e_small[i];
    let eb = e_large[i];
    blur[i] = blurriness(ed, eb);
    scale[i] = feature_scale(ed, eb);
}
