// Segmentation of small valid meshes along traced curves, Refine and Cut: the result must be
// valid with every face labeled, or the input rejected with invalid_argument.
#include "fuzz_input.h"
#include "livewire/livewire.h"
#include "segmentation/segmentation.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

using namespace lwr;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz::Bytes in(data, size);
    Points V;
    Faces F;
    fuzz::valid_mesh(in, V, F);
    try {
        const LiveWire lw(V, F);
        std::vector<Curve> curves;
        for (int c = in.index(3) + 1; c > 0; --c) {
            try {
                curves.push_back(lw.trace(fuzz::control_vertices(in, static_cast<int>(V.rows()), 5), in.index(2) == 1));
            } catch (const std::invalid_argument&) {
            }
        }
        SegmentOptions options;
        options.method = in.index(2) ? SegmentOptions::Method::Refine : SegmentOptions::Method::Cut;
        options.smooth = in.index(2) == 1;
        const SegmentResult r = segment(V, F, curves, options);
        fuzz::require_valid(r.mesh, true, "segment");
        if (r.unlabeled_left != 0 || r.mesh.n_faces() == 0) {
            std::fprintf(stderr, "segment left %d faces unlabeled\n", r.unlabeled_left);
            std::abort();
        }
        for (int f = 0; f < r.mesh.faces_size(); ++f)
            if (!r.mesh.is_deleted_face(f) && (r.mesh.label(f) < 0 || r.mesh.label(f) >= r.segments)) {
                std::fprintf(stderr, "face %d has label %d of %d segments\n", f, r.mesh.label(f), r.segments);
                std::abort();
            }
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
