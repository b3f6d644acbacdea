// Sobel gradient with the border replicated (`gradient::sobel`), or the
// colour gradient of three CIELAB planes (`sobel_colour`), then the split
// into unit directions and magnitudes divided by their maximum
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

// The colour gradient (`colour::colour_gradient`): three CIELAB planes, each
// with its own Sobel vector as above, combined by the structure tensor
// S = Σ ∇c ∇cᵀ into √λ₁ · v (`colour::tensor_gradient`). It writes the same
// raw vector and norm as `sobel`, so the passes after it do not change.
@group(0) @binding(4) var<storage, read> lab_l: array<f32>;
@group(0) @binding(5) var<storage, read> lab_a: array<f32>;
@group(0) @binding(6) var<storage, read> lab_b: array<f32>;

// Plane `c` (0: L*, 1: a*, 2: b*) at (x, y), the border replicated.
fn lab_at(c: u32, x: i32, y: i32) -> f32 {
    let cx = clamp(x, 0, i32(p.width) - 1);
    let cy = clamp(y, 0, i32(p.height) - 1);
    let i = u32(cy) * p.width + u32(cx);
    switch c {
        case 0u: { return lab_l[i]; }
        case 1u: { return lab_a[i]; }
        default: { return lab_b[i]; }
    }
}

// The Sobel vector of plane `c` at (x, y), divided by 8 (`sobel_vector`).
fn lab_sobel(c: u32, x: i32, y: i32) -> vec2<f32> {
    let gx = (lab_at(c, x + 1, y - 1) + 2.0 * lab_at(c, x + 1, y) + lab_at(c, x + 1, y + 1))
        - (lab_at(c, x - 1, y - 1) + 2.0 * lab_at(c, x - 1, y) + lab_at(c, x - 1, y + 1));
    let gy = (lab_at(c, x - 1, y + 1) + 2.0 * lab_at(c, x, y + 1) + lab_at(c, x + 1, y + 1))
        - (lab_at(c, x - 1, y - 1) + 2.0 * lab_at(c, x, y - 1) + lab_at(c, x + 1, y - 1));
    return vec2<f32>(gx / 8.0, gy / 8.0);
}

// √λ₁ · v of the tensor of the three channel gradients, operation by
// operation as `colour::tensor_gradient`: v is the longer of the two
// eigenvector candidates, normalised, and its sign makes it point up the
// channel whose projection on it is largest in size (the last of equals,
// as Rust's `max_by` keeps).
fn tensor_gradient(g0: vec2<f32>, g1: vec2<f32>, g2: vec2<f32>) -> vec2<f32> {
    let sxx = g0.x * g0.x + g1.x * g1.x + g2.x * g2.x;
    let sxy = g0.x * g0.y + g1.x * g1.y + g2.x * g2.y;
    let syy = g0.y * g0.y + g1.y * g1.y + g2.y * g2.y;
    let half_trace = 0.5 * (sxx + syy);
    let root = sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    let lambda = half_trace + root;
    if (lambda <= 0.0) {
        return vec2<f32>(0.0, 0.0);
    }
    let first = vec2<f32>(lambda - syy, sxy);
    let second = vec2<f32>(sxy, lambda - sxx);
    var v = second;
    if (length(first) >= length(second)) {
        v = first;
    }
    let len = length(v);
    if (len == 0.0) {
        return vec2<f32>(0.0, 0.0);
    }
    v = vec2<f32>(v.x / len, v.y / len);
    var strongest = g0.x * v.x + g0.y * v.y;
    let along1 = g1.x * v.x + g1.y * v.y;
    if (abs(along1) >= abs(strongest)) {
        strongest = along1;
    }
    let along2 = g2.x * v.x + g2.y * v.y;
    if (abs(along2) >= abs(strongest)) {
        strongest = along2;
    }
    var m = sqrt(lambda);
    if (strongest < 0.0) {
        m = -m;
    }
    return vec2<f32>(v.x * m, v.y * m);
}

@compute @workgroup_size(16, 16)
fn sobel_colour(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let x = i32(id.x);
    let y = i32(id.y);
    let g = tensor_gradient(lab_sobel(0u, x, y), lab_sobel(1u, x, y), lab_sobel(2u, x, y));
    let i = id.y * p.width + id.x;
    raw[i] = g;
    norm[i] = length(g);
}
