# libFuzzer target for the scene parser (scene/ and toml++, both instrumented). Needs clang.
# scripts/fuzz.sh builds this folder as a project of its own (no Kokkos needed); the main build
# adds it with -DROLLDEM_FUZZ=ON when it is itself compiled with clang. The checkpoint reader's
# fuzzer, fuzz_checkpoint.cpp, needs Kokkos and the simulation: tests/CMakeLists.txt builds it in
# the main build (CTest checkpoint_fuzz, checkpoint_fuzz_short).
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(rolldem_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(rolldem_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
else()
  set(rolldem_root ${PROJECT_SOURCE_DIR})
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
endif()
# Header-only toml++, so that its parser is instrumented too.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)

include(${rolldem_root}/scene/sources.cmake)
list(TRANSFORM ROLLDEM_SCENE_SOURCES PREPEND ${rolldem_root}/scene/)
add_executable(fuzz_scene fuzz_scene.cpp ${ROLLDEM_SCENE_SOURCES})
target_include_directories(fuzz_scene PRIVATE ${rolldem_root} ${TOMLPP_INCLUDE_DIR})
target_compile_definitions(fuzz_scene PRIVATE TOML_HEADER_ONLY=1
  ROLLDEM_FUZZ_SCENE_DIR="${rolldem_root}/tests/scenes/bad")
target_compile_options(fuzz_scene PRIVATE -Wall -Wextra -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined -include ${CMAKE_CURRENT_SOURCE_DIR}/toml_assert.hpp)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
