# subdivkit_module(<name> [INTERFACE] [SOURCES files...] [DEPS targets...])
#
# Defines the static library subdivkit_<name> with the aliases subdivkit::<name> (in this build)
# and, once installed, the exported target subdivkit::<name> (see cmake/SubdivkitInstall.cmake).
# Headers sit beside the sources under lib/ and are included as "subdivkit/<name>/<file>.h".
#
# DEPS may name our own modules (subdivkit::*), which stay public, and vendor targets (vendor::*).
# A vendor target is public only when our public headers include it (see
# cmake/SubdivkitDependencies.cmake: OpenMesh, GLM); every other vendor is private: its headers
# and compile flags are this module's alone, and an installed static archive asks the consumer
# only for the library file it links (-l<name>), never for the vendor's CMake package.
function(subdivkit_module name)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;DEPS" ${ARGN})
  set(target subdivkit_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    subdivkit_target_warnings(${target})
  endif()
  target_include_directories(${target} ${scope}
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>  # generated subdivkit/version.h
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} ${scope} cxx_std_20)
  foreach(dep IN LISTS ARG_DEPS)
    subdivkit_link_dependency(${target} ${scope} ${dep})
  endforeach()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(subdivkit::${name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY SUBDIVKIT_MODULES ${target})
endfunction()

# Links <target> to <dep> as described above. For a private vendor dependency of a static
# library, CMake would otherwise export $<LINK_ONLY:vendor::x>, a name no consumer defines.
function(subdivkit_link_dependency target scope dep)
  if(NOT dep MATCHES "^vendor::")
    target_link_libraries(${target} ${scope} ${dep})
    return()
  endif()
  get_target_property(public ${dep} SUBDIVKIT_PUBLIC_TARGET)
  if(public)
    target_link_libraries(${target} ${scope} $<BUILD_INTERFACE:${dep}> $<INSTALL_INTERFACE:${public}>)
    return()
  endif()
  get_target_property(link ${dep} SUBDIVKIT_INSTALL_LINK)
  if(scope STREQUAL "INTERFACE")
    target_link_libraries(${target} INTERFACE $<BUILD_INTERFACE:${dep}>)
  else()
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${dep}>)
  endif()
  if(link)
    foreach(l IN LISTS link)
      target_link_libraries(${target} INTERFACE $<INSTALL_INTERFACE:${l}>)
    endforeach()
  endif()
endfunction()
