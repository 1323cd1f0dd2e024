# One binary that links both Ceres and libtorch, as the hybrid estimator will:
# proves the BLAS fix of DESIGN §7 (no ATLAS in the process).
ssf_add_gtest(NAME blas_vendor_test SOURCES blas_vendor_test.cpp
  LINK Ceres::ceres ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS} LABELS blas)
