cmake_minimum_required(VERSION 3.25)
project(facsimile VERSION 0.1.0 LANGUAGES CXX)

# The whole build is C++20 with warnings on; floating-point contraction is off so
# that the CPU reference performs the same roundings as the compute shaders
# (which mark their sensitive arithmetic `precise`): CPU/GPU parity depends on it.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Vulkan structs are zero-initialised from their sType alone ({VK_STRUCTURE_TYPE_...});
# OpenCV 4.6 headers mix enum types, which C++20 deprecates.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers -Wno-deprecated-enum-enum-conversion -ffp-contract=off)

# scripts/sanitize.sh's build: AddressSanitizer and UndefinedBehaviorSanitizer over the
# whole engine, the CLI and the tests, and the parsers' fuzz targets (tests/fuzz) with
# libFuzzer, which needs clang; the engine is compiled with libFuzzer's coverage so the
# fuzzer sees the parsers' branches, not only the targets'.
option(FACSIMILE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACSIMILE_FUZZ "Build the fuzz targets with libFuzzer (clang only)" OFF)
if(FACSIMILE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FACSIMILE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FACSIMILE_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Vulkan REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio video objdetect)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(dlib REQUIRED)
find_package(Threads REQUIRED)
find_program(GLSLC glslc REQUIRED)

include(cmake/Shaders.cmake)
facsimile_embed_shaders(facsimile_shaders
  shaders/compute/flow_bandpass.comp
  shaders/compute/flow_downsample.comp
  shaders/compute/flow_warp.comp
  shaders/compute/flow_correlate.comp
  shaders/compute/flow_propagate.comp
  shaders/compute/flow_upsample.comp
  shaders/compute/flow_between.comp
  shaders/compute/flow_upsample_warp.comp
  shaders/compute/flow_between_warp.comp
  shaders/graphics/face_flat.vert
  shaders/graphics/face_textured.vert
  shaders/graphics/face_solid.vert
  shaders/graphics/face_flat.frag
  shaders/graphics/face_textured.frag
  shaders/graphics/face_solid.frag)

add_subdirectory(engine)
add_subdirectory(app)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
