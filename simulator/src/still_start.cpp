#include "ssf/simulator/still_start.h"

#include <algorithm>
#include <stdexcept>

namespace ssf::simulator {

StillStartTrajectory::StillStartTrajectory(std::unique_ptr<KinematicTrajectory> inner, double still_s, double ramp_s)
    : inner_(std::move(inner)), still_s_(still_s), ramp_s_(ramp_s) {
  if (!inner_ || !(still_s_ >= 0.0) || !(ramp_s_ > 0.0)) {
    throw std::invalid_argument("StillStartTrajectory: needs a trajectory, still_s >= 0 and ramp_s > 0");
  }
}

KinematicState StillStartTrajectory::evaluate(double t_s) const {
  const double t0 = inner_->startTime();
  if (t_s < t0 || t_s > endTime()) throw std::out_of_range("StillStartTrajectory::evaluate: time out of range");
  const double t = t_s - t0;
  // tau(t) - t0: 0 while still; the smoothstep's integral over the ramp; then t - still - ramp / 2.
  double tau = 0.0, rate = 0.0, rate_dot = 0.0;
  if (t >= still_s_ + ramp_s_) {
    tau = t - still_s_ - 0.5 * ramp_s_;
    rate = 1.0;
  } else if (t > still_s_) {
    const double u = (t - still_s_) / ramp_s_;
    tau = ramp_s_ * (u * u * u - 0.5 * u * u * u * u);
    rate = 3.0 * u * u - 2.0 * u * u * u;
    rate_dot = (6.0 * u - 6.0 * u * u) / ramp_s_;
  }
  KinematicState s = inner_->evaluate(t0 + std::min(tau, inner_->endTime() - t0));
  s.a_W = s.a_W * rate * rate + s.v_W * rate_dot;
  s.v_W *= rate;
  s.omega_B *= rate;
  return s;
}

}  // namespace ssf::simulator
