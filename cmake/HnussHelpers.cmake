# Small helpers shared by the CMakeLists of far/, osd_kernels/, examples/ and tests/.

# Warnings for our own sources only (PRIVATE: never exported to users of hnuss).
function(hnuss_target_warnings target)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(${target} PRIVATE -Wall -Wextra)
    elseif(MSVC)
        target_compile_options(${target} PRIVATE /W4)
    endif()
endfunction()

# hnuss_add_library(<target> <export-name> <header-subdir>)
# A library from every *.cpp in the current source dir (re-globbed at build time; static, or
# shared with BUILD_SHARED_LIBS), with alias hnuss::<export-name>. Its headers (*.h, the public
# ones: internal/ subfolders are not globbed) install to include/hnuss/<header-subdir>.
# With no *.cpp yet it is an INTERFACE (header-only) library, so the tree still configures.
function(hnuss_add_library target export_name header_subdir)
    file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
    file(GLOB _headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
    if(_sources)
        add_library(${target} ${_sources} ${_headers})
        set(_scope PUBLIC)
        hnuss_target_warnings(${target})
        set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    else()
        message(STATUS "hnuss: no *.cpp in ${CMAKE_CURRENT_SOURCE_DIR}: ${target} is header-only for now")
        add_library(${target} INTERFACE)
        set(_scope INTERFACE)
    endif()
    add_library(hnuss::${export_name} ALIAS ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
    target_compile_features(${target} ${_scope} cxx_std_17)
    target_include_directories(${target} ${_scope}
        "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
        "$<BUILD_INTERFACE:${HNUSS_BUILD_INCLUDE_DIR}>"
        "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    if(_headers)
        install(FILES ${_headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/hnuss/${header_subdir}")
    endif()
    set(HNUSS_LIBRARY_SCOPE ${_scope} PARENT_SCOPE)
endfunction()
