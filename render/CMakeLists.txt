# Off-screen OSMesa renderer (issue 4): particles from the Kokkos Views to PNG. See docs/render.md.
# Settings come as render/render_settings.hpp values: nothing here depends on scene/.
add_library(rolldem_render STATIC
  camera.cpp colormap.cpp field.cpp gl_context.cpp gl_draw.cpp legend.cpp png_io.cpp
  renderer.cpp text.cpp walls.cpp)
target_include_directories(rolldem_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_render
  PUBLIC Kokkos::kokkos Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype rolldem_warnings)
