include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(rolldem_scene STATIC ${ROLLDEM_SCENE_SOURCES})
target_include_directories(rolldem_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rolldem_scene PUBLIC rolldem_warnings PRIVATE tomlplusplus::tomlplusplus)
