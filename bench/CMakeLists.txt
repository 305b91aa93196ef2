# Benchmarks that print figures (not pass/fail): the shell obstacle course of docs/validation.md.
add_executable(shell_obstacle_course shell_obstacle_course.cpp)
target_link_libraries(shell_obstacle_course PRIVATE thinwall_internal)
target_include_directories(shell_obstacle_course PRIVATE ${PROJECT_SOURCE_DIR}/tests/c)

# Model build stage timings on capped cylinders of 2k, 12k and 50k vertices.
add_executable(model_assembly model_assembly.cpp)
target_link_libraries(model_assembly PRIVATE thinwall_internal)

# What the pinch pairs cost the factor by pattern (now, a normal-aligned basis, none): issue 9.
add_executable(pair_pattern_flops pair_pattern_flops.cpp)
target_link_libraries(pair_pattern_flops PRIVATE thinwall_internal)
