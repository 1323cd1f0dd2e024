# benchmarks

# Reading real EuRoC streams (datasets/). Needs ../shared/data or $SSF_SHARED_DATA.
find_package(benchmark REQUIRED)
add_executable(ssf_read_bench read_bench.cpp)
target_link_libraries(ssf_read_bench PRIVATE ssf::datasets benchmark::benchmark ssf_warnings)
target_compile_definitions(ssf_read_bench PRIVATE SSF_SHARED_DATA_DIR="${SSF_SHARED_DATA_DIR}")

# KLT tracking ms per frame on real EuRoC frames at 752x480 and 256x128, one thread.
add_executable(ssf_klt_bench klt_bench.cpp)
target_link_libraries(ssf_klt_bench PRIVATE ssf::frontends ssf::datasets opencv_imgproc benchmark::benchmark ssf_warnings)
target_compile_definitions(ssf_klt_bench PRIVATE SSF_SHARED_DATA_DIR="${SSF_SHARED_DATA_DIR}")

# Degradations on the fly: ms per 752x480 / 512x256 frame (occlusion, blur + noise), IMU pass per flight.
add_executable(ssf_degradations_bench degradations_bench.cpp)
target_link_libraries(ssf_degradations_bench PRIVATE ssf::degradations benchmark::benchmark ssf_warnings)

# Simulator rendering: frames per second at 256x128 and 752x480 per profile, one thread.
add_executable(ssf_render_bench render_bench.cpp)
target_link_libraries(ssf_render_bench PRIVATE ssf::simulator benchmark::benchmark ssf_warnings)

# MSCKF ms per frame on the feature-level simulation (150 features), one thread;
# --monte-carlo=20 prints the NEES consistency figures.
add_executable(ssf_msckf_bench msckf_bench.cpp)
target_include_directories(ssf_msckf_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
target_link_libraries(ssf_msckf_bench PRIVATE ssf::estimator benchmark::benchmark ssf_warnings)
