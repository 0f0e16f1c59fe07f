// The host/device data layouts of the Vulkan renderer, included by C++ (renderer/gpu) and GLSL (shaders/*.comp).
// Every struct is made of 16-byte vec4/uvec4 members only, so std430 and C++ agree without padding rules;
// renderer/gpu/gpu_layouts.cpp static_asserts sizes and offsets and tests/parity probes them on the device.
// Units: scene units (metres) and radians; directions unit length; normals outward (core/optics.h conventions).
#ifndef SNELL_SHARED_LAYOUTS_H
#define SNELL_SHARED_LAYOUTS_H

#include "shared/bridge.h"

SNELL_LAYOUT_BEGIN

/// Each struct below is its member list, written once: SNELL_MEMBERS_<Name>(M) applies M(struct, type, member) to
/// every member in order, and SNELL_STRUCT declares the struct from it. The same lists generate the C++ size and
/// offset checks (renderer/gpu/gpu_layouts.cpp), the device probe (shaders/probe_layout.comp) and its host side
/// (tests/parity/layout_probe_test.cpp), so a member added here reaches all four with no other edit. Members are
/// 16-byte vec4/uvec4 only (checked); each comment says what its components hold.
#define SNELL_DECLARE_MEMBER(S, type, name) type name;
#define SNELL_STRUCT(S)                         \
    struct S {                                  \
        SNELL_MEMBERS_##S(SNELL_DECLARE_MEMBER) \
    };
/// Every shared struct with its binding in the device probe (shaders/probe_layout.comp): X(struct, binding).
// clang-format off
#define SNELL_SHARED_STRUCTS(X)                                                                         \
    X(GpuBvhNode, 0) X(GpuTriangle, 1) X(GpuTriangleNormals, 2) X(GpuPnNode, 3) X(GpuSolverTriangle, 4) \
    X(GpuMedium, 5) X(GpuMaterial, 6) X(GpuLight, 7) X(GpuFrame, 8) X(GpuDispatch, 9)      \
    X(GpuPresentPush, 10)
// clang-format on
SNELL_CONST(uint, SNELL_SHARED_STRUCT_COUNT, 11u)

/// Scene BVH node over every triangle (eye rays and visibility), depth-first. 48 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuBvhNode(M)                                                                          \
    M(GpuBvhNode, vec4, lo)    /* xyz: box minimum */                                                        \
    M(GpuBvhNode, vec4, hi)    /* xyz: box maximum */                                                        \
    M(GpuBvhNode, uvec4, link) /* inner: x = left child, y = right child, z = 0; leaf: x = first */          \
                               /* triangle, y = count, z = 1 */
// clang-format on
SNELL_STRUCT(GpuBvhNode)

/// A scene triangle for ray intersection. 64 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuTriangle(M)                                                                         \
    M(GpuTriangle, vec4, p0)    /* xyz: vertex 0 */                                                          \
    M(GpuTriangle, vec4, e1)    /* xyz: p1 − p0 */                                                           \
    M(GpuTriangle, vec4, e2)    /* xyz: p2 − p0 */                                                           \
    M(GpuTriangle, uvec4, info) /* x: material index, y: medium (boundary) index or SNELL_NO_MEDIUM, z: */   \
                                /* SNELL_SURFACE_* (0 opaque, 1 boundary, 2 thin pane), w: scene index */
// clang-format on
SNELL_STRUCT(GpuTriangle)

/// Unit outward vertex normals of a scene triangle (shading). 48 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuTriangleNormals(M)                                                                  \
    M(GpuTriangleNormals, vec4, n0) /* xyz: normal at p0 */                                                  \
    M(GpuTriangleNormals, vec4, n1)                                                                          \
    M(GpuTriangleNormals, vec4, n2)
// clang-format on
SNELL_STRUCT(GpuTriangleNormals)

