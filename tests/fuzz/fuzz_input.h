// Turns fuzzer bytes into small meshes and choices, shared by the fuzz targets.
#pragma once

#include "mesh/types.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace lwr::fuzz {

class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
    bool empty() const { return pos_ >= size_; }
    uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
    int index(int n) { return n > 0 ? byte() % n : 0; }
    double unit() { return byte() / 255.0; }

private:
    const uint8_t* data_;
    size_t size_;
    size_t pos_ = 0;
};

//! Up to 16 vertices on a small lattice (so coincident and collinear points happen) and up to 32
//! faces with arbitrary indices, some of them out of range or repeated on purpose.
inline void small_mesh(Bytes& in, Points& V, Faces& F) {
    const int nv = 3 + in.index(14);
    const int nf = 1 + in.index(32);
    V.resize(nv, 3);
    for (int v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) V(v, k) = static_cast<double>(in.index(5));
    F.resize(nf, 3);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) F(f, k) = in.index(nv + 1);  // nv itself is out of range
}

}  // namespace lwr::fuzz
