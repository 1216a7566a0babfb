#include "io/mesh_io.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace lwr;

namespace {

// A fresh directory per test so that the tests can run in parallel.
class MeshIo : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("lwr_mesh_io_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string file(const std::string& name, const std::string& content) const {
        const std::string path = (dir_ / name).string();
        std::ofstream(path, std::ios::binary) << content;
        return path;
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    fs::path dir_;
};

// A tetrahedron with coordinates that need all 17 digits.
void tetrahedron(Points& V, Faces& F) {
    V.resize(4, 3);
    V << 0.1, 0.2, 0.3, 1.0 / 3.0, -2.5e-7, 0.0, 0.0, 1e10 / 7.0, -0.7, 0.25, 0.5, 1.0 / 7.0;
    F.resize(4, 3);
    F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
}

// Expects read_mesh(path) to throw std::invalid_argument whose message names the file and contains `what`.
void expect_bad(const std::string& path, const std::string& what) {
    try {
        read_mesh(path);
        ADD_FAILURE() << path << ": no exception";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(fs::path(path).filename().string()), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    }
}

std::string u32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string f32(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

std::string binary_stl(const std::vector<std::array<float, 9>>& tris, const std::string& header = "solid but binary") {
    std::string s = header;
    s.resize(80, ' ');
    s += u32(static_cast<uint32_t>(tris.size()));
    for (const auto& t : tris) {
        s += f32(0) + f32(0) + f32(1);
        for (float x : t) s += f32(x);
        s += std::string(2, '\0');
    }
    return s;
}

}  // namespace

TEST_F(MeshIo, RoundTripTextFormatsExactly) {
    Points V;
    Faces F;
    tetrahedron(V, F);
    for (const char* ext : {"off", "obj", "ply", "OFF"}) {
        const std::string p = path(std::string("tet.") + ext);
        write_mesh(p, V, F);
        EXPECT_FALSE(fs::exists(p + ".tmp"));
        const MeshArrays m = read_mesh(p);
        EXPECT_EQ(m.V, V) << ext;  // %.17g round-trips doubles exactly
        EXPECT_EQ(m.F, F) << ext;
    }
}

TEST_F(MeshIo, RoundTripStlMergesCorners) {
    Points V;
    Faces F;
    tetrahedron(V, F);
    const std::string p = path("tet.stl");
    write_mesh(p, V, F);
    EXPECT_EQ(fs::file_size(p), 84u + 50u * 4u);
    const MeshArrays m = read_mesh(p);
    ASSERT_EQ(m.V.rows(), 4);
    ASSERT_EQ(m.F.rows(), 4);
    // STL is single precision and vertices come in order of first use.
    for (Eigen::Index t = 0; t < F.rows(); ++t)
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(m.V(m.F(t, k), c), static_cast<double>(static_cast<float>(V(F(t, k), c))));
}

TEST_F(MeshIo, WriteRejectsBadInputAndLeavesNoFile) {
    Points V;
    Faces F;
    tetrahedron(V, F);
    EXPECT_THROW(write_mesh(path("tet.xyz"), V, F), std::invalid_argument);
    F(2, 1) = 4;
    EXPECT_THROW(write_mesh(path("tet.off"), V, F), std::invalid_argument);
    EXPECT_FALSE(fs::exists(path("tet.off")));
    F(2, 1) = 3;
    try {
        write_mesh(path("no/such/dir/tet.off"), V, F);
        ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("no/such/dir/tet.off"), std::string::npos) << e.what();
    }
}

TEST_F(MeshIo, ReadsLionHead) {
    const std::string p = LWR_MESH_DIR "/lion-head.off";
    if (!fs::exists(p)) GTEST_SKIP() << p << " not found";
    const MeshArrays m = read_mesh(p);
    EXPECT_EQ(m.V.rows(), 8356);
    EXPECT_EQ(m.F.rows(), 16674);
    EXPECT_GE(m.F.minCoeff(), 0);
    EXPECT_LT(m.F.maxCoeff(), 8356);
}

