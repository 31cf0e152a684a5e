//! Helpers for tests that need a GPU: one place decides whether to skip or fail without one.

use std::future::Future;
use std::pin::pin;
use std::sync::Arc;
use std::task::{Context, Poll, Wake, Waker};
use std::time::Duration;

use eframe::egui_wgpu;
use eframe::wgpu;
use glam::{Vec3, Vec4Swizzles};

use super::uniforms::{FLAG_ENCODE_SRGB, FrameUniforms, linear_from_srgb, srgb_from_linear};
use super::vertex::Rgba;

/// Environment variable that turns a missing adapter from a skip into a failure.
pub const REQUIRE_GPU_ENV: &str = "OSSA_REQUIRE_GPU";

/// Why a GPU helper failed.
#[derive(Debug, thiserror::Error)]
pub enum GpuTestError {
    /// No adapter or device could be made.
    #[error("{0}")]
    Setup(#[from] egui_wgpu::WgpuError),
    /// Waiting for the GPU failed.
    #[error("poll: {0}")]
    Poll(#[from] wgpu::PollError),
    /// The read-back buffer's mapping did not answer in time.
    #[error("map: {0}")]
    MapTimeout(#[from] std::sync::mpsc::RecvTimeoutError),
    /// The read-back buffer could not be mapped.
    #[error("map: {0}")]
    Map(#[from] wgpu::BufferAsyncError),
    /// The mapped range could not be read.
    #[error("mapped range: {0}")]
    MappedRange(#[from] wgpu::MapRangeError),
}

/// How long a test waits for the GPU before giving up.
const WAIT_TIMEOUT: Duration = Duration::from_secs(30);

/// A fresh egui render state on a software adapter if there is one (lavapipe), else any adapter.
///
/// Returns `None` after printing "skipped: no wgpu adapter" when no adapter exists, unless
/// `OSSA_REQUIRE_GPU=1`, in which case it panics so the test fails. The state is unused, so it
/// can be handed to `egui_kittest::wgpu::WgpuTestRenderer::from_render_state`.
pub fn test_gpu() -> Option<egui_wgpu::RenderState> {
    match create_render_state() {
        Ok(state) => Some(state),
        Err(error) => {
            if std::env::var(REQUIRE_GPU_ENV).is_ok_and(|value| value == "1") {
                panic!("{REQUIRE_GPU_ENV}=1 but no wgpu adapter is usable: {error}");
            }
            println!("skipped: no wgpu adapter ({error})");
            None
        }
    }
}

/// The render state, or why it could not be made.
fn create_render_state() -> Result<egui_wgpu::RenderState, GpuTestError> {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup
        .instance_descriptor
        .backends
        .remove(wgpu::Backends::BROWSER_WEBGPU);
    setup.native_adapter_selector = Some(Arc::new(|adapters, _surface| {
        let rank = |adapter: &wgpu::Adapter| {
            let info = adapter.get_info();
            let device_rank = match info.device_type {
                wgpu::DeviceType::Cpu => 0,
                wgpu::DeviceType::DiscreteGpu => 1,
                _ => 2,
            };
            let backend_rank = match info.backend {
                wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
                wgpu::Backend::Gl => 1,
                _ => 2,
            };
            (device_rank, backend_rank)
        };
        adapters
            .iter()
            .filter(|adapter| adapter.get_info().backend != wgpu::Backend::Noop)
            .min_by_key(|adapter| rank(adapter))
            .cloned()
            .ok_or_else(|| "no adapter found".to_owned())
    }));
    let setup = egui_wgpu::WgpuSetup::CreateNew(setup);
    let instance = block_on(setup.new_instance());
    let config = egui_wgpu::WgpuConfiguration {
        wgpu_setup: setup,
        ..Default::default()
    };
    block_on(egui_wgpu::RenderState::create(
        &config,
        &instance,
        None,
        egui_wgpu::RendererOptions::PREDICTABLE,
    ))
    .map_err(GpuTestError::from)
}

/// Copies a whole `Rgba8Unorm`-sized (4 bytes per texel) texture into tightly packed rows.
pub fn read_texture_rgba8(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<[u8; 4]>, GpuTestError> {
    let (width, height) = (texture.width(), texture.height());
    let unpadded = width * 4;
    let padded =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("ossa read-back"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("ossa read-back"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: None,
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    let submission = queue.submit(std::iter::once(encoder.finish()));
    let (sender, receiver) = std::sync::mpsc::channel();
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| drop(sender.send(result)));
    device.poll(wgpu::PollType::Wait {
        submission_index: Some(submission),
        timeout: Some(WAIT_TIMEOUT),
    })?;
    receiver.recv_timeout(WAIT_TIMEOUT)??;
    let mapped = buffer.slice(..).get_mapped_range()?;
    let pixels = mapped
        .chunks_exact(padded as usize)
        .flat_map(|row| {
            row[..unpadded as usize]
                .chunks_exact(4)
                .map(|texel| [texel[0], texel[1], texel[2], texel[3]])
        })
        .collect();
    Ok(pixels)
}

/// Waits for the device to finish all submitted work.
pub fn wait_idle(device: &wgpu::Device) -> Result<(), GpuTestError> {
    device.poll(wgpu::PollType::Wait {
        submission_index: None,
        timeout: Some(WAIT_TIMEOUT),
    })?;
    Ok(())
}

/// What `fs_solid` (shaders/solids.wgsl) writes for a surface point: a CPU reference for tests.
pub fn expected_solid_rgba(
    uniforms: &FrameUniforms,
    world: Vec3,
    normal: Vec3,
    color: Rgba,
) -> [u8; 4] {
    let eye = glam::Vec4::from(uniforms.eye);
    let to_eye = (eye.xyz() - world * eye.w).normalize();
    let mut normal = normal.normalize();
    if normal.dot(to_eye) < 0.0 {
        normal = -normal;
    }
    let light = glam::Vec4::from(uniforms.light);
    let sky = Vec3::from_slice(&uniforms.sky);
    let ground = Vec3::from_slice(&uniforms.ground);
    let ambient = ground.lerp(sky, 0.5 + 0.5 * normal.y);
    let diffuse = normal.dot(light.xyz()).max(0.0) * light.w;
    let halfway = (light.xyz() + to_eye).normalize();
    let specular = 0.12 * normal.dot(halfway).max(0.0).powf(48.0);
    let base = Vec3::new(
        linear_from_srgb(color[0]),
        linear_from_srgb(color[1]),
        linear_from_srgb(color[2]),
    );
    let lit = base * (ambient + Vec3::splat(diffuse)) + Vec3::splat(specular);
    let byte = |linear: f32| (srgb_from_linear(linear) * 255.0).round() as u8;
    [byte(lit.x), byte(lit.y), byte(lit.z), 255]
}

/// What `fs_background` writes on pixel row `row` of `height` (before its ±½-level dither).
pub fn expected_background_rgba(uniforms: &FrameUniforms, row: u32, height: u32) -> [u8; 4] {
    let t = (1.0 - (row as f32 + 0.5) / height.max(1) as f32).clamp(0.0, 1.0);
    let bottom = Vec3::from_slice(&uniforms.background_bottom);
    let top = Vec3::from_slice(&uniforms.background_top);
    let encode = |linear: Vec3| linear.to_array().map(srgb_from_linear);
    let encoded = if uniforms.flags & FLAG_ENCODE_SRGB != 0 {
        // The gradient runs in sRGB space when the shader encodes.
        Vec3::from(encode(bottom))
            .lerp(Vec3::from(encode(top)), t)
            .to_array()
    } else {
        encode(bottom.lerp(top, t))
    };
    let [r, g, b] = encoded.map(|channel| (channel * 255.0).round() as u8);
    [r, g, b, 255]
}

/// Runs a future to completion on this thread (wgpu's native futures resolve promptly).
fn block_on<F: Future>(future: F) -> F::Output {
    /// Wakes the blocked thread.
    struct ThreadWaker(std::thread::Thread);
    impl Wake for ThreadWaker {
        fn wake(self: Arc<Self>) {
            self.0.unpark();
        }
    }
    let waker = Waker::from(Arc::new(ThreadWaker(std::thread::current())));
    let mut context = Context::from_waker(&waker);
    let mut future = pin!(future);
    loop {
        match future.as_mut().poll(&mut context) {
            Poll::Ready(output) => return output,
            Poll::Pending => std::thread::park(),
        }
    }
}
