//! Live planning's workers, off the frame path: the thread that fits (or loads from the cache) each table's error
//! model on a headless device of its own — once for tables that share one — and the thread that builds
//! tessellations.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Mutex};

use crate::gpu::vk::{Context, ContextOptions, DeviceSelector, MessageCounts};
use crate::model::scene::{Mesh, Object, Scene};
use crate::studies::live::fit::FitOptions;
use crate::studies::live::{ErrorModel, cache};

/// A model fitted for one `[[object]]` table.
pub struct Fitted {
    /// The restage it was asked in (a model for an earlier scene is dropped).
    pub epoch: u64,
    /// The `[[object]]` table.
    pub entry: usize,
    /// The model, or why there is none.
    pub model: Result<ErrorModel, String>,
    /// Where it came from.
    pub source: Source,
}

/// Where a table's model came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Fitted now.
    Fitted,
    /// Read from the cache folder.
    Cache,
    /// Another table's of this session, of the same key.
    Shared,
    /// None: the fit failed.
    Failed,
}

/// The thread that fits (or loads) models, one table at a time.
pub struct Fitter {
    /// Jobs: the restage, the scene, the `[[object]]` table.
    pub jobs: Sender<(u64, Scene, usize)>,
    /// Fitted models.
    pub results: Receiver<Fitted>,
    /// Steps done and total of the fit in progress, and the `[[object]]` table it fits.
    pub progress: Arc<(AtomicUsize, AtomicUsize, AtomicUsize)>,
    /// The validation messages of the fitter's device.
    pub counts: Arc<Mutex<Option<Arc<MessageCounts>>>>,
    /// Set when the fitter is dropped: a fit in progress stops at its next step.
    stop: Arc<AtomicBool>,
    /// The thread, joined when the fitter is dropped: its device must be gone before the process exits (a
    /// device destroyed by a thread while the process's exit tears the driver down crashed it).
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Fitter {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // No more jobs: the thread's receive ends, and it drops its device.
        self.jobs = mpsc::channel().0;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Fitter {
    /// Starts the thread (it opens its device at once and fits as tables are sent).
    pub fn new(validation: bool, device: DeviceSelector, options: FitOptions, folder: Option<PathBuf>) -> Self {
        let (jobs, inbox) = mpsc::channel::<(u64, Scene, usize)>();
        let (outbox, results) = mpsc::channel();
        let progress = Arc::new((AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0)));
        let counts = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let (shared, shared_counts, stopped) = (progress.clone(), counts.clone(), stop.clone());
        let spawned = std::thread::Builder::new().name("shadelab-fit".into()).spawn(move || {
            let ctx = match Context::new(&ContextOptions::headless(validation, device)) {
                Ok(ctx) => ctx,
                Err(e) => {
                    while let Ok((epoch, _, entry)) = inbox.recv() {
                        let model = Err(format!("no device to fit on: {e}"));
                        let _ = outbox.send(Fitted { epoch, entry, model, source: Source::Failed });
                    }
                    return;
                }
            };
            *shared_counts.lock().unwrap_or_else(|p| p.into_inner()) = ctx.message_counts();
            // This session's models by key: tables of one mesh and material lit alike share one fit, with or
            // without a cache folder (cache::key).
            let mut fitted: HashMap<String, ErrorModel> = HashMap::new();
            while let Ok((epoch, scene, entry)) = inbox.recv() {
                if stopped.load(Ordering::Relaxed) {
                    break; // the jobs still queued are for a window that closed
                }
                let report = |done: usize, total: usize| {
                    shared.0.store(done, Ordering::Relaxed);
                    shared.1.store(total, Ordering::Relaxed);
                    !stopped.load(Ordering::Relaxed)
                };
                report(0, 0);
                shared.2.store(entry, Ordering::Relaxed);
                let key = cache::key(&ctx.info, &scene, entry, &options);
                let (model, source) = match fitted.get(&key) {
                    Some(model) => (Ok(model.clone()), Source::Shared),
                    None => match cache::load_or_fit(&ctx, folder.as_deref(), &scene, entry, &options, &report) {
                        Ok((model, cached)) => {
                            fitted.insert(key, model.clone());
                            (Ok(model), if cached { Source::Cache } else { Source::Fitted })
                        }
                        Err(e) => (Err(format!("{e:#}")), Source::Failed),
                    },
                };
                if outbox.send(Fitted { epoch, entry, model, source }).is_err() {
                    break;
                }
            }
        });
        let thread =
            spawned.map_err(|e| log::warn!("cannot start the error-model thread ({e}); live planning stays off")).ok();
        Self { jobs, results, progress, counts, stop, thread }
    }
}

/// A tessellation built off the frame path.
pub struct Built {
    /// The restage it was asked in (a mesh for an earlier scene is dropped).
    pub epoch: u64,
    /// The object it is for.
    pub object: usize,
    /// The tessellation asked for.
    pub requested: u32,
    /// The one built (less where the mesh budget holds it back).
    pub tessellation: u32,
    /// The mesh.
    pub mesh: Arc<Mesh>,
}

/// The thread that builds tessellations.
pub struct Tessellator {
    /// Jobs: the restage, the object's index, the object, the tessellation asked for, the mesh budget.
    pub jobs: Sender<(u64, usize, Object, u32, u64)>,
    /// Built meshes.
    pub results: Receiver<Built>,
}

impl Tessellator {
    /// Starts the thread.
    pub fn new() -> Self {
        let (jobs, inbox) = mpsc::channel::<(u64, usize, Object, u32, u64)>();
        let (outbox, results) = mpsc::channel();
        let spawned = std::thread::Builder::new().name("shadelab-tessellate".into()).spawn(move || {
            while let Ok((epoch, object, mut o, t, budget)) = inbox.recv() {
                let tessellation = o.retessellate_within(t, budget).unwrap_or(t);
                if outbox.send(Built { epoch, object, requested: t, tessellation, mesh: o.mesh }).is_err() {
                    break;
                }
            }
        });
        if let Err(e) = spawned {
            log::warn!("cannot start the tessellation thread ({e}); tessellations stay as they are");
        }
        Self { jobs, results }
    }
}
