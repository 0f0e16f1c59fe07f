// The solver's per-triangle record and normal cone as the shaders use them, unpacked from the shared GPU layouts
// (GpuSolverTriangle, GpuPnNode): GLSL twin of renderer/solver/boundary_mesh.h (the build stays on the host,
// renderer/gpu/solver_data.cpp).
#ifndef SNELL_SOLVER_BOUNDARY_MESH_GLSL
#define SNELL_SOLVER_BOUNDARY_MESH_GLSL

/// A bounding cone of unit normals: every normal n satisfies angle(n, axis) <= angle.
struct NormalCone {
    vec3 axis;
    float angle;      ///< half-angle in [0, π]; π means "any direction"
    float cos_angle;  ///< cos(angle) and sin(angle), precomputed on the host in f64
    float sin_angle;
};

/// Per-triangle solver record (method.md §7.1).
struct SolverTriangle {
    vec3 p0, p1, p2;
    vec3 n0, n1, n2;   ///< unit outward vertex normals (equal to ng when flat)
    vec3 ng;           ///< unit outward geometric normal
    vec3 center;       ///< bounding sphere (radius widened on the host to cover the f32 rounding of the centre)
    float radius;
    NormalCone cone;
    bool is_flat;      ///< 1-D solver (C++ `flat`, a reserved word in GLSL)
    bool sliver;       ///< skipped (f64 test on the host, so both back ends skip the same triangles)
    uint owns_edge;    ///< bit i: this triangle owns edge i (opposite vertex i), §4.7
    uint owns_vertex;  ///< bit i: this triangle owns vertex i
    uint scene_triangle;
};

SolverTriangle solver_triangle_from_gpu(GpuSolverTriangle g) {
    SolverTriangle t;
    t.p0 = g.p0.xyz, t.p1 = g.p1.xyz, t.p2 = g.p2.xyz;
    t.n0 = g.n0.xyz, t.n1 = g.n1.xyz, t.n2 = g.n2.xyz;
    t.ng = g.ng.xyz;
    t.center = g.center_radius.xyz;
    t.radius = g.center_radius.w;
    t.cone = NormalCone(g.cone.xyz, g.cone.w, g.cone_cs.x, g.cone_cs.y);
    t.is_flat = (g.info.x & SNELL_TRI_FLAT) != 0u;
    t.sliver = (g.info.x & SNELL_TRI_SLIVER) != 0u;
    t.owns_edge = g.info.y;
    t.owns_vertex = g.info.z;
    t.scene_triangle = g.info.w;
    return t;
}

/// The node's bounding sphere and cone (method.md §7.1 layout).
vec3 pn_node_center(GpuPnNode n) { return n.center_cos.xyz; }
float pn_node_radius(GpuPnNode n) { return n.lo_radius.w; }
NormalCone pn_node_cone(GpuPnNode n) { return NormalCone(n.axis_sin.xyz, n.hi_angle.w, n.center_cos.w, n.axis_sin.w); }
bool pn_node_leaf(GpuPnNode n) { return n.link.z != 0u; }

#endif
