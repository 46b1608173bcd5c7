// The viewer's one shader: lit triangles (terrain with a metre grid, bones and markers) and flat
// lines (debug drawing), all into an offscreen Rgba8Unorm target in display (sRGB) space.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: direction the light travels (normalised); w unused.
    light: vec4<f32>,
    // xyz: camera position; w unused.
    eye: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

fn to_display(linear: vec3<f32>) -> vec3<f32> {
    return pow(clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(1.0 / 2.2));
}

fn shade(color: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let n = normalize(normal);
    let diffuse = max(dot(n, -globals.light.xyz), 0.0);
    let sky = 0.30 + 0.12 * n.y;
    return color * (sky + 0.70 * diffuse);
}

// Terrain: lit, with a line every metre and a fainter one every 25 cm, and fog with distance.
@fragment
fn fs_terrain(in: VertexOut) -> @location(0) vec4<f32> {
    var c = shade(in.color.rgb, in.normal);
    let coarse = abs(fract(in.world.xz + 0.5) - 0.5) / max(fwidth(in.world.xz), vec2<f32>(1e-4));
    let fine = abs(fract(in.world.xz * 4.0 + 0.5) - 0.5) / max(fwidth(in.world.xz * 4.0), vec2<f32>(1e-4));
    let coarse_line = 1.0 - min(min(coarse.x, coarse.y), 1.0);
    let fine_line = 1.0 - min(min(fine.x, fine.y), 1.0);
    c = c * (1.0 - 0.45 * coarse_line) * (1.0 - 0.15 * fine_line);
    let distance = length(in.world - globals.eye.xyz);
    let fog = clamp((distance - 8.0) / 30.0, 0.0, 0.7);
    c = mix(c, vec3<f32>(0.55, 0.62, 0.70), fog);
    return vec4<f32>(to_display(c), 1.0);
}

// Bones, feet and markers: lit, alpha kept (ghosted characters blend).
@fragment
fn fs_lit(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_display(shade(in.color.rgb, in.normal)), in.color.a);
}

// Debug lines where they are visible.
@fragment
fn fs_line(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_display(in.color.rgb), in.color.a);
}

// Debug lines behind geometry: the same lines drawn again without the depth test, faint.
@fragment
fn fs_xray(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_display(in.color.rgb), in.color.a * 0.3);
}
