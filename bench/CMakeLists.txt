# Benchmarks. bench_remesh_cgal compares our uniform remesher, and our whole pipeline, with CGAL's
# isotropic_remeshing.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(bench_remesh_cgal bench_remesh_cgal.cpp)
  target_link_libraries(bench_remesh_cgal PRIVATE lwr_core CGAL::CGAL)
  target_compile_definitions(bench_remesh_cgal PRIVATE LWR_MESH_DIR="${CMAKE_SOURCE_DIR}/../shared/data/meshes")
  target_include_directories(bench_remesh_cgal PRIVATE ${CMAKE_SOURCE_DIR}/tests/native)  # section_curve.h
endif()

# Live-wire speed per stage (bench/README.md, live-wire section).
add_executable(bench_livewire bench_livewire.cpp)
target_link_libraries(bench_livewire PRIVATE lwr_core)
target_compile_definitions(bench_livewire PRIVATE LWR_MESH_DIR="${CMAKE_SOURCE_DIR}/../shared/data/meshes")
