//! Deferred destruction: what a frame slot's submission may still read, kept until that submission is done,
//! instead of waiting for the whole device before replacing it.

use std::any::Any;

/// Replaced resources, each kept until every frame slot that was pending when it was replaced has been waited for.
/// Dropping this drops what it keeps: its owner waits for the device first.
#[derive(Default)]
pub struct Retired {
    items: Vec<(Vec<usize>, Box<dyn Any>)>,
}

impl Retired {
    /// Keeps `item` until each of `pending` (the frame slots whose submissions may use it) is [`Self::done`].
    pub fn keep(&mut self, item: impl Any, pending: impl IntoIterator<Item = usize>) {
        let slots: Vec<usize> = pending.into_iter().collect();
        if !slots.is_empty() {
            self.items.push((slots, Box::new(item)));
        }
    }

    /// Slot `slot`'s submission is done (its fence waited): drops what no other pending slot still needs.
    pub fn done(&mut self, slot: usize) {
        for (slots, _) in &mut self.items {
            slots.retain(|&s| s != slot);
        }
        self.items.retain(|(slots, _)| !slots.is_empty());
    }

    /// The device is idle: drops everything.
    pub fn all_done(&mut self) {
        self.items.clear();
    }

    /// How many replaced resources are kept.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether nothing is kept.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};

    struct Counted(Arc<AtomicUsize>);
    impl Drop for Counted {
        fn drop(&mut self) {
            self.0.fetch_add(1, Ordering::SeqCst);
        }
    }

    #[test]
    fn an_item_lives_until_every_slot_that_was_pending_is_done() {
        let dropped = Arc::new(AtomicUsize::new(0));
        let mut retired = Retired::default();
        retired.keep(Counted(dropped.clone()), [0, 1]);
        retired.keep(Counted(dropped.clone()), [1]);
        retired.done(0);
        assert_eq!(dropped.load(Ordering::SeqCst), 0, "slot 1 may still read both");
        retired.done(1);
        assert_eq!(dropped.load(Ordering::SeqCst), 2);
        assert!(retired.is_empty());
    }

    #[test]
    fn nothing_pending_drops_at_once_and_idle_drops_all() {
        let dropped = Arc::new(AtomicUsize::new(0));
        let mut retired = Retired::default();
        retired.keep(Counted(dropped.clone()), []);
        assert_eq!(dropped.load(Ordering::SeqCst), 1);
        retired.keep(Counted(dropped.clone()), [0]);
        retired.done(1);
        assert_eq!(retired.len(), 1);
        retired.all_done();
        assert_eq!(dropped.load(Ordering::SeqCst), 2);
    }
}
