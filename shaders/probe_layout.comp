// Layout probe: reads every member of element 1 of each shared struct (shared/layouts.h) as the device lays it out
// and writes the raw words it found, so tests/parity/layout_probe_test.cpp can check std430 offsets and strides
// against the C++ sizeof/offsetof (the host fills word k of every buffer with 0x3f800000 + k, a normal float).
// Generated from layouts.h's member lists: a new member or struct is probed with no edit here.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/layouts.h"

layout(local_size_x = 1) in;

// One buffer per shared struct, at its binding in SNELL_SHARED_STRUCTS; the output after them.
#define PROBE_BUFFER(S, b) layout(std430, binding = b) readonly buffer S##_block { S S##_items[]; };
SNELL_SHARED_STRUCTS(PROBE_BUFFER)
layout(std430, binding = SNELL_SHARED_STRUCT_COUNT) writeonly buffer Out { uint out_words[]; };
layout(push_constant) uniform Push { GpuDispatch push_dispatch; };

uint n = 0u;
// Two words per member, its .x and its .w: together they pin the member's offset and its 16-byte extent.
void probe(vec4 v) {
    out_words[n++] = floatBitsToUint(v.x);
    out_words[n++] = floatBitsToUint(v.w);
}
void probe(uvec4 v) {
    out_words[n++] = v.x;
    out_words[n++] = v.w;
}
#define PROBE_MEMBER(S, type, name) probe(S##_items[1].name);
#define PROBE_STRUCT(S, b) SNELL_MEMBERS_##S(PROBE_MEMBER)

void main() {
    SNELL_SHARED_STRUCTS(PROBE_STRUCT)
    // The push-constant block, filled by the host the same way (word k = 0x3f800000 + k).
    out_words[n++] = push_dispatch.work.x; out_words[n++] = push_dispatch.work.w;
    out_words[n++] = push_dispatch.strata.x; out_words[n++] = push_dispatch.strata.w;
    out_words[n++] = 0xffffffffu;  // end marker: the host checks the member count matches
}
