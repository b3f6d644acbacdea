//! `fewlines edit`: a live editor in the browser (docs/ARCHITECTURE.md,
//! "The editor"). A small HTTP server on 127.0.0.1 holds one session over
//! the file named on the command line — an image with one staged
//! [`crate::pipeline::ImagePipeline`], a mesh read once, or a drawing
//! fewlines made (its options and guides restored) — and a page embedded
//! in the binary shows the drawing as live SVG, with controls generated
//! from the options records, guides drawn with the mouse, and exports
//! that are byte for byte what the command line writes.

pub mod command;
pub mod controls;
pub mod guard;
pub mod image;
pub mod mesh;
mod page;
pub mod server;
pub mod session;

pub use server::Editor;
pub use session::Session;
