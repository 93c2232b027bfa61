#pragma once
// Second-order Butterworth low-pass on a 3-vector, discretised by the bilinear transform
// with prewarping. INDI filters the gyro and the modelled rotor torque with the same
// filter so that both carry the same delay (Smeur et al.).
#include <Eigen/Core>
#include <cmath>

namespace rotorlab {

class LowPassFilter {
 public:
  LowPassFilter(double cutoff_hz, double dt) {
    const double k = std::tan(M_PI * cutoff_hz * dt), q = std::sqrt(2.0), norm = 1 / (1 + q * k + k * k);
    b0_ = k * k * norm;
    b1_ = 2 * b0_;
    a1_ = 2 * (k * k - 1) * norm;
    a2_ = (1 - q * k + k * k) * norm;
  }
  // Starts at rest at x (no transient from zero).
  void reset(const Eigen::Vector3d& x) { x1_ = x2_ = y1_ = y2_ = x; }
  Eigen::Vector3d update(const Eigen::Vector3d& x) {
    const Eigen::Vector3d y = b0_ * x + b1_ * x1_ + b0_ * x2_ - a1_ * y1_ - a2_ * y2_;
    x2_ = x1_;
    x1_ = x;
    y2_ = y1_;
    y1_ = y;
    return y;
  }

 private:
  double b0_, b1_, a1_, a2_;
  Eigen::Vector3d x1_ = Eigen::Vector3d::Zero(), x2_ = Eigen::Vector3d::Zero(), y1_ = Eigen::Vector3d::Zero(),
                  y2_ = Eigen::Vector3d::Zero();
};

}  // namespace rotorlab
