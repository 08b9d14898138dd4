//! How much memory this process may still take, so that a size or sample count the user asks for is refused
//! before the work with what it needs, rather than ending in a failed allocation (or the kernel's OOM killer)
//! after minutes of it.

/// The bytes this process may still allocate: the host's available memory (`MemAvailable`), and no more than
/// its address-space limit (`ulimit -v`) leaves above what it maps now. `None` where the system says neither.
pub fn host_available() -> Option<u64> {
    let available = meminfo_available();
    let headroom = address_space_limit().map(|limit| limit.saturating_sub(mapped_now().unwrap_or(0)));
    match (available, headroom) {
        (Some(a), Some(h)) => Some(a.min(h)),
        (a, h) => a.or(h),
    }
}

/// Fails when `what`, an image of `width × height`, needs more than [`host_available`]: the message says what it
/// needs, what there is, and the largest size that fits.
pub fn check_host_size(what: &str, (width, height): (u32, u32), need: u64) -> Result<(), String> {
    match host_available() {
        Some(free) if need > free => {
            let (w, h) = largest_size(width, height, need, free);
            Err(format!(
                "a {width}x{height} {what} needs about {} of memory, more than the {} this process may still take \
                 here: use a size of at most {w}x{h}",
                bytes(need),
                bytes(free)
            ))
        }
        _ => Ok(()),
    }
}

/// `bytes` for people: "3.2 GiB", "512 MiB", "12 KiB".
pub fn bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["bytes", "KiB", "MiB", "GiB", "TiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    match unit {
        0 => format!("{bytes} bytes"),
        _ if value < 10.0 => format!("{value:.1} {}", UNITS[unit]),
        _ => format!("{value:.0} {}", UNITS[unit]),
    }
}

/// The largest size of the shape `width × height` whose need fits `have` bytes where `width × height` needs
/// `need` (a need that grows with the pixels), each side at least 1.
pub fn largest_size(width: u32, height: u32, need: u64, have: u64) -> (u32, u32) {
    let scale = (have as f64 / need.max(1) as f64).sqrt().min(1.0);
    let side = |s: u32| ((f64::from(s) * scale).floor() as u32).max(1);
    (side(width), side(height))
}

/// A `kB` field of a `/proc` file ("MemAvailable:   23628716 kB"), in bytes.
fn proc_field(path: &str, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find_map(|l| l.strip_prefix(key))?;
    let kb: u64 = line.trim_start_matches(':').split_whitespace().next()?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

fn meminfo_available() -> Option<u64> {
    proc_field("/proc/meminfo", "MemAvailable")
}

fn mapped_now() -> Option<u64> {
    proc_field("/proc/self/status", "VmSize")
}

/// The soft address-space limit, from `/proc/self/limits` ("Max address space  4096000000  …  bytes").
fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find_map(|l| l.strip_prefix("Max address space"))?;
    line.split_whitespace().next()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_for_people() {
        assert_eq!(bytes(512), "512 bytes");
        assert_eq!(bytes(3 << 29), "1.5 GiB");
        assert_eq!(bytes(64 << 20), "64 MiB");
    }

    #[test]
    fn the_largest_size_keeps_the_shape_and_fits() {
        assert_eq!(largest_size(16384, 8192, 4 << 30, 1 << 30), (8192, 4096));
        let (w, h) = largest_size(1000, 700, 3 << 20, 1 << 20);
        assert!(
            u64::from(w) * u64::from(h) * 3 <= 1000 * 700
                && (f64::from(w) / f64::from(h) - 1000.0 / 700.0).abs() < 0.01
        );
        assert_eq!(largest_size(100, 100, 10, 1 << 30), (100, 100));
    }

    #[test]
    fn this_machine_says_how_much_is_free() {
        // Linux has /proc; what it says is positive.
        if cfg!(target_os = "linux") {
            assert!(host_available().is_some_and(|b| b > 0));
        }
    }
}