/// Position–normal tree node of one boundary (method.md §7.1, 80 bytes).
// clang-format off
#define SNELL_MEMBERS_GpuPnNode(M)                                                                           \
    M(GpuPnNode, vec4, lo_radius)  /* xyz: AABB minimum, w: bounding-sphere radius */                        \
    M(GpuPnNode, vec4, hi_angle)   /* xyz: AABB maximum, w: normal-cone half-angle φ (π = any direction) */  \
    M(GpuPnNode, vec4, center_cos) /* xyz: sphere centre (AABB centre), w: cos φ */                          \
    M(GpuPnNode, vec4, axis_sin)   /* xyz: cone axis, w: sin φ */                                            \
    M(GpuPnNode, uvec4, link)      /* inner: x = left, y = right, z = 0; leaf: x = first solver triangle, */ \
                                   /* y = count, z = 1 */
// clang-format on
SNELL_STRUCT(GpuPnNode)

/// A boundary triangle prepared for the solver (method.md §7.1). 192 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuSolverTriangle(M)                                                                   \
    M(GpuSolverTriangle, vec4, p0)            /* xyz: vertices (exactly the scene's f32 positions) */        \
    M(GpuSolverTriangle, vec4, p1)                                                                           \
    M(GpuSolverTriangle, vec4, p2)                                                                           \
    M(GpuSolverTriangle, vec4, n0)            /* unit outward vertex normals (equal to ng when flat) */      \
    M(GpuSolverTriangle, vec4, n1)                                                                           \
    M(GpuSolverTriangle, vec4, n2)                                                                           \
    M(GpuSolverTriangle, vec4, ng)            /* unit outward geometric normal */                            \
    M(GpuSolverTriangle, vec4, center_radius) /* bounding sphere (radius widened to cover the f32 */         \
                                              /* rounding of the centre) */                                  \
    M(GpuSolverTriangle, vec4, cone)          /* xyz: normal-cone axis, w: half-angle */                     \
    M(GpuSolverTriangle, uvec4, info)         /* x: flags (1 flat, 2 sliver), y: edge ownership bits, z: */  \
                                              /* vertex ownership bits, w: scene triangle */                 \
    M(GpuSolverTriangle, vec4, cone_cs)       /* x: cos of the cone half-angle, y: its sin (trig-free */     \
                                              /* culling, f64 on the host), zw: unused */                    \
    M(GpuSolverTriangle, uvec4, neighbor)     /* xyz: the solver triangle (global index) across edge i, */   \
                                              /* opposite vertex i, when it is the only one there and has */ \
                                              /* shading normals too (root following crosses into it), */    \
                                              /* else SNELL_NO_TRIANGLE; w: unused */
// clang-format on
SNELL_STRUCT(GpuSolverTriangle)

/// A medium and where its boundary's data lives. 80 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuMedium(M)                                                                           \
    M(GpuMedium, vec4, sigma_s_g)   /* xyz: σ_s (1/unit), w: Henyey–Greenstein g */                          \
    M(GpuMedium, vec4, sigma_a_eta) /* xyz: σ_a (1/unit), w: η = int_ior / ext_ior */                        \
    M(GpuMedium, vec4, bound)       /* xyz: bounding-sphere centre of the boundary, w: radius */             \
    M(GpuMedium, uvec4, range)      /* x: first PN node (root), y: first solver triangle, z: triangle */     \
                                    /* count, w: flags (1 inner visibility, 2 index matched (f32 ε_η), 4 */  \
                                    /* has shading, 8 has flat triangles) */                                 \
    M(GpuMedium, vec4, scale)       /* x: boundary scale S (bounding-box diagonal), y: ε_len = 1e-5·S of */  \
                                    /* the f32 solver, z: PN node count, w: unused */
// clang-format on
SNELL_STRUCT(GpuMedium)

/// A material: opaque Lambertian, medium boundary or thin pane. 32 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuMaterial(M)                                                                         \
    M(GpuMaterial, vec4, albedo_kind) /* xyz: albedo (opaque, a pane's diffuse base), w: SNELL_SURFACE_* */  \
                                      /* as a float */                                                       \
    M(GpuMaterial, vec4, pane)        /* thin pane: x transmissionFactor t, y ior (air outside is 1); zw */  \
                                      /* unused */
