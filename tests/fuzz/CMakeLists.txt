# libFuzzer targets: one executable per tests/fuzz/fuzz_*.cpp, seed corpus in corpus/<target>/.
file(GLOB LWR_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${LWR_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lwr_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
