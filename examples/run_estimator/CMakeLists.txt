# Runs the MSCKF (KLT front end) on a dataset folder, built against the installed package:
#   cmake -S examples/run_estimator -B build-run-estimator -DCMAKE_PREFIX_PATH=<install prefix>
#   build-run-estimator/ssf_run_estimator <EuRoC ASL or KITTI raw folder>
cmake_minimum_required(VERSION 3.22)
project(ssf_run_estimator LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ssf 0.1 REQUIRED)
add_executable(ssf_run_estimator main.cpp)
target_link_libraries(ssf_run_estimator PRIVATE ssf::estimator ssf::datasets ssf::frontends ssf::pipeline)
