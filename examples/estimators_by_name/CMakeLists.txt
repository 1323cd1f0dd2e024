# Estimators built by name (hybrid-soft, optimizer-classical, a YAML-configured msckf)
# against the installed package (a libtorch build of ssf, for hybrid-soft):
#   cmake -S examples/estimators_by_name -B build-by-name -DCMAKE_PREFIX_PATH=<install prefix>
#   build-by-name/ssf_estimators_by_name <dataset folder> examples/estimators_by_name/msckf.yaml
cmake_minimum_required(VERSION 3.22)
project(ssf_estimators_by_name LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ssf 0.1 REQUIRED)
add_executable(ssf_estimators_by_name main.cpp)
target_link_libraries(ssf_estimators_by_name PRIVATE ssf::pipeline)
