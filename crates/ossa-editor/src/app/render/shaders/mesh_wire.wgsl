// A mesh's edges as one-pixel lines over (or instead of) its surface.

// rgb: sRGB wire color; a: how much of it replaces the vertex color (0 = vertex colors).
struct Wire {
    color: vec4<f32>,
};

@group(1) @binding(0) var<uniform> wire: Wire;

struct WireIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct WireOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

@vertex
fn vs_wire(in: WireIn) -> WireOut {
    var out: WireOut;
    out.clip = frame.clip_from_world * vec4<f32>(in.position, 1.0);
    out.color = mix(linear_from_srgb(in.color.rgb), linear_from_srgb(wire.color.rgb), wire.color.a);
    return out;
}

@fragment
fn fs_wire(in: WireOut) -> @location(0) vec4<f32> {
    return target_color(vec4<f32>(in.color, 1.0));
}