// clang-format on
SNELL_STRUCT(GpuMaterial)

/// A point light, a uniform sphere light, a directional light or a spot light. 64 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuLight(M)                                                                            \
    M(GpuLight, vec4, position_radius) /* point, spot: xyz centre, w radius (0 = point, always 0 for */      \
                                       /* spots); directional: xyz the unit ω_L towards the light (minus */  \
                                       /* its direction of travel), w 0 */                                   \
    M(GpuLight, vec4, intensity)       /* xyz: radiant intensity I (W/sr), or a directional light's */       \
                                       /* irradiance E (W/m²); w: 0 */                                       \
    M(GpuLight, vec4, direction_kind)  /* xyz: spot, directional: unit world direction of travel; w: */      \
                                       /* SNELL_LIGHT_* as a float */                                        \
    M(GpuLight, vec4, spot_cone)       /* spot: x, y the glTF falloff's scale and offset, clamp(cos θ·x + */ \
                                       /* y, 0, 1)²; z, w the cosine and sine of θ_outer + */                \
                                       /* SNELL_SPOT_CULL_SLACK (the spot-cone cull's limit) */
// clang-format on
SNELL_STRUCT(GpuLight)

/// Per-render constants. 112 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuFrame(M)                                                                            \
    M(GpuFrame, vec4, camera_position) /* xyz, w: znear */                                                   \
    M(GpuFrame, vec4, camera_forward)  /* xyz, w: tan(yfov/2) */                                             \
    M(GpuFrame, vec4, camera_right)    /* xyz, w: image aspect W/H */                                        \
    M(GpuFrame, vec4, camera_up)       /* xyz, w: unused */                                                  \
    M(GpuFrame, uvec4, size)           /* x: width, y: height, z: light count, w: medium count */            \
    M(GpuFrame, uvec4, params)         /* x: seed, y: max specular depth, z: volume samples per eye */       \
                                       /* sample, w: triangle count */                                       \
    M(GpuFrame, vec4, options)         /* x: d_eff_min (SolverOptions), y: 1 = cull by spot cones */         \
                                       /* (SolverOptions::cull_spot), z: ray epsilon (scene units: 1e-5 */   \
                                       /* of the scene size, the CPU's), w: unused */
// clang-format on
SNELL_STRUCT(GpuFrame)

/// Per-dispatch constants (push constants). 32 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuDispatch(M)                                                                         \
    M(GpuDispatch, uvec4, work)   /* x: sample index, y: first pixel, z: pixel count, w: flags: bit 0 */     \
                                  /* resets the pixel's accumulator; bits 8–15 the segment slots M, bits */  \
                                  /* 16–23 this dispatch's slot j: with M > 1 only the eye sample's */       \
                                  /* medium segments with index ≡ j mod M are integrated */                  \
                                  /* (lib/transport.glsl) */                                                 \
    M(GpuDispatch, uvec4, strata) /* x: first volume stratum, y: strata in this dispatch, z: 1 = last */     \
                                  /* chunk of this sample, w: row stride S of the pass order, coprime to */  \
                                  /* the height H: pass position j is the pixel ((j / W)·S mod H)·W + j */   \
                                  /* mod W, so that any range of positions samples rows all over the */      \
                                  /* image */
// clang-format on
SNELL_STRUCT(GpuDispatch)

/// The viewer's present pass (shaders/present.comp, app/viewer/presenter.cpp): push constants. 48 bytes.
// clang-format off
#define SNELL_MEMBERS_GpuPresentPush(M)                                                                      \
    M(GpuPresentPush, uvec4, size)  /* x, y: image size; z: split column (pixels left of it show A, */       \
                                    /* the rest B); w: tone mapper SNELL_TONEMAP_* */                        \
    M(GpuPresentPush, vec4, params) /* x: exposure in stops; yz: light marker pixel position */              \
                                    /* (negative: none); w: marker radius */                                 \
    M(GpuPresentPush, uvec4, format) /* x: 1 = BGRA swapchain order, 0 = RGBA */
