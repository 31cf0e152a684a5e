//! Loading glTF buffers: the GLB binary chunk, `data:` URIs (base64 or percent-encoded) and
//! files beside the `.gltf`. Each buffer is cut to its declared `byteLength`, so later range
//! checks against buffer views are exact.

use std::path::Path;

use gltf::json::Root;

/// The bytes of every buffer of `root`, in order. `bin` is the GLB binary chunk; `base` the
/// directory relative URIs resolve against (`None`: external files are refused).
pub(super) fn load(
    root: &Root,
    bin: Option<&[u8]>,
    base: Option<&Path>,
) -> Result<Vec<Vec<u8>>, String> {
    let mut bin = bin;
    let mut out = Vec::with_capacity(root.buffers.len());
    for (index, buffer) in root.buffers.iter().enumerate() {
        let declared = usize::try_from(buffer.byte_length.0)
            .map_err(|_| format!("buffer {index}: byteLength is too large"))?;
        let mut data = match buffer.uri.as_deref() {
            None => bin
                .take()
                .map(<[u8]>::to_vec)
                .ok_or_else(|| format!("buffer {index}: no uri and no GLB binary chunk"))?,
            Some(uri) => read_uri(uri, base).map_err(|e| format!("buffer {index}: {e}"))?,
        };
        if data.len() < declared {
            return Err(format!(
                "buffer {index}: byteLength is {declared} but only {} bytes are there (truncated)",
                data.len()
            ));
        }
        data.truncate(declared);
        out.push(data);
    }
    Ok(out)
}

fn read_uri(uri: &str, base: Option<&Path>) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest
            .split_once(',')
            .ok_or_else(|| "data URI without ','".to_string())?;
        return if header.ends_with(";base64") {
            decode_base64(payload)
        } else {
            percent_decode(payload)
        };
    }
    if uri.contains("://") {
        return Err(format!("URI '{uri}' is not a data URI or a relative file"));
    }
    let relative = percent_decode(uri)?;
    let relative = String::from_utf8(relative)
        .map_err(|_| format!("URI '{uri}' is not UTF-8 after percent-decoding"))?;
    let base = base.ok_or_else(|| {
        format!("external file '{relative}' cannot be resolved (no base directory)")
    })?;
    let path = base.join(&relative);
    std::fs::read(&path).map_err(|e| format!("cannot read '{}': {e}", path.display()))
}

/// Decodes standard base64 (padding optional, whitespace ignored).
pub(super) fn decode_base64(text: &str) -> Result<Vec<u8>, String> {
    let value = |c: u8| -> Option<u32> {
        match c {
            b'A'..=b'Z' => Some(u32::from(c - b'A')),
            b'a'..=b'z' => Some(u32::from(c - b'a') + 26),
            b'0'..=b'9' => Some(u32::from(c - b'0') + 52),
            b'+' | b'-' => Some(62),
            b'/' | b'_' => Some(63),
            _ => None,
        }
    };
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.bytes().enumerate() {
        if c == b'=' {
            break;
        }
        if c.is_ascii_whitespace() {
            continue;
        }
        let v = value(c)
            .ok_or_else(|| format!("invalid base64 character '{}' at {i}", char::from(c)))?;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// Decodes `%XX` escapes.
fn percent_decode(text: &str) -> Result<Vec<u8>, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            out.push(hex.ok_or_else(|| format!("bad percent escape at {i} in '{text}'"))?);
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
    fn base64_and_percent_decoding() {
        assert_eq!(decode_base64("AAABAAMA").unwrap(), vec![0, 0, 1, 0, 3, 0]);
        assert_eq!(decode_base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode_base64("aGVsbG8").unwrap(), b"hello");
        assert!(decode_base64("a*b").is_err());
        assert_eq!(percent_decode("a%20b").unwrap(), b"a b");
        assert!(percent_decode("a%2").is_err());
        assert!(percent_decode("%FF").is_ok());
    }
}
