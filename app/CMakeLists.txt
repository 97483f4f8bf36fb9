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
  cmd_track.cpp
  track_outputs.cpp
  au_plot.cpp
  face_source.cpp
  cmd_face.cpp
  face_figures.cpp
  cmd_fit.cpp
  cmd_render.cpp
  cmd_show.cpp
  track_pipeline.cpp synth_folder.cpp cmd_synth.cpp cmd_demo.cpp)
# facsimile_window (GLFW) is for `show` alone; every other command is headless.
target_link_libraries(facsimile PRIVATE facsimile_app_options facsimile_flow facsimile_motion facsimile_io
  facsimile_face facsimile_fit facsimile_export facsimile_render facsimile_window facsimile_synth nlohmann_json::nlohmann_json)
# The CLI lands at build/facsimile, where the README says it is.
set_target_properties(facsimile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
