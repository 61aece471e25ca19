# FindOpenSubdivDebian
# --------------------
# Finds Pixar's OpenSubdiv as packaged by Debian (libosd-dev). Debian's own
# OpenSubdivConfig.cmake is broken (it references static libraries that the package does not
# ship), so we locate the header and the shared library ourselves.
#
# Use with:  find_package(OpenSubdivDebian MODULE)
#
# Result variables:
#   OpenSubdivDebian_FOUND, OpenSubdivDebian_VERSION
#   OpenSubdiv_INCLUDE_DIR, OpenSubdiv_osdCPU_LIBRARY, OpenSubdiv_osdGPU_LIBRARY (optional)
# Imported targets:
#   OpenSubdiv::osdCPU   (libosdCPU: far, vtr, sdc, bfr, the CPU/OpenMP evaluators)
#   OpenSubdiv::osdGPU   (libosdGPU, only if found; links OpenSubdiv::osdCPU)

find_path(OpenSubdiv_INCLUDE_DIR
    NAMES opensubdiv/version.h
    HINTS ENV OPENSUBDIV_ROOT
    PATH_SUFFIXES include)

find_library(OpenSubdiv_osdCPU_LIBRARY
    NAMES osdCPU
    HINTS ENV OPENSUBDIV_ROOT
    PATH_SUFFIXES lib lib64 lib/x86_64-linux-gnu)

find_library(OpenSubdiv_osdGPU_LIBRARY
    NAMES osdGPU
    HINTS ENV OPENSUBDIV_ROOT
    PATH_SUFFIXES lib lib64 lib/x86_64-linux-gnu)

set(OpenSubdivDebian_VERSION "")
if(OpenSubdiv_INCLUDE_DIR AND EXISTS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h")
    file(STRINGS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h" _osd_version_lines
         REGEX "^#define OPENSUBDIV_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
    foreach(_part MAJOR MINOR PATCH)
        string(REGEX REPLACE ".*OPENSUBDIV_VERSION_${_part} +([0-9]+).*" "\\1"
               _osd_${_part} "${_osd_version_lines}")
    endforeach()
    if(_osd_MAJOR MATCHES "^[0-9]+$" AND _osd_MINOR MATCHES "^[0-9]+$" AND _osd_PATCH MATCHES "^[0-9]+$")
        set(OpenSubdivDebian_VERSION "${_osd_MAJOR}.${_osd_MINOR}.${_osd_PATCH}")
    endif()
    unset(_osd_version_lines)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenSubdivDebian
    REQUIRED_VARS OpenSubdiv_osdCPU_LIBRARY OpenSubdiv_INCLUDE_DIR
    VERSION_VAR OpenSubdivDebian_VERSION)

if(OpenSubdivDebian_FOUND)
    if(NOT TARGET OpenSubdiv::osdCPU)
        add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED)
        set_target_properties(OpenSubdiv::osdCPU PROPERTIES
            IMPORTED_LOCATION "${OpenSubdiv_osdCPU_LIBRARY}"
            INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}")
    endif()
    if(OpenSubdiv_osdGPU_LIBRARY AND NOT TARGET OpenSubdiv::osdGPU)
        add_library(OpenSubdiv::osdGPU UNKNOWN IMPORTED)
        set_target_properties(OpenSubdiv::osdGPU PROPERTIES
            IMPORTED_LOCATION "${OpenSubdiv_osdGPU_LIBRARY}"
            INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}"
            INTERFACE_LINK_LIBRARIES OpenSubdiv::osdCPU)
    endif()
endif()

mark_as_advanced(OpenSubdiv_INCLUDE_DIR OpenSubdiv_osdCPU_LIBRARY OpenSubdiv_osdGPU_LIBRARY)
