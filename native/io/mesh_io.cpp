#include "io/mesh_io.h"

#include "mesh/polygon.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace lwr {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& where, const std::string& what) {
    throw std::invalid_argument(path + ": " + (where.empty() ? "" : where + ": ") + what);
}

std::string line_at(size_t line) { return "line " + std::to_string(line); }

std::string lower_extension(const std::string& path) {
    const size_t slash = path.find_last_of("/\\");
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string read_whole_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "", "cannot open file");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(path, "", "read error");
    return data;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits off the next whitespace-separated token of `line`; false when none is left.
bool next_token(std::string_view& line, std::string_view& token) {
    size_t i = 0;
    while (i < line.size() && is_space(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    token = line.substr(i, j - i);
    line.remove_prefix(j);
    return !token.empty();
}

// from_chars is locale independent (strtod is not) but rejects a leading '+'.
bool parse_double(std::string_view s, double& out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
}

bool parse_int(std::string_view s, long long& out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
}

std::string quoted(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + (s.size() > 40 ? "...'" : "'"); }

// Hands out the lines of a text one at a time, with comments stripped and blank lines skipped.
class LineReader {
public:
    LineReader(const std::string& text, char comment) : text_(text), comment_(comment) {}

    bool next(std::string_view& line) {
        while (pos_ < text_.size()) {
            size_t end = text_.find('\n', pos_);
            if (end == std::string::npos) end = text_.size();
            line = std::string_view(text_).substr(pos_, end - pos_);
            pos_ = end + 1;
            ++number_;
            if (comment_) line = line.substr(0, line.find(comment_));
            std::string_view probe = line, token;
            if (next_token(probe, token)) return true;
        }
        return false;
    }
    std::string where() const { return line_at(number_); }

private:
    const std::string& text_;
    char comment_;
    size_t pos_ = 0;
    size_t number_ = 0;
};

// Collects vertices and polygons, checks them and triangulates the polygons.
class MeshBuilder {
public:
    explicit MeshBuilder(const std::string& path) : path_(path) {}

    // Callers cap the counts against the file size first.
    void reserve(size_t vertices, size_t triangles) {
        xyz_.reserve(3 * vertices);
        tri_.reserve(3 * triangles);
    }

    int vertex_count() const { return static_cast<int>(xyz_.size() / 3); }

    void add_vertex(double x, double y, double z, const std::string& where) {
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            fail(path_, where, "vertex " + std::to_string(vertex_count()) + " has a non-finite coordinate");
        if (vertex_count() == std::numeric_limits<int>::max()) fail(path_, where, "too many vertices");
        xyz_.insert(xyz_.end(), {x, y, z});
    }

    // `polygon` holds 0-based indices; `shown_base` is added back for messages (1 for OBJ).
    void add_polygon(const std::vector<long long>& polygon, const std::string& where, int shown_base = 0) {
        const size_t face = faces_;
        if (polygon.size() < 3)
            fail(path_, where,
                 "face " + std::to_string(face) + " has " + std::to_string(polygon.size()) +
                     " vertices (at least 3 needed)");
        for (long long i : polygon)
            if (i < 0 || i >= vertex_count())
                fail(path_, where,
                     "vertex index " + std::to_string(i + shown_base) + " out of range (" +
                         std::to_string(vertex_count()) + " vertices)");
        if (polygon.size() == 3) {
            tri_.insert(tri_.end(),
                        {static_cast<int>(polygon[0]), static_cast<int>(polygon[1]), static_cast<int>(polygon[2])});
        } else {
            corners_.clear();
            for (long long i : polygon) corners_.emplace_back(xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]);
            for (const auto& t : triangulate_polygon(corners_))
                tri_.insert(tri_.end(), {static_cast<int>(polygon[t[0]]), static_cast<int>(polygon[t[1]]),
                                         static_cast<int>(polygon[t[2]])});
        }
        if (tri_.size() / 3 > static_cast<size_t>(std::numeric_limits<int>::max()))
            fail(path_, where, "too many faces");
        ++faces_;
    }

    MeshArrays finish() {
        if (tri_.empty()) fail(path_, "", "the mesh has no faces");
        MeshArrays m;
        m.V = Eigen::Map<const Points>(xyz_.data(), static_cast<Eigen::Index>(xyz_.size() / 3), 3);
        m.F = Eigen::Map<const Faces>(tri_.data(), static_cast<Eigen::Index>(tri_.size() / 3), 3);
        return m;
    }

private:
    const std::string& path_;
    std::vector<double> xyz_;
    std::vector<int> tri_;
    std::vector<Vec3> corners_;
    size_t faces_ = 0;
};

// ---------------------------------------------------------------------------------------- OFF

MeshArrays read_off(const std::string& path, const std::string& text) {
    LineReader lines(text, '#');
    std::string_view line, token;
    if (!lines.next(line)) fail(path, "", "the file is empty");
    next_token(line, token);
    // [ST][C][N]OFF: the prefixes only add per-vertex columns, which are skipped.
    const bool is_off = token.size() >= 3 && token.substr(token.size() - 3) == "OFF" &&
                        token.substr(0, token.size() - 3).find_first_not_of("STCN") == std::string_view::npos;
    if (!is_off) {
        if (token.size() >= 3 && token.substr(token.size() - 3) == "OFF")
            fail(path, lines.where(), "unsupported OFF variant " + quoted(token) + " (only 3D is read)");
        fail(path, lines.where(), "expected an OFF header, found " + quoted(token));
    }
    // The counts follow on the header line or on the next one.
    if (!next_token(line, token)) {
        if (!lines.next(line)) fail(path, lines.where(), "the file ends before the vertex and face counts");
        next_token(line, token);
    }
    long long nv = 0, nf = 0;
    std::string_view face_token;
    if (!parse_int(token, nv) || !next_token(line, face_token) || !parse_int(face_token, nf) || nv < 0 || nf < 0)
        fail(path, lines.where(), "expected vertex and face counts");
    // Shortest records: "0 0 0\n" and "3 0 0 0\n".
    const long long size = static_cast<long long>(text.size());
    if (nv > size / 6 || nf > size / 8 || 6 * nv + 8 * nf > size)
        fail(path, lines.where(),
             "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                 " faces, more than a file of " + std::to_string(size) + " bytes can hold");

    MeshBuilder mesh(path);
    mesh.reserve(static_cast<size_t>(nv), static_cast<size_t>(nf));
    for (long long i = 0; i < nv; ++i) {
        if (!lines.next(line))
            fail(path, lines.where(),
                 "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
        double c[3];
        for (double& x : c) {
            if (!next_token(line, token))
                fail(path, lines.where(), "vertex " + std::to_string(i) + " has fewer than 3 coordinates");
            if (!parse_double(token, x)) fail(path, lines.where(), "bad number " + quoted(token));
        }
        mesh.add_vertex(c[0], c[1], c[2], lines.where());
    }
    std::vector<long long> polygon;
    for (long long f = 0; f < nf; ++f) {
        if (!lines.next(line))
            fail(path, lines.where(),
                 "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
        long long k = 0;
        next_token(line, token);
        if (!parse_int(token, k)) fail(path, lines.where(), "bad vertex count " + quoted(token));
        polygon.clear();
        // Anything after the k indices is a face colour.
        for (long long j = 0; j < k; ++j) {
            long long index = 0;
            if (!next_token(line, token))
                fail(path, lines.where(),
                     "face " + std::to_string(f) + " lists fewer than " + std::to_string(k) + " indices");
            if (!parse_int(token, index)) fail(path, lines.where(), "bad vertex index " + quoted(token));
            polygon.push_back(index);
        }
        mesh.add_polygon(polygon, lines.where());
    }
    if (lines.next(line))
        fail(path, lines.where(), "unexpected data after the " + std::to_string(nf) + " declared faces");
    return mesh.finish();
}

// ---------------------------------------------------------------------------------------- OBJ

MeshArrays read_obj(const std::string& path, const std::string& text) {
    LineReader lines(text, '#');
    MeshBuilder mesh(path);
    std::string_view line, token;
    std::vector<long long> polygon;
    while (lines.next(line)) {
        next_token(line, token);
        if (token == "v") {
            double c[3];
            for (double& x : c) {
                if (!next_token(line, token)) fail(path, lines.where(), "vertex has fewer than 3 coordinates");
                if (!parse_double(token, x)) fail(path, lines.where(), "bad number " + quoted(token));
            }
            mesh.add_vertex(c[0], c[1], c[2], lines.where());
        } else if (token == "f") {
            polygon.clear();
            while (next_token(line, token)) {
                // v, v/vt, v//vn or v/vt/vn: only the position index matters.
                const std::string_view v = token.substr(0, token.find('/'));
                long long index = 0;
                if (!parse_int(v, index) || index == 0) fail(path, lines.where(), "bad vertex index " + quoted(token));
                const long long n = mesh.vertex_count();
                if (index > n || index < -n)
                    fail(
                        path, lines.where(),
                        "vertex index " + std::to_string(index) + " out of range (" + std::to_string(n) + " vertices)");
                polygon.push_back(index > 0 ? index - 1 : n + index);
            }
            mesh.add_polygon(polygon, lines.where(), 1);
        }
    }
    return mesh.finish();
}

// ---------------------------------------------------------------------------------------- PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view name, PlyType& t) {
    static const std::pair<const char*, PlyType> names[] = {
        {"char", PlyType::i8},   {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
        {"short", PlyType::i16}, {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
        {"int", PlyType::i32},   {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
        {"float", PlyType::f32}, {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
    for (const auto& [n, type] : names)
        if (name == n) {
            t = type;
            return true;
        }
    return false;
}

size_t ply_size(PlyType t) {
    switch (t) {
        case PlyType::i8:
        case PlyType::u8:
            return 1;
        case PlyType::i16:
        case PlyType::u16:
            return 2;
        case PlyType::i32:
        case PlyType::u32:
        case PlyType::f32:
            return 4;
        case PlyType::f64:
            return 8;
    }
    return 0;
}

bool ply_is_integer(PlyType t) { return t != PlyType::f32 && t != PlyType::f64; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::f32;
    bool is_list = false;
    PlyType count_type = PlyType::u8;
};

struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { ascii, little_endian, big_endian };

// Reads the scalar values of the body, ascii or binary, as doubles (exact for every PLY type).
class PlyReader {
public:
    PlyReader(const std::string& path, const std::string& text, size_t begin, PlyFormat format, size_t header_lines)
        : path_(path), text_(text), pos_(begin), format_(format), line_(header_lines + 1) {}

    size_t remaining() const { return text_.size() - pos_; }
    bool ascii() const { return format_ == PlyFormat::ascii; }
    std::string where() const { return ascii() ? line_at(line_) : "byte " + std::to_string(pos_); }

    double read(PlyType t) { return ascii() ? read_ascii(t) : read_binary(t); }

private:
    double read_ascii(PlyType t) {
        while (pos_ < text_.size() && (is_space(text_[pos_]) || text_[pos_] == '\n')) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == text_.size()) fail(path_, where(), "the data ends early (truncated file)");
        size_t end = pos_;
        while (end < text_.size() && !is_space(text_[end]) && text_[end] != '\n') ++end;
        const std::string_view token = std::string_view(text_).substr(pos_, end - pos_);
        pos_ = end;
        double x = 0;
        if (!parse_double(token, x) || (ply_is_integer(t) && x != std::floor(x)))
            fail(path_, where(), "bad number " + quoted(token));
        return x;
    }

    double read_binary(PlyType t) {
        const size_t n = ply_size(t);
        if (remaining() < n) fail(path_, where(), "the data ends early (truncated file)");
        unsigned char b[8];
        std::memcpy(b, text_.data() + pos_, n);
        pos_ += n;
        const uint16_t probe = 1;
        const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
        if (host_little != (format_ == PlyFormat::little_endian)) std::reverse(b, b + n);
        switch (t) {
            case PlyType::i8:
                return get<int8_t>(b);
            case PlyType::u8:
                return get<uint8_t>(b);
            case PlyType::i16:
                return get<int16_t>(b);
            case PlyType::u16:
                return get<uint16_t>(b);
            case PlyType::i32:
                return get<int32_t>(b);
            case PlyType::u32:
                return get<uint32_t>(b);
            case PlyType::f32:
                return get<float>(b);
            case PlyType::f64:
                return get<double>(b);
        }
        return 0;
    }

    template <class T>
    static double get(const unsigned char* b) {
        T v;
        std::memcpy(&v, b, sizeof v);
        return static_cast<double>(v);
    }

    const std::string& path_;
    const std::string& text_;
    size_t pos_;
    PlyFormat format_;
    size_t line_;
};

MeshArrays read_ply(const std::string& path, const std::string& text) {
    // The header is text up to and including the "end_header" line.
    size_t pos = 0, line_no = 0;
    bool have_format = false;
    PlyFormat format = PlyFormat::ascii;
    std::vector<PlyElement> elements;
    for (bool done = false; !done;) {
        if (pos >= text.size()) fail(path, line_at(line_no), "the header has no end_header line");
        size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        std::string_view line = std::string_view(text).substr(pos, end - pos), token;
        pos = end + 1;
        ++line_no;
        const std::string where = line_at(line_no);
        next_token(line, token);
        if (line_no == 1) {
            if (token != "ply") fail(path, where, "expected 'ply' as the first line");
        } else if (token == "format") {
            next_token(line, token);
            if (token == "ascii")
                format = PlyFormat::ascii;
            else if (token == "binary_little_endian")
                format = PlyFormat::little_endian;
            else if (token == "binary_big_endian")
                format = PlyFormat::big_endian;
            else
                fail(path, where, "unknown format " + quoted(token));
            have_format = true;
        } else if (token == "element") {
            PlyElement e;
            std::string_view count;
            if (!next_token(line, token) || !next_token(line, count) || !parse_int(count, e.count) || e.count < 0)
                fail(path, where, "expected 'element <name> <count>'");
            e.name = std::string(token);
            elements.push_back(std::move(e));
        } else if (token == "property") {
            if (elements.empty()) fail(path, where, "property before any element");
            PlyProperty p;
            next_token(line, token);
            if (token == "list") {
                p.is_list = true;
                if (!next_token(line, token) || !ply_type(token, p.count_type) || !ply_is_integer(p.count_type))
                    fail(path, where, "bad list count type " + quoted(token));
                next_token(line, token);
            }
            if (!ply_type(token, p.type)) fail(path, where, "unknown property type " + quoted(token));
            if (!next_token(line, token)) fail(path, where, "property without a name");
            p.name = std::string(token);
            elements.back().properties.push_back(std::move(p));
        } else if (token == "end_header") {
            done = true;
        } else if (token != "comment" && token != "obj_info" && !token.empty()) {
            fail(path, where, "unexpected header line starting with " + quoted(token));
        }
    }
    if (!have_format) fail(path, "", "the header has no format line");

    PlyReader data(path, text, std::min(pos, text.size()), format, line_no);
    MeshBuilder mesh(path);
    std::vector<long long> polygon;
    for (const PlyElement& e : elements) {
        if (e.properties.empty()) continue;
        // Every instance takes at least this many bytes (ascii: a digit and a separator per value),
        // so a larger count is a lie; checking it first keeps reserve() proportional to the file.
        size_t min_bytes = 0;
        for (const PlyProperty& p : e.properties)
            min_bytes += data.ascii() ? 2 : ply_size(p.is_list ? p.count_type : p.type);
        if (static_cast<unsigned long long>(e.count) > (data.remaining() + 1) / min_bytes)
            fail(path, data.where(),
                 "the header declares " + std::to_string(e.count) + " " + e.name + " elements but only " +
                     std::to_string(data.remaining()) + " bytes of data follow");
        const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
        int xyz_slot[3] = {-1, -1, -1}, index_slot = -1;
        for (size_t k = 0; k < e.properties.size(); ++k) {
            const PlyProperty& p = e.properties[k];
            for (int c = 0; c < 3; ++c)
                if (is_vertex && !p.is_list && p.name == std::string(1, static_cast<char>('x' + c)))
                    xyz_slot[c] = int(k);
            if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) index_slot = int(k);
        }
        if (is_vertex && (xyz_slot[0] < 0 || xyz_slot[1] < 0 || xyz_slot[2] < 0))
            fail(path, "", "element vertex lacks one of the properties x, y, z");
        if (is_face && index_slot < 0) fail(path, "", "element face lacks a vertex_indices list");
        if (is_vertex) mesh.reserve(static_cast<size_t>(e.count), 0);

        for (long long i = 0; i < e.count; ++i) {
            double xyz[3] = {0, 0, 0};
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const PlyProperty& p = e.properties[k];
                if (!p.is_list) {
                    const double v = data.read(p.type);
                    for (int c = 0; c < 3; ++c)
                        if (xyz_slot[c] == int(k)) xyz[c] = v;
                    continue;
                }
                const double n = data.read(p.count_type);
                if (n < 0) fail(path, data.where(), e.name + " " + std::to_string(i) + ": negative list length");
                const bool keep = int(k) == index_slot;
                if (keep) polygon.clear();
                // Each item consumes input, so a huge bogus length ends in "truncated", not a hang.
                for (double j = 0; j < n; ++j) {
                    const double v = data.read(p.type);
                    if (keep) polygon.push_back(static_cast<long long>(std::clamp(v, -1.0, 4e9)));
                }
            }
            if (is_vertex) mesh.add_vertex(xyz[0], xyz[1], xyz[2], data.where());
            if (is_face) mesh.add_polygon(polygon, data.where());
        }
    }
    return mesh.finish();
}

// ---------------------------------------------------------------------------------------- STL

// STL stores a position per triangle corner; equal positions become one vertex.
class VertexMerger {
public:
    explicit VertexMerger(MeshBuilder& mesh) : mesh_(mesh) {}

    long long add(double x, double y, double z, const std::string& where) {
        // Adding 0.0 turns -0.0 into +0.0, so that equal values have equal bits.
        const Key key{x + 0.0, y + 0.0, z + 0.0};
        const auto [it, inserted] = index_.try_emplace(key, mesh_.vertex_count());
        if (inserted) mesh_.add_vertex(x, y, z, where);
        return it->second;
    }

private:
    struct Key {
        double c[3];
        bool operator==(const Key& o) const { return c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2]; }
    };
    struct Hash {
        size_t operator()(const Key& k) const {
            uint64_t h = 1469598103934665603ull;
            for (double d : k.c) {
                uint64_t bits;
                std::memcpy(&bits, &d, sizeof bits);
                h = (h ^ bits) * 1099511628211ull;
                h ^= h >> 29;
            }
            return static_cast<size_t>(h);
        }
    };
    MeshBuilder& mesh_;
    std::unordered_map<Key, int, Hash> index_;
};

MeshArrays read_stl_binary(const std::string& path, const std::string& text, uint32_t n) {
    MeshBuilder mesh(path);
    mesh.reserve(n / 2 + 3, n);
    VertexMerger merger(mesh);
    std::vector<long long> tri(3);
    const auto read_float = [&](size_t at) {
        unsigned char b[4];
        std::memcpy(b, text.data() + at, 4);
        uint32_t bits = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
        float f;
        std::memcpy(&f, &bits, 4);
        return static_cast<double>(f);
    };
    for (uint32_t t = 0; t < n; ++t) {
        const size_t base = 84 + 50 * size_t(t) + 12;  // skip the normal
        const std::string where = "triangle " + std::to_string(t);
        for (int k = 0; k < 3; ++k) {
            const size_t at = base + 12 * size_t(k);
            tri[k] = merger.add(read_float(at), read_float(at + 4), read_float(at + 8), where);
        }
        mesh.add_polygon(tri, where);
    }
    return mesh.finish();
}

MeshArrays read_stl_ascii(const std::string& path, const std::string& text) {
    LineReader lines(text, '\0');
    MeshBuilder mesh(path);
    VertexMerger merger(mesh);
    std::string_view line, token;
    std::vector<long long> polygon;
    bool in_solid = false, in_facet = false;
    while (lines.next(line)) {
        next_token(line, token);
        if (token == "solid" && !in_solid) {
            in_solid = true;
        } else if (!in_solid) {
            fail(path, lines.where(), "expected 'solid', found " + quoted(token));
        } else if (token == "facet" && !in_facet) {
            in_facet = true;
            polygon.clear();
        } else if (token == "vertex" && in_facet) {
            double c[3];
            for (double& x : c) {
                if (!next_token(line, token)) fail(path, lines.where(), "vertex has fewer than 3 coordinates");
                if (!parse_double(token, x)) fail(path, lines.where(), "bad number " + quoted(token));
            }
            polygon.push_back(merger.add(c[0], c[1], c[2], lines.where()));
        } else if (token == "endfacet" && in_facet) {
            mesh.add_polygon(polygon, lines.where());
            in_facet = false;
        } else if (token == "endsolid" && !in_facet) {
            in_solid = false;
        } else if ((token != "outer" && token != "endloop") || !in_facet) {
            fail(path, lines.where(), "unexpected " + quoted(token));
        }
    }
    if (in_facet) fail(path, lines.where(), "the file ends inside a facet (truncated file)");
    return mesh.finish();
}

MeshArrays read_stl(const std::string& path, const std::string& text) {
    // Binary files may start with "solid" too, so the size decides.
    std::string size_problem = "size " + std::to_string(text.size()) + " is below the 84-byte header";
    if (text.size() >= 84) {
        const auto* b = reinterpret_cast<const unsigned char*>(text.data() + 80);
        const uint32_t n = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
        if (text.size() == 84 + 50 * uint64_t(n)) return read_stl_binary(path, text, n);
        size_problem = "size " + std::to_string(text.size()) + " is not 84 + 50 x " + std::to_string(n) + " triangles";
    }
    // A NUL byte means a damaged binary file rather than text.
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || text.compare(first, 5, "solid") != 0 || text.find('\0') != std::string::npos)
        fail(path, "", "neither binary STL (" + size_problem + ") nor ascii STL");
    return read_stl_ascii(path, text);
}

// ---------------------------------------------------------------------------------------- writing

// Runs `body` on `path.tmp` and renames it to `path` only when everything went well.
void write_atomically(const std::string& path, const std::function<void(std::FILE*)>& body) {
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot create " + tmp + ": " + std::strerror(errno));
    try {
        body(f);
    } catch (...) {
        std::fclose(f);
        std::remove(tmp.c_str());
        throw;
    }
    const bool write_failed = std::ferror(f) != 0;
    const int saved_errno = errno;
    if (std::fclose(f) != 0 || write_failed) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": write failed: " + std::strerror(write_failed ? saved_errno : errno));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot rename " + tmp + " into place: " + std::strerror(e));
    }
}

void write_vertices(std::FILE* f, const Points& V, const char* prefix) {
    for (Eigen::Index i = 0; i < V.rows(); ++i)
        std::fprintf(f, "%s%.17g %.17g %.17g\n", prefix, V(i, 0), V(i, 1), V(i, 2));
}

void put_u32(std::FILE* f, uint32_t v) {
    const unsigned char b[4] = {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
    std::fwrite(b, 1, 4, f);
}

void put_float(std::FILE* f, double d) {
    const float x = static_cast<float>(d);
    uint32_t bits;
    std::memcpy(&bits, &x, 4);
    put_u32(f, bits);
}

void write_stl(std::FILE* f, const Points& V, const Faces& F) {
    char header[80] = {};
    std::snprintf(header, sizeof header, "binary STL written by Live-wire Remesh");
    std::fwrite(header, 1, sizeof header, f);
    put_u32(f, static_cast<uint32_t>(F.rows()));
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
        const Vec3 a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
        Vec3 n = (b - a).cross(c - a);
        const double len = n.norm();
        if (len > 0) n /= len;
        for (int k = 0; k < 3; ++k) put_float(f, n[k]);
        for (const Vec3* p : {&a, &b, &c})
            for (int k = 0; k < 3; ++k) put_float(f, (*p)[k]);
        const unsigned char attribute[2] = {0, 0};
        std::fwrite(attribute, 1, 2, f);
    }
}

}  // namespace

