// Links ssf::estimator and ssf::datasets from an installed ssf and uses both:
// projects a world point through a camera mounted on a moving body, and, given
// an EuRoC ASL folder, prints its stream sizes.
#include <cmath>
#include <iostream>

#include "ssf/datasets/euroc.h"
#include "ssf/estimator/camera.h"
#include "ssf/core/input_error.h"
#include "ssf/core/se3.h"

int main(int argc, char** argv) {
  const ssf::SE3 T_W_B(ssf::so3::expQuat(Eigen::Vector3d(0.0, 0.0, M_PI / 2)), Eigen::Vector3d(1.0, 2.0, 0.0));
  // Camera looking along the body x axis: z_C = x_B, x_C = -y_B, y_C = -z_B.
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const ssf::SE3 T_B_C(R_B_C, Eigen::Vector3d::Zero());
  ssf::CameraIntrinsics intrinsics;
  intrinsics.width = 640;
  intrinsics.height = 480;
  intrinsics.fx = intrinsics.fy = 500.0;
  intrinsics.cx = 319.5;
  intrinsics.cy = 239.5;
  const ssf::CameraModel camera(intrinsics);

  // The body faces +y in the world; a point 5 m ahead projects to the principal point.
  const Eigen::Vector3d p_W(1.0, 7.0, 0.0);
  const Eigen::Vector3d p_C = (T_W_B * T_B_C).inverse() * p_W;
  const auto uv = camera.project(p_C);
  if (!uv || std::abs(uv->x() - 319.5) > 1e-9 || std::abs(uv->y() - 239.5) > 1e-9) {
    std::cerr << "unexpected projection\n";
    return 1;
  }
  std::cout << "projected to " << uv->transpose() << " at depth " << p_C.z() << " m\n";

  if (argc > 1) {
    try {
      const ssf::Sequence sequence = ssf::readEurocAsl(argv[1]);
      std::cout << sequence.imu.size() << " IMU samples, "
                << (sequence.cameras.empty() ? 0 : sequence.cameras[0].frames.size()) << " frames\n";
    } catch (const ssf::InputError& e) {
      std::cerr << e.what() << "\n";
      return 2;
    }
  }
  return 0;
}
