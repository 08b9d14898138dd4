//! Where a glTF file's buffers and images come from: `data:` URIs (base64) or files beside the model, read within
//! the model's folder and the limits every file has.

use std::path::{Path, PathBuf};

use base64::Engine as _;

/// A buffer's or image's bytes: a `data:` URI (base64) or a file beside the model.
pub(super) fn read_uri(dir: &Path, uri: &str) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, data) = rest.split_once(";base64,").ok_or("a data: URI that is not base64")?;
        if data.len() as u64 > crate::util::limits::OBJ * 4 / 3 {
            return Err("a data: URI larger than a model may be".into());
        }
        return base64::engine::general_purpose::STANDARD.decode(data).map_err(|e| format!("bad base64: {e}"));
    }
    if uri.contains("://") {
        return Err("only files beside the model and data: URIs are read".into());
    }
    let path = uri_file(dir, uri)?;
    crate::util::read_limited(&path, crate::util::limits::OBJ, "glTF buffer")
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// The file a URI that is not `data:` names, beside the model in `dir` ([`crate::util::beside`]).
pub(super) fn uri_file(dir: &Path, uri: &str) -> Result<PathBuf, String> {
    let file = percent_decoded(uri).ok_or("a file name with a bad %-escape")?;
    crate::util::beside(dir, &file.to_string_lossy())
}

/// `%20` and the like, as URIs write them.
fn percent_decoded(s: &str) -> Option<PathBuf> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok().map(PathBuf::from)
}
