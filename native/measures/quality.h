// Whole-mesh quality report with the columns of the paper's Tables 1-3.
#pragma once

#include "mesh/types.h"

namespace lwr {

class SurfaceMesh;

struct QualityReport {
    int vertices = 0;
    int faces = 0;
    double q_min = 0, q_avg = 0;
    double angle_min = 0;            //!< degrees, smallest angle in the mesh
    double angle_min_avg = 0;        //!< degrees, mean over triangles of their smallest angle
    double angle_max = 0;            //!< degrees, largest angle in the mesh
    double small_angle_percent = 0;  //!< share of triangles with an angle below kSmallAngleDeg
    double ar_max = 0, ar_avg = 0;
    double regular_percent = 0;  //!< share of vertices of valence 5, 6 or 7
};

//! \pre every index of F is in [0, V.rows()). Unreferenced vertices count as irregular.
//! \throw std::invalid_argument for an index out of range
QualityReport quality(const Points& V, const Faces& F);

//! Smallest angle of every face, degrees.
Eigen::VectorXd face_min_angles(const Points& V, const Faces& F);

//! Largest angle of every face, degrees.
Eigen::VectorXd face_max_angles(const Points& V, const Faces& F);

//! Vertex valence (number of distinct neighbours) from the face array.
Eigen::VectorXi vertex_valences(int n_vertices, const Faces& F);

//! Length of the bounding-box diagonal.
double bounding_box_diagonal(const Points& V);

//! Mean length of the mesh's (not deleted) edges; 0 without edges.
double mean_edge_length(const SurfaceMesh& m);

//! Throws std::invalid_argument if a face index is outside [0, n_vertices).
void check_face_indices(int n_vertices, const Faces& F);

}  // namespace lwr
