//! What measures the renderer: the exact reference and metrics ([`truth`]), the timing sweep ([`bench`]), the
//! speed-vs-accuracy chart ([`chart`]), per-object planning ([`auto`]), where methods fail ([`stability`]) and the
//! lecture's figures ([`gallery`]), each run in one [`harness`].

pub mod auto;
pub mod bench;
pub mod chart;
pub mod gallery;
pub mod harness;
pub mod live;
pub mod stability;
pub mod truth;
