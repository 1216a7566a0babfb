# libFuzzer targets: one executable per fuzz_<name>.cpp, seed corpus in corpus/<target>/.
foreach(name fuzz_mesh fuzz_read_mesh fuzz_remesh fuzz_segment fuzz_trace)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE lwr_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
