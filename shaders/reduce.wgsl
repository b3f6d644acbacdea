// Minimum and maximum of a field in two passes: `partial` has each of 256
// workgroups stride over the field and fold its 256 lanes in workgroup
// memory; `finish` folds the 256 partial results into ranges[slot]. The
// grouping is fixed, so the result does not depend on the adapter (min and
// max are exact in any order anyway).

struct Reduce {
    // Number of values.
    count: u32,
    // Index of the result in `ranges`.
    slot: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(0) var<uniform> r: Reduce;
@group(0) @binding(1) var<storage, read> values: array<f32>;
@group(0) @binding(2) var<storage, read_write> partials: array<Range>;
@group(0) @binding(3) var<storage, read_write> ranges: array<Range>;

const LANES: u32 = 256u;
const GROUPS: u32 = 256u;

var<workgroup> lo_s: array<f32, 256>;
var<workgroup> hi_s: array<f32, 256>;

fn fold(lane: u32) {
    var step = LANES / 2u;
    loop {
        if (step == 0u) {
            break;
        }
        if (lane < step) {
            lo_s[lane] = min(lo_s[lane], lo_s[lane + step]);
            hi_s[lane] = max(hi_s[lane], hi_s[lane + step]);
        }
        workgroupBarrier();
        step = step / 2u;
    }
}

@compute @workgroup_size(256)
fn partial(@builtin(local_invocation_id) lid: vec3<u32>,
           @builtin(workgroup_id) gid: vec3<u32>) {
    var lo = BIG;
    var hi = -BIG;
    var i = gid.x * LANES + lid.x;
    loop {
        if (i >= r.count) {
            break;
        }
        let v = values[i];
        lo = min(lo, v);
        hi = max(hi, v);
        i = i + LANES * GROUPS;
    }
    lo_s[lid.x] = lo;
    hi_s[lid.x] = hi;
    workgroupBarrier();
    fold(lid.x);
    if (lid.x == 0u) {
        partials[gid.x] = Range(lo_s[0], hi_s[0]);
    }
}

@compute @workgroup_size(256)
fn finish(@builtin(local_invocation_id) lid: vec3<u32>) {
    let part = partials[lid.x];
    lo_s[lid.x] = part.lo;
    hi_s[lid.x] = part.hi;
    workgroupBarrier();
    fold(lid.x);
    if (lid.x == 0u) {
        ranges[r.slot] = Range(lo_s[0], hi_s[0]);
    }
}
