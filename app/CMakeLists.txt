add_library(facsimile_app_options STATIC flow_options.cpp)
target_include_directories(facsimile_app_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(facsimile_app_options PUBLIC facsimile_flow CLI11::CLI11)

add_executable(facsimile
  main.cpp
  cmd_info.cpp
  cmd_flow.cpp
  cmd_flowcmp.cpp
  cmd_bench.cpp
  bench_face.cpp
  bench_track.cpp
  cmd_track.cpp
  face_source.cpp
  cmd_face.cpp
  face_figures.cpp
  cmd_fit.cpp
  cmd_render.cpp
  cmd_show.cpp
  cmd_synth.cpp
  cmd_demo.cpp
  progress.cpp
  stop_signals.cpp)
# facsimile_window (GLFW) is for `show` alone; every other command is headless.
target_link_libraries(facsimile PRIVATE facsimile_app_options facsimile_track facsimile_flow facsimile_motion facsimile_io
  facsimile_face facsimile_fit facsimile_export facsimile_render facsimile_window facsimile_synth nlohmann_json::nlohmann_json)
# app/ is the command line: argument parsing, the viewer and the benchmarks' printing,
# over engine/ (the tracking pipeline itself is engine/track/).
# The CLI lands at build/facsimile, where the README says it is.
set_target_properties(facsimile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `facsimile --version` prints the project's version.
target_compile_definitions(facsimile PRIVATE FACSIMILE_VERSION="${PROJECT_VERSION}")

# The viewer (`facsimile view`, app/view/): Dear ImGui from Debian's libimgui-dev (a
# static library with its GLFW and Vulkan backends) over facsimile_window.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_sources(facsimile PRIVATE cmd_view.cpp view/layout.cpp view/view_input.cpp
  view/video_overlay.cpp view/viewer_state.cpp view/imgui_layer.cpp view/frame_composer.cpp view/panels.cpp
  view/viewer.cpp)
target_link_libraries(facsimile PRIVATE PkgConfig::IMGUI glfw Vulkan::Vulkan Threads::Threads)
