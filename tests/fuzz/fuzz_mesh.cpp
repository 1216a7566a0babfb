// Mesh construction from arbitrary arrays, then random topological operations: every accepted
// input must stay valid by the invariant checker, every rejected one must throw invalid_argument.
// Half the inputs are first repaired by orient_faces, after which no edge may be refused for
// running the same way in both of its faces.
#include "fuzz_input.h"
#include "mesh/orientation.h"
#include "mesh/surface_mesh.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

using namespace lwr;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz::Bytes in(data, size);
    Points V;
    Faces F;
    fuzz::small_mesh(in, V, F);
    const bool oriented = in.index(2) == 1;
    if (oriented) {
        try {
            orient_faces(F, static_cast<int>(V.rows()));
        } catch (const std::invalid_argument&) {
            return 0;
        }
    }
    SurfaceMesh mesh;
    try {
        mesh = SurfaceMesh::from_arrays(V, F);
    } catch (const std::invalid_argument& e) {
        if (oriented && std::string(e.what()).find("same direction") != std::string::npos) {
            std::fprintf(stderr, "orient_faces left an inconsistent edge: %s\n", e.what());
            std::abort();
        }
        return 0;
    }
    auto check = [&](const char* after) {
        const std::string err = mesh.check_invariants();
        if (!err.empty()) {
            std::fprintf(stderr, "invariant broken after %s: %s\n", after, err.c_str());
            std::abort();
        }
    };
    check("construction");
    for (int step = 0; step < 64 && !in.empty() && mesh.n_edges() > 0; ++step) {
        const int e = in.index(mesh.edges_size());
        if (mesh.is_deleted_edge(e)) continue;
        switch (in.index(4)) {
            case 0:
                if (mesh.is_flip_ok(e)) mesh.flip(e), check("flip");
                break;
            case 1: {
                const int h = 2 * e;
                const double t = 0.1 + 0.8 * in.unit();
                mesh.split(e, (1 - t) * mesh.position(mesh.from_vertex(h)) + t * mesh.position(mesh.to_vertex(h)));
                check("split");
                break;
            }
            case 2: {
                const int h = 2 * e + in.index(2);
                if (mesh.is_collapse_ok(h)) mesh.collapse(h), check("collapse");
                break;
            }
            default:
                mesh.garbage_collection();
                check("garbage collection");
        }
        if (mesh.n_vertices() > 400) break;
    }
    return 0;
}