// clang-format on
SNELL_STRUCT(GpuPresentPush)
/// The present pass's storage buffers, bindings 0..4: mean A, mean B, packed pixels, row map A, row map B.
SNELL_CONST(uint, SNELL_PRESENT_BINDINGS, 5u)
/// GpuPresentPush::size.w: the tone mapper, snell::ToneMapper's values (gpu_layouts.cpp checks).
SNELL_CONST(uint, SNELL_TONEMAP_PBR_NEUTRAL, 0u)
SNELL_CONST(uint, SNELL_TONEMAP_ACES, 1u)
SNELL_CONST(uint, SNELL_TONEMAP_LINEAR, 2u)

/// GpuDispatch::work.w, written by renderer/gpu/gpu_renderer.cpp and read by render.comp and lib/transport.glsl.
SNELL_CONST(uint, SNELL_DISPATCH_RESET, 1u)        ///< bit 0: reset the pixel's accumulator
SNELL_CONST(uint, SNELL_DISPATCH_SLOTS_SHIFT, 8u)  ///< bits 8–15: the root slots M (0 or 1: no split)
SNELL_CONST(uint, SNELL_DISPATCH_SLOT_SHIFT, 16u)  ///< bits 16–23: this dispatch's slot j
SNELL_CONST(uint, SNELL_DISPATCH_SLOT_MASK, 0xffu)

SNELL_CONST(uint, SNELL_NO_MEDIUM, 0xffffffffu)
SNELL_CONST(uint, SNELL_NO_TRIANGLE, 0xffffffffu)
SNELL_CONST(uint, SNELL_TRI_FLAT, 1u)
SNELL_CONST(uint, SNELL_TRI_SLIVER, 2u)
// GpuTriangle::info.z and GpuMaterial::albedo_kind.w: what the surface is.
SNELL_CONST(uint, SNELL_SURFACE_OPAQUE, 0u)
SNELL_CONST(uint, SNELL_SURFACE_BOUNDARY, 1u)
SNELL_CONST(uint, SNELL_SURFACE_PANE, 2u)
/// Connections one receiver's query keeps, on both back ends (renderer/solver/connect.h k_max_connections, the
/// GLSL solver's g_roots[] and g_connections[]); more are counted (SolverStats::root_overflows,
/// SNELL_COUNTER_ROOT_OVERFLOW). Under a sun the bumpy sphere's bumps focus the beam onto up to 12 roots per receiver
/// (tests/parity/connect_parity_test.cpp); 8, the Vulkan list's size until issue 14, lost the roots past it.
SNELL_CONST(uint, SNELL_MAX_CONNECTIONS, 16u)
/// The heuristic oracle's tuned constants (method.md §5.2), one value for both solvers: the depth cap D_H (the spec's
/// 4 tuned to 3: recall 100% on every test set, half the work) and κ_H (the spec's 0.5 tuned to 0.25 against the
/// guaranteed oracle), the defaults of solver::SolverOptions and compiled into the GLSL solver (its stack is sized
/// 3·D_H + 1, so Vulkan refuses other values: settings_problem); and the fold margin of the at-most-one-root
/// verdict (a sub-triangle whose Jacobian keeps its sign by this margin holds at most one root). Macros, not
/// SNELL_CONST: GLSL needs D_H in #if, and each side reads κ_H and the margin in its own precision.
#define SNELL_HEURISTIC_DEPTH 3
#define SNELL_HEURISTIC_KAPPA 0.25
#define SNELL_FOLD_MARGIN 0.1
/// The spot-cone cull's slack (radians, added to the outer cone's half-angle θ_outer; renderer/solver/cull.h
/// cull_spot_cone and lib/solver/cull.glsl): a node or triangle is culled only when every root it can hold is this far
/// outside the cone, where cos θ ≤ cos(θ_outer + 1e-3) lies ≥ 1e-3·sin θ_outer + 5e-7 below cos θ_outer — beyond the
/// f32 rounding of the falloff's argument (~3e-7: the dot of two rounded unit vectors and the f32 scale and offset)
/// for any θ_outer, so a culled root's falloff is exactly 0 on both back ends. It costs 0.06° of the cone.
SNELL_CONST(float, SNELL_SPOT_CULL_SLACK, 1e-3f)
/// The most thin panes one visibility ray passes; a ray that meets more is blocked (the CPU's k_max_pane_crossings).
SNELL_CONST(uint, SNELL_MAX_PANE_CROSSINGS, 8u)
SNELL_CONST(uint, SNELL_MEDIUM_INNER_VISIBILITY, 1u)
SNELL_CONST(uint, SNELL_MEDIUM_INDEX_MATCHED, 2u)
SNELL_CONST(uint, SNELL_MEDIUM_HAS_SHADING, 4u)
SNELL_CONST(uint, SNELL_MEDIUM_HAS_FLAT, 8u)
// GpuLight::direction_kind.w (the values of snell::LightType).
SNELL_CONST(uint, SNELL_LIGHT_POINT, 0u)
SNELL_CONST(uint, SNELL_LIGHT_DIRECTIONAL, 1u)
SNELL_CONST(uint, SNELL_LIGHT_SPOT, 2u)

