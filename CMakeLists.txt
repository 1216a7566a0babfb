cmake_minimum_required(VERSION 3.18)
project(livewire_remesh LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LWR_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LWR_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LWR_BUILD_PYTHON "Build the Python module _native and the add-on zip (needs pybind11)" ON)
option(LWR_BUILD_TESTS "Build the C++ tests (needs GoogleTest)" ON)
option(LWR_BENCH "Build the benchmark programs (the CGAL peer when CGAL is found)" ON)

if(LWR_SANITIZE OR LWR_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LWR_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wno-unused-parameter)
endif()

# Eigen 3.3 or newer; Eigen 5's version file refuses a request for 3.x, so the floor is checked here.
find_package(Eigen3 REQUIRED NO_MODULE)
if(Eigen3_VERSION VERSION_LESS 3.3)
  message(FATAL_ERROR "Eigen ${Eigen3_VERSION} found; 3.3 or newer is needed")
endif()
find_package(Threads REQUIRED)

# The core: geometry only, no Python, no Blender. Sources are listed, so that a new file is a
# visible change of the build.
set(LWR_CORE_SOURCES
  ${CMAKE_SOURCE_DIR}/native/curvature/curvature.cpp
  ${CMAKE_SOURCE_DIR}/native/io/mesh_io.cpp
  ${CMAKE_SOURCE_DIR}/native/livewire/livewire.cpp
  ${CMAKE_SOURCE_DIR}/native/livewire/metric.cpp
  ${CMAKE_SOURCE_DIR}/native/measures/hausdorff.cpp
  ${CMAKE_SOURCE_DIR}/native/measures/quality.cpp
  ${CMAKE_SOURCE_DIR}/native/measures/triangle_quality.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/creases.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/orientation.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/polygon.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/primitives.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/repair.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/surface_mesh.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/transfer.cpp
  ${CMAKE_SOURCE_DIR}/native/mesh/validate.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/error_bound.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/error_control.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/local_editing.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/options.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/quality_optimization.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/remeshing.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/segment_remeshing.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/sizing.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/small_angle_removal.cpp
  ${CMAKE_SOURCE_DIR}/native/remeshing/tangential_smoothing.cpp
  ${CMAKE_SOURCE_DIR}/native/segmentation/cut.cpp
  ${CMAKE_SOURCE_DIR}/native/segmentation/embedding.cpp
  ${CMAKE_SOURCE_DIR}/native/segmentation/refine.cpp
  ${CMAKE_SOURCE_DIR}/native/segmentation/segmentation.cpp
  ${CMAKE_SOURCE_DIR}/native/spatial/aabb_tree.cpp)
add_library(lwr_core STATIC ${LWR_CORE_SOURCES})
target_include_directories(lwr_core PUBLIC ${CMAKE_SOURCE_DIR}/native)
target_link_libraries(lwr_core PUBLIC Eigen3::Eigen Threads::Threads)

if(LWR_FUZZ)
  # A fuzzing build is the core plus the fuzz targets only.
  add_subdirectory(tests/fuzz)
  return()
endif()

if(LWR_BUILD_PYTHON)
  # The Python module, placed inside the add-on package (or LWR_MODULE_DIR, for a sanitizer build
  # that must not replace the Release module). Blender 3.4 on Debian runs /usr/bin/python3.
  set(LWR_MODULE_DIR ${CMAKE_SOURCE_DIR}/addon/livewire_remesh CACHE PATH "Where the _native module goes")
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  set(LWR_PY_SOURCES
    ${CMAKE_SOURCE_DIR}/native/python/arrays.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_io.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_livewire.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_measures.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_mesh.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_options.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_remeshing.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_segmentation.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_small_angles.cpp
    ${CMAKE_SOURCE_DIR}/native/python/bind_spatial.cpp
    ${CMAKE_SOURCE_DIR}/native/python/module.cpp)
  pybind11_add_module(_native ${LWR_PY_SOURCES})
  target_link_libraries(_native PRIVATE lwr_core)
  set_target_properties(_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LWR_MODULE_DIR})

  # The add-on as the zip that Blender's "Install from file" takes: the package folder with the
  # compiled module of this build and every other one placed beside it (tests/matrix.sh copies in
  # those built for the other Blenders' Pythons; the ABI tag in each name lets Python pick), no caches.
  file(GLOB LWR_ADDON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}/addon
       ${CMAKE_SOURCE_DIR}/addon/livewire_remesh/*.py ${CMAKE_SOURCE_DIR}/addon/livewire_remesh/*.toml
       ${CMAKE_SOURCE_DIR}/addon/livewire_remesh/*.md ${CMAKE_SOURCE_DIR}/addon/livewire_remesh/_native.*.so)
  list(REMOVE_ITEM LWR_ADDON_FILES livewire_remesh/_native.${Python3_SOABI}.so)
  add_custom_target(addon_zip ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/dist
    COMMAND ${CMAKE_COMMAND} -E tar cf ${CMAKE_BINARY_DIR}/dist/livewire_remesh.zip --format=zip --
            ${LWR_ADDON_FILES} livewire_remesh/$<TARGET_FILE_NAME:_native>
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/addon
    DEPENDS _native
    COMMENT "Packaging the add-on into ${CMAKE_BINARY_DIR}/dist/livewire_remesh.zip")
endif()

if(LWR_BUILD_TESTS)
  # C++ tests.
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(LWR_TEST_SOURCES
    ${CMAKE_SOURCE_DIR}/tests/native/test_aabb_tree.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_curvature.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_error_bound_coarse.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_error_bound_features.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_features_kept.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_fuzz_findings.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_livewire.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_local_editing.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_mesh_io.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_orientation.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_parallel.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_polygon.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_quality.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_ray_cast.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_real_meshes.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_remeshing.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_repair.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_segmentation.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_sizing.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_small_angles.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_surface_mesh.cpp
    ${CMAKE_SOURCE_DIR}/tests/native/test_validate.cpp)
  add_executable(native_tests ${LWR_TEST_SOURCES})
  target_link_libraries(native_tests PRIVATE lwr_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(native_tests PRIVATE LWR_MESH_DIR="${CMAKE_SOURCE_DIR}/../shared/data/meshes")
  gtest_discover_tests(native_tests DISCOVERY_TIMEOUT 60)
endif()

if(LWR_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
