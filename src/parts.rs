//! Strokes grouped by the part of an assembly they belong to (`fewlines
//! mesh --parts`), written as sub-layers of `lines`, `hidden` and
//! `centerlines` in the SVG and as nested optional content groups in the
//! PDF (docs/ARCHITECTURE.md, "SVG" and "PDF").
//!
//! The grouping travels beside the [`crate::Drawing`] rather than in it, so
//! the middle form and its other producers stay as they are.

/// The parts of a drawing and the part of each stroke.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PartLayers {
    /// Part names, unique, in layer order.
    pub names: Vec<String>,
    /// The part of each stroke of the drawing (an index into `names`).
    pub of_stroke: Vec<u32>,
}

impl PartLayers {
    /// The id of part `p`'s sub-layer of `layer` (e.g. `lines-part-2`):
    /// built from its number, so any name makes a valid, stable id.
    pub fn layer_id(layer: &str, p: usize) -> String {
        format!("{layer}-part-{}", p + 1)
    }

    /// The strokes of part `p` among `members`, in their order.
    pub fn members_of(&self, p: usize, members: &[usize]) -> Vec<usize> {
        members
            .iter()
            .copied()
            .filter(|&k| self.of_stroke.get(k).copied() == Some(p as u32))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_are_split_by_part_and_ids_use_numbers() {
        let parts = PartLayers {
            names: vec!["base <1>".into(), "lid".into()],
            of_stroke: vec![1, 0, 1],
        };
        assert_eq!(parts.members_of(1, &[0, 1, 2]), [0, 2]);
        assert_eq!(parts.members_of(0, &[0, 2]), Vec::<usize>::new());
        assert_eq!(PartLayers::layer_id("lines", 1), "lines-part-2");
    }
}
