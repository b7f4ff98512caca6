# Warnings apply to our own targets only; vendor headers are included as SYSTEM by their
# imported targets and stay quiet.
function(subdivkit_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
  if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # A unity build #includes each .cpp into a generated file, so GCC takes the .cpp for a
    # header and flags anonymous-namespace types used by its own classes (gtest fixtures,
    # renderer contexts): true of headers, false of these sources.
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
  if(SUBDIVKIT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
