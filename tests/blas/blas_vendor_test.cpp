// Fails if a binary linking Ceres and libtorch resolves BLAS to ATLAS.
#include <dlfcn.h>

#include <fstream>
#include <string>

#include <ceres/ceres.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

namespace {

struct Square {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] - T(3.0);
    return true;
  }
};

std::string libraryDefining(const char* symbol) {
  void* address = dlsym(RTLD_DEFAULT, symbol);
  if (address == nullptr) return "";
  Dl_info info{};
  if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "";
  return info.dli_fname;
}

std::string mappedLibraries() {
  std::ifstream maps("/proc/self/maps");
  return std::string(std::istreambuf_iterator<char>(maps), std::istreambuf_iterator<char>());
}

TEST(BlasVendor, CeresAndTorchShareOpenBlasNotAtlas) {
  // Use both libraries so neither is dropped by --as-needed.
  double x = 0.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Square, 1, 1>(new Square), nullptr, &x);
  ceres::Solver::Options options;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_NEAR(x, 3.0, 1e-6);

  const torch::Tensor a = torch::ones({64, 64});
  const torch::Tensor c = torch::mm(a, a);
  EXPECT_FLOAT_EQ(c[0][0].item<float>(), 64.0f);

  const std::string sgemm = libraryDefining("sgemm_");
  ASSERT_FALSE(sgemm.empty()) << "sgemm_ is not resolvable in this process";
  EXPECT_EQ(sgemm.find("atlas"), std::string::npos) << "sgemm_ binds to " << sgemm;
  EXPECT_EQ(libraryDefining("dgemm_").find("atlas"), std::string::npos);
  const std::string maps = mappedLibraries();
  EXPECT_EQ(maps.find("libatlas"), std::string::npos) << "libatlas is mapped into the process";
  EXPECT_EQ(maps.find("libf77blas"), std::string::npos) << "libf77blas is mapped into the process";
}

}  // namespace
