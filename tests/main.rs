//! shadelab's integration tests, one binary: each file of `tests/` is a module of this one (linking the
//! dependencies once rather than once a file is most of a fresh build's time), `common/` what they share. The
//! tests run side by side in one process, so none may change process-wide state: the environment, the working
//! folder, or a model view set for every later open (each passes what it needs instead).

mod common;

mod accuracy_cli;
mod assets;
mod bench;
mod bound;
mod builds;
mod cli;
mod cutout;
mod declared_sizes;
mod demo;
mod device_mask;
mod double_sided;
mod emission;
mod encode;
mod error_model_cache;
mod flat_paths;
mod gallery;
mod hostile;
mod interp_space;
mod lab;
mod layout;
mod lifetimes;
mod live_planning;
mod model_files;
mod model_fuzz;
mod model_view;
mod normal_maps;
mod open_model;
mod oracle;
mod orientation;
mod pipeline_cache;
mod raster_lights;
mod readme;
mod recording_order;
mod reference;
mod scene_files;
mod shader_build;
mod spectral;
mod stability;
mod term_maps;
mod texture;
mod texture_files;
mod validation;
mod variants;
mod vertex_colours;
