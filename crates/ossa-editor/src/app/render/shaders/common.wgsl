// Shared by every viewport shader: the per-frame uniforms and color-space helpers.
// Vertex colors arrive sRGB-encoded; shading happens in linear light.

struct Frame {
    clip_from_world: mat4x4<f32>,
    // xyz: the eye position with w = 1 (perspective), or the unit direction toward the eye with
    // w = 0 (orthographic); `eye.xyz - world * eye.w` points toward the viewer either way.
    eye: vec4<f32>,
    // xyz: unit direction toward the headlight in world space; w: its diffuse strength.
    light: vec4<f32>,
    // Linear ambient light from above and from below (hemispheric ambient).
    sky: vec4<f32>,
    ground: vec4<f32>,
    // Linear background colors at the top and the bottom of the viewport.
    background_top: vec4<f32>,
    background_bottom: vec4<f32>,
    // Viewport size in physical pixels.
    viewport_px: vec2<f32>,
    // Clip-space w of the near plane (0 for orthographic views, which need no clipping).
    near_w: f32,
    pixels_per_point: f32,
    // Bit 0: the target is not sRGB-aware, so the shader encodes sRGB itself.
    flags: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

@group(0) @binding(0) var<uniform> frame: Frame;

const FLAG_ENCODE_SRGB: u32 = 1u;

fn linear_from_srgb(srgb: vec3<f32>) -> vec3<f32> {
    let cutoff = srgb < vec3<f32>(0.04045);
    let lower = srgb / vec3<f32>(12.92);
    let higher = pow((srgb + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

fn srgb_from_linear(linear: vec3<f32>) -> vec3<f32> {
    let clamped = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let cutoff = clamped < vec3<f32>(0.0031308);
    let lower = clamped * vec3<f32>(12.92);
    let higher = vec3<f32>(1.055) * pow(clamped, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(higher, lower, cutoff);
}

// The value to write for a linear color: the hardware encodes sRGB unless the flag says otherwise.
fn target_color(linear: vec4<f32>) -> vec4<f32> {
    if (frame.flags & FLAG_ENCODE_SRGB) != 0u {
        return vec4<f32>(srgb_from_linear(linear.rgb), linear.a);
    }
    return linear;
}
