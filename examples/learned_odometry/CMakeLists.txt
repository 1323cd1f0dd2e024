# Runs the learned relative-pose front end (a shipped selective-fusion model) on a
# dataset folder, built against the installed package (needs an ssf built with torch):
#   cmake -S examples/learned_odometry -B build-learned-odometry -DCMAKE_PREFIX_PATH=<install prefix>
#   build-learned-odometry/ssf_learned_odometry <prefix>/share/ssf/models/soft.pt <EuRoC ASL folder>
cmake_minimum_required(VERSION 3.22)
project(ssf_learned_odometry LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ssf 0.1 REQUIRED)
if(NOT TARGET ssf::learned)
  message(FATAL_ERROR "this ssf was built without torch (SSF_WITH_TORCH=OFF): no ssf::learned")
endif()
add_executable(ssf_learned_odometry main.cpp)
# ssf::learned's headers are torch-free; torch comes in only at link time.
target_link_libraries(ssf_learned_odometry PRIVATE ssf::learned ssf::datasets)
