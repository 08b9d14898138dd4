//! Whether a set of allocations fits the device before any is made: each within `maxMemoryAllocationSize`,
//! together within the largest device-local heap less what this context holds already, and — on a device whose
//! memory is the host's, or for what the host keeps — within what the host may still give this process. So a
//! size the user asks for is refused with what it needs and what there is, not a failed allocation midway.

use super::Context;

/// What a piece of work will allocate.
#[derive(Debug, Clone, Default)]
pub struct MemoryNeed {
    /// Each GPU allocation: what it is for, bytes.
    pub allocations: Vec<(&'static str, u64)>,
    /// Host memory the work takes besides (copies read back, images encoded), bytes.
    pub host: u64,
}

/// Where a [`MemoryNeed`] does not fit: which budget, what it needs of it and what it has.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shortfall {
    /// The budget in words ("one allocation on llvmpipe", "llvmpipe's device-local heap", "host memory").
    pub budget: String,
    /// What was asked of it ("the multisampled colour image", "the images"), bytes needed and bytes there are.
    pub what: String,
    /// Bytes needed.
    pub need: u64,
    /// Bytes there are.
    pub have: u64,
}

impl Shortfall {
    /// "needs 4.0 GiB for the multisampled colour image, more than the 2.0 GiB of one allocation on llvmpipe".
    pub fn describe(&self) -> String {
        use crate::util::memory::bytes;
        format!("needs {} for {}, more than the {} of {}", bytes(self.need), self.what, bytes(self.have), self.budget)
    }

    /// The size of the same shape, from `width × height`, whose need would fit (every need here grows with the
    /// pixels).
    pub fn largest_size(&self, width: u32, height: u32) -> (u32, u32) {
        crate::util::memory::largest_size(width, height, self.need, self.have)
    }
}

impl Context {
    /// Checks `need` against this device and the host (see the module's description); where several budgets
    /// are short, the one short by the largest factor, so the size [`Shortfall::largest_size`] gives fits them all.
    pub fn check_memory(&self, need: &MemoryNeed) -> Result<(), Shortfall> {
        let device = &self.info.name;
        let mut short = Vec::new();
        if let Some(&(what, bytes)) = need.allocations.iter().max_by_key(|a| a.1) {
            short.push(Shortfall {
                budget: format!("one allocation on {device}"),
                what: format!("the {what}"),
                need: bytes,
                have: self.limits.max_allocation,
            });
        }
        let total: u64 = need.allocations.iter().map(|a| a.1).sum();
        if self.limits.device_heap > 0 {
            let held = self.allocator().generate_report().total_capacity_bytes;
            short.push(Shortfall {
                budget: format!("device-local memory left on {device}"),
                what: "its images and buffers".into(),
                need: total,
                have: self.limits.device_heap.saturating_sub(held),
            });
        }
        if let Some(free) = crate::util::memory::host_available() {
            short.push(Shortfall {
                budget: "memory this process may still take here".into(),
                what: "it on the host".into(),
                need: need.host + if self.unified_memory() { total } else { 0 },
                have: free,
            });
        }
        let ratio = |s: &Shortfall| s.have as f64 / s.need.max(1) as f64;
        match short.into_iter().filter(|s| s.need > s.have).min_by(|a, b| ratio(a).total_cmp(&ratio(b))) {
            Some(s) => Err(s),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_size_fits_and_keeps_the_shape() {
        let s = Shortfall { budget: "b".into(), what: "w".into(), need: 4 << 30, have: 1 << 30 };
        assert_eq!(s.largest_size(16384, 8192), (8192, 4096));
        assert!(s.describe().contains("4.0 GiB") && s.describe().contains("1.0 GiB"));
    }
}
