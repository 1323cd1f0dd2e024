# Warning and sanitizer flags, attached per target through ssf_warnings
# (never through global CMAKE_CXX_FLAGS).
add_library(ssf_warnings INTERFACE)
target_compile_options(ssf_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wnon-virtual-dtor>
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)

if(SSF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Debug builds fill Eigen matrices with NaN so uninitialised use shows up.
add_compile_definitions($<$<CONFIG:Debug>:EIGEN_INITIALIZE_MATRICES_BY_NAN>)

# ssf_add_library(NAME name SOURCES ... LINK_PUBLIC ... LINK_PRIVATE ...)
# Creates ssf_<name> with alias ssf::<name>, headers in <folder>/include.
function(ssf_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LINK_PUBLIC;LINK_PRIVATE" ${ARGN})
  set(target ssf_${ARG_NAME})
  add_library(${target} ${ARG_SOURCES})
  add_library(ssf::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME} OUTPUT_NAME ssf_${ARG_NAME})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_LINK_PUBLIC} PRIVATE ${ARG_LINK_PRIVATE} $<BUILD_INTERFACE:ssf_warnings>)
  if(SSF_SANITIZE)
    # A sanitized static library needs its runtime wherever it is linked, also in a
    # program built against the installed package.
    target_link_options(${target} INTERFACE -fsanitize=address,undefined)
  endif()
  install(TARGETS ${target} EXPORT ssfTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
