// snell_solver_bench: times solver::find_connections on a committed scene's boundary and checks that a solver change
// finds the same roots. Receivers are uniform inside the medium (fixed seed 7 unless --seed), the light is the
// scene's first light; each query's roots can be written to a file (--dump) and compared with one written by another
// build (--compare: roots paired within 1e-9·S, every miss and every extra root printed).
//
//   snell_solver_bench assets/pool.glb [--receivers N] [--reps K] [--seed S] [--oracle guaranteed]
//                      [--dump FILE | --compare FILE]
#include "core/rng.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_topology.h"
#include "solver/boundary_mesh.h"
#include "solver/connect.h"

#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace snell;

namespace {

struct Query {
    glm::dvec3 v, l;
};

std::vector<Query> receivers(const Scene& scene, const solver::BoundaryMesh& mesh, uint32_t b, int n, uint32_t seed) {
    const Boundary& bd = scene.boundaries[b];
    std::vector<glm::dvec3> pos;
    std::vector<glm::uvec3> tris;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (uint32_t t = 0; t < bd.triangle_count; ++t) {
        const glm::uvec3& idx = scene.triangles[bd.first_triangle + t];
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 p(scene.positions[idx[k]]);
            pos.push_back(p);
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
        tris.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    Rng rng(seed, 3, 11);
    std::vector<Query> out;
    const glm::dvec3 light =
        scene.lights.empty() ? mesh.bound_center + glm::dvec3(0, 0, 4 * mesh.bound_radius) : scene.lights[0].position;
    while (int(out.size()) < n) {
        glm::dvec3 p(lo.x + (hi.x - lo.x) * rng.next_double(), lo.y + (hi.y - lo.y) * rng.next_double(),
                     lo.z + (hi.z - lo.z) * rng.next_double());
        if (point_inside_mesh(p, pos, tris)) out.push_back({p, light});
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr,
                     "usage: snell_solver_bench SCENE [--receivers N] [--reps K] [--seed S] [--oracle guaranteed] "
                     "[--dump FILE | --compare FILE]\n");
        return 2;
    }
    int n = 2000, reps = 3;
    uint32_t seed = 7;
    std::string dump, compare;
    solver::SolverOptions o;
    for (int i = 2; i + 1 < argc; i += 2) {
        std::string a = argv[i], v = argv[i + 1];
        if (a == "--receivers") n = std::atoi(v.c_str());
        else if (a == "--reps") reps = std::atoi(v.c_str());
        else if (a == "--seed") seed = uint32_t(std::atoi(v.c_str()));
        else if (a == "--oracle") o.oracle = v == "guaranteed" ? solver::Oracle::guaranteed : solver::Oracle::heuristic;
        else if (a == "--dump") dump = v;
        else if (a == "--compare") compare = v;
    }
    Scene scene = load_scene(argv[1]);
    std::vector<solver::BoundaryMesh> meshes;
    std::vector<std::vector<Query>> queries;
    double build_seconds = 0;
    for (uint32_t b = 0; b < scene.boundaries.size(); ++b) {
        timespec b0{}, b1{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b0);
        meshes.push_back(solver::build_boundary_mesh(scene, b));
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b1);
        build_seconds += double(b1.tv_sec - b0.tv_sec) + 1e-9 * double(b1.tv_nsec - b0.tv_nsec);
        queries.push_back(receivers(scene, meshes.back(), b, n, seed + b));
    }
    std::vector<solver::Connection> cs;
    std::vector<std::vector<glm::dvec3>> found;
    solver::SolverStats stats;
    double best = 1e300;
    for (int r = 0; r < reps; ++r) {
        solver::SolverStats s;
        std::vector<std::vector<glm::dvec3>> f;
        // Thread CPU time: on a shared machine it varies far less than wall time between runs.
        timespec c0{}, c1{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
        for (size_t b = 0; b < meshes.size(); ++b)
            for (const Query& q : queries[b]) {
                solver::find_connections(meshes[b], q.v, q.l, o, cs, s);
                f.emplace_back();
                for (const solver::Connection& c : cs) f.back().push_back(c.p);
            }
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
        double dt = double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
        if (dt < best) best = dt;
        stats = s, found = f;
    }
    const double q = double(stats.queries);
    std::printf("%s: %.0f queries, best of %d: %.3f s CPU, %.2f us/query (boundary build %.3f s)\n", argv[1], q, reps,
                best, 1e6 * best / q, build_seconds);
    std::printf(
        "  per receiver: nodes %.2f (culled side %.2f crit %.2f spindle %.2f hcone %.2f), triangles %.2f (culled "
        "plane %.2f hcone %.2f spindle %.2f crit %.2f), solved %.3f (excluded %.3f), GN runs %.3f (iter %.2f, failed %.3f), "
        "subdiv %.3f (children excluded %.3f), krawczyk %.2f, roots %.4f, dup %.3f\n",
        stats.nodes_visited / q, stats.nodes_culled[0] / q, stats.nodes_culled[1] / q, stats.nodes_culled[2] / q,
        stats.nodes_culled[3] / q, stats.triangles_tested / q, stats.triangles_culled[0] / q,
        stats.triangles_culled[1] / q, stats.triangles_culled[2] / q, stats.triangles_culled[3] / q,
        stats.triangles_solved / q, stats.triangles_excluded / q, stats.gauss_newton_runs / q,
        stats.gauss_newton_iterations / q, stats.gauss_newton_failures / q, stats.subdivisions / q,
        stats.subtriangles_excluded / q, stats.krawczyk_tests / q, stats.roots / q, stats.duplicates_merged / q);
    std::printf("  root overflows %llu, uncertified %llu\n", (unsigned long long)stats.root_overflows,
                (unsigned long long)stats.uncertified_roots);
    if (!dump.empty()) {
        std::ofstream out(dump);
        out.precision(17);
        for (const auto& f : found) {
            out << f.size();
            for (const glm::dvec3& p : f) out << ' ' << p.x << ' ' << p.y << ' ' << p.z;
            out << '\n';
        }
    }
    if (!compare.empty()) {
        std::ifstream in(compare);
        const double tol = 1e-9 * meshes[0].scale;
        int missed = 0, extra = 0, roots = 0;
        for (size_t i = 0; i < found.size(); ++i) {
            size_t k = 0;
            in >> k;
            std::vector<glm::dvec3> ref(k);
            for (glm::dvec3& p : ref) in >> p.x >> p.y >> p.z;
            roots += int(k);
            std::vector<bool> used(found[i].size(), false);
            for (const glm::dvec3& p : ref) {
                bool hit = false;
                for (size_t j = 0; j < found[i].size() && !hit; ++j)
                    if (!used[j] && glm::length(found[i][j] - p) <= tol) used[j] = hit = true;
                if (!hit) {
                    ++missed;
                    std::printf("  query %zu: missed (%g %g %g)\n", i, p.x, p.y, p.z);
                }
            }
            for (size_t j = 0; j < found[i].size(); ++j)
                if (!used[j]) {
                    ++extra;
                    std::printf("  query %zu: extra (%g %g %g)\n", i, found[i][j].x, found[i][j].y, found[i][j].z);
                }
        }
        std::printf("compare: %d reference roots, %d missed, %d extra\n", roots, missed, extra);
        return missed + extra > 0 ? 1 : 0;
    }
    return 0;
}
