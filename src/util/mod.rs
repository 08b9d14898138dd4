//! Small helpers shared across modules.

use std::io::Write;
use std::path::Path;

use anyhow::Context as _;

pub mod memory;

/// Fails unless `path` is absent or a regular file: shadelab never replaces a device node, FIFO, socket, folder
/// or symbolic link (renaming over a link would replace the link, not what it points to; following it could
/// write anywhere). The message names what is there and what to do.
pub fn check_replaceable(path: &Path) -> std::io::Result<()> {
    // Nothing there (or a parent that is not a folder): nothing to replace; creating the file reports the rest.
    let Ok(meta) = std::fs::symlink_metadata(path) else { return Ok(()) };
    let kind = meta.file_type();
    let what = if kind.is_file() {
        if !is_input(&meta) {
            return Ok(());
        }
        "a file this run reads (its scene, model, material library, texture or image): writing there would \
         replace one of its inputs — give another path"
    } else if kind.is_symlink() {
        "a symbolic link (shadelab writes regular files only: give the link's target or another path)"
    } else if kind.is_dir() {
        "a folder (give a file name)"
    } else {
        "not a regular file (a device, FIFO or socket): shadelab refuses to replace it — give another path"
    };
    Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("{} is {what}", path.display())))
}

/// The files this run has read, by device and inode, once [`protect_inputs`] was called (else `None`).
static INPUTS: std::sync::Mutex<Option<Vec<(u64, u64)>>> = std::sync::Mutex::new(None);

/// From now on every file [`read_limited`] reads is one this process may not replace: [`check_replaceable`], and
/// so [`write_atomic`], refuse it, whatever path names it (a hard link or another spelling). The command line
/// calls it first, so a run never writes onto its own scene, model, texture or images; a library user who wants
/// to replace what it read does not call it.
pub fn protect_inputs() {
    let mut inputs = INPUTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    inputs.get_or_insert_with(Vec::new);
}

fn record_input(meta: &std::fs::Metadata) {
    use std::os::unix::fs::MetadataExt;
    let mut inputs = INPUTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(inputs) = inputs.as_mut() {
        inputs.push((meta.dev(), meta.ino()));
    }
}

fn is_input(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    let inputs = INPUTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    inputs.as_ref().is_some_and(|inputs| inputs.contains(&(meta.dev(), meta.ino())))
}

/// Whether `a` and `b` name one file: the same device and inode where both exist, else the same file name in the
/// same folder (folders compared by their canonical paths), so `out.png` and `./x/../out.png` match.
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        return (x.dev(), x.ino()) == (y.dev(), y.ino());
    }
    let folder = |p: &Path| {
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        std::fs::canonicalize(parent).ok()
    };
    a.file_name().is_some() && a.file_name() == b.file_name() && folder(a).is_some() && folder(a) == folder(b)
}

/// Fails early, before any GPU work, when the output's folder is missing or the path holds anything but a regular
/// file (a folder, a device, a FIFO, a symbolic link).
pub fn check_writable(out: &Path) -> anyhow::Result<()> {
    check_replaceable(out).map_err(|e| anyhow::anyhow!("output {e}"))?;
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let meta = std::fs::metadata(parent).with_context(|| {
        format!("output folder {} does not exist — create it or choose another --out", parent.display())
    })?;
    if !meta.is_dir() {
        anyhow::bail!("output folder {} is not a folder — choose another --out", parent.display());
    }
    Ok(())
}

/// Fails early, before any work, unless the output folder `out` is absent (it is made) or a real folder: a
/// symbolic link (which would send every file elsewhere), a file, a FIFO or a device is refused.
pub fn check_folder(out: &Path) -> anyhow::Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(out) else { return Ok(()) };
    let kind = meta.file_type();
    let what = if kind.is_dir() {
        return Ok(());
    } else if kind.is_symlink() {
        "a symbolic link: shadelab writes into real folders only — give the folder the link points to, or a new name"
    } else if kind.is_file() {
        "a file, not a folder — give a folder to write into (it is made when missing)"
    } else {
        "not a folder (a device, FIFO or socket) — give a folder to write into"
    };
    anyhow::bail!("--out {} is {what}", out.display())
}

/// shadelab's cache folder: `$XDG_CACHE_HOME/shadelab` or `~/.cache/shadelab` (`None` without either variable).
pub fn cache_dir() -> Option<std::path::PathBuf> {
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| std::path::PathBuf::from(h).join(".cache")))?;
    Some(base.join("shadelab"))
}

/// Writes `data` to a temporary file beside `path`, then renames it over `path`: readers see the old file or
/// the new one, never a partial write. Creates missing parent folders. Refuses to replace anything but a
/// regular file ([`check_replaceable`]).
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    check_replaceable(path)?;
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

