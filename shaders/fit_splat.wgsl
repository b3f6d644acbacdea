// The line fits of eqs. (1)–(2) at h_d and h_b (`fit::fit_two`) and the
// accumulation of the weighted local likelihoods of eqs. (3), (7)–(9)
// (`fields::compute_fields` with `likelihood::splat`), one invocation per
// source pixel p_i.
//
// Accumulation is a scatter, as on the CPU: each invocation adds its two
// ellipses K'_i to `acc` over exactly the pixel spans the CPU visits. WGSL
// has no float atomics, so `acc` holds fixed-point sums (steps of
// p.acc_step = 2⁻²⁶) added with atomicAdd: integer addition is associative,
// so the result is the same in any order, on any adapter, every run. Every
// term is ≥ 0, and a pixel's total is below 8π (≈ 25.1) for any h_b (at most
// π(2h_b)² pixels reach it, each with two weights ≤ 1/h_b²), under the 64
// that a u32 holds at this step.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> dir: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> mag: array<f32>;
// Offsets (dx, dy) of the large disk, nearest first (`fit::Kernels`).
@group(0) @binding(3) var<storage, read> offsets: array<vec2<i32>>;
@group(0) @binding(4) var<storage, read_write> e_small: array<f32>;
@group(0) @binding(5) var<storage, read_write> e_large: array<f32>;
@group(0) @binding(6) var<storage, read_write> acc: array<atomic<u32>>;

struct Fit {
    ok: bool,
    error: f32,
    normal: vec2<f32>,
    centre: vec2<f32>,
    short_radius: f32,
}

// eq. (2): w_i(p_j) = ĝ_j · max(g_i·g_j, 0), 0 outside the image.
fn weight(x: i32, y: i32, k: u32, ui: vec2<f32>) -> f32 {
    let o = offsets[k];
    let xx = x + o.x;
    let yy = y + o.y;
    if (xx < 0 || yy < 0 || xx >= i32(p.width) || yy >= i32(p.height)) {
        return 0.0;
    }
    let j = u32(yy) * p.width + u32(xx);
    let uj = dir[j];
    return mag[j] * max(ui.x * uj.x + ui.y * uj.y, 0.0);
}

// `fit::finish`: the line through the weighted mean along the smallest
// principal axis, its error and the short radius of K'_i, over the first
// `count` offsets.
fn finish(m0: f32, mx_: f32, my_: f32, mxx: f32, mxy: f32, myy: f32,
          radius: f32, count: u32, x: i32, y: i32, ui: vec2<f32>) -> Fit {
    var fit: Fit;
    fit.ok = false;
    if (m0 <= EPSILON) {
        return fit;
    }
    let mx = mx_ / m0;
    let my = my_ / m0;
    let cxx = max(mxx / m0 - mx * mx, 0.0);
    let cxy = mxy / m0 - mx * my;
    let cyy = max(myy / m0 - my * my, 0.0);
    let e = smallest_eigen(cxx, cxy, cyy);
    let n = e.yz;
    let offset = n.x * mx + n.y * my;
    // Σ w |n·(dx, dy) − offset| in the four lanes of the CPU's sum.
    var lanes = vec4<f32>(0.0);
    let body = count - count % 4u;
    for (var k = 0u; k < count; k = k + 1u) {
        let w = weight(x, y, k, ui);
        let o = vec2<f32>(offsets[k]);
        let d = w * abs(n.x * o.x + n.y * o.y - offset);
        var lane = 0u;
        if (k < body) {
            lane = k % 4u;
        }
        lanes[lane] = lanes[lane] + d;
    }
    let dist = (lanes.x + lanes.y) + (lanes.z + lanes.w);
    fit.ok = true;
    fit.error = clamp(e.x / (radius * radius), 0.0, 1.0); // eq. (1)
    fit.normal = n;
    fit.centre = vec2<f32>(mx, my);
    fit.short_radius = clamp(GAMMA * dist / m0, MIN_SHORT_RADIUS, radius);
    return fit;
}

fn add(i: u32, value: f32) {
    let q = u32(max(value, 0.0) / p.acc_step + 0.5);
    if (q > 0u) {
        atomicAdd(&acc[i], q);
    }
}

