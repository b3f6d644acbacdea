// Ridge pixels of the normalised likelihood (§4.2.1, `ridge::find_ridges`):
// L above max(T_l, the noise floor), a negative eigenvalue of the Hessian,
// and L at least its bilinear samples one pixel away on either side along
// the normal, strictly more on one side.

@group(0) @binding(0) var<uniform> p: Params;
@group(0) @binding(1) var<storage, read> l: array<f32>;
@group(0) @binding(2) var<storage, read_write> is_ridge: array<u32>;
@group(0) @binding(3) var<storage, read_write> normal: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read_write> offset: array<f32>;

fn at(x: i32, y: i32) -> f32 {
    let cx = clamp(x, 0, i32(p.width) - 1);
    let cy = clamp(y, 0, i32(p.height) - 1);
    return l[u32(cy) * p.width + u32(cx)];
}

fn sample(x: f32, y: f32) -> f32 {
    let fx = floor(x);
    let fy = floor(y);
    let ax = x - fx;
    let ay = y - fy;
    let ix = i32(fx);
    let iy = i32(fy);
    let top = at(ix, iy) * (1.0 - ax) + at(ix + 1, iy) * ax;
    let bottom = at(ix, iy + 1) * (1.0 - ax) + at(ix + 1, iy + 1) * ax;
    return top * (1.0 - ay) + bottom * ay;
}

@compute @workgroup_size(16, 16)
fn ridges(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= p.width || id.y >= p.height) {
        return;
    }
    let i = id.y * p.width + id.x;
    is_ridge[i] = 0u;
    normal[i] = vec2<f32>(0.0, 0.0);
    offset[i] = 0.0;
    let v = l[i];
    if (v <= p.ridge_low || v <= RIDGE_NOISE_FLOOR) {
        return;
    }
    let x = i32(id.x);
    let y = i32(id.y);
    let lxx = at(x + 1, y) - 2.0 * v + at(x - 1, y);
    let lyy = at(x, y + 1) - 2.0 * v + at(x, y - 1);
    let lxy = 0.25 * (at(x + 1, y + 1) - at(x + 1, y - 1) - at(x - 1, y + 1) + at(x - 1, y - 1));
    let e = smallest_eigen(lxx, lxy, lyy);
    if (e.x >= 0.0) {
        return;
    }
    let n = e.yz;
    let xf = f32(x);
    let yf = f32(y);
    let ahead = sample(xf + n.x, yf + n.y);
    let behind = sample(xf - n.x, yf - n.y);
    let is_max = v >= ahead && v >= behind && (v > ahead || v > behind);
    if (!is_max) {
        return;
    }
    let curv = ahead - 2.0 * v + behind;
    var o = 0.0;
    if (curv < 0.0) {
        o = clamp(0.5 * (behind - ahead) / curv, -0.5, 0.5);
    }
    is_ridge[i] = 1u;
    normal[i] = n;
    offset[i] = o;
}