/// The progress bar every long command shows on stderr (hidden unless `visible`): `len` steps of `unit`, the
/// time so far and the estimated time left.
pub fn progress_bar(len: u64, unit: &str, visible: bool) -> indicatif::ProgressBar {
    let bar = if visible { indicatif::ProgressBar::new(len) } else { indicatif::ProgressBar::hidden() };
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} {{msg}} ({{elapsed}}, about {{eta}} left)");
    bar.set_style(indicatif::ProgressStyle::with_template(&template).expect("a valid template"));
    bar
}

/// A spinner with `message` and the time so far on stderr, for a step of unknown length (reading a large model),
/// shown only when stderr is a terminal.
pub fn spinner(message: String) -> indicatif::ProgressBar {
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner().with_message(message);
    bar.set_style(indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})").expect("a valid template"));
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// Tells glibc's allocator to keep freed memory instead of handing it back to the kernel at once
/// (`M_TRIM_THRESHOLD` 1 GiB). Lavapipe allocates and frees tens of megabytes of vertex and bin memory every
/// frame; with the default threshold each frame's free trims the heap and the next frame faults every page back
/// in, which measured 25–30 % of a 261k-triangle frame. Setting it also fixes the threshold above which glibc
/// maps large blocks on their own (instead of raising it after each large free), so a large model's parse
/// returns its big buffers whole: called at start on every device, the peak memory of opening a 2 M-triangle
/// OBJ was measured lower than with the call moved to the context, after the model is read. The cost is that the
/// process keeps its peak heap. `GLIBC_TUNABLES=glibc.malloc.trim_threshold=…` set by the user wins. Does nothing
/// on other C libraries.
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

/// What was wrong with a run's input files but survivable (a texture that did not load, an MTL value clamped):
/// collected while the files are read and said once, counted, when the command ends
/// ([`take_notices`]), where the user sees them rather than scrolled away above the command's output.
static NOTICES: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Adds a notice; one already given (a file read twice) is not repeated.
pub fn notice(message: String) {
    let mut notices = NOTICES.lock().unwrap_or_else(|p| p.into_inner());
    if !notices.contains(&message) {
        log::info!("{message}");
        notices.push(message);
    }
}

/// The notices given so far, in order, leaving none.
pub fn take_notices() -> Vec<String> {
    std::mem::take(&mut *NOTICES.lock().unwrap_or_else(|p| p.into_inner()))
}

/// How much shadelab reads of each kind of input file at most (a file larger than this is an error that says so).
pub mod limits {
    /// A scene file (TOML).
    pub const SCENE: u64 = 4 << 20;
    /// A demo script.
    pub const SCRIPT: u64 = 1 << 20;
    /// An OBJ mesh.
    pub const OBJ: u64 = 512 << 20;
    /// An MTL material library.
    pub const MTL: u64 = 16 << 20;
    /// A spectrum or metal file (CSV).
    pub const SPECTRUM: u64 = 16 << 20;
    /// An image (PNG texture, or an image `compare` reads).
    pub const IMAGE: u64 = 1 << 30;
    /// A bench report read as a baseline (JSON).
    pub const BENCH_REPORT: u64 = 64 << 20;
}

/// Opens the regular file at `path` (a symbolic link to one is followed) to read at most `limit` bytes of it: a
/// device, FIFO or folder, or a file larger than `limit`, is an error naming the problem — so `/dev/zero` cannot
/// grow memory. `what` names the kind of file for the message ("scene file", "texture"). Returns the reader
/// and the file's size.
pub fn open_limited(
    path: &Path,
    limit: u64,
    what: &str,
) -> std::io::Result<(std::io::BufReader<std::io::Take<std::fs::File>>, u64)> {
    use std::io::Read;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let kind = if meta.is_dir() { "a folder" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(invalid_input(format!("it is {kind}; a {what} must be a file")));
    }
    if meta.len() > limit {
        return Err(too_big(limit, what));
    }
    record_input(&meta);
    let file = std::fs::File::open(path)?;
    Ok((std::io::BufReader::with_capacity(1 << 16, file.take(limit + 1)), meta.len()))
}

fn invalid_input(message: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

fn too_big(limit: u64, what: &str) -> std::io::Error {
    invalid_input(format!("it is larger than the {} MiB a {what} may have", limit >> 20))
}

/// Reads at most `limit` bytes of the regular file at `path`, as [`open_limited`] checks it.
pub fn read_limited(path: &Path, limit: u64, what: &str) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let (mut reader, len) = open_limited(path, limit, what)?;
    let mut bytes = Vec::with_capacity(len as usize);
    reader.read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_big(limit, what)); // it grew while being read
    }
    Ok(bytes)
}