// `likelihood::splat`: adds weight · L_i(x, h) of eq. (3) over K'_i.
fn splat(px: u32, py: u32, fit: Fit, h: f32, wt: f32) {
    let nx = fit.normal.x;
    let ny = fit.normal.y;
    let tx = -ny;
    let ty = nx;
    let s = fit.short_radius;
    let cx = f32(px) + fit.centre.x;
    let cy = f32(py) + fit.centre.y;
    let ey = sqrt(h * h * ty * ty + s * s * ny * ny);
    let y0 = max(i32(ceil(cy - ey)), 0);
    let y1 = min(i32(floor(cy + ey)), i32(p.height) - 1);
    let inv_h2 = 1.0 / (h * h);
    let inv_s2 = 1.0 / (s * s);
    let a = tx * tx * inv_h2 + nx * nx * inv_s2;
    let b_per_dy = tx * ty * inv_h2 + nx * ny * inv_s2;
    let c_per_dy2 = ty * ty * inv_h2 + ny * ny * inv_s2;
    let inv_a = 1.0 / a;
    let last_x = i32(p.width) - 1;
    for (var y = y0; y <= y1; y = y + 1) {
        let dy = f32(y) - cy;
        let b = b_per_dy * dy;
        let c = c_per_dy2 * dy * dy;
        let disc = b * b - a * (c - 1.0);
        if (disc <= 0.0) {
            continue;
        }
        let root = sqrt(disc);
        let x0 = max(i32(ceil(cx + (-b - root) * inv_a)), 0);
        let x1 = min(i32(floor(cx + (-b + root) * inv_a)), last_x);
        let uy = dy * ty;
        let vy = dy * ny;
        let dx = f32(x0) - cx;
        let row = u32(y) * p.width;
        for (var xx = x0; xx <= x1; xx = xx + 1) {
            let dxk = dx + f32(xx - x0);
            let u = dxk * tx + uy;
            let v = dxk * nx + vy;
            let r2 = u * u * inv_h2 + v * v * inv_s2;
            let li = phi(sqrt(r2)) * (1.0 - v * v * inv_h2); // eq. (3)
            add(row + u32(xx), wt * li);
        }
    }
}

@compute @workgroup_size(16, 16)
fn fit_splat(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    let g = mag[i];
    let ui = dir[i];
    if (g == 0.0 || (ui.x == 0.0 && ui.y == 0.0)) {
        e_small[i] = NO_LINE_ERROR;
        e_large[i] = NO_LINE_ERROR;
        return;
    }
    let x = i32(id.x);
    let y = i32(id.y);
    // Moments Σw, Σw·dx, Σw·dy, Σw·dx², Σw·dx·dy, Σw·dy², small disk first.
    var m0 = 0.0;
    var m1 = 0.0;
    var m2 = 0.0;
    var m3 = 0.0;
    var m4 = 0.0;
    var m5 = 0.0;
    var small: Fit;
    for (var k = 0u; k < p.large_count; k = k + 1u) {
        if (k == p.small_count) {
            small = finish(m0, m1, m2, m3, m4, m5, p.small_radius, k, x, y, ui);
        }
        let w = weight(x, y, k, ui);
        let o = vec2<f32>(offsets[k]);
        m0 = m0 + w;
        m1 = m1 + w * o.x;
        m2 = m2 + w * o.y;
        m3 = m3 + w * (o.x * o.x);
        m4 = m4 + w * (o.x * o.y);
        m5 = m5 + w * (o.y * o.y);
    }
    if (p.small_count == p.large_count) {
        small = finish(m0, m1, m2, m3, m4, m5, p.small_radius, p.large_count, x, y, ui);
    }
    let large = finish(m0, m1, m2, m3, m4, m5, p.large_radius, p.large_count, x, y, ui);
    var ed = NO_LINE_ERROR;
    var eb = NO_LINE_ERROR;
    if (small.ok) {
        ed = small.error;
    }
    if (large.ok) {
        eb = large.error;
    }
    e_small[i] = ed;
    e_large[i] = eb;
    let b = blurriness(ed, eb);
    let inv_hb2 = 1.0 / (p.large_radius * p.large_radius);
    if (small.ok) {
        let wt = (1.0 - b) * g * (1.0 - ed) * inv_hb2; // eqs. (7), (9)
        if (wt > 0.0) {
            splat(id.x, id.y, small, p.small_radius, wt);
        }
    }
    if (large.ok) {
        let wt = b * g * (1.0 - eb) * inv_hb2; // eqs. (8), (9)
        if (wt > 0.0) {
            splat(id.x, id.y, large, p.large_radius, wt);
        }
    }
}
