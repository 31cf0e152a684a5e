//! Loading glTF buffers: the GLB binary chunk, `data:` URIs (base64 or percent-encoded) and
//! files beside the `.gltf`. Each buffer is cut to its declared `byteLength`, so later range
//! checks against buffer views are exact.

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
            Some(uri) => read_uri(uri, base).map_err(|e| e.at(&format!("buffer {index}")))?,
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

/// The bytes `uri` names: a `data:` URI's payload, or a file relative to `base`.
fn read_uri(uri: &str, base: Option<&Path>) -> Result<Vec<u8>, ImportError> {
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
    if uri.contains("://") {
        return Err(ImportError::broken(format!(
            "URI '{uri}' is not a data URI or a relative file"
        )));
    }
    let relative = percent_decode(uri)?;
    let relative = String::from_utf8(relative).map_err(|_| {
        ImportError::broken(format!("URI '{uri}' is not UTF-8 after percent-decoding"))
    })?;
    let base = base.ok_or_else(|| {
        ImportError::broken(format!(
            "external file '{relative}' cannot be resolved (no base directory)"
        ))
    })?;
    let path = base.join(&relative);
    std::fs::read(&path)
        .map_err(|e| ImportError::broken(format!("cannot read '{}': {e}", path.display())))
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
