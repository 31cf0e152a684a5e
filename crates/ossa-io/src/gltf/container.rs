//! The two glTF containers: a `.gltf` JSON text, or a `.glb` binary (12-byte header, a JSON
//! chunk, an optional BIN chunk). Split by hand on import, so that a truncated or lying header is
//! an error message, never an arithmetic overflow; joined on export.

/// The JSON text and, for `.glb`, the binary chunk.
pub(super) struct Container<'a> {
    /// The glTF JSON.
    pub json: &'a [u8],
    /// The GLB `BIN` chunk (the buffer without a `uri`), if any.
    pub bin: Option<&'a [u8]>,
}

const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_VERSION: u32 = 2;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Why a GLB file could not be split.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum ContainerError {
    /// Fewer than 12 bytes.
    #[error("GLB header: truncated (fewer than 12 bytes)")]
    HeaderTruncated,
    /// Not glTF 2.0.
    #[error("GLB header: version {0} is not supported (only glTF 2.0)")]
    Version(u32),
    /// The header's length is more than the file has.
    #[error("GLB header: declares {declared} bytes but the file has {actual} (truncated)")]
    FileTruncated {
        /// The header's length.
        declared: usize,
        /// The file's length.
        actual: usize,
    },
    /// A chunk header is cut off.
    #[error("GLB chunk {chunk}: header truncated at byte {at}")]
    ChunkHeaderTruncated {
        /// The chunk's index.
        chunk: usize,
        /// Where its header starts.
        at: usize,
    },
    /// A chunk is longer than what is left of the file.
    #[error("GLB chunk {chunk}: declares {declared} bytes but only {remaining} remain (truncated)")]
    ChunkTruncated {
        /// The chunk's index.
        chunk: usize,
        /// Its declared length.
        declared: u32,
        /// The bytes after its header.
        remaining: usize,
    },
    /// The first chunk is not JSON.
    #[error("GLB chunk 0 has type 0x{0:08X}, expected JSON")]
    FirstChunkNotJson(u32),
    /// No JSON chunk at all.
    #[error("GLB file has no JSON chunk")]
    NoJson,
    /// Neither the GLB magic bytes nor a JSON object (random bytes, another format).
    #[error(
        "not a glTF or GLB file: a .glb starts with the bytes \"glTF\" and a .gltf is a JSON \
         object, but this starts with {0}"
    )]
    NotGltf(String),
}

/// The first bytes of `bytes` as the error shows them (`0x89 0x50 0x4E 0x47`).
fn first_bytes(bytes: &[u8]) -> String {
    if bytes.is_empty() {
        return "nothing (the file is empty)".to_string();
    }
    let shown: Vec<String> = bytes.iter().take(4).map(|b| format!("0x{b:02X}")).collect();
    shown.join(" ")
}

/// The byte a JSON object starts with.
const OBJECT_START: u8 = b'{';

/// Whether `bytes` starts like a JSON object: `{` after optional whitespace and a UTF-8 BOM.
pub(super) fn looks_like_json(bytes: &[u8]) -> bool {
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    text.iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b == OBJECT_START)
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits `bytes` into JSON and binary chunk: a GLB starts with `glTF`, a `.gltf` is a JSON object;
/// anything else is refused as not glTF at all.
pub(super) fn split(bytes: &[u8]) -> Result<Container<'_>, ContainerError> {
    if !bytes.starts_with(GLB_MAGIC) {
        if !looks_like_json(bytes) {
            return Err(ContainerError::NotGltf(first_bytes(bytes)));
        }
        return Ok(Container {
            json: bytes,
            bin: None,
        });
    }
    let version = u32_at(bytes, 4).ok_or(ContainerError::HeaderTruncated)?;
    if version != GLB_VERSION {
        return Err(ContainerError::Version(version));
    }
    let length = u32_at(bytes, 8).ok_or(ContainerError::HeaderTruncated)? as usize;
    if length > bytes.len() {
        return Err(ContainerError::FileTruncated {
            declared: length,
            actual: bytes.len(),
        });
    }
    let body = &bytes[..length];
    let mut at = 12;
    let mut json = None;
    let mut bin = None;
    let mut index = 0;
    while at < body.len() {
        let (Some(chunk_length), Some(kind)) = (u32_at(body, at), u32_at(body, at + 4)) else {
            return Err(ContainerError::ChunkHeaderTruncated { chunk: index, at });
        };
        let start = at + 8;
        let end = start
            .checked_add(chunk_length as usize)
            .filter(|&e| e <= body.len())
            .ok_or(ContainerError::ChunkTruncated {
                chunk: index,
                declared: chunk_length,
                remaining: body.len().saturating_sub(start),
            })?;
        let data = &body[start..end];
        match (index, kind) {
            (0, CHUNK_JSON) => json = Some(data),
            (0, _) => return Err(ContainerError::FirstChunkNotJson(kind)),
            (1, CHUNK_BIN) => bin = Some(data),
            // Unknown chunk types are skipped, as the spec asks.
            _ => {}
        }
        // Chunks are 4-byte aligned; a missing final pad is tolerated.
        at = end.saturating_add(3) & !3;
        index += 1;
    }
    let json = json.ok_or(ContainerError::NoJson)?;
    Ok(Container { json, bin })
}

/// A GLB container: header, JSON chunk (space padded), BIN chunk (zero padded) when not empty.
pub(super) fn join_glb(mut json: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let bin_chunk = if bin.is_empty() { 0 } else { 8 + bin.len() };
    let total = 12 + 8 + json.len() + bin_chunk;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(GLB_MAGIC);
    out.extend_from_slice(&GLB_VERSION.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(&bin);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_what_it_joins_and_refuses_truncation() {
        let file = join_glb(b"{}".to_vec(), vec![1, 2, 3, 4]);
        let c = split(&file).unwrap();
        assert_eq!(c.json, b"{}  ");
        assert_eq!(c.bin, Some(&[1u8, 2, 3, 4][..]));
        let err = split(&file[..file.len() - 2]).err().unwrap().to_string();
        assert!(err.contains("truncated"), "{err}");
        let mut lying = file.clone();
        lying[12..16].copy_from_slice(&1000u32.to_le_bytes());
        assert!(split(&lying).err().unwrap().to_string().contains("chunk 0"));
        assert!(split(b"glTF\x02\x00").is_err());
        assert_eq!(split(b"{\"asset\":{}}").unwrap().bin, None);
    }

    #[test]
    fn random_bytes_are_not_gltf_but_json_with_a_bom_or_spaces_is() {
        let err = split(&[0x13, 0x9A, 0x00, 0xFF, 0x42])
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("not a glTF or GLB file"), "{err}");
        assert!(err.contains("0x13 0x9A 0x00 0xFF"), "{err}");
        assert!(split(b"").err().unwrap().to_string().contains("empty"));
        assert!(split(b"\xEF\xBB\xBF \n {\"asset\":{}}").is_ok());
        assert!(split(b"[1, 2]").is_err(), "glTF JSON is an object");
    }

    #[test]
    fn chunk_tags_spell_json_and_bin() {
        assert_eq!(&CHUNK_JSON.to_le_bytes(), b"JSON");
        assert_eq!(&CHUNK_BIN.to_le_bytes(), b"BIN\0");
    }
}
