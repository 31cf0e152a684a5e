// A full-screen vertical gradient drawn first, at the far depth.

struct BackgroundOut {
    @builtin(position) position: vec4<f32>,
    // 0 at the bottom of the viewport, 1 at the top.
    @location(0) height: f32,
};

@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> BackgroundOut {
    // One triangle covering the screen: (0, 0), (2, 0), (0, 2) in uv.
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: BackgroundOut;
    out.position = vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
    out.height = uv.y;
    return out;
}

// Interleaved gradient noise (Jimenez 2014) to hide 8-bit banding in the gradient.
fn gradient_noise(pixel: vec2<f32>) -> f32 {
    return fract(52.9829189 * fract(0.06711056 * pixel.x + 0.00583715 * pixel.y));
}

@fragment
fn fs_background(in: BackgroundOut) -> @location(0) vec4<f32> {
    let t = clamp(in.height, 0.0, 1.0);
    let linear = mix(frame.background_bottom.rgb, frame.background_top.rgb, t * t * (3.0 - 2.0 * t));
    let dithered = srgb_from_linear(linear) + vec3<f32>((gradient_noise(in.position.xy) - 0.5) / 255.0);
    return target_color(vec4<f32>(linear_from_srgb(dithered), 1.0));
}