/// Debug counters (uint array at binding SNELL_BINDING_COUNTERS), indices:
SNELL_CONST(uint, SNELL_COUNTER_MAX_LOOP, 0u)  ///< atomicMax of loop iterations of any invocation
SNELL_CONST(uint, SNELL_COUNTER_RECEIVERS, 1u)
SNELL_CONST(uint, SNELL_COUNTER_NODES, 2u)
SNELL_CONST(uint, SNELL_COUNTER_TRIANGLES, 3u)
SNELL_CONST(uint, SNELL_COUNTER_ROOTS, 4u)
SNELL_CONST(uint, SNELL_COUNTER_NEWTON, 5u)
SNELL_CONST(uint, SNELL_COUNTER_STACK_OVERFLOW, 6u)
SNELL_CONST(uint, SNELL_COUNTER_ROOT_OVERFLOW, 7u)
SNELL_CONST(uint, SNELL_COUNTER_CLAMPED, 8u)
SNELL_CONST(uint, SNELL_COUNTER_LEAKS, 9u)
SNELL_CONST(uint, SNELL_COUNTER_VISIBLE, 10u)
SNELL_CONST(uint, SNELL_COUNTER_BUDGET_HITS, 11u)  ///< invocations that stopped because their loop budget ran out
SNELL_CONST(uint, SNELL_COUNTER_TRUNCATED, 12u)  ///< invocations whose end probe loop did not finish: lavapipe cut them
SNELL_CONST(uint, SNELL_COUNTER_PIECES, 13u)     ///< integrate: half pieces traced
SNELL_CONST(uint, SNELL_COUNTER_PIECE_NODES, 14u)     ///< integrate: nodes accepted on them
SNELL_CONST(uint, SNELL_COUNTER_PIECE_CUT, 15u)       ///< integrate: half pieces cut by the node cap or the loop budget
SNELL_CONST(uint, SNELL_COUNTER_GHOSTS, 16u)          ///< f32 roots the f64 confirmation rejected (render_f64 only)
SNELL_CONST(uint, SNELL_COUNTER_MAX_GROUP_LOOP, 17u)  ///< atomicMax of a SIMD group's loop count (lavapipe)
SNELL_CONST(uint, SNELL_COUNTER_LOOP_UNDERCOUNT, 18u)  ///< audit: most a group's driver count exceeded its own
SNELL_CONST(uint, SNELL_COUNTER_COUNT, 19u)

