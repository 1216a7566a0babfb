// The shared test meshes (../shared/data/meshes), read with the library's own reader.
#pragma once

#include "io/mesh_io.h"

#include <fstream>
#include <string>

namespace lwr::test {

//! Reads the shared mesh `name` (e.g. "lion-head.off") into m; false when the file is absent,
//! so the caller can GTEST_SKIP() with a reason.
inline bool load_shared_mesh(const std::string& name, MeshArrays& m) {
    const std::string path = std::string(LWR_MESH_DIR) + "/" + name;
    if (!std::ifstream(path)) return false;
    m = read_mesh(path);
    return true;
}

}  // namespace lwr::test
