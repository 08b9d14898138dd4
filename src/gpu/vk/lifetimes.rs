//! What keeps a resource alive while the GPU may use it. Every recording is a *submission* with a serial number,
//! open from [`super::Commands::begin`] until its fence has been waited (or until it is dropped unsubmitted).
//! A resource dropped while submissions are open is not destroyed: its destruction waits until every submission
//! that was open when it was dropped is done — a superset of those that can use it, since a recording can name
//! only what exists while it records. So `…submit()?; drop(image)` is sound in safe code, for every resource
//! type, with no opt-in; a resource dropped while nothing is open is destroyed at once.
//!
//! This is wgpu's model (resources freed by the lifetime tracker once the submissions that may use them are
//! done), coarser than vulkano's (a future holding exactly what its commands used): shadelab's submissions are
//! short and waited each frame, so what waits is at most one frame's garbage.

use std::collections::BTreeSet;

/// One submission's number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Serial(u64);

/// A destruction deferred until its submissions are done; it gets the context to destroy with.
type Destroy<C> = Box<dyn FnOnce(&C) + Send>;

/// The open submissions and the destructions waiting for them. `C` is what a destruction needs (the context;
/// the tests use a counter).
pub(crate) struct Lifetimes<C> {
    next: u64,
    open: BTreeSet<Serial>,
    waiting: Vec<(Vec<Serial>, Destroy<C>)>,
}

impl<C> Default for Lifetimes<C> {
    fn default() -> Self {
        Self { next: 0, open: BTreeSet::new(), waiting: Vec::new() }
    }
}

impl<C> Lifetimes<C> {
    /// A submission begins recording.
    pub(crate) fn open(&mut self) -> Serial {
        let serial = Serial(self.next);
        self.next += 1;
        self.open.insert(serial);
        serial
    }

    /// Submission `serial` is done (its fence waited, or it was never submitted): returns the destructions that
    /// waited on nothing else, for the caller to run outside its lock, in the order they were dropped.
    #[must_use = "the destructions returned are the caller's to run"]
    pub(crate) fn close(&mut self, serial: Serial) -> Vec<Destroy<C>> {
        self.open.remove(&serial);
        let open = &self.open;
        let (ready, waiting): (Vec<_>, Vec<_>) = std::mem::take(&mut self.waiting)
            .into_iter()
            .partition(|(serials, _)| serials.iter().all(|s| !open.contains(s)));
        self.waiting = waiting;
        ready.into_iter().map(|(_, destroy)| destroy).collect()
    }

    /// A resource is dropped: its destruction, returned to run now when no submission is open, else kept until
    /// each one open now is closed.
    #[must_use = "a destruction returned is the caller's to run"]
    pub(crate) fn release(&mut self, destroy: Destroy<C>) -> Option<Destroy<C>> {
        if self.open.is_empty() {
            return Some(destroy);
        }
        self.waiting.push((self.open.iter().copied().collect(), destroy));
        None
    }

    /// The device is idle: every destruction, in the order they were dropped.
    pub(crate) fn drain(&mut self) -> Vec<Destroy<C>> {
        self.open.clear();
        std::mem::take(&mut self.waiting).into_iter().map(|(_, destroy)| destroy).collect()
    }

    /// How many destructions wait.
    pub(crate) fn waiting(&self) -> usize {
        self.waiting.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    type Log = Mutex<Vec<&'static str>>;

    fn destroy(name: &'static str) -> Destroy<Log> {
        Box::new(move |log: &Log| log.lock().unwrap().push(name))
    }

    fn run(log: &Log, destroys: Vec<Destroy<Log>>) {
        destroys.into_iter().for_each(|d| d(log));
    }

    #[test]
    fn a_drop_with_nothing_open_destroys_at_once() {
        let log = Log::default();
        let mut lifetimes = Lifetimes::default();
        run(&log, lifetimes.release(destroy("a")).into_iter().collect());
        assert_eq!(*log.lock().unwrap(), ["a"]);
        assert_eq!(lifetimes.waiting(), 0);
    }

    #[test]
    fn a_drop_waits_for_every_submission_open_then_and_no_later_one() {
        let log = Log::default();
        let mut lifetimes = Lifetimes::default();
        let first = lifetimes.open();
        let second = lifetimes.open();
        assert!(lifetimes.release(destroy("a")).is_none());
        let third = lifetimes.open(); // began after the drop: cannot name "a"
        run(&log, lifetimes.close(second));
        assert!(log.lock().unwrap().is_empty(), "the first submission may still use it");
        run(&log, lifetimes.close(first));
        assert_eq!(*log.lock().unwrap(), ["a"], "the third one began after it was dropped");
        assert!(lifetimes.release(destroy("b")).is_none());
        run(&log, lifetimes.close(third));
        assert_eq!(*log.lock().unwrap(), ["a", "b"]);
    }

    #[test]
    fn ready_destructions_run_in_drop_order_and_idle_drains_all() {
        let log = Log::default();
        let mut lifetimes = Lifetimes::default();
        let s = lifetimes.open();
        for name in ["view", "image", "memory"] {
            assert!(lifetimes.release(destroy(name)).is_none());
        }
        run(&log, lifetimes.close(s));
        assert_eq!(*log.lock().unwrap(), ["view", "image", "memory"]);
        lifetimes.open();
        assert!(lifetimes.release(destroy("late")).is_none());
        run(&log, lifetimes.drain());
        assert_eq!(log.lock().unwrap().last(), Some(&"late"));
        assert_eq!(lifetimes.waiting(), 0);
    }
}
