# All third-party packages come from Debian. Each gets one alias here, so the rest of the build
# names dependencies as vendor::<name> and never cares how a package spells its targets.
#
# Two properties on each alias tell cmake/SubdivkitModule.cmake how an installed subdivkit
# exposes it (see cmake/subdivkitConfig.cmake.in):
#   SUBDIVKIT_PUBLIC_TARGET  our public headers include this vendor: consumers find its package
#                            (find_dependency) and link this target.
#   SUBDIVKIT_INSTALL_LINK   a private vendor: our static archives need only these library files
#                            at link time (-l<name>); its headers and package stay ours.
# CGAL and OpenSubdiv are required: the compare, stress and benchmark code is built on them.

find_package(OpenMesh REQUIRED)          # targets OpenMeshCore, OpenMeshTools (no namespace)
find_package(TinyGLTF REQUIRED)          # TinyGLTF::TinyGLTF (shared library)
find_package(glm REQUIRED)               # glm::glm
find_package(CLI11 REQUIRED)             # CLI11::CLI11
find_package(fmt REQUIRED)               # fmt::fmt
find_package(nlohmann_json REQUIRED)     # nlohmann_json::nlohmann_json
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)              # CGAL::CGAL (header-only, links GMP and MPFR)
message(STATUS "subdivkit: CGAL ${CGAL_VERSION} (required: exact predicates, reference schemes)")
find_package(embree 3 REQUIRED)          # embree (the ray engine, lib/subdivkit/rays)

function(_subdivkit_alias alias target)
  cmake_parse_arguments(ARG "" "PUBLIC" "LINK" ${ARGN})
  if(NOT TARGET ${target})
    message(FATAL_ERROR "expected imported target ${target} for ${alias}")
  endif()
  add_library(${alias} INTERFACE IMPORTED GLOBAL)
  target_link_libraries(${alias} INTERFACE ${target})
  if(ARG_PUBLIC)
    set_target_properties(${alias} PROPERTIES SUBDIVKIT_PUBLIC_TARGET ${ARG_PUBLIC})
  endif()
  if(ARG_LINK)
    set_target_properties(${alias} PROPERTIES SUBDIVKIT_INSTALL_LINK "${ARG_LINK}")
  endif()
endfunction()

_subdivkit_alias(vendor::openmesh OpenMeshCore PUBLIC OpenMeshCore)   # core/mesh.h
_subdivkit_alias(vendor::glm glm::glm PUBLIC glm::glm)                 # scene/scene.h, raster/*.h
_subdivkit_alias(vendor::openmesh_tools OpenMeshTools LINK OpenMeshTools)
_subdivkit_alias(vendor::tinygltf TinyGLTF::TinyGLTF LINK tinygltf)
_subdivkit_alias(vendor::cli11 CLI11::CLI11)
_subdivkit_alias(vendor::fmt fmt::fmt LINK fmt)
_subdivkit_alias(vendor::json nlohmann_json::nlohmann_json)
_subdivkit_alias(vendor::cgal CGAL::CGAL LINK gmp mpfr)
_subdivkit_alias(vendor::embree embree LINK embree3)

# stb ships a library with a pkg-config file and headers under /usr/include/stb.
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
add_library(_subdivkit_stb INTERFACE IMPORTED)
target_include_directories(_subdivkit_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(_subdivkit_stb INTERFACE ${STB_LIBRARY})
_subdivkit_alias(vendor::stb _subdivkit_stb LINK stb)

# Debian's OpenSubdivConfig.cmake names a static libosdCPU.a that the package does not ship,
# so find_package(OpenSubdiv) fails; the shared library and headers are found directly.
find_library(OSD_CPU_LIBRARY osdCPU)
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h)
if(NOT OSD_CPU_LIBRARY OR NOT OSD_INCLUDE_DIR)
  message(FATAL_ERROR "OpenSubdiv not found (Debian package libosd-dev; tools/setup.sh installs it)")
endif()
message(STATUS "subdivkit: OpenSubdiv ${OSD_CPU_LIBRARY} (required: reference scheme, yardstick)")
add_library(_subdivkit_osd INTERFACE IMPORTED)
target_include_directories(_subdivkit_osd SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
target_link_libraries(_subdivkit_osd INTERFACE ${OSD_CPU_LIBRARY})
_subdivkit_alias(vendor::opensubdiv _subdivkit_osd LINK osdCPU)

# Mesa's OSMesa (headless OpenGL on llvmpipe), for the OpenGL reference renderer in tests/ only.
# libOSMesa exports the whole GL API itself, so nothing else (no libGL) is linked beside it.
find_library(OSMESA_LIBRARY OSMesa)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
if(OSMESA_LIBRARY AND OSMESA_INCLUDE_DIR)
  add_library(vendor::osmesa INTERFACE IMPORTED GLOBAL)
  target_include_directories(vendor::osmesa SYSTEM INTERFACE ${OSMESA_INCLUDE_DIR})
  target_link_libraries(vendor::osmesa INTERFACE ${OSMESA_LIBRARY})
endif()
