# The tracking pipeline as a library (issue 18): the per-frame tracker (the flows,
# the regions' fits, the AUs), the 3D face it drives, and a run that reads an input
# and hands each frame to its sinks (the CSVs, regions.json, the videos, aus.png,
# animation.glb). `facsimile track`, `demo`, `view` and `bench track` call it.
add_library(facsimile_track STATIC
  track_flows.cpp
  face_frame.cpp
  face_identity.cpp
  frame_tracker.cpp
  head_pose_from_face.cpp
  fit_points_from_regions.cpp
  face_animator.cpp
  face_from_frame.cpp
  face_photo.cpp
  region_overlay.cpp
  side_by_side.cpp
  au_plot.cpp
  sinks/finishing_room_sink.cpp
  sinks/csv_sink.cpp
  sinks/regions_json_sink.cpp
  sinks/video_sink.cpp
  sinks/au_plot_sink.cpp
  sinks/gltf_sink.cpp
  track_outputs.cpp
  track_run.cpp)
target_include_directories(facsimile_track PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(facsimile_track PUBLIC facsimile_flow facsimile_motion facsimile_face facsimile_fit
  facsimile_render facsimile_export facsimile_io nlohmann_json::nlohmann_json)
