# libFuzzer targets of the scene readers, built only with PIPS_FUZZ (clang). scripts/test runs
# each for a minute from the seed corpus in corpus/, under AddressSanitizer and UBSan.
#
# The readers are compiled in directly rather than through pips_scene, so that a fuzz build
# needs neither the rest of the scene library nor the core's compiled code.
set(PIPS_SCENE_READER_SOURCES
  ${PROJECT_SOURCE_DIR}/scene/csg_file.cpp
  ${PROJECT_SOURCE_DIR}/scene/description.cpp
  ${PROJECT_SOURCE_DIR}/scene/diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/scene/face_set.cpp
  ${PROJECT_SOURCE_DIR}/scene/iv_convert.cpp
  ${PROJECT_SOURCE_DIR}/scene/iv_fields.cpp
  ${PROJECT_SOURCE_DIR}/scene/iv_lexer.cpp
  ${PROJECT_SOURCE_DIR}/scene/iv_nodes.cpp
  ${PROJECT_SOURCE_DIR}/scene/iv_parser.cpp
  ${PROJECT_SOURCE_DIR}/scene/load.cpp
  ${PROJECT_SOURCE_DIR}/scene/name_flags.cpp
  ${PROJECT_SOURCE_DIR}/scene/obj_file.cpp
  ${PROJECT_SOURCE_DIR}/scene/obj_instance.cpp)
set(PIPS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
# simd/ has GCC-only warning pragmas that clang reports as unknown.
set(PIPS_FUZZ_COMPILE_FLAGS ${PIPS_FUZZ_FLAGS} -Wno-unknown-warning-option)
# The readers once, shared by the three targets.
add_library(pips_fuzz_readers OBJECT ${PIPS_SCENE_READER_SOURCES})
# The OBJ reader's tinyobjloader is Debian's build, not instrumented: a crash in it still ends
# the run, but libFuzzer steers by coverage of our code only.
target_link_libraries(pips_fuzz_readers PUBLIC pips_simd tinyobjloader::tinyobjloader)
target_compile_options(pips_fuzz_readers PUBLIC ${PIPS_FUZZ_COMPILE_FLAGS})
foreach(reader iv csg obj)
  add_executable(pips_fuzz_${reader} ${reader}_fuzz.cpp)
  target_link_libraries(pips_fuzz_${reader} PRIVATE pips_fuzz_readers)
  target_link_options(pips_fuzz_${reader} PRIVATE ${PIPS_FUZZ_FLAGS})
endforeach()

# The extreme scenes (tests/support/extreme_scenes.h) rendered under the sanitizers: a plain executable (no libFuzzer),
# with the core and scene libraries it links. Those carry ASan and UBSan only when the build is
# configured with -DPIPS_SANITIZE=ON (scripts/test does), so that a report inside the renderer
# is caught where it happens.
add_executable(pips_extreme_scenes extreme_scenes_main.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/extreme_scenes.cpp)
target_link_libraries(pips_extreme_scenes PRIVATE pips_scene)
target_compile_options(pips_extreme_scenes PRIVATE -fsanitize=address,undefined
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Wno-unknown-warning-option)
target_link_options(pips_extreme_scenes PRIVATE -fsanitize=address,undefined)
if(NOT PIPS_SANITIZE)
  message(WARNING "pips_extreme_scenes: the core and scene libraries are not sanitized "
    "without -DPIPS_SANITIZE=ON")
endif()
