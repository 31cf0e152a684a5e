//! Reading glTF accessors ourselves, with every range checked: the element layout (component
//! type, matrix column padding, byte stride), the buffer view and buffer bounds, accessors
//! without a buffer view (zeros), and sparse substitution. The `gltf` crate's readers are not
//! used: they panic on quantized positions (gltf-rs issue #400) and reject accessors without a
//! buffer view.

use gltf::json::Root;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::validation::Checked;

use super::error::ImportError;

/// Accessor values decoded to `f64` (exact for every glTF component type), `components` per
/// element, plus what they were stored as.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Values {
    /// Number of elements.
    pub count: usize,
    /// Components per element (1 for SCALAR … 16 for MAT4).
    pub components: usize,
    /// `count × components` values; normalized integers already mapped to [0, 1] / [−1, 1].
    pub data: Vec<f64>,
    /// The stored component type.
    pub component_type: ComponentType,
    /// Whether integers were normalized.
    pub normalized: bool,
}

impl Values {
    /// Element `i` as a slice of `components` values.
    pub fn element(&self, i: usize) -> &[f64] {
        &self.data[i * self.components..(i + 1) * self.components]
    }
}

/// Upper bound on values decoded from one accessor (guards zero-filled accessors with absurd
/// counts; data in buffer views is bounded by the buffer anyway): 2^24 values, 128 MiB.
const MAX_VALUES: usize = 1 << 24;

/// Upper bound on values decoded from all accessors of one file together: many primitives or
/// samplers naming the same big accessor must not multiply memory without bound (2^26 values,
/// 512 MiB of `f64`, far above any real model's few million).
pub(in crate::gltf) const MAX_TOTAL_VALUES: usize = 1 << 26;

/// Reads accessors of one document against its loaded buffers.
pub(super) struct Reader<'a> {
    root: &'a Root,
    buffers: &'a [Vec<u8>],
    /// Values decoded so far, against [`MAX_TOTAL_VALUES`].
    decoded: std::cell::Cell<usize>,
}

fn size_of(t: ComponentType) -> usize {
    match t {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

/// Name of a component type as the glTF spec writes it.
pub(super) fn type_name(t: ComponentType) -> &'static str {
    match t {
        ComponentType::I8 => "BYTE",
        ComponentType::U8 => "UNSIGNED_BYTE",
        ComponentType::I16 => "SHORT",
        ComponentType::U16 => "UNSIGNED_SHORT",
        ComponentType::U32 => "UNSIGNED_INT",
        ComponentType::F32 => "FLOAT",
    }
}

fn dims(t: Type) -> (usize, usize) {
    match t {
        Type::Scalar => (1, 1),
        Type::Vec2 => (2, 1),
        Type::Vec3 => (3, 1),
        Type::Vec4 => (4, 1),
        Type::Mat2 => (2, 2),
        Type::Mat3 => (3, 3),
        Type::Mat4 => (4, 4),
    }
}

fn decode(bytes: &[u8], t: ComponentType, normalized: bool) -> f64 {
    let v = match t {
        ComponentType::I8 => f64::from(bytes[0] as i8),
        ComponentType::U8 => f64::from(bytes[0]),
        ComponentType::I16 => f64::from(i16::from_le_bytes([bytes[0], bytes[1]])),
        ComponentType::U16 => f64::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        ComponentType::U32 => {
            f64::from(u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
        }
        ComponentType::F32 => {
            return f64::from(f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]));
        }
    };
    if !normalized {
        return v;
    }
    match t {
        ComponentType::I8 => (v / 127.0).max(-1.0),
        ComponentType::U8 => v / 255.0,
        ComponentType::I16 => (v / 32767.0).max(-1.0),
        ComponentType::U16 => v / 65535.0,
        ComponentType::U32 => v / 4_294_967_295.0,
        ComponentType::F32 => v,
    }
}

/// How an accessor's elements are stored: how many, their shape and component type.
#[derive(Clone, Copy, Debug)]
struct Layout {
    /// Number of elements.
    count: usize,
    /// Rows of an element (components of a vector).
    rows: usize,
    /// Columns of an element (1 unless a matrix).
    cols: usize,
    /// The stored component type.
    component_type: ComponentType,
    /// Whether integers are normalized.
    normalized: bool,
}

impl Layout {
    /// The layout `accessor` declares, checked (the message does not name the accessor).
    fn of(accessor: &gltf::json::Accessor) -> Result<Layout, ImportError> {
        let Checked::Valid(component) = accessor.component_type else {
            return Err(ImportError::broken("invalid componentType"));
        };
        let component_type = component.0;
        let Checked::Valid(kind) = accessor.type_ else {
            return Err(ImportError::broken("invalid type"));
        };
        let normalized = accessor.normalized && component_type != ComponentType::F32;
        let count = usize::try_from(accessor.count.0)
            .map_err(|_| ImportError::broken("count is too large"))?;
        let (rows, cols) = dims(kind);
        count
            .checked_mul(rows * cols)
            .filter(|&t| t <= MAX_VALUES)
            .ok_or_else(|| ImportError::broken(format!("count {count} is too large")))?;
        Ok(Layout {
            count,
            rows,
            cols,
            component_type,
            normalized,
        })
    }

