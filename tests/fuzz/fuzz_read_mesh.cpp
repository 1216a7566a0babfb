// Every file reader on arbitrary bytes: a result or std::invalid_argument, nothing else.
// The first byte picks the format; the rest is the file's content.
#include "io/mesh_io.h"
#include "mesh/surface_mesh.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

using namespace lwr;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    static const char* const kExtensions[] = {".off", ".obj", ".ply", ".stl"};
    const std::string path = "/tmp/lwr_fuzz_" + std::to_string(getpid()) + kExtensions[data[0] % 4];
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        const MeshArrays mesh = read_mesh(path);
        try {
            SurfaceMesh::from_arrays(mesh.V, mesh.F);
        } catch (const std::invalid_argument&) {
        }
    } catch (const std::invalid_argument&) {
    }
    std::remove(path.c_str());
    return 0;
}
