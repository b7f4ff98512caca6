# All third-party packages come from Debian. Each gets one alias here, so the rest of the build
# names dependencies as vendor::<name> and never cares how a package spells its targets.

find_package(OpenMesh REQUIRED)          # targets OpenMeshCore, OpenMeshTools (no namespace)
find_package(TinyGLTF REQUIRED)          # TinyGLTF::TinyGLTF (shared library)
find_package(glm REQUIRED)               # glm::glm
find_package(CLI11 REQUIRED)             # CLI11::CLI11
find_package(fmt REQUIRED)               # fmt::fmt
find_package(nlohmann_json REQUIRED)     # nlohmann_json::nlohmann_json
find_package(Threads REQUIRED)

function(_subdivkit_alias alias target)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "expected imported target ${target} for ${alias}")
  endif()
  add_library(${alias} INTERFACE IMPORTED GLOBAL)
  target_link_libraries(${alias} INTERFACE ${target})
endfunction()

_subdivkit_alias(vendor::openmesh OpenMeshCore)
_subdivkit_alias(vendor::openmesh_tools OpenMeshTools)
_subdivkit_alias(vendor::tinygltf TinyGLTF::TinyGLTF)
_subdivkit_alias(vendor::glm glm::glm)
_subdivkit_alias(vendor::cli11 CLI11::CLI11)
_subdivkit_alias(vendor::fmt fmt::fmt)
_subdivkit_alias(vendor::json nlohmann_json::nlohmann_json)

# stb ships a static library with a pkg-config file and headers under /usr/include/stb.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
add_library(vendor::stb INTERFACE IMPORTED GLOBAL)
target_include_directories(vendor::stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(vendor::stb INTERFACE ${STB_LIBRARY})

# Heavier packages used by comparison, stress and benchmark code only.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  _subdivkit_alias(vendor::cgal CGAL::CGAL)
endif()
# Debian's OpenSubdivConfig.cmake names a static libosdCPU.a that the package does not ship,
# so find_package(OpenSubdiv) fails; the shared library and headers are found directly.
find_library(OSD_CPU_LIBRARY osdCPU)
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h)
if(OSD_CPU_LIBRARY AND OSD_INCLUDE_DIR)
  add_library(vendor::opensubdiv INTERFACE IMPORTED GLOBAL)
  target_include_directories(vendor::opensubdiv SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
  target_link_libraries(vendor::opensubdiv INTERFACE ${OSD_CPU_LIBRARY})
endif()

# Mesa's OSMesa (headless OpenGL on llvmpipe), for the OpenGL reference renderer in tests/ only.
# libOSMesa exports the whole GL API itself, so nothing else (no libGL) is linked beside it.
find_library(OSMESA_LIBRARY OSMesa)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
if(OSMESA_LIBRARY AND OSMESA_INCLUDE_DIR)
  add_library(vendor::osmesa INTERFACE IMPORTED GLOBAL)
  target_include_directories(vendor::osmesa SYSTEM INTERFACE ${OSMESA_INCLUDE_DIR})
  target_link_libraries(vendor::osmesa INTERFACE ${OSMESA_LIBRARY})
endif()
