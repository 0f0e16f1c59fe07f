// The guaranteed subdivision oracle (method.md §5.1): Krawczyk's test on the square system g = Bᵀ(H + σN_s) over
// the (u, v) box of each sub-triangle, with interval enclosures of g and its Jacobian. Certified boxes hold
// exactly one root of g (a true root or a mirror root, told apart by §4.7).
#pragma once

#include "solver/interval.h"
#include "solver/root_exclusion.h"
#include "solver/triangle_solve.h"

#include <vector>

namespace snell::solver {

/// Appends the accepted roots of one shading-normal triangle found by Krawczyk subdivision (depth cap
/// `max_depth`; roots found at the cap are flagged uncertified). Inside test and dedupe are left to the caller.
/// `shape` (optional): the triangle's root_exclusion.h shape, when the caller has it.
void solve_triangle_krawczyk(const SolverTriangle& t, const TriangleQuery& q, int max_depth, std::vector<Root>& roots,
                             SolverStats& stats, const TriangleShape* shape = nullptr);

/// Result of one Krawczyk test on a (u, v) box (exposed for tests).
enum class KrawczykVerdict { no_root, unique_root, undecided };
KrawczykVerdict krawczyk_test(const SolverTriangle& t, const TriangleQuery& q, Interval u, Interval v);

}  // namespace snell::solver
