# The closed loop's synthetic input (issue 5): scripted AU timelines rendered as
# greyscale frames through the graphics pass, with the regions the tracker starts
# from and the scoring of what it read back against the truth.
add_library(facsimile_synth STATIC
  au_timeline.cpp
  sequence_renderer.cpp
  loop_metrics.cpp
  synth_folder.cpp
  synth_video.cpp)
target_include_directories(facsimile_synth PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(facsimile_synth PUBLIC facsimile_render facsimile_face facsimile_motion facsimile_fit facsimile_io)
