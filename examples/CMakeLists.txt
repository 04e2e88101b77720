# pips's examples, built as an outside project against an installed pips (docs/api.md):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-examples
# scripts/test_install does so on every run of scripts/test.
cmake_minimum_required(VERSION 3.25)
project(pips_examples LANGUAGES CXX)

find_package(pips 0.1 CONFIG REQUIRED)

add_executable(trace_mesh trace_mesh/main.cpp)
target_compile_features(trace_mesh PRIVATE cxx_std_20)
target_link_libraries(trace_mesh PRIVATE pips::core)

add_executable(render_file render_file/main.cpp)
target_compile_features(render_file PRIVATE cxx_std_20)
target_link_libraries(render_file PRIVATE pips::scene)
