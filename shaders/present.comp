// The viewer's display pass: tone-maps the accumulation (or two of them, split at a column for the walter/naive
// comparison) into packed 8-bit pixels that are copied into the swapchain image; draws the light marker. Each
// screen row reads the accumulation row its row map names (app/viewer/display_rows.h): during a first pass, the
// nearest row already rendered, so that no frame shows a row that has not been.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/layouts.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(std430, binding = 0) readonly buffer MeanA { vec4 mean_a[]; };
layout(std430, binding = 1) readonly buffer MeanB { vec4 mean_b[]; };
layout(std430, binding = 2) writeonly buffer Pixels { uint pixels[]; };
layout(std430, binding = 3) readonly buffer RowsA { uint rows_a[]; };  ///< per screen row: the row of A to show
layout(std430, binding = 4) readonly buffer RowsB { uint rows_b[]; };  ///< the same for B

layout(push_constant) uniform Push { GpuPresentPush push; };  // shared/layouts.h

#include "lib/tonemap.glsl"

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= push.size.x || p.y >= push.size.y) return;
    uint i = p.y * push.size.x + p.x;
    vec3 c = p.x < push.size.z ? mean_a[rows_a[p.y] * push.size.x + p.x].xyz : mean_b[rows_b[p.y] * push.size.x + p.x].xyz;
    c = tone_map(c, push.size.w, push.params.x);
    vec3 s = vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b));
    // The split line and the light marker (a ring) are drawn over the image.
    if (push.size.z > 0u && push.size.z < push.size.x && (p.x == push.size.z || p.x + 1u == push.size.z)) s = vec3(1.0);
    if (push.params.y >= 0.0) {
        float d = length(vec2(p) + 0.5 - push.params.yz);
        if (abs(d - push.params.w) < 1.2) s = vec3(1.0, 0.85, 0.2);
    }
    uvec3 b = uvec3(round(clamp(s, 0.0, 1.0) * 255.0));
    pixels[i] = push.format.x == 1u ? (b.b | (b.g << 8) | (b.r << 16) | (255u << 24)) : (b.r | (b.g << 8) | (b.b << 16) | (255u << 24));
}