/// Binding numbers of the render pipeline (set 0).
SNELL_CONST(uint, SNELL_BINDING_FRAME, 0u)
SNELL_CONST(uint, SNELL_BINDING_BVH, 1u)
SNELL_CONST(uint, SNELL_BINDING_TRIANGLES, 2u)
SNELL_CONST(uint, SNELL_BINDING_NORMALS, 3u)
SNELL_CONST(uint, SNELL_BINDING_MATERIALS, 4u)
SNELL_CONST(uint, SNELL_BINDING_MEDIA, 5u)
SNELL_CONST(uint, SNELL_BINDING_LIGHTS, 6u)
SNELL_CONST(uint, SNELL_BINDING_PN_NODES, 7u)
SNELL_CONST(uint, SNELL_BINDING_SOLVER_TRIANGLES, 8u)
SNELL_CONST(uint, SNELL_BINDING_ACCUM_MEAN, 9u)
SNELL_CONST(uint, SNELL_BINDING_ACCUM_M2, 10u)
SNELL_CONST(uint, SNELL_BINDING_PARTIAL, 11u)
SNELL_CONST(uint, SNELL_BINDING_COUNTERS, 12u)
SNELL_CONST(uint, SNELL_BINDING_COUNT, 13u)

/// Specialization constant ids: features absent from the scene are compiled out of the pipeline.
SNELL_CONST(uint, SNELL_SPEC_METHOD, 0u)            ///< SNELL_METHOD_* below
SNELL_CONST(uint, SNELL_SPEC_SHADING, 1u)           ///< shading-normal boundary triangles (2-D solver)
SNELL_CONST(uint, SNELL_SPEC_FLAT, 2u)              ///< flat boundary triangles (1-D solver)
SNELL_CONST(uint, SNELL_SPEC_INNER_VISIBILITY, 3u)  ///< V→P visibility (non-convex boundary or occluders)
SNELL_CONST(uint, SNELL_SPEC_SPHERE_LIGHTS, 4u)
SNELL_CONST(uint, SNELL_SPEC_OPAQUE_OUTSIDE, 5u)
SNELL_CONST(uint, SNELL_SPEC_OPAQUE_INSIDE, 6u)
SNELL_CONST(uint, SNELL_SPEC_INDEX_MATCHED, 7u)
SNELL_CONST(uint, SNELL_SPEC_SAMPLER, 8u)             ///< 0 independent, 1 sobol (core/rng.h Sampler)
SNELL_CONST(uint, SNELL_SPEC_SPLIT_DEPTH, 9u)         ///< boundary events that follow both Fresnel branches
SNELL_CONST(uint, SNELL_MAX_SPLIT_DEPTH, 3u)          ///< the Vulkan eye chain's pending-branch stack holds 3
SNELL_CONST(uint, SNELL_SPEC_VOLUME_ESTIMATOR, 10u)   ///< walter inside media: SNELL_VOLUME_* below
SNELL_CONST(uint, SNELL_SPEC_THIN_PANES, 11u)         ///< thin panes: pane events and visibility walks through panes
SNELL_CONST(uint, SNELL_SPEC_GROUP_LOOP_BUDGET, 12u)  ///< the loop budget is the SIMD group's (lavapipe)
SNELL_CONST(uint, SNELL_SPEC_LOOP_AUDIT, 13u)         ///< measure the driver's loop count against the group's (tests)
/// SNELL_SPEC_METHOD's and SNELL_SPEC_VOLUME_ESTIMATOR's values: snell::Method's and snell::VolumeEstimator's
/// (renderer/gpu/gpu_layouts.cpp checks; `auto` is resolved before a pipeline is made).
SNELL_CONST(uint, SNELL_METHOD_WALTER, 0u)
SNELL_CONST(uint, SNELL_METHOD_NAIVE, 1u)
SNELL_CONST(uint, SNELL_METHOD_PATHTRACE, 2u)
SNELL_CONST(uint, SNELL_VOLUME_SAMPLE, 0u)
SNELL_CONST(uint, SNELL_VOLUME_INTEGRATE, 1u)

