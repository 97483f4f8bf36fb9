# The engine: one static library per module; app/ and tests/ link what they use.

add_library(facsimile_gpu STATIC
  gpu/check.cpp
  gpu/validation.cpp
  gpu/context.cpp
  gpu/buffer.cpp
  gpu/shader_library.cpp
  gpu/kernel.cpp
  gpu/submission.cpp
  gpu/image.cpp)
target_include_directories(facsimile_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(facsimile_gpu PUBLIC Vulkan::Vulkan PRIVATE facsimile_shaders)

add_library(facsimile_io STATIC
  io/atomic_file.cpp
  io/input_file.cpp
  io/image_io.cpp
  io/png_chunks.cpp
  io/mat_convert.cpp
  io/frame_source.cpp
  io/color_image.cpp
  io/output_folder.cpp
  io/folder_lock.cpp
  io/disk_reserve.cpp
  io/library_logs.cpp
  io/video_file.cpp
  io/h264_writer.cpp
  io/image_reduce.cpp)
target_include_directories(facsimile_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facsimile_io PUBLIC ${OpenCV_LIBS} Threads::Threads)
# io/png_chunks.h's CRC-32.
find_package(ZLIB REQUIRED)
target_link_libraries(facsimile_io PRIVATE ZLIB::ZLIB)
# The H.264 videos (io/h264_writer.h): FFmpeg's own libraries, which OpenCV's video
# I/O already runs on.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
target_link_libraries(facsimile_io PRIVATE PkgConfig::FFMPEG)

add_library(facsimile_flow STATIC
  flow/params.cpp
  flow/cpu.cpp
  flow/strip_layout.cpp
  flow/gpu_stages.cpp
  flow/gpu.cpp
  flow/flow_io.cpp
  flow/flow_color.cpp
  flow/metrics.cpp
  flow/synthetic.cpp
  flow/peers.cpp
  flow/roi.cpp
  flow/cpu_flow.cpp
  flow/finite_check.cpp
  flow/flow_runner.cpp)
target_include_directories(facsimile_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(facsimile_flow PUBLIC facsimile_gpu)
target_link_libraries(facsimile_flow PUBLIC facsimile_io)

# Region motion (paper §4.1-4.4): parametric models, fitting, regions. CPU only.
add_library(facsimile_motion STATIC
  motion/model.cpp
  motion/normal_equations.cpp
  motion/region_pixels.cpp
  motion/fit.cpp
  motion/face_regions.cpp
  motion/regions_json.cpp
  motion/region_tracker.cpp
  motion/anchor_match.cpp
  motion/anthropometric.cpp
  motion/action_units.cpp
  motion/action_unit_measures.cpp
  motion/action_unit_intensities.cpp
  motion/face_detector.cpp
  motion/affine_map.cpp
  motion/eye_appearance.cpp
  motion/lip_appearance.cpp
  motion/profile_shift.cpp
  motion/feature_window.cpp
  motion/skin_patches.cpp
  motion/non_negative_fit.cpp
  motion/brow_finder.cpp
  motion/lip_finder.cpp
  motion/face_landmarks.cpp
  motion/aus_csv.cpp)
target_include_directories(facsimile_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facsimile_motion PUBLIC nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads facsimile_io
                      PRIVATE dlib::dlib)

# The 3D face (paper §3, DESIGN §4): the generic mesh, its Action Units, measurements.
add_library(facsimile_face STATIC
  face/skin_texture.cpp
  face/face_mesh.cpp
  face/mesh_normals.cpp
  face/delaunay.cpp
  face/face_shape.cpp
  face/generic_face.cpp
  face/face_asset.cpp
  face/embedded_face.cpp
  face/harmonic_fill.cpp
  face/au_catalog.cpp
  face/action_units.cpp
  face/expressions.cpp
  face/measurements.cpp)
include(face/EmbedFaceAsset.cmake)
facsimile_embed_face_asset(facsimile_face ${PROJECT_SOURCE_DIR}/assets/face/generic_face.obj
  ${PROJECT_SOURCE_DIR}/assets/face/generic_face.json)
target_include_directories(facsimile_face PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facsimile_face PUBLIC glm::glm nlohmann_json::nlohmann_json ${OpenCV_LIBS})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(facsimile_face PUBLIC Eigen3::Eigen)  # harmonic_fill.h's factor

# Modules with their own list file: render/ (Vulkan graphics pass), fit/ (fit to a
# photo), export/ (glTF).
foreach(module render fit export synth track)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
