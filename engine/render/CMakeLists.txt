# The Vulkan graphics pass (DESIGN §4, the paper's Fig. 2 and 3): facsimile_render
# draws a face offscreen and needs no display; facsimile_window adds the GLFW window
# and its swapchain, and is the only library that links GLFW.
add_library(facsimile_render STATIC
  render_mode.cpp
  camera.cpp
  mesh_geometry.cpp
  mesh_buffers.cpp
  face_pipelines.cpp
  face_texture.cpp
  render_target.cpp
  renderer.cpp)
target_include_directories(facsimile_render PUBLIC ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(facsimile_render PUBLIC facsimile_gpu facsimile_face glm::glm)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/window.cpp)
  add_library(facsimile_window STATIC
    window.cpp
    swapchain.cpp
    presenter.cpp)
  target_link_libraries(facsimile_window PUBLIC facsimile_render glfw)
endif()
