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
    pub fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, initial_capacity: u64) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = create(device, label, usage, initial_capacity.max(MIN_CAPACITY));
        Self { label, usage, buffer, len: 0 }
    }

    /// Replaces the contents with `bytes` (a multiple of 4 long), growing to the next power of two
    /// if needed. Returns true when the buffer was reallocated.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> bool {
        let needed = bytes.len() as u64;
        debug_assert_eq!(needed % wgpu::COPY_BUFFER_ALIGNMENT, 0, "writes must be 4-byte multiples");
        let grown = needed > self.buffer.size();
        if grown {
            let capacity = needed.next_power_of_two().max(MIN_CAPACITY);
            self.buffer = create(device, self.label, self.usage, capacity);
        }
        let aligned = needed - needed % wgpu::COPY_BUFFER_ALIGNMENT;
        if aligned > 0 {
            queue.write_buffer(&self.buffer, 0, &bytes[..aligned as usize]);
        }
        self.len = aligned;
        grown
    }

    /// The bytes written last, as a slice to bind.
    pub fn written(&self) -> wgpu::BufferSlice<'_> {
        self.buffer.slice(..self.len.max(wgpu::COPY_BUFFER_ALIGNMENT))
    }

    /// Capacity in bytes.
    pub fn capacity(&self) -> u64 {
        self.buffer.size()
    }
}

/// A buffer of `capacity` bytes.
fn create(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, capacity: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size: capacity, usage, mapped_at_creation: false })
}
