//! The two glTF containers: a `.gltf` JSON text, or a `.glb` binary (12-byte header, a JSON
//! chunk, an optional BIN chunk). Parsed here by hand so that a truncated or lying header is an
//! error message, never an arithmetic overflow.

/// The JSON text and, for `.glb`, the binary chunk.
pub(super) struct Container<'a> {
    /// The glTF JSON.
    pub json: &'a [u8],
    /// The GLB `BIN` chunk (the buffer without a `uri`), if any.
    pub bin: Option<&'a [u8]>,
}

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits `bytes` into JSON and binary chunk; anything not starting with `glTF` is JSON.
pub(super) fn split(bytes: &[u8]) -> Result<Container<'_>, String> {
    if !bytes.starts_with(GLB_MAGIC) {
        return Ok(Container {
            json: bytes,
            bin: None,
        });
    }
    let header = |what: &str| format!("GLB header: {what}");
    let version = u32_at(bytes, 4).ok_or_else(|| header("truncated (fewer than 12 bytes)"))?;
    if version != 2 {
        return Err(header(&format!(
            "version {version} is not supported (only glTF 2.0)"
        )));
    }
    let length =
        u32_at(bytes, 8).ok_or_else(|| header("truncated (fewer than 12 bytes)"))? as usize;
    if length > bytes.len() {
        return Err(header(&format!(
            "declares {length} bytes but the file has {} (truncated)",
            bytes.len()
        )));
    }
    let body = &bytes[..length];
    let mut at = 12;
    let mut json = None;
    let mut bin = None;
    let mut index = 0;
    while at < body.len() {
        let (Some(chunk_length), Some(kind)) = (u32_at(body, at), u32_at(body, at + 4)) else {
            return Err(format!("GLB chunk {index}: header truncated at byte {at}"));
        };
        let start = at + 8;
        let end = start.checked_add(chunk_length as usize).filter(|&e| e <= body.len()).ok_or_else(|| {
            format!("GLB chunk {index}: declares {chunk_length} bytes but only {} remain (truncated)", body.len().saturating_sub(start))
        })?;
        let data = &body[start..end];
        match (index, kind) {
            (0, CHUNK_JSON) => json = Some(data),
            (0, _) => return Err(format!("GLB chunk 0 has type 0x{kind:08X}, expected JSON")),
            (1, CHUNK_BIN) => bin = Some(data),
            // Unknown chunk types are skipped, as the spec asks.
            _ => {}
        }
        // Chunks are 4-byte aligned; a missing final pad is tolerated.
        at = end.saturating_add(3) & !3;
        index += 1;
    }
    let json = json.ok_or_else(|| "GLB file has no JSON chunk".to_string())?;
    Ok(Container { json, bin })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend(0u32.to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(CHUNK_JSON.to_le_bytes());
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(CHUNK_BIN.to_le_bytes());
        out.extend(bin);
        let n = out.len() as u32;
        out[8..12].copy_from_slice(&n.to_le_bytes());
        out
    }

    #[test]
    fn splits_and_refuses_truncation() {
        let file = glb(b"{}  ", &[1, 2, 3, 4]);
        let c = split(&file).unwrap();
        assert_eq!(c.json, b"{}  ");
        assert_eq!(c.bin, Some(&[1u8, 2, 3, 4][..]));
        let err = split(&file[..file.len() - 2]).err().unwrap();
        assert!(err.contains("truncated"), "{err}");
        let mut lying = file.clone();
        lying[12..16].copy_from_slice(&1000u32.to_le_bytes());
        assert!(split(&lying).err().unwrap().contains("chunk 0"));
        assert!(split(b"glTF\x02\x00").is_err());
        assert_eq!(split(b"{\"asset\":{}}").unwrap().bin, None);
    }
}
