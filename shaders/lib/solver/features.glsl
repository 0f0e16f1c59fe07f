// Specialization constants that compile absent solver features out of a pipeline (ids in shared/layouts.h).
//
// The host sets each from the scene (gpu::solver_spec_constants): a scene without shading-normal boundary
// triangles gets k_shading = false, and the driver removes the 2-D Gauss–Newton solver, the heuristic oracle and
// the ray-differential effective distance; k_flat guards the 1-D Newton of flat triangles; k_index_matched the
// straight-line connections of |η − 1| < ε_η media (method.md §10). All default to true (everything compiled in).
#ifndef SNELL_SOLVER_FEATURES_GLSL
#define SNELL_SOLVER_FEATURES_GLSL

layout(constant_id = SNELL_SPEC_SHADING) const bool k_shading = true;
layout(constant_id = SNELL_SPEC_FLAT) const bool k_flat = true;
layout(constant_id = SNELL_SPEC_INDEX_MATCHED) const bool k_index_matched = true;

#endif
