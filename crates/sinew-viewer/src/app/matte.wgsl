// The viewer's matte material: a colour lit by two fixed directional lights and an ambient
// term, with nothing else: cheap enough for a software renderer (see matte.rs).
#import bevy_pbr::forward_io::VertexOutput

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> color: vec4<f32>;

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    let n = normalize(in.world_normal);
    let key = normalize(vec3<f32>(0.45, 0.8, 0.4));
    let fill = normalize(vec3<f32>(-0.6, 0.35, -0.5));
    let shade = 0.38 + 0.55 * max(dot(n, key), 0.0) + 0.2 * max(dot(n, fill), 0.0);
    return vec4<f32>(color.rgb * min(shade, 1.0), 1.0);
}
