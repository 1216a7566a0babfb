// Remeshing of small valid meshes (uniform or adaptive, 1-2 iterations, random labels and locks),
// then small-angle removal against the input: every result must stay valid.
#include "fuzz_input.h"
#include "remeshing/remeshing.h"
#include "remeshing/small_angle_removal.h"
#include "spatial/aabb_tree.h"

#include <stdexcept>

using namespace lwr;

namespace {
constexpr int kMaxFacesForAngles = 800;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz::Bytes in(data, size);
    Points V;
    Faces F;
    fuzz::valid_mesh(in, V, F);
    SurfaceMesh mesh = fuzz::labelled_mesh(in, V, F);
    try {
        RemeshOptions rar;
        rar.mode = in.index(2) ? RemeshOptions::Mode::Adaptive : RemeshOptions::Mode::Uniform;
        rar.iterations = 1 + in.index(2);
        // Relative to the unit-sized primitives: at most a few hundred faces, so runs stay fast.
        rar.target_edge_length = in.index(3) == 0 ? 0.25 + in.unit() : 0;
        rar.feature_angle_deg = in.index(2) ? 45 : 0;
        // Adaptive sizing refines a jittered fold down to its minimum length (by default 0.2% of
        // the diagonal: a million faces from a dozen); a floor relative to the unit-sized
        // primitives keeps the fuzzed meshes small.
        rar.min_edge_length = 0.1;
        remesh(mesh, rar);
        fuzz::require_valid(mesh, true, "remesh");
        // Adaptive remeshing at the automatic length can refine a primitive's corners into over
        // a thousand faces; small-angle removal on those under ASan takes tens of seconds (a
        // libFuzzer timeout, not a finding), so only small results go on.
        if (mesh.n_faces() > kMaxFacesForAngles) return 0;
        const AabbTree reference(V, F);
        SmallAngleOptions angles;
        angles.min_angle_deg = 20 + in.index(20);
        angles.max_passes = 1 + in.index(5);
        remove_small_angles(mesh, reference, angles);
        fuzz::require_valid(mesh, true, "remove_small_angles");
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