MeshArrays read_mesh(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
        fail(path, "", "unknown extension '" + ext + "' (expected off, obj, ply or stl)");
    const std::string text = read_whole_file(path);
    if (ext == "off") return read_off(path, text);
    if (ext == "obj") return read_obj(path, text);
    if (ext == "ply") return read_ply(path, text);
    return read_stl(path, text);
}

void write_mesh(const std::string& path, const Points& V, const Faces& F) {
    const std::string ext = lower_extension(path);
    if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
        fail(path, "", "unknown extension '" + ext + "' (expected off, obj, ply or stl)");
    for (Eigen::Index t = 0; t < F.rows(); ++t)
        for (int k = 0; k < 3; ++k)
            if (F(t, k) < 0 || F(t, k) >= V.rows())
                fail(path, "face " + std::to_string(t),
                     "vertex index " + std::to_string(F(t, k)) + " out of range (" + std::to_string(V.rows()) +
                         " vertices)");
    write_atomically(path, [&](std::FILE* f) {
        if (ext == "off") {
            std::fprintf(f, "OFF\n%lld %lld 0\n", (long long)V.rows(), (long long)F.rows());
            write_vertices(f, V, "");
            for (Eigen::Index t = 0; t < F.rows(); ++t) std::fprintf(f, "3 %d %d %d\n", F(t, 0), F(t, 1), F(t, 2));
        } else if (ext == "obj") {
            write_vertices(f, V, "v ");
            for (Eigen::Index t = 0; t < F.rows(); ++t)
                std::fprintf(f, "f %d %d %d\n", F(t, 0) + 1, F(t, 1) + 1, F(t, 2) + 1);
        } else if (ext == "ply") {
            std::fprintf(f,
                         "ply\nformat ascii 1.0\nelement vertex %lld\nproperty double x\nproperty double y\n"
                         "property double z\nelement face %lld\nproperty list uchar int vertex_indices\nend_header\n",
                         (long long)V.rows(), (long long)F.rows());
            write_vertices(f, V, "");
            for (Eigen::Index t = 0; t < F.rows(); ++t) std::fprintf(f, "3 %d %d %d\n", F(t, 0), F(t, 1), F(t, 2));
        } else {
            write_stl(f, V, F);
        }
    });
}

}  // namespace lwr
