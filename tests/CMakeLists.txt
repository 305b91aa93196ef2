# C/C++ tests (GoogleTest, one ctest entry per test case).
#   tests/c/abi_*.cpp|.c   use the shared library through the C ABI only;
#   tests/c/internal_*.cpp are C++ unit tests that may reach inside (static archive).
find_package(GTest REQUIRED)
include(GoogleTest)

set(TW_ASSETS_DIR "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH "Third-party test assets")

file(GLOB TW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/*.cpp)
foreach(source ${TW_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name MATCHES "^internal_")
    target_link_libraries(${name} PRIVATE thinwall_internal GTest::gtest_main)
  else()
    target_link_libraries(${name} PRIVATE thinwall GTest::gtest_main ${CMAKE_DL_LIBS})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/c)
  target_compile_definitions(${name} PRIVATE
    TW_ASSETS_DIR="${TW_ASSETS_DIR}"
    TW_PLUGIN_DIR="${TW_PLUGIN_OUTPUT_DIR}" TW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# The public header must compile as plain C.
add_executable(abi_header_is_c ${CMAKE_CURRENT_SOURCE_DIR}/c/header_is_c.c)
target_link_libraries(abi_header_is_c PRIVATE thinwall)
if(TW_SANITIZE)
  # clang's C driver leaves out the C++ half of the UBSan runtime the library's checks call.
  set_target_properties(abi_header_is_c PROPERTIES LINKER_LANGUAGE CXX)
endif()
add_test(NAME abi_header_is_c COMMAND abi_header_is_c)
