#pragma once
// A still start in front of any trajectory (SimulationConfig::still_start_s): the
// platform rests at the trajectory's first pose for `still_s`, then eases into the
// motion over `ramp_s` by a time warp tau(t) whose rate tau' rises from 0 to 1 as the
// smoothstep 3u^2 - 2u^3 (u = (t - still_s) / ramp_s), so velocity and acceleration
// stay continuous and the IMU synthesized from the derivatives stays consistent:
//   v = v(tau) tau',  a = a(tau) tau'^2 + v(tau) tau'',  omega = omega(tau) tau'.
// Real sequences start like this (EuRoC's MAV rests on the ground), and static
// initialization needs it.
#include <memory>

#include "ssf/simulator/kinematic_trajectory.h"

namespace ssf::simulator {

class StillStartTrajectory final : public KinematicTrajectory {
 public:
  /// `inner` must start at 0 (a profile trajectory); still_s >= 0, ramp_s > 0 [s].
  StillStartTrajectory(std::unique_ptr<KinematicTrajectory> inner, double still_s, double ramp_s = 1.0);
  double startTime() const override { return inner_->startTime(); }
  /// The warped clock runs behind: the inner end is reached later than the inner's end.
  double endTime() const override { return inner_->endTime(); }
  KinematicState evaluate(double t_s) const override;

 private:
  std::unique_ptr<KinematicTrajectory> inner_;
  double still_s_, ramp_s_;
};

}  // namespace ssf::simulator