TEST_F(MeshIo, OffVariants) {
    // COFF colours, comments, counts on the header line, a quad, a face colour.
    const MeshArrays m = read_mesh(file("q.off",
                                        "COFF 5 2 0 # counts here\n"
                                        "# a comment line\n"
                                        "0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 0 0 0 0\n"
                                        "0 1 0 1 1 1 1\n\n 2 2 2 0 0 0 0\n"
                                        "4 0 1 2 3 0.5 0.5 0.5\n3 0 1 4\n"));
    ASSERT_EQ(m.V.rows(), 5);
    ASSERT_EQ(m.F.rows(), 3);
    Faces expected(3, 3);
    expected << 0, 1, 2, 0, 2, 3, 0, 1, 4;
    EXPECT_EQ(m.F, expected);
    EXPECT_EQ(m.V(4, 2), 2.0);
    const MeshArrays n =
        read_mesh(file("n.off", "NOFF\r\n3 1 0\r\n0 0 0 0 0 1\r\n1 0 0 0 0 1\r\n0 1 0 0 0 1\r\n3 0 1 2\r\n"));
    EXPECT_EQ(n.F.rows(), 1);
}

TEST_F(MeshIo, ObjFormsAndNegativeIndices) {
    const MeshArrays m = read_mesh(file("m.OBJ",
                                        "# obj\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                        "vt 0 0\nvn 0 0 1\ns off\nusemtl m\n"
                                        "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -4//1 -2//1 -1//1\nf 1/1 2/1 3/1\nl 1 2\n"));
    ASSERT_EQ(m.V.rows(), 4);
    Faces expected(4, 3);
    expected << 0, 1, 2, 0, 2, 3, 0, 2, 3, 0, 1, 2;
    EXPECT_EQ(m.F, expected);
}

TEST_F(MeshIo, PlyAsciiAndBinaryWithExtraElements) {
    const std::string header_tail =
        "element vertex 4\nproperty uchar red\nproperty float x\nproperty double y\nproperty short z\n"
        "property list uchar int junk\n"
        "element edge 1\nproperty int a\nproperty int b\n"
        "element face 2\nproperty list uchar uint vertex_indices\nproperty float quality\n"
        "element extra 2\nproperty list int float stuff\nend_header\n";
    Faces expected(3, 3);
    expected << 0, 1, 2, 0, 2, 3, 1, 2, 3;
    const std::string ascii = "ply\nformat ascii 1.0\ncomment hello\n" + header_tail +
                              "9 0 0 0 2 7 7\n9 1 0 0 0\n9 1 1 0 1 5\n9 0 1 3 0\n0 1\n4 0 1 2 3 0.5\n3 1 2 3 1\n"
                              "1 0.5\n0\n";
    const MeshArrays a = read_mesh(file("a.ply", ascii));
    EXPECT_EQ(a.F, expected);
    EXPECT_EQ(a.V(3, 2), 3.0);

    for (const bool big : {false, true}) {
        const auto put = [big](const void* p, size_t n) {
            std::string s(static_cast<const char*>(p), n);
            if (big) std::reverse(s.begin(), s.end());
            return s;
        };
        const auto u8 = [](int v) { return std::string(1, static_cast<char>(v)); };
        const auto i16 = [&](int16_t v) { return put(&v, 2); };
        const auto i32 = [&](int32_t v) { return put(&v, 4); };
        const auto fl = [&](float v) { return put(&v, 4); };
        const auto db = [&](double v) { return put(&v, 8); };
        std::string body;
        const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 3}};
        for (int i = 0; i < 4; ++i)
            body += u8(9) + fl(float(xyz[i][0])) + db(xyz[i][1]) + i16(int16_t(xyz[i][2])) + u8(1) + i32(42);
        body += i32(0) + i32(1);
        body += u8(4) + i32(0) + i32(1) + i32(2) + i32(3) + fl(0.5f);
        body += u8(3) + i32(1) + i32(2) + i32(3) + fl(1.f);
        body += i32(2) + fl(1.f) + fl(2.f) + i32(0);
        const std::string text = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                                 " 1.0\n" + header_tail + body;
        const MeshArrays b = read_mesh(file(big ? "be.ply" : "le.ply", text));
        EXPECT_EQ(b.F, expected) << big;
        EXPECT_EQ(b.V(3, 2), 3.0) << big;
        // One byte short of the last element.
        expect_bad(file("short.ply", text.substr(0, text.size() - 1)), "truncated");
    }
}

