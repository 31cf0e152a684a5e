//! A GPU buffer rewritten every frame that grows geometrically when its data outgrows it and
//! never shrinks, so steady-state frames allocate nothing.

use eframe::wgpu;

/// Smallest capacity in bytes.
const MIN_CAPACITY: u64 = 64 * 1024;

/// A vertex (or other) buffer whose contents are replaced with `queue.write_buffer`.
pub struct GrowableBuffer {
    /// Debug label.
    label: &'static str,
    /// Usage flags (`COPY_DST` is always added).
    usage: wgpu::BufferUsages,
    /// The current buffer.
    buffer: wgpu::Buffer,
    /// Bytes written by the last [`Self::write`].
    len: u64,
}

impl GrowableBuffer {
    /// An empty buffer with room for `initial_capacity` bytes (at least 64 KiB).
    pub fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        initial_capacity: u64,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = create(device, label, usage, initial_capacity.max(MIN_CAPACITY));
        Self {
            label,
            usage,
            buffer,
            len: 0,
        }
    }

    /// Replaces the contents with whole elements of `bytes` (`element_size` bytes each, a multiple
    /// of 4), growing to the next power of two if needed but never past the device's buffer size
    /// limit: what does not fit is dropped. Returns the number of elements written.
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
        element_size: u64,
    ) -> u64 {
        debug_assert!(
            element_size > 0 && element_size.is_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
            "elements must be 4-byte multiples"
        );
        let element_size = element_size.max(wgpu::COPY_BUFFER_ALIGNMENT);
        let needed = bytes.len() as u64 / element_size * element_size;
        if needed > self.buffer.size() {
            let limit = device.limits().max_buffer_size / element_size * element_size;
            let capacity = needed
                .next_power_of_two()
                .max(MIN_CAPACITY)
                .min(limit.max(MIN_CAPACITY));
            if capacity > self.buffer.size() {
                self.buffer = create(device, self.label, self.usage, capacity);
            }
        }
        let written = needed.min(self.buffer.size() / element_size * element_size);
        if written > 0 {
            queue.write_buffer(&self.buffer, 0, &bytes[..written as usize]);
        }
        self.len = written;
        written / element_size
    }

    /// The bytes written last, as a slice to bind.
    pub fn written(&self) -> wgpu::BufferSlice<'_> {
        self.buffer
            .slice(..self.len.max(wgpu::COPY_BUFFER_ALIGNMENT))
    }

    /// Capacity in bytes.
    pub fn capacity(&self) -> u64 {
        self.buffer.size()
    }
}

/// A buffer of `capacity` bytes.
fn create(
    device: &wgpu::Device,
    label: &'static str,
    usage: wgpu::BufferUsages,
    capacity: u64,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: capacity,
        usage,
        mapped_at_creation: false,
    })
}
