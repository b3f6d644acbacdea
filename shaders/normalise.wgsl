// Min–max normalisation of the likelihood (§8, `fields::normalise`):
// ranges[1] holds the extremes of L; a constant field becomes 0. b and f
// stay absolute (eqs. (6), (10) give [0, 1]; `fields` says why): they are
// only clamped, which leaves every value the resolve pass wrote as it is.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> ranges: array<Range>;
@group(0) @binding(2) var<storage, read_write> likelihood: array<f32>;
@group(0) @binding(3) var<storage, read_write> blur: array<f32>;
@group(0) @binding(4) var<storage, read_write> scale: array<f32>;

fn norm(v: f32, r: Range) -> f32 {
    let span = r.hi - r.lo;
    // Also false for NaN, as on the CPU.
    if (!(span > 0.0)) {
        return 0.0;
    }
    return (v - r.lo) * (1.0 / span);
}

@compute @workgroup_size(16, 16)
fn normalise(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    likelihood[i] = norm(likelihood[i], ranges[1]);
    blur[i] = clamp(blur[i], 0.0, 1.0);
    scale[i] = clamp(scale[i], 0.0, 1.0);
}
