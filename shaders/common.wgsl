// Shared by every fewlines compute shader: the parameter block (mirrors
// `gpu::layout::Params`), the constants of the CPU reference and the small
// helpers that both the line fit and the ridge test use. The host prepends
// this file to each shader.

struct Params {
    width: u32,
    height: u32,
    // Offsets (the first ones of `offsets`) inside the small disk, h_d.
    small_count: u32,
    // Offsets inside the large disk, h_b.
    large_count: u32,
    small_radius: f32,
    large_radius: f32,
    // T_l of the ridge test.
    ridge_low: f32,
    // 1 / 2^k: the fixed-point step of the likelihood accumulator.
    acc_step: f32,
}

// A reduction result: the smallest and the largest value (mirrors
// `gpu::layout::Range`).
struct Range {
    lo: f32,
    hi: f32,
}

const EPSILON: f32 = 1.1920929e-7;      // f32::EPSILON
const MIN_POSITIVE: f32 = 1.1754944e-38; // f32::MIN_POSITIVE
const GAMMA: f32 = 1.4142135;           // fit::GAMMA = √2
const MIN_SHORT_RADIUS: f32 = 1.0;      // fit::MIN_SHORT_RADIUS
const NO_LINE_ERROR: f32 = 1.0;         // fields::NO_LINE_ERROR
const BETA: f32 = 3.5;                  // fields::BETA, eq. (6)
const FEATURE_SCALE_GAIN: f32 = 5.0;    // fields::FEATURE_SCALE_GAIN, eq. (10)
const FRAC_2_PI: f32 = 0.63661977;
const RIDGE_NOISE_FLOOR: f32 = 0.02;    // ridge::RIDGE_NOISE_FLOOR
const BIG: f32 = 3.4028235e38;          // f32::MAX, the empty reduction

// The smaller eigenvalue of [[a, b], [b, c]] and its unit eigenvector, as
// `fit::smallest_eigen`. Returned as (λ, vx, vy).
fn smallest_eigen(a: f32, b: f32, c: f32) -> vec3<f32> {
    let half_tr = 0.5 * (a + c);
    let disc = sqrt(0.25 * (a - c) * (a - c) + b * b);
    let lambda = half_tr - disc;
    let v1 = vec2<f32>(b, lambda - a);
    let v2 = vec2<f32>(lambda - c, b);
    let n1 = sqrt(v1.x * v1.x + v1.y * v1.y);
    let n2 = sqrt(v2.x * v2.x + v2.y * v2.y);
    if (max(n1, n2) <= EPSILON * max(abs(a) + abs(c), MIN_POSITIVE)) {
        if (a <= c) {
            return vec3<f32>(lambda, 1.0, 0.0);
        }
        return vec3<f32>(lambda, 0.0, 1.0);
    }
    if (n1 >= n2) {
        return vec3<f32>(lambda, v1.x / n1, v1.y / n1);
    }
    return vec3<f32>(lambda, v2.x / n2, v2.y / n2);
}

// φ of `likelihood::phi`: 1 at the ellipse's centre, 0 from its boundary on.
fn phi(r: f32) -> f32 {
    let t = 2.0 * r;
    let a = max(2.0 - t, 0.0);
    let b = max(1.0 - t, 0.0);
    return 0.25 * (a * a * a - 4.0 * b * b * b);
}

// eq. (6), as `fields::blurriness`.
fn blurriness(e_small: f32, e_large: f32) -> f32 {
    return clamp(BETA * (e_small + e_small * e_large), 0.0, 1.0);
}

// eq. (10), as `fields::feature_scale`.
fn feature_scale(e_small: f32, e_large: f32) -> f32 {
    let f_prime = FRAC_2_PI * atan(FEATURE_SCALE_GAIN * (e_large - e_small));
    return 0.5 * (1.0 - f_prime);
}
