# A program outside the ssf tree, built against the installed package:
#   cmake -S examples/find_package_consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.22)
project(ssf_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ssf 0.1 REQUIRED)
add_executable(ssf_consumer main.cpp)
target_link_libraries(ssf_consumer PRIVATE ssf::estimator ssf::datasets)
