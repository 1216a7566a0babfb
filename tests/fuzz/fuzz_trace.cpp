// Live-wire on small valid meshes with random control vertices: trace, seed and path_to either
// return a curve whose points lie on the mesh, or throw invalid_argument.
#include "fuzz_input.h"
#include "livewire/livewire.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

using namespace lwr;

namespace {

void require_on_mesh(const Curve& c, const SurfaceMesh& mesh) {
    for (const CurvePoint& p : c.points) {
        const bool ok = p.vertex >= 0 ? p.vertex < mesh.vertices_size()
                                      : mesh.find_halfedge(p.edge_v0, p.edge_v1) >= 0 && p.t > 0 && p.t < 1;
        if (!ok || !p.position.allFinite()) {
            std::fprintf(stderr, "curve point off the mesh (vertex %d, edge %d-%d, t %g)\n", p.vertex, p.edge_v0,
                         p.edge_v1, p.t);
            std::abort();
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz::Bytes in(data, size);
    Points V;
    Faces F;
    fuzz::valid_mesh(in, V, F);
    LiveWireOptions options;
    options.metric = in.index(2) ? LiveWireOptions::Metric::Anisotropic : LiveWireOptions::Metric::Isotropic;
    options.steiner_points = in.index(4);
    try {
        LiveWire lw(V, F, options);
        const int n = static_cast<int>(V.rows());
        try {
            require_on_mesh(lw.trace(fuzz::control_vertices(in, n, 5), in.index(2) == 1), lw.mesh());
        } catch (const std::invalid_argument&) {
        }
        try {
            lw.seed(in.index(n));
            for (int i = 0; i < 3; ++i) require_on_mesh(lw.path_to(in.index(n)), lw.mesh());
        } catch (const std::invalid_argument&) {
        }
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
