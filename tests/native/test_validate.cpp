// The shared mesh check and the size limits of the generators: bad input is an invalid_argument
// naming the entry point and the element, before anything is allocated or computed.
#include "livewire/livewire.h"
#include "mesh/primitives.h"
#include "mesh/validate.h"
#include "segmentation/segmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lwr {
namespace {

std::string message_of(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(Validate, NamesTheEntryPointAndTheElement) {
    MeshArrays s = icosphere(1);
    EXPECT_EQ(message_of([&] { validated_mesh(s.V, Faces(0, 3), "who"); }), "who: the mesh has no faces");
    Points V = s.V;
    V(7, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(message_of([&] { validated_mesh(V, s.F, "who"); }), "who: vertex 7 has a non-finite coordinate");
    V = s.V;
    V(2, 0) = 1e50;  // the live-wire's float distances would overflow
    EXPECT_EQ(message_of([&] { validated_mesh(V, s.F, "who"); }),
              "who: vertex 2 has a coordinate beyond +-1e15 (use smaller units)");
    Faces F = s.F;
    F(3, 1) = F(3, 0);
    EXPECT_NE(message_of([&] { validated_mesh(s.V, F, "who"); }).find("who: degenerate face 3"), std::string::npos);
    EXPECT_EQ(validated_mesh(s.V, s.F, "who").check_invariants(), "");
}

TEST(Validate, EntryPointsShareTheCheck) {
    const MeshArrays s = icosphere(1);
    EXPECT_EQ(message_of([&] { LiveWire(s.V, Faces(0, 3)); }), "LiveWire: the mesh has no faces");
    EXPECT_EQ(message_of([&] { segment(s.V, Faces(0, 3), {}); }), "segment: the mesh has no faces");
}

TEST(Validate, GeneratorsRefuseHugeAndNonFiniteSizes) {
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_NE(message_of([] { torus(1, 0.5, 100000, 100000); }).find("torus: would make"), std::string::npos);
    EXPECT_NE(message_of([] { cylinder(1, 1, 100000, 100000); }).find("cylinder: would make"), std::string::npos);
    EXPECT_NE(message_of([] { box(100000); }).find("box: would make"), std::string::npos);
    EXPECT_NE(message_of([] { grid(100000, 100000); }).find("grid: would make"), std::string::npos);
    EXPECT_NE(message_of([&] { torus(inf, 0.5, 8, 8); }).find("torus"), std::string::npos);
    EXPECT_NE(message_of([&] { cylinder(1, inf, 8, 2); }).find("cylinder"), std::string::npos);
    const MeshArrays s = icosphere(2);
    EXPECT_NE(message_of([&] { subdivide_midpoint(s, 12); }).find("subdivide: would make"), std::string::npos);
    EXPECT_NE(message_of([&] { subdivide_midpoint(s, -1); }).find("subdivide: times"), std::string::npos);
    MeshArrays bad = s;
    bad.F(5, 2) = static_cast<int>(s.V.rows());
    EXPECT_NE(message_of([&] { subdivide_midpoint(bad); }).find("face 5"), std::string::npos);
    EXPECT_EQ(subdivide_midpoint(s, 2).F.rows(), 16 * s.F.rows());
}

}  // namespace
}  // namespace lwr
