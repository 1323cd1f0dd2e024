#include "ssf/estimator/imu_state.h"

#include "ssf/core/so3.h"

namespace ssf {

ImuState boxPlus(const ImuState& state, const ImuErrorVector& dx) {
  ImuState out = state;
  out.q_W_B = (state.q_W_B * so3::expQuat(dx.segment<3>(ImuErrorIndex::kTheta))).normalized();
  out.p_W_B += dx.segment<3>(ImuErrorIndex::kPosition);
  out.v_W += dx.segment<3>(ImuErrorIndex::kVelocity);
  out.gyro_bias += dx.segment<3>(ImuErrorIndex::kGyroBias);
  out.accel_bias += dx.segment<3>(ImuErrorIndex::kAccelBias);
  return out;
}

ImuErrorVector boxMinus(const ImuState& a, const ImuState& b) {
  ImuErrorVector dx;
  dx.segment<3>(ImuErrorIndex::kTheta) = so3::log(b.q_W_B.conjugate() * a.q_W_B);
  dx.segment<3>(ImuErrorIndex::kPosition) = a.p_W_B - b.p_W_B;
  dx.segment<3>(ImuErrorIndex::kVelocity) = a.v_W - b.v_W;
  dx.segment<3>(ImuErrorIndex::kGyroBias) = a.gyro_bias - b.gyro_bias;
  dx.segment<3>(ImuErrorIndex::kAccelBias) = a.accel_bias - b.accel_bias;
  return dx;
}

}  // namespace ssf
