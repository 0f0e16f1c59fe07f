// A trivial compute shader that proves the build path (glslc -> embedded SPIR-V); doubles each element.
#version 460
#include "shared/bridge.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer Data { uint values[]; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < push.count) values[i] = values[i] * 2u + 1u;
}
