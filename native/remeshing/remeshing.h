// Isotropic remeshing, uniform or curvature-adaptive, after Dunyach, Vanderhaeghe, Barthe and
// Botsch, "Adaptive remeshing for real-time mesh deformation" (EG 2013), with the constraints
// the pipeline needs: locked vertices, constrained edges (features, label boundaries, borders).
#pragma once

#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "remeshing/defaults.h"

namespace lwr {

struct RemeshOptions {
    enum class Mode { Uniform, Adaptive };
    Mode mode = Mode::Uniform;
    //! Uniform: the target edge length. 0 -> chosen from target_vertices when that is > 0,
    //! else the mean input edge length.
    double target_edge_length = 0;
    //! Uniform, when target_edge_length == 0: aim at about this many vertices (the length is
    //! estimated from the area, then corrected from the vertex count during the iterations);
    //! more where the error control needs them (see max_error). At most kMaxTargetVertices.
    int target_vertices = 0;
    //! Adaptive: the approximation error eps of the sizing field. 0 -> 0.001 * bbox diagonal.
    double tolerance = 0;
    //! Adaptive clamps of the sizing field (error control too stays above min_edge_length).
    //! 0 -> 0.002 resp. 0.05 * bbox diagonal.
    double min_edge_length = 0, max_edge_length = 0;
    //! Error control (both modes): after each iteration but the last three, the distance from
    //! the input's vertices and edge midpoints to the remesh is measured, and the sizing field
    //! (on the input) shrinks where it exceeds 0.4 * max_error, by sqrt(target / distance),
    //! graded so that lengths change smoothly; uniform mode with target_vertices keeps the
    //! count by rescaling all lengths. Where the count cannot meet the bound, only the worst
    //! 10% of the samples refine per iteration (the error evens out), and where the largest
    //! distance of one of the last two measurements exceeds 1.5 * max_error the count aimed at
    //! grows by its ratio to max_error (at most 2x per measurement: the bound wins over the
    //! count; report.vertex_goal).
    //! A goal, not a guarantee: the report says what was measured. 0 -> 0.002 * bbox diagonal; infinity -> no error
    //! control (plain RAR).
    double max_error = 0;
    int iterations = kDefaultIterations;  //!< in [1, kMaxIterations]
    //! > 0: edges whose faces' normals differ by more than this (degrees) are constrained too.
    double feature_angle_deg = 0;
    //! Project moved and new vertices back onto the input surface (constraint vertices onto
    //! the input's constraint lines). Without it vertices stay in their tangent planes.
    bool project = true;
    Progress progress;  //!< called a few times per iteration; false -> Cancelled
};

struct RemeshReport {
    int iterations_done = 0;
    //! Uniform: the final base length (error control shortens edges locally); adaptive: the
    //! mean edge length of the result.
    double target_edge_length = 0;
    double tolerance = 0;                             //!< adaptive: the eps used
    double min_edge_length = 0, max_edge_length = 0;  //!< adaptive: the clamps used
    int input_vertices = 0, output_vertices = 0;
    //! Uniform with target_vertices: the count steered at in the end, above target_vertices
    //! where the error bound needed more vertices (0 otherwise).
    int vertex_goal = 0;
    int constrained_edges = 0;  //!< constrained edges of the input (features, label boundaries, borders)
    int fixed_vertices = 0;     //!< locked vertices and corners of the input
    //! Of those, the corners (corner_vertices()) not locked by the caller, plus the cone points
    //! pinned during the run (see remesh()).
    int corners = 0;
    double min_angle = 0;  //!< degrees, smallest angle of the result
    double max_error = 0;  //!< the bound used (infinity: no error control)
    //! The largest distance from an input sample to the remesh at the last error measurement
    //! (0 when none was made), and the samples then over the target 0.4 * max_error.
    double measured_error = 0;
    int samples_over_target = 0;
    //! A split pass stopped at its vertex budget (twice what the sizing field asks for): a mesh
    //! whose splits did not shorten its edges.
    bool vertex_cap_reached = false;
    double seconds = 0;
};

//! Remeshes `mesh` in place: split long edges, collapse short ones, flip towards valence 6
//! (4 on borders) and better angles, tangential smoothing and projection, `iterations` times.
//!
//! Constraints: locked vertices never move and are never removed. Constrained edges are the
//! input's feature edges, edges between faces of different labels, border edges, and sharp edges
//! (feature_angle_deg > 0); all of them are flagged as features in the result. They are never
//! flipped, may be split (the halves stay constrained) and collapse only along their line.
//! Vertices with two constrained edges slide along their line (projected onto the input's
//! polyline); other vertices on constrained edges and corners (corner_vertices(): a border or a
//! flagged line turning by more than kCornerTurnDeg) are fixed like locked vertices. With error
//! control, a tall cone point of the input (cone_vertices() higher than 5 * max_error over its
//! neighbours) that a measurement finds cut by more than the error target, and no nearer than
//! at the measurement before, gets the nearest free vertex moved onto it and fixed there:
//! shorter edges do not reduce that distance. Corners are unlocked in the result. Face
//! labels survive.
//!
//! \throw std::invalid_argument for a mesh without faces or invalid options (naming the option),
//!        or when the target length would give an unreasonable number of vertices (> 2e7).
//! \throw Cancelled when options.progress returns false; `mesh` is then unchanged.
RemeshReport remesh(SurfaceMesh& mesh, const RemeshOptions& options);

//! remesh() without the copy that keeps `mesh` unchanged on an exception (the input would be
//! held twice, ~80 bytes per input vertex): then `mesh` is left partly remeshed. For callers that
//! drop the mesh when it throws.
RemeshReport remesh_in_place(SurfaceMesh& mesh, const RemeshOptions& options);

//! The one check of the options remesh() takes (every remeshing entry point runs it first).
//! \throw std::invalid_argument naming the first bad option and its value
void validate(const RemeshOptions& options);

}  // namespace lwr