/// Root following along an eye segment (renderer/solver/root_curve.h TraceOptions, shaders/lib/solver/
/// root_curve.glsl): the step control both back ends use. Lengths are fractions of the segment's length.
SNELL_CONST(float, SNELL_TRACE_TARGET_CHANGE, 0.1f)  ///< shading normals: relative change of 1/D per step
/// Flat triangles step at 0.05 and 1/8 of the segment at most: 0.15 and 1/2 left 2–3 nodes per half piece, +0.3% on
/// the flat slab's mean even after the exponential fit (tests/render/analytic_radiance_test.cpp).
SNELL_CONST(float, SNELL_TRACE_TARGET_CHANGE_FLAT, 0.05f)  ///< flat triangles: the same
SNELL_CONST(float, SNELL_TRACE_TARGET_MOVE, 0.5f)          ///< flat triangles: barycentric distance per step
SNELL_CONST(float, SNELL_TRACE_FIRST_STEP, 0.015625f)      ///< shading: first step from the anchor (1/64)
SNELL_CONST(float, SNELL_TRACE_FIRST_STEP_FLAT, 0.125f)    ///< flat: the same (1/8)
SNELL_CONST(float, SNELL_TRACE_MAX_STEP, 0.25f)            ///< shading: largest step (exp(−σ_t t) and phase vary)
SNELL_CONST(float, SNELL_TRACE_MAX_STEP_FLAT, 0.125f)
SNELL_CONST(float, SNELL_TRACE_VANISH_RESOLUTION, 1e-5f)  ///< a vanishing root's end is bracketed to this
/// Vulkan only: a shading-normal piece shorter than this fraction of its segment is credited by its point value at
/// every anchor that finds it (the `sample` term) instead of by ∫/P(found). P ∝ its length, so a piece whose trace
/// ends right after its anchor — on the GPU often a ghost root its f32 solver accepted and cannot follow — would
/// weigh up to 10⁴× a point value. Both estimates are unbiased. Measured at 48², 16 spp, seeds 1 and 2 against the
/// round-1 build (docs/benchmarks.md §5.1): on Vulkan sphere_1280's noise 18.4% → 9.5%; on the CPU, which has no
/// ghosts, the same rule raised it 2.8% → 3.9% (bumpy sphere 6.6% → 10.6%: point values near folds are worse than
/// the integrals there), so the CPU twin keeps the Horvitz–Thompson weight for every piece. The f64 pipeline
/// (render_f64: shaderFloat64), which rejects ghosts, does not use the rule either (lib/transport.glsl).
SNELL_CONST(float, SNELL_TRACE_SHORT_PIECE, 0.03125f)
/// Nodes one half piece may hold on the GPU (they are kept for the end-matched quadrature; the CPU keeps 1 024).
/// A half piece cut here is counted in SNELL_COUNTER_PIECE_CUT: the bumpy sphere's average is 44 (docs/benchmarks.md).
SNELL_CONST(uint, SNELL_TRACE_MAX_NODES_GPU, 128u)

/// Per-invocation loop budget: lavapipe silently ends every loop of an invocation after 65,535 iterations in
/// total (docs/platform.md). The shaders stop themselves well before, count it, and a test fails if they must.
/// Measured since: the 65,535 are shared by a SIMD group of 8 invocations, and masked (untaken) loops count too;
/// lib/solver/solver_types.glsl says how g_loop accounts for that, render.comp how the group's count is kept. The
/// margin of 5 535 covers what the group's count misses (the eye chain's masked passes: at most 2 600 measured by
/// the audit, tests/render/gpu_integrate_test.cpp GpuLoopBudget).
SNELL_CONST(uint, SNELL_LOOP_BUDGET, 60000u)

SNELL_LAYOUT_END

#endif  // SNELL_SHARED_LAYOUTS_H
