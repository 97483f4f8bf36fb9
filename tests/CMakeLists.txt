# Tests: tests/cpu need no Vulkan device; tests/gpu run on lavapipe for real, with the
# Khronos validation layer on (FACSIMILE_VALIDATE=1) — any validation error fails.
find_package(GTest REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Real images from Debian's opencv-doc (installed by scripts/setup.sh).
set(FACSIMILE_TEST_IMAGES "/usr/share/doc/opencv-doc/examples/data" CACHE PATH "opencv-doc example data")

add_library(facsimile_testing STATIC support/test_images.cpp support/region_sequence.cpp)
target_include_directories(facsimile_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(facsimile_testing PUBLIC FACSIMILE_TEST_IMAGES="${FACSIMILE_TEST_IMAGES}")
target_link_libraries(facsimile_testing PUBLIC facsimile_flow facsimile_io facsimile_motion GTest::gtest)

# facsimile_test(NAME LABEL cpu|gpu SOURCES ...)
function(facsimile_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if(T_LABEL STREQUAL "gpu")
    target_sources(${name} PRIVATE support/gpu_main.cpp)
    target_link_libraries(${name} PRIVATE facsimile_testing)
  else()
    target_link_libraries(${name} PRIVATE facsimile_testing GTest::gtest_main)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "FACSIMILE_VALIDATE=1")
endfunction()

facsimile_test(flow_params_test LABEL cpu SOURCES cpu/flow_params_test.cpp)
facsimile_test(flow_io_test LABEL cpu SOURCES cpu/flow_io_test.cpp)
facsimile_test(flow_color_test LABEL cpu SOURCES cpu/flow_color_test.cpp)
facsimile_test(metrics_test LABEL cpu SOURCES cpu/metrics_test.cpp)
facsimile_test(flow_stage_parity_test LABEL gpu SOURCES gpu/flow_stage_parity_test.cpp)
facsimile_test(flow_parity_test LABEL gpu SOURCES gpu/flow_parity_test.cpp)
facsimile_test(context_test LABEL gpu SOURCES gpu/context_test.cpp)
facsimile_test(buffer_view_test LABEL gpu SOURCES gpu/buffer_view_test.cpp)
facsimile_test(flow_accuracy_test LABEL cpu SOURCES cpu/flow_accuracy_test.cpp)
# The slot API and regions of interest (flow/roi.h, flow/cpu_flow.h, app's TrackFlows).
facsimile_test(flow_roi_test LABEL cpu SOURCES cpu/flow_roi_test.cpp)
# No NaN or Inf leaves the flow stages (flow/finite_check.h).
facsimile_test(flow_finite_test LABEL cpu SOURCES cpu/flow_finite_test.cpp)
facsimile_test(flow_strip_layout_test LABEL cpu SOURCES cpu/flow_strip_layout_test.cpp)
facsimile_test(frame_read_ahead_test LABEL cpu SOURCES cpu/frame_read_ahead_test.cpp)
# The videos track writes (io/video_file.h): H.264, every frame.
facsimile_test(video_file_test LABEL cpu SOURCES cpu/video_file_test.cpp)
# Room on the output's disk (io/disk_reserve.h, track/sinks/finishing_room_sink.h).
facsimile_test(disk_room_test LABEL cpu SOURCES cpu/disk_room_test.cpp)
target_link_libraries(disk_room_test PRIVATE facsimile_track)
facsimile_test(flow_slots_test LABEL gpu SOURCES gpu/flow_slots_test.cpp)
target_link_libraries(flow_slots_test PRIVATE facsimile_track)
facsimile_test(motion_fit_test LABEL cpu SOURCES cpu/motion_fit_test.cpp)
target_link_libraries(motion_fit_test PRIVATE facsimile_motion Eigen3::Eigen)
facsimile_test(region_tracker_test LABEL cpu SOURCES cpu/region_tracker_test.cpp)
facsimile_test(region_tracking_test LABEL gpu SOURCES gpu/region_tracking_test.cpp)
# The tracking pipeline as a library: trackVideo with a program's own sinks (issue 18).
facsimile_test(track_run_test LABEL gpu SOURCES gpu/track_run_test.cpp)
target_link_libraries(track_run_test PRIVATE facsimile_track facsimile_synth)
# The tracking loop's look-ahead (track/frame_tracker.h's finish(upcoming)).
facsimile_test(frame_tracker_lookahead_test LABEL gpu SOURCES gpu/frame_tracker_lookahead_test.cpp)
target_link_libraries(frame_tracker_lookahead_test PRIVATE facsimile_track)
facsimile_test(action_units_test LABEL cpu SOURCES cpu/action_units_test.cpp)
facsimile_test(eye_appearance_test LABEL cpu SOURCES cpu/eye_appearance_test.cpp)
# The skin patches and the non-negative fit of issue 20 (AU06, AU07, AU09, AU10, AU17).
facsimile_test(skin_patches_test LABEL cpu SOURCES cpu/skin_patches_test.cpp)
facsimile_test(lip_finder_test LABEL cpu SOURCES cpu/lip_finder_test.cpp)
# The lips' picture of issue 20 (AU28's red rolled in, the line's ends for AU12).
facsimile_test(lip_appearance_test LABEL cpu SOURCES cpu/lip_appearance_test.cpp)
# The viewer's face following the tracker's AUs, one-sided ones included (app/view/).
facsimile_test(viewer_state_test LABEL cpu SOURCES cpu/viewer_state_test.cpp ../app/view/viewer_state.cpp)
target_include_directories(viewer_state_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(viewer_state_test PRIVATE facsimile_face facsimile_motion facsimile_render)
facsimile_test(mouth_picture_test LABEL cpu SOURCES cpu/mouth_picture_test.cpp)
facsimile_test(brow_finder_test LABEL cpu SOURCES cpu/brow_finder_test.cpp)
facsimile_test(action_units_flow_test LABEL gpu SOURCES gpu/action_units_flow_test.cpp)
# The 68 landmarks of track --init auto (motion/face_landmarks.h) on the generic face's render.
facsimile_test(face_landmarks_test LABEL gpu SOURCES gpu/face_landmarks_test.cpp)
target_link_libraries(face_landmarks_test PRIVATE facsimile_synth facsimile_fit)

# The CLI run as a child process: exit codes, messages, files left. Labelled gpu
# because flow defaults to the GPU backend (and it links gpu_main's context).
# cli/cli_support.cpp (the child process and the refusal checks) is compiled into
# both CLI tests, each with its own FACSIMILE_CLI.
facsimile_test(cli_test LABEL gpu SOURCES cli/cli_test.cpp cli/cli_support.cpp)
target_compile_definitions(cli_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_test facsimile)

# facsimile track run as a child process on small synthetic frame folders and
# Megamind.avi: its files, their layout and the refusals. Labelled gpu as cli_test.
facsimile_test(track_cli_test LABEL gpu SOURCES cli/track_cli_test.cpp cli/cli_support.cpp)
target_compile_definitions(track_cli_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
target_link_libraries(track_cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(track_cli_test facsimile)

# The graphics pass (engine/render): goldens under data/golden (regenerate with
# FACSIMILE_UPDATE_GOLDEN=1), properties, refusals; `facsimile show` under xvfb-run.
facsimile_test(render_offscreen_test LABEL gpu SOURCES gpu/render_offscreen_test.cpp gpu/render_test_support.cpp)
target_link_libraries(render_offscreen_test PRIVATE facsimile_render)
target_compile_definitions(render_offscreen_test PRIVATE FACSIMILE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/golden")
facsimile_test(render_show_test LABEL gpu SOURCES gpu/render_show_test.cpp gpu/render_test_support.cpp)
target_link_libraries(render_show_test PRIVATE facsimile_window)
target_compile_definitions(render_show_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>"
  FACSIMILE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/golden")
add_dependencies(render_show_test facsimile)

# The generic face, its asset, Action Units and measurements (paper §3, DESIGN §4).
facsimile_test(face_mesh_test LABEL cpu SOURCES cpu/face_mesh_test.cpp)
target_link_libraries(face_mesh_test PRIVATE facsimile_face)
facsimile_test(face_asset_test LABEL cpu SOURCES cpu/face_asset_test.cpp)
target_link_libraries(face_asset_test PRIVATE facsimile_face)
target_compile_definitions(face_asset_test PRIVATE FACSIMILE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets/face")
facsimile_test(face_au_test LABEL cpu SOURCES cpu/face_au_test.cpp)
target_link_libraries(face_au_test PRIVATE facsimile_face)
facsimile_test(face_au_combination_test LABEL cpu SOURCES cpu/face_au_combination_test.cpp)
target_link_libraries(face_au_combination_test PRIVATE facsimile_face)
facsimile_test(face_measurements_test LABEL cpu SOURCES cpu/face_measurements_test.cpp)
target_link_libraries(face_measurements_test PRIVATE facsimile_face)

# Fit to a photo (engine/fit), the skin texture, the glTF export (engine/export).
foreach(t pts_file_test fit_landmark_map_test fit_photo_fit_test fit_detect_points_test fit_skin_texture_test gltf_export_test)
  facsimile_test(${t} LABEL cpu SOURCES cpu/${t}.cpp)
  target_link_libraries(${t} PRIVATE facsimile_fit facsimile_export)
endforeach()
# facsimile fit run as a child process; cpu: the fit uses no GPU.
facsimile_test(fit_cli_test LABEL cpu SOURCES cpu/fit_cli_test.cpp cli/cli_support.cpp)
target_compile_definitions(fit_cli_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
target_link_libraries(fit_cli_test PRIVATE facsimile_fit facsimile_export)
add_dependencies(fit_cli_test facsimile)

# facsimile render run as a child process: pictures, AUs and expressions, a fitted
# face, and the refusals. Labelled gpu: it renders on lavapipe.
facsimile_test(render_cli_test LABEL gpu SOURCES cli/render_cli_test.cpp cli/cli_support.cpp)
target_compile_definitions(render_cli_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
target_link_libraries(render_cli_test PRIVATE facsimile_face)
add_dependencies(render_cli_test facsimile)

# The closed loop (issue 5, engine/synth): scripted timelines and their scoring (cpu);
# facsimile synth and facsimile demo run as child processes (gpu: they render and
# track on lavapipe).
facsimile_test(synth_timeline_test LABEL cpu SOURCES cpu/synth_timeline_test.cpp)
target_link_libraries(synth_timeline_test PRIVATE facsimile_synth)
foreach(t synth_cli_test demo_loop_test)
  facsimile_test(${t} LABEL gpu SOURCES gpu/${t}.cpp cli/cli_support.cpp)
  target_compile_definitions(${t} PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
  target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(${t} facsimile)
endforeach()

# The viewer (`facsimile view`, app/view/) under xvfb-run: its screenshot's video and
# face panels, read at the rectangles of the viewer's own layout; the refusals.
facsimile_test(view_test LABEL gpu SOURCES gpu/view_test.cpp gpu/render_test_support.cpp ../app/view/layout.cpp)
target_include_directories(view_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(view_test PRIVATE facsimile_render facsimile_synth)
target_compile_definitions(view_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>"
  FACSIMILE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/golden")
add_dependencies(view_test facsimile)

# track's 3D face (issue 5): head pose, fitting points, the .glb's rotation channel
# and the progress lines (cpu, app's progress compiled in); face.mp4, side_by_side.mp4,
# animation.glb and failing writes of `facsimile track` as a child process (gpu).
facsimile_test(track_face_test LABEL cpu SOURCES cpu/track_face_test.cpp)
target_link_libraries(track_face_test PRIVATE facsimile_track)
# The face's own frame (issue 18): its map round-trips, its working image and fits.
facsimile_test(face_frame_test LABEL cpu SOURCES cpu/face_frame_test.cpp)
target_link_libraries(face_frame_test PRIVATE facsimile_track)
facsimile_test(face_identity_test LABEL cpu SOURCES cpu/face_identity_test.cpp)
target_link_libraries(face_identity_test PRIVATE facsimile_track)
# What track shows of an HD input at a bounded size (issue 18): overlay.mp4 up to HD,
# side_by_side's panels, the 3D face's photo.
facsimile_test(track_pictures_test LABEL cpu SOURCES cpu/track_pictures_test.cpp)
target_link_libraries(track_pictures_test PRIVATE facsimile_track)
facsimile_test(track_progress_test LABEL cpu SOURCES cpu/track_progress_test.cpp ${PROJECT_SOURCE_DIR}/app/progress.cpp)
target_include_directories(track_progress_test PRIVATE ${PROJECT_SOURCE_DIR})
facsimile_test(track_face_cli_test LABEL gpu SOURCES cli/track_face_cli_test.cpp cli/cli_support.cpp)
target_compile_definitions(track_face_cli_test PRIVATE FACSIMILE_CLI="$<TARGET_FILE:facsimile>")
target_link_libraries(track_face_cli_test PRIVATE facsimile_face facsimile_export)
add_dependencies(track_face_cli_test facsimile)
add_subdirectory(fuzz)

# scripts/sanitize.sh preloads this into the sanitized processes (its comment says why).
# Plain code: no sanitizer or coverage hooks, which a preloaded library could not resolve.
if(FACSIMILE_SANITIZE)
  add_library(facsimile_keep_libraries_loaded SHARED sanitize/keep_libraries_loaded.cpp)
  set_target_properties(facsimile_keep_libraries_loaded PROPERTIES COMPILE_OPTIONS "-O1" LINK_OPTIONS "")
endif()
