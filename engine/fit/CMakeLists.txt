# Fitting the generic face to a frontal photo (paper §3.1): .pts landmarks or Haar
# cascades -> the 39 fitting points -> affine fit + thin-plate spline.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(facsimile_fit STATIC
  pts_file.cpp
  landmark_map.cpp
  thin_plate_spline.cpp
  photo_fit.cpp
  detect_points.cpp
  face_source.cpp)
target_include_directories(facsimile_fit PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(facsimile_fit PUBLIC facsimile_face facsimile_io facsimile_motion PRIVATE facsimile_export Eigen3::Eigen)
