# glTF 2.0 binary export of a face (and the reader its tests and `render --face` use).
# Debian's libtinygltf carries the implementation (built against its libstb), so no
# translation unit here defines TINYGLTF_IMPLEMENTATION.
add_library(facsimile_export STATIC
  gltf_export.cpp
  gltf_read.cpp)
target_include_directories(facsimile_export PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(facsimile_export PUBLIC facsimile_face facsimile_io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
