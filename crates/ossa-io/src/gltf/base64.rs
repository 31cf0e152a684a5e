//! Standard base64 (RFC 4648), for `data:` URIs: decoded on import, encoded on export.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// A character that is not base64.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid base64 character '{character}' at {at}")]
pub(super) struct InvalidBase64 {
    /// The character.
    pub character: char,
    /// Its byte position in the text.
    pub at: usize,
}

/// `bytes` as standard base64 with padding.
pub(super) fn encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes standard base64 (padding optional, whitespace ignored, the URL-safe `-` and `_`
/// accepted).
pub(super) fn decode(text: &str) -> Result<Vec<u8>, InvalidBase64> {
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
        let v = value(c).ok_or(InvalidBase64 {
            character: char::from(c),
            at: i,
        })?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoding_matches_the_rfc_examples() {
        assert_eq!(encode(b""), "");
        assert_eq!(encode(b"f"), "Zg==");
        assert_eq!(encode(b"fo"), "Zm8=");
        assert_eq!(encode(b"foo"), "Zm9v");
        assert_eq!(encode(b"foobar"), "Zm9vYmFy");
    }

    #[test]
    fn decoding_takes_padding_optional_and_refuses_other_characters() {
        assert_eq!(decode("AAABAAMA").unwrap(), vec![0, 0, 1, 0, 3, 0]);
        assert_eq!(decode("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(decode("aGVsbG8").unwrap(), b"hello");
        assert_eq!(
            decode("a*b").err().map(|e| e.to_string()).as_deref(),
            Some("invalid base64 character '*' at 1")
        );
        for bytes in [&b""[..], b"f", b"fo", b"foo", b"\x00\xff\x10\x80"] {
            assert_eq!(decode(&encode(bytes)).unwrap(), bytes);
        }
    }
}
