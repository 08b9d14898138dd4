//! Live planning's side of the fitter thread: the models as they arrive, and what the fitter is doing.

use std::sync::atomic::Ordering;

use super::Planning;
use super::workers::Source;

impl Planning {
    /// What the fitter is doing, for the panel: `None` when every model is in.
    pub fn progress(&self) -> Option<String> {
        if self.fitting == 0 {
            return None;
        }
        let (done, total) =
            (self.fitter.progress.0.load(Ordering::Relaxed), self.fitter.progress.1.load(Ordering::Relaxed));
        let entry = self.fitter.progress.2.load(Ordering::Relaxed);
        let name = self.units.iter().find(|u| u.entry == entry).map_or("", |u| &u.name);
        let ready = self.units.len().saturating_sub(self.fitting);
        Some(format!(
            "fitting the error model of {name}: step {done} of {total} (once per material and device); {ready} of {} \
             tables ready",
            self.units.len()
        ))
    }

    /// The validation messages of the fitter's device so far.
    pub fn validation_messages(&self) -> u32 {
        self.fitter.counts.lock().unwrap_or_else(|p| p.into_inner()).as_ref().map_or(0, |c| c.total())
    }

    /// Takes the models fitted (or read, or shared) since the last frame, saying each one's arrival.
    pub(super) fn take_models(&mut self) {
        while let Ok(fitted) = self.fitter.results.try_recv() {
            self.fitting = self.fitting.saturating_sub(1);
            if fitted.epoch != self.epoch {
                continue;
            }
            let (ready, tables) = (self.units.len() - self.fitting, self.units.len());
            let after = self.restaged.elapsed().as_secs_f64();
            if let Some(u) = self.units.iter_mut().find(|u| u.entry == fitted.entry) {
                match fitted.model {
                    Ok(model) => {
                        let how = match fitted.source {
                            Source::Fitted | Source::Failed => format!("fitted in {:.1} s", model.seconds),
                            Source::Cache => "read from the cache".to_string(),
                            Source::Shared => "another table's, of the same mesh and material lit alike".to_string(),
                        };
                        println!(
                            "planning: {}'s error model ready {after:.1} s after planning began ({how}; {ready} of \
                             {tables} tables)",
                            u.name
                        );
                        u.model = Some(model);
                    }
                    Err(e) => {
                        log::warn!("no error model for {}: {e}", u.name);
                        u.failed = Some(e);
                    }
                }
            }
        }
    }
}