    /// Components per element.
    fn components(&self) -> usize {
        self.rows * self.cols
    }

    /// Bytes of one component.
    fn size(&self) -> usize {
        size_of(self.component_type)
    }

    /// Bytes from one matrix column to the next: columns start on 4-byte boundaries (MAT2/MAT3
    /// of bytes or shorts are padded).
    fn column_stride(&self) -> usize {
        if self.cols > 1 {
            (self.rows * self.size()).next_multiple_of(4)
        } else {
            self.rows * self.size()
        }
    }

    /// Bytes of one element, without the padding after its last column.
    fn element_size(&self) -> usize {
        self.column_stride() * (self.cols - 1) + self.rows * self.size()
    }
}

/// The bytes of a buffer view an accessor reads, checked by [`Reader::checked_view`] to hold
/// every element: element `i` starts at `offset + i * stride`.
struct ViewSlice<'a> {
    bytes: &'a [u8],
    offset: usize,
    stride: usize,
}

/// Decodes the elements of `layout` from `view` into `data` (bounds checked beforehand).
fn read_view(view: &ViewSlice, layout: &Layout, data: &mut [f64]) {
    let Layout {
        count, rows, cols, ..
    } = *layout;
    let (size, column_stride, components) =
        (layout.size(), layout.column_stride(), layout.components());
    for i in 0..count {
        let base = view.offset + i * view.stride;
        for c in 0..cols {
            for r in 0..rows {
                let at = base + c * column_stride + r * size;
                data[i * components + c * rows + r] = decode(
                    &view.bytes[at..at + size],
                    layout.component_type,
                    layout.normalized,
                );
            }
        }
    }
}

