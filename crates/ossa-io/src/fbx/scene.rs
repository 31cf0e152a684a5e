//! ufbx's load options: how FBX transforms are normalised (see the module docs of
//! [`super`]) and the limits that keep a hostile file from exhausting memory.

/// The least memory ufbx may use for a file (temporary and result, each).
const MIN_MEMORY: u64 = 256 << 20;
/// Memory ufbx may use per byte of file (each of temporary and result): FBX arrays are
/// deflate-compressed, so a small file can ask for far more than its size.
const MEMORY_PER_FILE_BYTE: u64 = 64;
/// The most memory ufbx may use for any file (each of temporary and result).
const MAX_MEMORY: u64 = 4 << 30;
/// The deepest node hierarchy accepted (FK is a flat loop, but ufbx recurses).
pub(super) const NODE_DEPTH_LIMIT: u32 = 4096;

/// The memory limit for a file of `bytes` bytes.
pub(super) fn memory_limit(bytes: usize) -> usize {
    let wanted = (bytes as u64).saturating_mul(MEMORY_PER_FILE_BYTE);
    usize::try_from(wanted.clamp(MIN_MEMORY, MAX_MEMORY)).unwrap_or(usize::MAX)
}

/// Allocator options with `limit` bytes.
pub(super) fn allocator(limit: usize) -> ufbx::AllocatorOpts {
    ufbx::AllocatorOpts {
        memory_limit: limit,
        ..Default::default()
    }
}

/// Parses `bytes` as an FBX scene, normalised into `T · R · S` nodes, in the file's own units
/// and axes. The error is one line.
pub(super) fn load(bytes: &[u8]) -> Result<ufbx::SceneRoot, String> {
    let limit = memory_limit(bytes.len());
    let opts = ufbx::LoadOpts {
        temp_allocator: allocator(limit),
        result_allocator: allocator(limit),
        node_depth_limit: NODE_DEPTH_LIMIT,
        load_external_files: false,
        ignore_embedded: true,
        pivot_handling: ufbx::PivotHandling::AdjustToPivot,
        geometry_transform_handling: ufbx::GeometryTransformHandling::ModifyGeometry,
        inherit_mode_handling: ufbx::InheritModeHandling::Compensate,
        file_format: ufbx::FileFormat::Fbx,
        no_format_from_content: true,
        no_format_from_extension: true,
        ..Default::default()
    };
    ufbx::load_memory(bytes, opts).map_err(|e| describe(&e))
}

/// One line saying why ufbx refused the file.
pub(super) fn describe(error: &ufbx::Error) -> String {
    let what: &str = &error.description;
    let what = what.replace(['\n', '\r'], " ");
    let kind = match error.type_ {
        ufbx::ErrorType::TruncatedFile => "truncated file",
        ufbx::ErrorType::EmptyFile => "empty file",
        ufbx::ErrorType::UnrecognizedFileFormat => "not an FBX file",
        ufbx::ErrorType::UnsupportedVersion => "unsupported FBX version",
        ufbx::ErrorType::MemoryLimit | ufbx::ErrorType::AllocationLimit => {
            "the file asks for more memory than the limit"
        }
        ufbx::ErrorType::NodeDepthLimit => "the node hierarchy is too deep",
        ufbx::ErrorType::OutOfMemory => "out of memory",
        _ => "broken FBX file",
    };
    if what.is_empty() || what.eq_ignore_ascii_case(kind) {
        format!("cannot read FBX: {kind}")
    } else {
        format!("cannot read FBX: {kind} ({what})")
    }
}
