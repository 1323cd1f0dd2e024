# Every dependency comes from Debian 12's packages (tools/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video calib3d features2d)
# libdeflate: the fast path of grayscale PNG decoding (datasets/include/ssf/datasets/gray_png.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(libdeflate REQUIRED IMPORTED_TARGET libdeflate)

# BLAS fix (DESIGN §7). Debian's Ceres imports a static libceres.a whose link
# interface hard-codes ATLAS; in a binary that also links libtorch, torch's
# sgemm_ would then bind to ATLAS. Both parts are needed: a generic BLAS vendor
# (resolved through the alternatives system to OpenBLAS-openmp), and ATLAS
# removed from the imported target's interface.
set(BLA_VENDOR Generic)
find_package(Ceres REQUIRED)
include(SsfCeresBlasFix)
ssf_drop_atlas_from_ceres()

if(SSF_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()
