find_package(GTest REQUIRED)

# Small helpers every suite shares (where the real data lives, temp folders).
add_library(ssf_test_support INTERFACE)
target_include_directories(ssf_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(ssf_test_support INTERFACE
  SSF_SHARED_DATA_DIR="${SSF_SHARED_DATA_DIR}"
  SSF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SSF_BINARY_DIR="${PROJECT_BINARY_DIR}")

# ssf_add_gtest(NAME name SOURCES ... LINK ... [LABELS ...])
function(ssf_add_gtest)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LINK;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} ssf_test_support GTest::gtest_main GTest::gmock ssf_warnings)
  # One ctest entry per binary: each process pays ~0.5 s of shared-library
  # start-up (OpenCV pulls in ~140 libraries), so per-case discovery would cost
  # minutes. Failures still name the failing gtest cases in the output.
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_NAME} --gtest_color=no)
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 900)
endfunction()

add_subdirectory(core)
add_subdirectory(estimator)
add_subdirectory(datasets)
add_subdirectory(evaluation)
add_subdirectory(report)
add_subdirectory(simulator)
add_subdirectory(degradations)
add_subdirectory(frontends)
add_subdirectory(tools)
add_subdirectory(pipeline)
add_subdirectory(experiment)
if(SSF_WITH_TORCH)
  add_subdirectory(blas)
endif()
if(SSF_WITH_TORCH)
  add_subdirectory(learned)
endif()
add_subdirectory(package)
