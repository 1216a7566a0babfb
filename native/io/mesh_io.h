// Reading and writing triangle meshes in the common interchange formats.
#pragma once

#include "mesh/types.h"

#include <string>

namespace lwr {

//! Reads the mesh at \p path; the format is chosen by the extension (case-insensitive):
//! .off (also COFF/NOFF/... with extra per-vertex columns), .obj (v and f records),
//! .ply (ascii, binary_little_endian, binary_big_endian) and .stl (ascii or binary; identical
//! vertex positions are merged so that the result is indexed).
//! Polygons with more than 3 vertices are triangulated by triangulate_polygon() (ear clipping:
//! a non-convex polygon never folds). Vertices are kept even when no
//! face uses them (except in STL, where vertices only exist through faces).
//! \throw std::invalid_argument when the file cannot be opened, the extension is unknown, or
//! the content is malformed (truncated data, bad numbers, non-finite coordinates, an index out
//! of range, a face with fewer than 3 vertices, counts that do not match, no faces at all).
//! The message names the file and, where it can, the line (text) or element (binary).
MeshArrays read_mesh(const std::string& path);

//! Writes the mesh to \p path in the format given by the extension: .off, .obj, .ply (ascii)
//! with 17 significant digits, or .stl (binary, single precision as the format demands).
//! The data goes to `path + ".tmp"` first and is renamed into place, so a failure never leaves
//! a half-written file at \p path.
//! \throw std::invalid_argument for an unknown extension or a face index out of range.
//! \throw std::runtime_error naming the path when writing or renaming fails.
void write_mesh(const std::string& path, const Points& V, const Faces& F);

}  // namespace lwr
