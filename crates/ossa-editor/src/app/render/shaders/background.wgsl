// A full-screen vertical gradient drawn first, at the far depth.
// The colors are interpolated by the rasterizer (linear in linear light) and dithered; the
// fragment stage does no transfer-function math, which matters on software rasterizers.

struct BackgroundOut {
    @builtin(position) position: vec4<f32>,
    // The color to write (linear, or sRGB-encoded when the shader must encode).
    @location(0) color: vec3<f32>,
    // One 8-bit step of the output encoding, expressed in the written value's units.
    @location(1) dither_step: vec3<f32>,
};

// d(linear)/d(sRGB) at an encoded value, times one 8-bit step.
fn linear_step_at(encoded: vec3<f32>) -> vec3<f32> {
    let high = (2.4 / 1.055) * pow((encoded + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(1.4));
    let slope = select(high, vec3<f32>(1.0 / 12.92), encoded < vec3<f32>(0.04045));
    return slope / 255.0;
}

@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> BackgroundOut {
    // One triangle covering the screen: (0, 0), (2, 0), (0, 2) in uv, so the attribute at
    // uv.y = 2 is extrapolated and the rasterizer's interpolation is exact at every pixel.
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: BackgroundOut;
    out.position = vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
    let bottom = frame.background_bottom.rgb;
    let top = frame.background_top.rgb;
    if (frame.flags & FLAG_ENCODE_SRGB) != 0u {
        let bottom_encoded = srgb_from_linear(bottom);
        out.color = mix(bottom_encoded, srgb_from_linear(top), uv.y);
        out.dither_step = vec3<f32>(1.0 / 255.0);
    } else {
        out.color = mix(bottom, top, uv.y);
        let step_bottom = linear_step_at(srgb_from_linear(bottom));
        out.dither_step = mix(step_bottom, linear_step_at(srgb_from_linear(top)), uv.y);
    }
    return out;
}

// Interleaved gradient noise (Jimenez 2014) in 0..1.
fn gradient_noise(pixel: vec2<f32>) -> f32 {
    return fract(52.9829189 * fract(0.06711056 * pixel.x + 0.00583715 * pixel.y));
}

@fragment
fn fs_background(in: BackgroundOut) -> @location(0) vec4<f32> {
    let noise = 0.95 * (gradient_noise(in.position.xy) - 0.5);
    return vec4<f32>(in.color + noise * in.dither_step, 1.0);
}
