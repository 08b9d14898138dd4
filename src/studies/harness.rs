//! What every headless run shares, so that a study is only its own logic: the device and the validation policy,
//! the contexts it opens, the output folder checked before any work, the progress bar, and the rule that a
//! validation message fails the run.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::gpu::vk::{Context, ContextOptions, DeviceSelector, MessageCounts};

/// How a run meets the GPU and the user. Every context a study opens comes from here, so that [`Harness::run`]
/// can count what the validation layer said in all of them.
#[derive(Debug)]
pub struct Harness {
    device: DeviceSelector,
    validation: bool,
    progress: bool,
    counts: Mutex<Vec<Arc<MessageCounts>>>,
}

/// Whether a run's work is timed: validation distorts timings, so a timed run leaves it off unless asked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timing {
    /// The run reports timings (`bench`, `chart`, `auto`).
    Timed,
    /// The run reports images or numbers that time does not change.
    Untimed,
}

impl Harness {
    /// The harness for `device`; `validation` is what the user asked (`None`: on in debug builds unless the run is
    /// [`Timing::Timed`]). Progress bars show when standard error is a terminal.
    pub fn new(device: DeviceSelector, validation: Option<bool>, timing: Timing) -> Self {
        let validation = validation.unwrap_or(cfg!(debug_assertions) && timing == Timing::Untimed);
        let progress = std::io::IsTerminal::is_terminal(&std::io::stderr());
        Self { device, validation, progress, counts: Mutex::new(Vec::new()) }
    }

    /// Whether the validation layer is asked for.
    pub fn validation(&self) -> bool {
        self.validation
    }

    /// The device asked for.
    pub fn device(&self) -> &DeviceSelector {
        &self.device
    }

    /// A headless context on the chosen device, without a pipeline cache (a study's timings start cold).
    pub fn context(&self) -> anyhow::Result<Arc<Context>> {
        self.context_with_cache(None)
    }

    /// A headless context that loads and saves the pipeline cache at `cache`.
    pub fn context_with_cache(&self, cache: Option<PathBuf>) -> anyhow::Result<Arc<Context>> {
        let ctx = Context::new(&ContextOptions {
            pipeline_cache: cache,
            ..ContextOptions::headless(self.validation, self.device.clone())
        })?;
        if let Some(counts) = ctx.message_counts() {
            self.counts.lock().unwrap_or_else(|p| p.into_inner()).push(counts);
        }
        Ok(ctx)
    }

    /// A progress bar of `len` steps counted in `unit`, hidden unless standard error is a terminal.
    pub fn progress_bar(&self, len: u64, unit: &str) -> indicatif::ProgressBar {
        crate::util::progress_bar(len, unit, self.progress)
    }

    /// Runs `work`, then fails when the validation layer reported anything in a context it opened (those
    /// contexts are gone by then, so their teardown counts too). `work` writes its own files: a run that the
    /// layer fails keeps what it wrote, for the user to look at.
    pub fn run<T>(&self, work: impl FnOnce(&Self) -> anyhow::Result<T>) -> anyhow::Result<T> {
        let value = work(self)?;
        let counts = self.counts.lock().unwrap_or_else(|p| p.into_inner());
        fail_on_validation_messages(counts.iter().map(|c| c.total()).sum())?;
        Ok(value)
    }

    /// [`Harness::run`] for a study that writes into the folder `out`: the folder is checked before any work.
    pub fn run_into<T>(&self, out: &Path, work: impl FnOnce(&Self) -> anyhow::Result<T>) -> anyhow::Result<T> {
        crate::util::check_folder(out)?;
        self.run(work)
    }
}

/// The rule every command that uses Vulkan ends with: a message from the validation layer fails the run (exit 1),
/// whatever was written.
pub fn fail_on_validation_messages(messages: u32) -> anyhow::Result<()> {
    if messages > 0 {
        anyhow::bail!("the validation layer reported {messages} messages (see the log above)");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timed_runs_leave_validation_off_unless_asked() {
        let on = |v, t| Harness::new(DeviceSelector::Auto, v, t).validation();
        assert!(!on(None, Timing::Timed));
        assert_eq!(on(None, Timing::Untimed), cfg!(debug_assertions));
        assert!(on(Some(true), Timing::Timed));
        assert!(!on(Some(false), Timing::Untimed));
    }

    #[test]
    fn a_validation_message_fails_the_run_after_its_work() {
        assert!(fail_on_validation_messages(0).is_ok());
        let e = fail_on_validation_messages(3).unwrap_err().to_string();
        assert!(e.contains("3 messages"), "{e}");
    }
}
