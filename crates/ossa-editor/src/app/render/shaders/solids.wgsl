// Lit triangles: a headlight plus hemispheric ambient, two-sided.

struct SolidIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct SolidOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_solid(in: SolidIn) -> SolidOut {
    var out: SolidOut;
    out.clip = frame.clip_from_world * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = in.color;
    return out;
}

@fragment
fn fs_solid(in: SolidOut) -> @location(0) vec4<f32> {
    let to_eye = normalize(frame.eye.xyz - in.world * frame.eye.w);
    var normal = to_eye;
    if dot(in.normal, in.normal) > 1e-12 {
        normal = normalize(in.normal);
    }
    // Two-sided: light whichever side faces the viewer.
    if dot(normal, to_eye) < 0.0 {
        normal = -normal;
    }
    let base = linear_from_srgb(in.color.rgb);
    let ambient = mix(frame.ground.rgb, frame.sky.rgb, 0.5 + 0.5 * normal.y);
    let diffuse = max(dot(normal, frame.light.xyz), 0.0) * frame.light.w;
    let halfway = normalize(frame.light.xyz + to_eye);
    let specular = 0.12 * pow(max(dot(normal, halfway), 0.0), 48.0);
    let lit = base * (ambient + vec3<f32>(diffuse)) + vec3<f32>(specular);
    return target_color(vec4<f32>(lit, 1.0));
}
