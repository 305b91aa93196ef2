# libFuzzer targets (clang only: configure with CC=clang-14 CXX=clang++-14 -DTW_FUZZ=ON; see
# docs/fuzzing.md). The library is built with ASan + UBSan + fuzzer coverage; each target links
# the static archive so it may also reach inside (the plugin answer check).
set(TW_FUZZ_TARGETS fuzz_mesh fuzz_mesh_assimp fuzz_urdf fuzz_twmap fuzz_plugin_answer)
foreach(name ${TW_FUZZ_TARGETS})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE thinwall_internal)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${TW_FUZZ_TARGETS})
