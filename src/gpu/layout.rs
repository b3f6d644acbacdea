//! The structs shared with the WGSL shaders, byte for byte.
//!
//! bytemuck's derives expand to `unsafe impl Pod`/`Zeroable` (sound here:
//! every field is a plain `u32`/`f32` and there is no padding, which the
//! derive itself checks). The crate forbids `unsafe` everywhere else; this
//! module alone allows it, for those generated impls and nothing written by
//! hand.
#![allow(unsafe_code)]

use bytemuck::{Pod, Zeroable};

/// `Params` of `shaders/common.wgsl`: the image size, the two kernels and
/// the thresholds every pass reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Number of the (nearest-first) offsets that lie in the small disk h_d.
    pub small_count: u32,
    /// Number of offsets in the large disk h_b.
    pub large_count: u32,
    /// h_d.
    pub small_radius: f32,
    /// h_b.
    pub large_radius: f32,
    /// T_l of the ridge test.
    pub ridge_low: f32,
    /// The step of the fixed-point likelihood accumulator.
    pub acc_step: f32,
}

/// `Range` of `shaders/common.wgsl`: the extremes a reduction found.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Range {
    /// The smallest value.
    pub lo: f32,
    /// The largest value.
    pub hi: f32,
}

/// `Reduce` of `shaders/reduce.wgsl`: what one reduction folds and where
/// its result goes. Padded to 16 bytes, the size of a uniform block's
/// smallest stride.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Reduce {
    /// Number of values.
    pub count: u32,
    /// Index of the result in the ranges buffer.
    pub slot: u32,
    /// Padding.
    pub pad0: u32,
    /// Padding.
    pub pad1: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn params_match_the_wgsl_layout() {
        assert_eq!(size_of::<Params>(), 32);
        assert_eq!(offset_of!(Params, width), 0);
        assert_eq!(offset_of!(Params, height), 4);
        assert_eq!(offset_of!(Params, small_count), 8);
        assert_eq!(offset_of!(Params, large_count), 12);
        assert_eq!(offset_of!(Params, small_radius), 16);
        assert_eq!(offset_of!(Params, large_radius), 20);
        assert_eq!(offset_of!(Params, ridge_low), 24);
        assert_eq!(offset_of!(Params, acc_step), 28);
    }

    #[test]
    fn range_and_reduce_match_the_wgsl_layout() {
        assert_eq!(size_of::<Range>(), 8);
        assert_eq!(offset_of!(Range, lo), 0);
        assert_eq!(offset_of!(Range, hi), 4);
        assert_eq!(size_of::<Reduce>(), 16);
        assert_eq!(offset_of!(Reduce, count), 0);
        assert_eq!(offset_of!(Reduce, slot), 4);
    }

    #[test]
    fn wgsl_declares_the_same_fields_in_the_same_order() {
        // The Rust side is checked above; this keeps the WGSL side in step.
        let common = include_str!("../../shaders/common.wgsl");
        let fields = |src: &str, name: &str| -> Vec<String> {
            let start = src.find(&format!("struct {name} {{")).expect(name);
            let body = &src[start..start + src[start..].find('}').unwrap()];
            body.lines()
                .filter_map(|l| l.trim().split_once(':').map(|(f, _)| f.to_string()))
                .filter(|f| !f.starts_with("//") && !f.starts_with("struct"))
                .collect()
        };
        assert_eq!(
            fields(common, "Params"),
            [
                "width",
                "height",
                "small_count",
                "large_count",
                "small_radius",
                "large_radius",
                "ridge_low",
                "acc_step"
            ]
        );
        assert_eq!(fields(common, "Range"), ["lo", "hi"]);
        let reduce = include_str!("../../shaders/reduce.wgsl");
        assert_eq!(
            fields(reduce, "Reduce"),
            ["count", "slot", "_pad0", "_pad1"]
        );
    }
}
