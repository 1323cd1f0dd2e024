#include "ssf/estimator/relative_pose_measurement.h"

#include <cmath>
#include <sstream>

namespace ssf {
namespace {

void put(std::ostringstream& out, double v) {
  out << ',';
  if (std::isnan(v)) {
    out << "nan";
  } else {
    out << v;
  }
}

}  // namespace

std::string relativePoseCsvHeader() {
  return "t_prev_ns,t_curr_ns,index,tx,ty,tz,rx,ry,rz,var_tx,var_ty,var_tz,var_rx,var_ry,var_rz,"
         "visual_selection,inertial_selection,image_missing,imu_missing,inference_ms";
}

std::string toCsvRow(const RelativePoseMeasurement& m) {
  std::ostringstream out;
  out.precision(17);   // max_digits10: a replayed recording (hybrid-replay) reproduces its run
  out << m.t_prev_ns << ',' << m.t_curr_ns << ',' << m.index;
  const Vector6d xi_parts = [&] {
    Vector6d v;
    v.head<3>() = m.T_prev_curr.translation();
    v.tail<3>() = so3::log(m.T_prev_curr.rotation());
    return v;
  }();
  for (int i = 0; i < 6; ++i) put(out, xi_parts[i]);
  for (int i = 0; i < 6; ++i) put(out, m.variance[i]);
  put(out, m.visual_selection);
  put(out, m.inertial_selection);
  out << ',' << (m.image_missing ? 1 : 0) << ',' << (m.imu_missing ? 1 : 0);
  put(out, m.inference_ms);
  return out.str();
}

}  // namespace ssf
