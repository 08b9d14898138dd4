//! `shadelab stability` and `shadelab gallery`: the reports that show where each method fails, and the lecture's
//! figures.

use std::path::{Path, PathBuf};

use crate::studies::harness::Harness;

/// Runs the stability report into `out`; returns its reading and the files written.
pub fn stability(harness: &Harness, out: &Path, quick: bool) -> anyhow::Result<(Vec<String>, Vec<PathBuf>)> {
    harness.run_into(out, |h| {
        let stability = crate::studies::stability::report::run(h, quick)?;
        let written = stability.write(out)?;
        Ok((stability.findings(), written))
    })
}

/// Renders the lecture's figures into `out`; returns the files written.
pub fn gallery(harness: &Harness, out: &Path) -> anyhow::Result<Vec<PathBuf>> {
    harness.run_into(out, |h| crate::studies::gallery::write(&h.context()?, out))
}
