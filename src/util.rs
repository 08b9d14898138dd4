//! Small helpers shared across modules.

use std::io::Write;
use std::path::Path;

/// Writes `data` to a temporary file beside `path`, then renames it over `path`: readers see the old file or
/// the new one, never a partial write. Creates missing parent folders.
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().ok_or_else(|| std::io::Error::other("the path names no file"))?;
    let tmp = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(data)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Tells glibc's allocator to keep freed memory instead of handing it back to the kernel at once
/// (`M_TRIM_THRESHOLD` 1 GiB). Lavapipe allocates and frees tens of megabytes of vertex and bin memory every
/// frame; with the default threshold each frame's free trims the heap and the next frame faults every page back
/// in, which measured 25–30 % of a 261k-triangle frame. The cost is that the process keeps its peak heap.
/// `GLIBC_TUNABLES=glibc.malloc.trim_threshold=…` set by the user wins. Does nothing on other C libraries.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        if std::env::var_os("GLIBC_TUNABLES").is_some_and(|t| t.to_string_lossy().contains("trim_threshold")) {
            return;
        }
        const M_TRIM_THRESHOLD: std::ffi::c_int = -1;
        unsafe extern "C" {
            fn mallopt(param: std::ffi::c_int, value: std::ffi::c_int) -> std::ffi::c_int;
        }
        // SAFETY: mallopt only changes the allocator's parameters; it is called before any other thread starts.
        unsafe {
            mallopt(M_TRIM_THRESHOLD, 1 << 30);
        }
    }
}
