//! The truth the studies measure against: an exact CPU reference renderer that shares no geometry with the
//! rasteriser, image metrics (RMSE, PSNR, max and percentile error, FLIP's mean and tail) over whole images,
//! objects, interiors and silhouettes, and what "within the tolerance" means for an object ([`bound`]).

pub mod bound;
mod bvh;
mod colour_model;
pub mod delta_e;
pub mod flip_tiles;
pub mod golden;
pub mod matching;
pub mod metrics;
mod polynomial;
mod reference;
mod shapes;

pub use bvh::{MeshBvh, TriangleHit};
pub use colour_model::ColourModel;
pub use metrics::{Comparison, Difference, Measure, Metric, Metrics, quantisation_floor};
pub use reference::{MAX_SAMPLES_PER_SIDE, ObjectMap, Reference, ReferenceRenderer, ReferenceRequest};
pub use shapes::{LocalHit, TORUS_RADII, intersect};