/// The error a text file that is not UTF-8 gets.
pub fn not_utf8(what: &str) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, format!("it is not UTF-8 text; a {what} must be"))
}

/// [`read_limited`] as UTF-8 text, without the byte-order mark some editors put first.
pub fn read_text_limited(path: &Path, limit: u64, what: &str) -> std::io::Result<String> {
    let text = String::from_utf8(read_limited(path, limit, what)?).map_err(|_| not_utf8(what))?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// [`open_limited`] for a text file read line by line (a model of hundreds of MB is then never held whole),
/// past the byte-order mark some editors put first. The reader does not check UTF-8; its lines do, as they are
/// read into `String`s (map the error with [`not_utf8`]).
pub fn open_text_limited(
    path: &Path,
    limit: u64,
    what: &str,
) -> std::io::Result<std::io::BufReader<std::io::Take<std::fs::File>>> {
    use std::io::BufRead;
    let (mut reader, _) = open_limited(path, limit, what)?;
    if reader.fill_buf()?.starts_with("\u{feff}".as_bytes()) {
        reader.consume(3);
    }
    Ok(reader)
}

/// `path` with `.` parts dropped and each `name/..` pair removed, lexically (the file system is not asked, so a
/// symbolic link in the path may make this name another file — it is for messages and joining relative paths):
/// `scenes/../corpus/x.obj` becomes `corpus/x.obj`. A `..` at the start stays.
pub fn tidy_path(path: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            Component::ParentDir if matches!(out.last(), Some(Component::RootDir | Component::Prefix(_))) => {}
            other => out.push(other),
        }
    }
    if out.is_empty() { ".".into() } else { out.iter().collect() }
}

/// A scene's name made safe as the start of a file name in the current folder: letters, digits, `-`, `_` and
/// `.` kept, anything else (path separators included) replaced by `_`, no leading dot; `scene` if nothing is left.
pub fn file_stem(name: &str) -> String {
    let kept: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
    let kept = kept.trim_start_matches('.').to_string();
    if kept.chars().all(|c| c == '_') { "scene".into() } else { kept }
}

/// The file that a model file in `dir` names `name`, found as other tools find it: backslashes read as separators
/// (a file written on Windows, `.\\tex\\Wood.jpg`); where no file has the name as written, the one whose name
/// differs from it only in letter case (component by component); failing that, a file of its last component's
/// name beside the model (an absolute path from the author's machine). Where none is found, the name as written
/// (tidied), so that the message says what the file asked for.
///
/// A model reads only what is in its folder or below it: a name that leads out of it — an absolute path, `..`, a
/// link to elsewhere — is taken as its last component beside the model, and where there is none it is an error
/// naming the file (a model from the internet must not read the user's files).
pub fn beside(dir: &Path, name: &str) -> Result<std::path::PathBuf, String> {
    use std::path::Component;
    // A model named without a folder (`model.gltf`) has the parent "": the working folder.
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    let written = tidy_path(&dir.join(name.replace('\\', "/")));
    let inside = |p: &Path| within(dir, p);
    if written.exists() && inside(&written) {
        return Ok(written);
    }
    let any_case = || {
        let mut found = std::path::PathBuf::new();
        for c in written.components() {
            let next = found.join(c);
            let Component::Normal(part) = c else {
                found = next;
                continue;
            };
            if next.exists() {
                found = next;
                continue;
            }
            let want = part.to_str()?.to_lowercase();
            let parent = if found.as_os_str().is_empty() { Path::new(".") } else { found.as_path() };
            let entry = std::fs::read_dir(parent)
                .ok()?
                .filter_map(Result::ok)
                .find(|e| e.file_name().to_str().is_some_and(|n| n.to_lowercase() == want))?;
            found.push(entry.file_name());
        }
        Some(found).filter(|f| inside(f))
    };
    let last = || {
        let file = Path::new(&name.replace('\\', "/")).file_name()?.to_owned();
        let at = dir.join(file);
        (at.exists() && inside(&at)).then_some(at)
    };
    if let Some(found) = any_case().or_else(last) {
        return Ok(found);
    }
    if inside(&written) {
        return Ok(written);
    }
    Err(format!(
        "names {name:?}, which is outside the model's folder {}: shadelab reads only the files in a model's folder \
         and below it (a model from elsewhere must not read your files) — copy the file beside the model",
        dir.display()
    ))
}

