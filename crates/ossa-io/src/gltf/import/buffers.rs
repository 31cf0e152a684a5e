//! Loading glTF buffers: the GLB binary chunk, `data:` URIs (base64 or percent-encoded) and
//! files beside the `.gltf`. Each buffer is cut to its declared `byteLength`, so later range
//! checks against buffer views are exact.
//!
//! A file reference must be a relative reference (glTF spec) that stays inside the folder of
//! the `.gltf`: absolute paths, any scheme (`file://`, `http:`, `C:`), backslashes and `..` that
//! leave the folder (also through a symbolic link) are refused; only regular files are read, and
//! never more than `byteLength` bytes of them.

use std::path::Path;

use gltf::json::Root;

use super::super::base64;
use super::error::ImportError;

/// The bytes of every buffer of `root`, in order. `bin` is the GLB binary chunk; `base` the
/// directory relative URIs resolve against (`None`: external files are refused).
pub(super) fn load(
    root: &Root,
    bin: Option<&[u8]>,
    base: Option<&Path>,
) -> Result<Vec<Vec<u8>>, ImportError> {
    let mut bin = bin;
    let mut out = Vec::with_capacity(root.buffers.len());
    for (index, buffer) in root.buffers.iter().enumerate() {
        let declared = usize::try_from(buffer.byte_length.0)
            .map_err(|_| ImportError::broken(format!("buffer {index}: byteLength is too large")))?;
        let mut data = match buffer.uri.as_deref() {
            None => bin.take().map(<[u8]>::to_vec).ok_or_else(|| {
                ImportError::broken(format!("buffer {index}: no uri and no GLB binary chunk"))
            })?,
            Some(uri) => {
                read_uri(uri, base, declared).map_err(|e| e.at(&format!("buffer {index}")))?
            }
        };
        if data.len() < declared {
            return Err(ImportError::broken(format!(
                "buffer {index}: byteLength is {declared} but only {} bytes are there (truncated)",
                data.len()
            )));
        }
        data.truncate(declared);
        out.push(data);
    }
    Ok(out)
}

/// The bytes `uri` names: a `data:` URI's payload, or (at most `limit` bytes of) a file
/// relative to `base`.
fn read_uri(uri: &str, base: Option<&Path>, limit: usize) -> Result<Vec<u8>, ImportError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest
            .split_once(',')
            .ok_or_else(|| ImportError::broken("data URI without ','"))?;
        return if header.ends_with(";base64") {
            base64::decode(payload).map_err(|e| ImportError::broken(e.to_string()))
        } else {
            percent_decode(payload)
        };
    }
    let relative = relative_path(uri)?;
    let base = base.ok_or_else(|| {
        ImportError::broken(format!(
            "external file '{}' cannot be resolved (no base directory)",
            relative.display()
        ))
    })?;
    read_inside(base, &relative, limit)
}

/// The path of a relative-reference `uri`, percent-decoded and with `.` and `..` resolved; an
/// error when it has a scheme, is absolute or leaves its folder.
fn relative_path(uri: &str) -> Result<std::path::PathBuf, ImportError> {
    let refuse = |why: &str| {
        ImportError::broken(format!(
            "URI '{uri}' {why}; a buffer is a data URI or a file inside the glTF file's folder"
        ))
    };
    // RFC 3986: a scheme is a letter, then letters, digits, '+', '-', '.', then ':'.
    if let Some((scheme, _)) = uri.split_once(':')
        && scheme.starts_with(|c: char| c.is_ascii_alphabetic())
        && scheme
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
    {
        return Err(refuse("has a scheme (file://, http:, a drive letter)"));
    }
    let decoded = String::from_utf8(percent_decode(uri)?)
        .map_err(|_| refuse("is not UTF-8 after percent-decoding"))?;
    if decoded.contains(['\\', '\0']) {
        return Err(refuse("holds a backslash or a NUL byte"));
    }
    if decoded.starts_with('/') {
        return Err(refuse("is an absolute path"));
    }
    let mut parts: Vec<&str> = Vec::new();
    for part in decoded.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                if parts.pop().is_none() {
                    return Err(refuse("leaves the folder ('..')"));
                }
            }
            p => parts.push(p),
        }
    }
    if parts.is_empty() {
        return Err(refuse("names no file"));
    }
    Ok(parts.iter().collect())
}

/// At most `limit` bytes of the regular file `relative` inside `base` (symbolic links may not
/// lead outside `base`).
fn read_inside(base: &Path, relative: &Path, limit: usize) -> Result<Vec<u8>, ImportError> {
    use std::io::Read as _;
    let path = base.join(relative);
    let cannot =
        |e: std::io::Error| ImportError::broken(format!("cannot read '{}': {e}", path.display()));
    let not_regular = || {
        ImportError::broken(format!(
            "'{}' is not a regular file; refused",
            path.display()
        ))
    };
    if !std::fs::metadata(&path).map_err(cannot)?.is_file() {
        return Err(not_regular());
    }
    let folder = std::fs::canonicalize(if base.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base
    })
    .map_err(cannot)?;
    let real = std::fs::canonicalize(&path).map_err(cannot)?;
    if !real.starts_with(&folder) {
        return Err(ImportError::broken(format!(
            "'{}' leads outside the glTF file's folder (through a link); refused",
            path.display()
        )));
    }
    let file = std::fs::File::open(&real).map_err(cannot)?;
    let meta = file.metadata().map_err(cannot)?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    let expected = usize::try_from(meta.len()).unwrap_or(usize::MAX).min(limit);
    let mut data = Vec::with_capacity(expected);
    file.take(limit as u64)
        .read_to_end(&mut data)
        .map_err(cannot)?;
    Ok(data)
}

/// Decodes `%XX` escapes.
fn percent_decode(text: &str) -> Result<Vec<u8>, ImportError> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            out.push(hex.ok_or_else(|| {
                ImportError::broken(format!("bad percent escape at {i} in '{text}'"))
            })?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%20b").unwrap(), b"a b");
        assert!(percent_decode("a%2").is_err());
        assert!(percent_decode("%FF").is_ok());
    }
}
