//! The binary buffer being written and the accessors and buffer views that describe it.

use super::json::{Accessor, View};

/// `bufferView.target` of vertex attributes.
pub(super) const ARRAY_BUFFER: u32 = 34962;
/// `bufferView.target` of index lists.
pub(super) const ELEMENT_ARRAY_BUFFER: u32 = 34963;
/// `componentType` FLOAT.
const FLOAT: u32 = 5126;
/// `componentType` UNSIGNED_SHORT.
pub(super) const UNSIGNED_SHORT: u32 = 5123;
/// `componentType` UNSIGNED_INT.
pub(super) const UNSIGNED_INT: u32 = 5125;

/// The buffer and the accessor and view lists being written.
pub(super) struct Writer {
    /// The buffer's bytes.
    pub bin: Vec<u8>,
    /// `bufferViews`.
    pub views: Vec<View>,
    /// `accessors`.
    pub accessors: Vec<Accessor>,
    /// Factor applied to every length.
    pub scale: f32,
}

/// An integer accessor: raw bytes and how to read them.
pub(super) struct Integers<'a> {
    /// The little-endian elements.
    pub bytes: &'a [u8],
    /// `componentType` (e.g. [`UNSIGNED_SHORT`]).
    pub component_type: u32,
    /// Number of elements.
    pub count: usize,
    /// `type` (`"SCALAR"`, `"VEC4"`, …).
    pub ty: &'static str,
    /// `bufferView.target`.
    pub target: u32,
}

impl Writer {
    /// An empty buffer; lengths will be multiplied by `scale`.
    pub fn new(scale: f32) -> Writer {
        Writer {
            bin: Vec::new(),
            views: Vec::new(),
            accessors: Vec::new(),
            scale,
        }
    }

    /// Pads the buffer with zeros to a multiple of four bytes.
    pub fn align(&mut self) {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
    }

    /// Appends `bytes` as a buffer view (4-byte aligned); returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        self.align();
        self.views.push(View {
            buffer: 0,
            byte_offset: self.bin.len(),
            byte_length: bytes.len(),
            target,
        });
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// A float accessor of `components`-wide elements; `bounds` adds min and max.
    pub fn floats(
        &mut self,
        data: &[f32],
        ty: &'static str,
        components: usize,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let view = self.view(bytemuck::cast_slice(data), target);
        let count = data.len() / components;
        let mut a = Accessor {
            buffer_view: view,
            component_type: FLOAT,
            count,
            ty,
            min: None,
            max: None,
        };
        if bounds {
            let mut min = vec![f32::INFINITY; components];
            let mut max = vec![f32::NEG_INFINITY; components];
            for e in data.chunks_exact(components) {
                for (k, &x) in e.iter().enumerate() {
                    min[k] = min[k].min(x);
                    max[k] = max[k].max(x);
                }
            }
            a.min = Some(min.iter().map(|&x| f64::from(x)).collect());
            a.max = Some(max.iter().map(|&x| f64::from(x)).collect());
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// An integer accessor; returns its index.
    pub fn integers(&mut self, data: Integers) -> usize {
        let view = self.view(data.bytes, Some(data.target));
        self.accessors.push(Accessor {
            buffer_view: view,
            component_type: data.component_type,
            count: data.count,
            ty: data.ty,
            min: None,
            max: None,
        });
        self.accessors.len() - 1
    }
}
