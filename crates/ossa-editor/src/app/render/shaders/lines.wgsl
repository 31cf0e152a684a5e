// Line segments as screen-space quads of constant pixel width, one instance per segment.
// The segment is clipped to the near plane first so lines reaching behind the eye stay correct.

struct SegmentIn {
    @location(0) a_pos: vec3<f32>,
    @location(1) a_width: f32,
    @location(2) a_color: vec4<f32>,
    @location(3) b_pos: vec3<f32>,
    @location(4) b_width: f32,
    @location(5) b_color: vec4<f32>,
};

struct LineOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    // Signed distance from the center line in pixels, and the half width in pixels.
    @location(1) across_px: f32,
    @location(2) half_width_px: f32,
};

// Extra pixels beside the line for its smoothed edge (coverage reaches 0 half a pixel out).
const EDGE_PAD_PX: f32 = 0.5;

@vertex
fn vs_line(in: SegmentIn, @builtin(vertex_index) index: u32) -> LineOut {
    var out: LineOut;
    var clip_a = frame.clip_from_world * vec4<f32>(in.a_pos, 1.0);
    var clip_b = frame.clip_from_world * vec4<f32>(in.b_pos, 1.0);
    let near_w = frame.near_w;
    if clip_a.w < near_w && clip_b.w < near_w {
        // Entirely behind the near plane: a degenerate quad outside the depth range.
        out.position = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        return out;
    }
    if clip_a.w < near_w {
        clip_a = mix(clip_a, clip_b, (near_w - clip_a.w) / (clip_b.w - clip_a.w));
    } else if clip_b.w < near_w {
        clip_b = mix(clip_b, clip_a, (near_w - clip_b.w) / (clip_a.w - clip_b.w));
    }

    // (end, side) of the six quad corners: end 0 = a, 1 = b; side −1/+1 across the line.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let corner = corners[index % 6u];
    let at_b = corner.x > 0.5;
    let half_viewport = 0.5 * frame.viewport_px;
    let screen_a = clip_a.xy / clip_a.w * half_viewport;
    let screen_b = clip_b.xy / clip_b.w * half_viewport;
    let delta = screen_b - screen_a;
    let length_px = length(delta);
    var along = vec2<f32>(1.0, 0.0);
    if length_px > 1e-6 {
        along = delta / length_px;
    }
    let across = vec2<f32>(-along.y, along.x);

    let width_px = mix(in.a_width, in.b_width, corner.x) * frame.pixels_per_point;
    let half_width_px = 0.5 * max(width_px, 1.0);
    let extent_px = half_width_px + EDGE_PAD_PX;
    // Butt ends: consecutive segments of a polyline meet without overlapping, so translucent
    // arcs and faded grid lines blend evenly (the gaps outside bends are sub-pixel for arcs).
    let offset_px = across * (corner.y * extent_px);

    var clip = select(clip_a, clip_b, at_b);
    clip = vec4<f32>(clip.xy + offset_px / half_viewport * clip.w, clip.zw);
    out.position = clip;
    let color = mix(in.a_color, in.b_color, corner.x);
    // Lines thinner than a pixel are drawn one pixel wide and proportionally fainter.
    out.color = vec4<f32>(linear_from_srgb(color.rgb), color.a * clamp(width_px, 0.0, 1.0));
    out.across_px = corner.y * extent_px;
    out.half_width_px = half_width_px;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    let coverage = clamp(in.half_width_px + 0.5 - abs(in.across_px), 0.0, 1.0);
    return target_color(vec4<f32>(in.color.rgb, in.color.a * coverage));
}
