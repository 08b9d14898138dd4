//! Accuracy: an exact CPU reference renderer that shares no geometry with the rasteriser, image metrics
//! (RMSE, PSNR, max and percentile error, FLIP) over whole images, objects, interiors and silhouettes, the
//! speed-vs-accuracy chart and `auto`, which picks for each object the cheapest variant within a tolerance.

pub mod auto;
mod bvh;
pub mod chart;
pub mod golden;
pub mod lines;
pub mod matching;
pub mod metrics;
pub mod plot;
mod polynomial;
mod reference;
mod shapes;

pub use bvh::{MeshBvh, TriangleHit};
pub use metrics::{Comparison, Difference, Measure, Metric, Metrics, quantisation_floor};
pub use reference::{MAX_SAMPLES_PER_SIDE, ObjectMap, Reference, ReferenceRenderer, ReferenceRequest};
pub use shapes::{LocalHit, TORUS_RADII, intersect};
