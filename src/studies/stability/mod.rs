//! Where each method fails: `shadelab stability` sweeps every variant over hostile inputs, measures the
//! highlight a tessellation loses and how much it crawls from frame to frame, and checks the models' energy
//! and symmetry on the CPU.

pub mod cases;
pub mod colour;
mod colour_report;
pub mod energy;
mod energy_report;
pub mod highlight;
pub mod report;
pub mod space;
pub mod sweep;
