# An outside project against an installed pips (scripts/test_install): every installed header
# compiles on its own, so the install rules (cmake/install.cmake) miss none that another needs.
cmake_minimum_required(VERSION 3.25)
project(pips_install_check LANGUAGES CXX)

find_package(pips 0.1 CONFIG REQUIRED)

file(GLOB_RECURSE headers RELATIVE ${pips_INCLUDE_DIR} CONFIGURE_DEPENDS ${pips_INCLUDE_DIR}/*.h)
list(LENGTH headers count)
if(count LESS 10)
  message(FATAL_ERROR "only ${count} headers under ${pips_INCLUDE_DIR}")
endif()
set(sources)
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER ${header} name)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/alone/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n")
  list(APPEND sources ${source})
endforeach()
add_library(each_header_alone OBJECT ${sources})
target_compile_features(each_header_alone PRIVATE cxx_std_20)
target_link_libraries(each_header_alone PRIVATE pips::scene)
message(STATUS "pips install check: ${count} headers")