/// Whether `path` lies in `dir` or below it, links followed (lexically where it does not exist).
fn within(dir: &Path, path: &Path) -> bool {
    let absolute = |p: &Path| std::path::absolute(p).map(|a| tidy_path(&a)).unwrap_or_else(|_| tidy_path(p));
    let (dir, path) = match (std::fs::canonicalize(dir), std::fs::canonicalize(path)) {
        (Ok(d), Ok(p)) => (d, p),
        (Ok(d), Err(_)) => (d, absolute(path)),
        _ => (absolute(dir), absolute(path)),
    };
    path.starts_with(&dir)
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_file_named_as_windows_writes_it_or_in_another_case_is_found_beside_the_model() {
        let dir = std::env::temp_dir().join(format!("shadelab-beside-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("Textures")).unwrap();
        std::fs::write(dir.join("Textures").join("Wood.JPG"), b"x").unwrap();
        std::fs::write(dir.join("plain.png"), b"x").unwrap();
        let found = dir.join("Textures").join("Wood.JPG");
        let beside = |name: &str| beside(&dir, name).unwrap();
        assert_eq!(beside(".\\Textures\\Wood.JPG"), found, "backslashes");
        assert_eq!(beside("textures/wood.jpg"), found, "another letter case");
        assert_eq!(beside("TEXTURES\\wood.jpg"), found, "both");
        assert_eq!(beside("C:\\Users\\me\\plain.png"), dir.join("plain.png"), "the author's absolute path");
        assert_eq!(beside("plain.png"), dir.join("plain.png"));
        assert_eq!(beside("missing.png"), dir.join("missing.png"), "none: the name as written");
        // Nothing outside the model's folder is read: a name leading out of it is its file name beside the model,
        // else an error.
        let outside = dir.with_extension("outside");
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(outside.join("secret.bin"), b"x").unwrap();
        let up = format!("../{}/secret.bin", outside.file_name().unwrap().to_string_lossy());
        for name in [outside.join("secret.bin").display().to_string(), up] {
            let e = super::beside(&dir, &name).unwrap_err();
            assert!(e.contains("outside the model's folder"), "{name}: {e}");
        }
        std::fs::write(dir.join("secret.bin"), b"y").unwrap();
        assert_eq!(beside(&outside.join("secret.bin").display().to_string()), dir.join("secret.bin"));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(outside.join("secret.bin"), dir.join("link.bin")).unwrap();
            assert!(super::beside(&dir, "link.bin").unwrap_err().contains("outside"), "a link out of the folder");
        }
        let _ = std::fs::remove_dir_all(&outside);
        let _ = std::fs::remove_dir_all(&dir);
    }
    use super::*;

    #[test]
    fn names_become_plain_file_names() {
        assert_eq!(file_stem("default"), "default");
        assert_eq!(file_stem("../../escaped"), "_.._escaped");
        assert_eq!(file_stem("/abs/x"), "_abs_x");
        assert_eq!(file_stem(".hidden"), "hidden");
        assert_eq!(file_stem(""), "scene");
        assert_eq!(file_stem("//"), "scene");
        assert_eq!(file_stem("glossy sphere é"), "glossy_sphere__");
        for name in ["../../escaped", "/abs/x", "a/../../b"] {
            let stem = file_stem(name);
            assert!(!stem.contains('/') && !stem.starts_with('.'), "{name} → {stem}");
        }
    }

    #[test]
    fn paths_are_tidied_lexically() {
        for (given, tidy) in [
            ("scenes/../corpus/x.obj", "corpus/x.obj"),
            ("./a/./b/../c", "a/c"),
            ("../up/x", "../up/x"),
            ("/../x", "/x"),
            ("a/..", "."),
            ("a/../../b", "../b"),
        ] {
            assert_eq!(tidy_path(Path::new(given)), Path::new(tidy), "{given}");
        }
    }

    #[test]
    fn only_regular_files_are_replaced_or_read() {
        let dir = std::env::temp_dir().join(format!("shadelab-util-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("f.txt");
        write_atomic(&file, b"one").unwrap();
        write_atomic(&file, b"two").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"two");
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        let e = write_atomic(&link, b"three").unwrap_err().to_string();
        assert!(e.contains("symbolic link"), "{e}");
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is untouched");
        assert_eq!(std::fs::read(&file).unwrap(), b"two");
        assert!(write_atomic(&dir, b"x").unwrap_err().to_string().contains("folder"));
        // A character device is refused without opening it (/dev/null exists on every Linux machine).
        let e = check_replaceable(Path::new("/dev/null")).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        let e = read_limited(Path::new("/dev/zero"), 1024, "scene file").unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        assert!(read_limited(&file, 2, "scene file").unwrap_err().to_string().contains("larger than"));
        assert_eq!(read_limited(&link, 16, "scene file").unwrap(), b"two", "links to files are read");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
