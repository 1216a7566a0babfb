// Inputs the fuzzers found, replayed through the same byte-to-mesh code (tests/fuzz/fuzz_input.h).
#include "../fuzz/fuzz_input.h"
#include "remeshing/remeshing.h"
#include "remeshing/small_angle_removal.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

namespace lwr {
namespace {

// fuzz_remesh timeout (51 s under ASan): target_edge_length 0.05 on a unit box made a 25k-face
// mesh, which small-angle removal then repaired in 0.6 s (Release). Not a core bug (the harness now
// keeps lengths >= 0.25); kept because it checks that the work stays proportional to the mesh.
TEST(FuzzFindings, SmallAngleRemovalWorkIsProportionalToTheMesh) {
    const uint8_t bytes[] = {0xce, 0xda, 0xd4, 0x15, 0x1c, 0xf6, 0x65, 0x06, 0x5b, 0x8d, 0x73, 0x65, 0x4e, 0x14, 0x84,
                             0x8d, 0x2f, 0xdb, 0xc1, 0xb2, 0x88, 0xd7, 0xe2, 0x3e, 0xea, 0x8e, 0x36, 0x2f, 0xf9, 0xd0,
                             0x72, 0x00, 0x00, 0x00, 0x00, 0x26, 0x54, 0x21, 0x1e, 0x29, 0x16, 0xb6, 0xfa, 0x94};
    fuzz::Bytes in(bytes, sizeof bytes);
    Points V;
    Faces F;
    fuzz::valid_mesh(in, V, F);
    SurfaceMesh mesh = fuzz::labelled_mesh(in, V, F);
    RemeshOptions rar;
    rar.mode = in.index(2) ? RemeshOptions::Mode::Adaptive : RemeshOptions::Mode::Uniform;
    rar.iterations = 1 + in.index(2);
    rar.target_edge_length = in.index(3) == 0 ? 0.05 + in.unit() : 0;
    rar.feature_angle_deg = in.index(2) ? 45 : 0;
    remesh(mesh, rar);
    ASSERT_EQ(mesh.check_invariants(true), "");
    const int faces = mesh.n_faces();
    const AabbTree reference(V, F);
    SmallAngleOptions angles;
    angles.min_angle_deg = 20 + in.index(20);
    angles.max_passes = 1 + in.index(5);
    const SmallAngleReport r = remove_small_angles(mesh, reference, angles);
    EXPECT_EQ(mesh.check_invariants(true), "");
    std::printf(
        "[fuzz finding] %d faces -> %d, bad %d -> %d, collapses %d flips %d splits %d relocations %d passes %d, %.2f "
        "s\n",
        faces, mesh.n_faces(), r.bad_before, r.bad_after, r.collapses, r.flips, r.splits, r.relocations, r.passes,
        r.seconds);
    EXPECT_LE(r.splits, 2 * faces + 16);
    EXPECT_LE(r.collapses + r.flips + r.splits + r.relocations, 50 * faces + 100);
}

}  // namespace
}  // namespace lwr
