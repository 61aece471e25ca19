# hnuss_viewer: the real-time viewer (GLFW window, OpenGL 4.1 core through libepoxy, Dear ImGui
# panel, PNG screenshots through libpng), built as ./build/hnuss_viewer. Its headless screenshots
# are tested by tests/test_viewer.cpp. Not installed: it is an example, and its default mesh is
# the source tree's examples/data/closed_ep56.obj.
#
# Missing packages do not fail the configure: the viewer is skipped with a warning, and
# HNUSS_VIEWER_MISSING (a global property) tells tests/test_viewer.cpp what to say when it fails.
find_package(glfw3 3.3 QUIET)
find_package(PNG QUIET)
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
    # libepoxy: GL entry points of the current context without a generated loader.
    pkg_check_modules(HNUSS_EPOXY QUIET IMPORTED_TARGET epoxy)
    # Debian's libimgui-dev: a static libimgui.a that includes the GLFW and OpenGL 3 backends.
    pkg_check_modules(HNUSS_IMGUI QUIET IMPORTED_TARGET imgui)
endif()

set(_missing "")
if(NOT TARGET glfw)
    list(APPEND _missing libglfw3-dev)
endif()
if(NOT PNG_FOUND)
    list(APPEND _missing libpng-dev)
endif()
if(NOT HNUSS_EPOXY_FOUND)
    list(APPEND _missing libepoxy-dev)
endif()
if(NOT HNUSS_IMGUI_FOUND)
    list(APPEND _missing libimgui-dev)
endif()
if(_missing)
    string(REPLACE ";" " " _missing "${_missing}")
    message(WARNING "hnuss: the viewer is not built: install ${_missing} (see .ci/install-deps.sh)")
    set_property(GLOBAL PROPERTY HNUSS_VIEWER_MISSING "${_missing}")
    return()
endif()

set(_viewer_sources
    animation.cpp control_cage.cpp evaluator_backends.cpp frame_timing.cpp
    gl_objects.cpp gl_offscreen_target.cpp gl_window.cpp headless_mode.cpp interactive_mode.cpp
    knot_strips.cpp limit_tessellation.cpp main.cpp orbit_camera.cpp png_file.cpp scene_renderer.cpp
    surface_pipeline.cpp surface_vertices.cpp viewer_options.cpp viewer_panel.cpp viewer_session.cpp)
add_executable(hnuss_viewer ${_viewer_sources})
target_link_libraries(hnuss_viewer PRIVATE hnuss_examples_common hnuss::osd_backends hnuss::osd hnuss::far glfw PkgConfig::HNUSS_EPOXY
                      PkgConfig::HNUSS_IMGUI PNG::PNG)
target_compile_definitions(hnuss_viewer PRIVATE
    HNUSS_VIEWER_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
if(TARGET hnuss_osd_opencl)
    target_link_libraries(hnuss_viewer PRIVATE hnuss::osd_opencl)
    target_compile_definitions(hnuss_viewer PRIVATE HNUSS_HAVE_OPENCL=1)
endif()
if(TARGET hnuss_osd_vulkan)
    target_link_libraries(hnuss_viewer PRIVATE hnuss::osd_vulkan)
    target_compile_definitions(hnuss_viewer PRIVATE HNUSS_HAVE_VULKAN=1)
endif()
hnuss_target_warnings(hnuss_viewer)
set_target_properties(hnuss_viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
install(TARGETS hnuss_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # finds the meshes in ../share/hnuss/data