impl<'a> Reader<'a> {
    /// A reader over `root`'s accessors with the loaded `buffers`.
    pub fn new(root: &'a Root, buffers: &'a [Vec<u8>]) -> Reader<'a> {
        Reader {
            root,
            buffers,
            decoded: std::cell::Cell::new(0),
        }
    }

    /// The bytes of buffer view `view`, checked against its buffer; errors name the view.
    fn view_bytes(&self, view: usize) -> Result<(&'a [u8], Option<usize>), ImportError> {
        let broken = |m: String| ImportError::Broken(format!("bufferView {view}: {m}"));
        let v = self.root.buffer_views.get(view).ok_or_else(|| {
            ImportError::Broken(format!(
                "bufferView {view} does not exist (the file has {})",
                self.root.buffer_views.len()
            ))
        })?;
        if v.extensions
            .as_ref()
            .is_some_and(|e| e.others.contains_key("EXT_meshopt_compression"))
        {
            return Err(ImportError::Unsupported(format!(
                "bufferView {view} is compressed with EXT_meshopt_compression (not supported)"
            )));
        }
        let buffer = v.buffer.value();
        let data = self
            .buffers
            .get(buffer)
            .ok_or_else(|| broken(format!("buffer {buffer} does not exist")))?;
        let offset = v.byte_offset.map_or(0, |o| o.0);
        let length = v.byte_length.0;
        let end = offset
            .checked_add(length)
            .ok_or_else(|| broken("byte range overflows".into()))?;
        if end > data.len() as u64 {
            return Err(broken(format!(
                "bytes {offset}..{end} exceed buffer {buffer} ({} bytes; truncated?)",
                data.len()
            )));
        }
        Ok((
            &data[offset as usize..end as usize],
            v.byte_stride.map(|s| s.0),
        ))
    }

    /// Reads accessor `index` and decodes every value. Errors name the accessor.
    pub fn read(&self, index: usize) -> Result<Values, ImportError> {
        let broken = |m: String| ImportError::Broken(format!("accessor {index}: {m}"));
        let a = self.root.accessors.get(index).ok_or_else(|| {
            ImportError::Broken(format!(
                "accessor {index} does not exist (the file has {})",
                self.root.accessors.len()
            ))
        })?;
        // Broken data is this accessor's fault; unsupported data is its buffer view's.
        let in_accessor = |e: ImportError| match e {
            ImportError::Broken(m) => broken(m),
            u => u,
        };
        let layout = Layout::of(a).map_err(in_accessor)?;
        let values = layout.count * layout.components();
        let total = self.decoded.get().saturating_add(values);
        if total > MAX_TOTAL_VALUES {
            return Err(broken(format!(
                "the file's accessors decode to more than {MAX_TOTAL_VALUES} values (refused)"
            )));
        }
        self.decoded.set(total);
        let offset = usize::try_from(a.byte_offset.map_or(0, |o| o.0))
            .map_err(|_| broken("byteOffset is too large".into()))?;
        let view = match a.buffer_view {
            Some(view) => Some(
                self.checked_view(view.value(), offset, &layout)
                    .map_err(in_accessor)?,
            ),
            None => None,
        };
        let mut data = vec![0.0; values];
        if let Some(view) = view {
            read_view(&view, &layout, &mut data);
        }
        if let Some(sparse) = &a.sparse {
            self.apply_sparse(index, sparse, &layout, &mut data)?;
        }
        Ok(Values {
            count: layout.count,
            components: layout.components(),
            data,
            component_type: layout.component_type,
            normalized: layout.normalized,
        })
    }

    /// The bytes of buffer view `view` from which `layout`'s elements are read at byte `offset`,
    /// checked to hold every element (with overflow-free arithmetic). Errors name the view.
    fn checked_view(
        &self,
        view: usize,
        offset: usize,
        layout: &Layout,
    ) -> Result<ViewSlice<'a>, ImportError> {
        let (bytes, stride) = self.view_bytes(view)?;
        let count = layout.count;
        let element_size = layout.element_size();
        let stride = stride.unwrap_or(layout.column_stride() * layout.cols);
        if stride < element_size {
            return Err(ImportError::Broken(format!(
                "byteStride {stride} is smaller than an element ({element_size} bytes)"
            )));
        }
        if count > 0 {
            let needed = (count - 1)
                .checked_mul(stride)
                .and_then(|b| b.checked_add(element_size))
                .and_then(|b| b.checked_add(offset));
            if needed.is_none_or(|n| n > bytes.len()) {
                return Err(ImportError::Broken(format!(
                    "count {count} needs {} bytes from offset {offset} but bufferView {view} has {} (truncated?)",
                    (count - 1)
                        .saturating_mul(stride)
                        .saturating_add(element_size),
                    bytes.len()
                )));
            }
        }
        Ok(ViewSlice {
            bytes,
            offset,
            stride,
        })
    }

    /// Substitutes the sparse values of accessor `index` into `data` (elements of `layout`).
    fn apply_sparse(
        &self,
        index: usize,
        sparse: &gltf::json::accessor::sparse::Sparse,
        layout: &Layout,
        data: &mut [f64],
    ) -> Result<(), ImportError> {
        let broken = |m: String| ImportError::Broken(format!("accessor {index}: sparse: {m}"));
        let (count, components) = (layout.count, layout.components());
        let n = usize::try_from(sparse.count.0).map_err(|_| broken("count is too large".into()))?;
        let Checked::Valid(index_type) = sparse.indices.component_type else {
            return Err(broken("invalid indices componentType".into()));
        };
        let index_type = index_type.0;
        let index_size = size_of(index_type);
        let (index_bytes, _) = self.view_bytes(sparse.indices.buffer_view.value())?;
        let (value_bytes, _) = self.view_bytes(sparse.values.buffer_view.value())?;
        let index_offset = usize::try_from(sparse.indices.byte_offset.0)
            .map_err(|_| broken("indices byteOffset is too large".into()))?;
        let value_offset = usize::try_from(sparse.values.byte_offset.0)
            .map_err(|_| broken("values byteOffset is too large".into()))?;
        let size = layout.size();
        let fits = |offset: usize, per: usize, bytes: &[u8]| {
            n.checked_mul(per)
                .and_then(|b| b.checked_add(offset))
                .is_some_and(|e| e <= bytes.len())
        };
        if !fits(index_offset, index_size, index_bytes) {
            return Err(broken(format!(
                "{n} indices exceed bufferView {} (truncated?)",
                sparse.indices.buffer_view.value()
            )));
        }
        if !fits(value_offset, components * size, value_bytes) {
            return Err(broken(format!(
                "{n} values exceed bufferView {} (truncated?)",
                sparse.values.buffer_view.value()
            )));
        }
        for k in 0..n {
            let at = index_offset + k * index_size;
            let target = decode(&index_bytes[at..at + index_size], index_type, false) as usize;
            if target >= count {
                return Err(broken(format!(
                    "index {k} is {target}, but the accessor has {count} elements"
                )));
            }
            for c in 0..components {
                let at = value_offset + (k * components + c) * size;
                data[target * components + c] = decode(
                    &value_bytes[at..at + size],
                    layout.component_type,
                    layout.normalized,
                );
            }
        }
        Ok(())
    }

    /// Reads accessor `index` and checks its type is one of `types` and its component type one
    /// of `components` (`what` names the use in errors, e.g. `JOINTS_0`).
    pub fn read_as(
        &self,
        index: usize,
        what: &str,
        types: &[Type],
        components: &[ComponentType],
    ) -> Result<Values, ImportError> {
        let a = self.root.accessors.get(index).ok_or_else(|| {
            ImportError::Broken(format!(
                "{what}: accessor {index} does not exist (the file has {})",
                self.root.accessors.len()
            ))
        })?;
        if let Checked::Valid(t) = a.type_
            && !types.contains(&t)
        {
            return Err(ImportError::Broken(format!(
                "accessor {index}: {what} must be {types:?}, not {t:?}"
            )));
        }
        if let Checked::Valid(c) = a.component_type
            && !components.contains(&c.0)
        {
            let allowed: Vec<&str> = components.iter().map(|&c| type_name(c)).collect();
            return Err(ImportError::Broken(format!(
                "accessor {index}: {what} must have componentType {}, not {}",
                allowed.join(" or "),
                type_name(c.0)
            )));
        }
        self.read(index)
    }
}
