# libthinwall: one shared library; the C ABI in include/thinwall is its only door.
find_package(fcl REQUIRED)
find_package(ccd QUIET)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(OPENBLAS_LIBRARY openblas REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
find_path(QHULL_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)

file(GLOB_RECURSE TW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The sources compile once; the shared library (the product) and a static archive (for the
# internal C++ unit tests, which may reach inside) are both made from the same objects.
add_library(thinwall_objects OBJECT ${TW_SOURCES})
target_include_directories(thinwall_objects
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
          ${CHOLMOD_INCLUDE_DIR} ${NANOFLANN_INCLUDE_DIR} ${QHULL_INCLUDE_DIR})
target_link_libraries(thinwall_objects PUBLIC
  Eigen3::Eigen fcl urdfdom::urdfdom_model assimp::assimp embree CGAL::CGAL TBB::tbb
  ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${OPENBLAS_LIBRARY} ${QHULL_R_LIBRARY} Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(thinwall_objects PRIVATE
  TW_LIBRARY_VERSION="${PROJECT_VERSION}" TW_BUILD_PLUGIN_DIR="${TW_PLUGIN_OUTPUT_DIR}")
target_compile_options(thinwall_objects PRIVATE -Wall -Wextra -Wno-unused-parameter)
# Only the tw_ symbols of the ABI are exported from the shared library.
set_target_properties(thinwall_objects PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(thinwall SHARED $<TARGET_OBJECTS:thinwall_objects>)
target_link_libraries(thinwall PRIVATE thinwall_objects)
target_include_directories(thinwall PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(thinwall PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

add_library(thinwall_internal STATIC $<TARGET_OBJECTS:thinwall_objects>)
target_link_libraries(thinwall_internal PUBLIC thinwall_objects)

install(TARGETS thinwall LIBRARY DESTINATION lib)
install(DIRECTORY include/thinwall DESTINATION include)
