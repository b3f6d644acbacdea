//! How strokes look: colour and brush shape.

pub mod brush;

pub use brush::{outline, Brush};

/// The look of a drawing's strokes.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Stroke colour as a CSS hex colour.
    pub colour: String,
    /// End shape and outline accuracy.
    pub brush: Brush,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            colour: "#1a1a1a".into(),
            brush: Brush::default(),
        }
    }
}
