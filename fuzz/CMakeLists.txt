# libFuzzer targets for every text parser (see README.md). Only built with
# -DSSF_BUILD_FUZZERS=ON and clang; the default GCC build never enters this folder.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SSF_BUILD_FUZZERS=ON needs clang++ (-DCMAKE_CXX_COMPILER=clang++); found ${CMAKE_CXX_COMPILER_ID}")
endif()

set(SSF_FUZZ_SANITIZERS "address,undefined")
# ssf_warnings' -Wshadow=local is GCC's spelling; clang would warn about it on every file.
# The libraries under test get coverage feedback and the sanitizers too, or the
# fuzzer would be blind inside them. Link options travel to whatever links them.
foreach(lib ssf_estimator ssf_datasets)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${SSF_FUZZ_SANITIZERS} -fno-omit-frame-pointer
                                        -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  target_link_options(${lib} INTERFACE $<BUILD_INTERFACE:-fsanitize=${SSF_FUZZ_SANITIZERS}>)
endforeach()

# ssf_add_fuzzer(name): fuzz_<name> from fuzz_<name>.cpp, seeds in corpus/<name>/.
function(ssf_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SSF_FUZZ_SANITIZERS} -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SSF_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${name} PRIVATE ssf::datasets ssf_warnings)
endfunction()

ssf_add_fuzzer(csv_reader)
ssf_add_fuzzer(trajectory)
ssf_add_fuzzer(kitti_oxts)
ssf_add_fuzzer(kitti_timestamps)
ssf_add_fuzzer(kitti_calibration)
ssf_add_fuzzer(kitti_raw)
ssf_add_fuzzer(euroc)
ssf_add_fuzzer(sensor_yaml)
ssf_add_fuzzer(gray_png)
target_link_libraries(fuzz_gray_png PRIVATE opencv_imgcodecs opencv_core PkgConfig::libdeflate)

add_custom_target(ssf_fuzzers DEPENDS fuzz_csv_reader fuzz_trajectory fuzz_kitti_oxts fuzz_kitti_timestamps
                                      fuzz_kitti_calibration fuzz_kitti_raw fuzz_euroc fuzz_sensor_yaml
                                      fuzz_gray_png)
