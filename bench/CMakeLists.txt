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

# KLT + MSCKF on rendered frames: frames per second (tracking + update) at 752x480 with
# 150 features and at 256x128, one thread; --monte-carlo=20 prints the pose NEES over
# 20 rendered sequences.
add_executable(ssf_msckf_rendered_bench msckf_rendered_bench.cpp)
target_link_libraries(ssf_msckf_rendered_bench PRIVATE ssf::estimator ssf::frontends ssf::simulator ssf::pipeline benchmark::benchmark ssf_warnings)

# Learned front end (only with SSF_WITH_TORCH): inference ms per frame at 1 and 2
# threads for config/network/default.yaml and paper.yaml; training frame pairs per minute.
if(SSF_WITH_TORCH)
  add_executable(ssf_learned_bench learned_bench.cpp)
  target_include_directories(ssf_learned_bench PRIVATE ${PROJECT_SOURCE_DIR}/learned/src)
  target_compile_definitions(ssf_learned_bench PRIVATE SSF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(ssf_learned_bench PRIVATE ssf::learned ${TORCH_LIBRARIES} opencv_core benchmark::benchmark ssf_warnings)
endif()

# Rendering along real motions: ms per frame of KITTI 05 (620x188, 1241x376) and EuRoC V1_02
# (376x240, 752x480), one thread. Needs ../shared/data or $SSF_SHARED_DATA.
add_executable(ssf_real_motion_bench real_motion_bench.cpp)
target_link_libraries(ssf_real_motion_bench PRIVATE ssf::simulator ssf::datasets benchmark::benchmark ssf_warnings)
target_compile_definitions(ssf_real_motion_bench PRIVATE SSF_SHARED_DATA_DIR="${SSF_SHARED_DATA_DIR}"
  SSF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Threaded rendering: ms per frame (wall and whole-process CPU) of KITTI 05 at 620x188 with
# 1, 2 and all render threads (RenderOptions::threads). Needs ../shared/data.
add_executable(ssf_parallel_render_bench parallel_render_bench.cpp)
target_link_libraries(ssf_parallel_render_bench PRIVATE ssf::simulator ssf::datasets benchmark::benchmark ssf_warnings)
target_compile_definitions(ssf_parallel_render_bench PRIVATE SSF_SHARED_DATA_DIR="${SSF_SHARED_DATA_DIR}"
  SSF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Exact optical-flow ground truth per frame pair at 256x128 (projection + occlusion alone, and
# with the one depth render per pair that writeFlowSequence pays), one thread.
add_executable(ssf_flow_bench flow_bench.cpp)
target_link_libraries(ssf_flow_bench PRIVATE ssf::simulator benchmark::benchmark ssf_warnings)

# Sliding-window estimator ms per frame (solve + marginalization) for windows of 5, 10, 20
# frames on the feature-level simulation, one Ceres thread; network inference excluded.
add_executable(ssf_sliding_window_bench sliding_window_bench.cpp)
target_include_directories(ssf_sliding_window_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
target_link_libraries(ssf_sliding_window_bench PRIVATE ssf::optimizer benchmark::benchmark ssf_warnings)

# Sliding-window building blocks, one thread: IMU preintegration ns per sample,
# repropagation, ImuFactor::Evaluate with/without Jacobians, marginalizing the oldest state.
add_executable(ssf_optimizer_bench optimizer_bench.cpp)
target_link_libraries(ssf_optimizer_bench PRIVATE ssf::optimizer benchmark::benchmark ssf_warnings)
