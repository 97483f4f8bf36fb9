add_library(facsimile_app_options STATIC flow_options.cpp)
target_include_directories(facsimile_app_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(facsimile_app_options PUBLIC facsimile_flow CLI11::CLI11)

add_executable(facsimile
  main.cpp
  cmd_info.cpp
  cmd_flow.cpp
  cmd_flowcmp.cpp
  cmd_bench.cpp
  cmd_track.cpp
  track_outputs.cpp)
target_link_libraries(facsimile PRIVATE facsimile_app_options facsimile_flow facsimile_motion facsimile_io nlohmann_json::nlohmann_json)
# The CLI lands at build/facsimile, where the README says it is.
set_target_properties(facsimile PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# facsimile fit: the generic face fitted to a photo, written as .glb.
target_sources(facsimile PRIVATE cmd_fit.cpp)
target_link_libraries(facsimile PRIVATE facsimile_fit facsimile_export)

# facsimile show: the generic face in a GLFW window (the only command that links GLFW).
target_sources(facsimile PRIVATE cmd_show.cpp)
target_link_libraries(facsimile PRIVATE facsimile_window facsimile_face)

# facsimile face: the generic face's asset rebuilt from its generator.
target_sources(facsimile PRIVATE cmd_face.cpp)
target_link_libraries(facsimile PRIVATE facsimile_face facsimile_io)