TEST_F(MeshIo, StlAsciiAndBinaryStartingWithSolid) {
    const MeshArrays a = read_mesh(file("a.stl",
                                        "solid thing\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                                        "  vertex 1 1 0\n endloop\nendfacet\nfacet normal 0 0 1\n outer loop\n"
                                        "  vertex 0 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n endloop\nendfacet\n"
                                        "endsolid thing\n"));
    EXPECT_EQ(a.V.rows(), 4);
    EXPECT_EQ(a.F.rows(), 2);
    // -0 and 0 are the same position.
    const MeshArrays b =
        read_mesh(file("b.stl", binary_stl({{0, 0, 0, 1, 0, 0, 1, 1, 0}, {-0.f, 0, 0, 1, 1, 0, 0, 1, 0}})));
    EXPECT_EQ(b.V.rows(), 4);
    Faces expected(2, 3);
    expected << 0, 1, 2, 0, 2, 3;
    EXPECT_EQ(b.F, expected);
}

TEST_F(MeshIo, MalformedInputThrowsNamingTheFile) {
    const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
    expect_bad(path("missing.off"), "cannot open");
    expect_bad(file("mesh.xyz", "whatever"), "unknown extension");
    expect_bad(file("noext", "OFF\n"), "unknown extension");
    expect_bad(file("empty.off", ""), "empty");
    expect_bad(file("header.off", "FOO\n3 1 0\n" + tri + "3 0 1 2\n"), "line 1: expected an OFF header");
    expect_bad(file("fourd.off", "4OFF\n3 1 0\n"), "unsupported");
    expect_bad(file("trunc_v.off", "OFF\n3 1 0\n0.000 0.000 0.000\n1.000 0.000 0.000\n"), "ends after 2 of 3 vertices");
    expect_bad(file("trunc_f.off", "OFF\n3 2 0\n" + tri + "3 0 1 2\n"), "ends after 1 of 2 faces");
    expect_bad(file("number.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"), "line 4: bad number 'x'");
    expect_bad(file("range.off", "OFF\n3 1 0\n" + tri + "3 0 1 9000\n"),
               "line 6: vertex index 9000 out of range (3 vertices)");
    expect_bad(file("negative.off", "OFF\n3 1 0\n" + tri + "3 0 -1 2\n"), "vertex index -1 out of range");
    expect_bad(file("two.off", "OFF\n3 1 0\n" + tri + "2 0 1\n"), "face 0 has 2 vertices");
    expect_bad(file("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), "line 4: vertex 1 has a non-finite");
    expect_bad(file("inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n"), "non-finite");
    expect_bad(file("huge.off", "OFF\n3 1 0\n0 0 1e999\n1 0 0\n0 1 0\n3 0 1 2\n"), "line 3: bad number");
    expect_bad(file("extra.off", "OFF\n3 1 0\n" + tri + "3 0 1 2\n3 0 1 2\n"),
               "unexpected data after the 1 declared faces");
    expect_bad(file("hostile.off", "OFF\n2000000000 2000000000 0\n" + tri), "more than a file of");
    expect_bad(file("nofaces.off", "OFF\n3 0 0\n" + tri), "no faces");
    expect_bad(file("short_face.off", "OFF\n3 1 0\n" + tri + "3 0 1\n"), "lists fewer than 3");

    expect_bad(file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
               "line 4: vertex index 4 out of range (3 vertices)");
    expect_bad(file("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"), "vertex index -4 out of range");
    expect_bad(file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "bad vertex index '0'");
    expect_bad(file("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), "has 2 vertices");
    expect_bad(file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "line 2: vertex 1 has a non-finite");
    expect_bad(file("short.obj", "v 0 0\n"), "line 1: vertex has fewer than 3");
    expect_bad(file("empty.obj", "# nothing\n"), "no faces");

    const std::string ply_head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    expect_bad(file("magic.ply", "plx\n"), "line 1: expected 'ply'");
    expect_bad(file("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), "no end_header");
    expect_bad(file("range.ply", ply_head + tri + "3 0 1 7\n"), "line 13: vertex index 7 out of range (3 vertices)");
    expect_bad(file("two.ply", ply_head + tri + "2 0 1\n"), "has 2 vertices");
    expect_bad(file("trunc.ply", ply_head + tri + "3 0 1\n"), "truncated");
    expect_bad(file("number.ply", ply_head + "0 0 0\n1 0 0\n0 y 0\n3 0 1 2\n"), "line 12: bad number 'y'");
    expect_bad(file("nan.ply", ply_head + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"), "non-finite");
    expect_bad(file("frac.ply", ply_head + tri + "3 0 1.5 2\n"), "bad number '1.5'");
    expect_bad(
        file("hostile.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n" +
                 std::string(24, '\0')),
        "declares 4000000000 vertex elements but only 24 bytes");
    expect_bad(file("noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
               "lacks one of the properties");
    expect_bad(file("noface.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n" +
                        tri),
               "no faces");
    {
        // A huge list length in a skipped element ends in "truncated", not in a hang.
        uint32_t n = 0xFFFFFFFFu;
        expect_bad(file("biglist.ply",
                        "ply\nformat binary_little_endian 1.0\nelement junk 1\nproperty list uint int v\n"
                        "end_header\n" +
                            std::string(reinterpret_cast<const char*>(&n), 4) + "abcd"),
                   "truncated");
    }

    expect_bad(file("empty.stl", ""), "neither binary STL");
    expect_bad(file("zero.stl", binary_stl({})), "no faces");
    expect_bad(file("cut.stl", binary_stl({{0, 0, 0, 1, 0, 0, 1, 1, 0}}).substr(0, 120)),
               "neither binary STL (size 120 is not 84 + 50 x 1 triangles)");
    expect_bad(file("nan.stl", binary_stl({{0, 0, 0, 1, NAN, 0, 1, 1, 0}})), "triangle 0: vertex 1 has a non-finite");
    expect_bad(file("nan_ascii.stl",
                    "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex inf 1 0\n"
                    "endloop\nendfacet\nendsolid\n"),
               "line 6: vertex 2 has a non-finite");
    expect_bad(file("trunc_ascii.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"),
               "ends inside a facet");
    expect_bad(file("two_ascii.stl",
                    "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                    "endfacet\nendsolid\n"),
               "line 7: face 0 has 2 vertices");
    expect_bad(file("number_ascii.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 q\n"),
               "line 5: bad number 'q'");
}

TEST_F(MeshIo, CorruptedFilesThrowOrParseButNeverCrash) {
    Points V;
    Faces F;
    tetrahedron(V, F);
    std::mt19937 rng(3);
    for (const char* ext : {"off", "obj", "ply", "stl"}) {
        const std::string good = path(std::string("good.") + ext);
        write_mesh(good, V, F);
        std::ifstream in(good, std::ios::binary);
        const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (int round = 0; round < 300; ++round) {
            std::string s = original;
            const int edits = 1 + static_cast<int>(rng() % 4);
            for (int e = 0; e < edits && !s.empty(); ++e) {
                const size_t at = rng() % s.size();
                switch (rng() % 4) {
                    case 0:
                        s[at] = static_cast<char>(rng());
                        break;
                    case 1:
                        s.resize(at);
                        break;
                    case 2:
                        s.insert(at, 1, "0123456789-.e \n#/"[rng() % 17]);
                        break;
                    default:
                        s.erase(at, 1 + rng() % 8);
                        break;
                }
            }
            const std::string p = file(std::string("bad.") + ext, s);
            try {
                const MeshArrays m = read_mesh(p);
                ASSERT_GT(m.F.rows(), 0);
                EXPECT_GE(m.F.minCoeff(), 0);
                EXPECT_LT(m.F.maxCoeff(), m.V.rows());
                EXPECT_TRUE(m.V.allFinite());
            } catch (const std::invalid_argument& e) {
                EXPECT_NE(std::string(e.what()).find("bad."), std::string::npos) << e.what();
            }
        }
    }
}

TEST_F(MeshIo, BinaryPlyWithHostileListLengthIsTruncated) {
    // Reading must stop at the end of the data, not trust the header's vertex count.
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
    s += std::string(36, '\0') + u32(0x7FFFFFFF) + u32(0) + u32(1) + u32(2);
    expect_bad(file("hostile_face.ply", s), "truncated");
}

TEST_F(MeshIo, NonConvexPolygonsAreTriangulatedWithoutFolds) {
    // A chevron whose last corner is the notch: the fan from the first corner folds over it.
    const std::string off = "OFF\n4 1 0\n2 0 0\n1 2 0\n0 0 0\n1 0.5 0\n4 0 1 2 3\n";
    const std::string obj = "v 2 0 0\nv 1 2 0\nv 0 0 0\nv 1 0.5 0\nf 1 2 3 4\n";
    for (const std::string& path : {file("arrow.off", off), file("arrow.obj", obj)}) {
        const MeshArrays m = read_mesh(path);
        ASSERT_EQ(m.F.rows(), 2) << path;
        double area = 0;
        for (int f = 0; f < 2; ++f) {
            const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
            const double z = (b - a).cross(c - a).z();
            EXPECT_GT(z, 0) << path << ": face " << f << " folds";
            area += 0.5 * z;
        }
        EXPECT_NEAR(area, 1.5, 1e-12) << path;
    }
}
