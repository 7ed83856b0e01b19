// Riser clearance of swing feet (clearance.hpp), the same operations in the same order as
// ismpc/fmus/kinematics/clearance.py.
#include "ismpc/kinematics/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ismpc::kinematics {

namespace {

constexpr double kLevelM = 0.005;  // ground height differences below this are level
constexpr int kPathSamples = 33;   // points along the path where the ground is read
constexpr int kTimeSamples = 25;   // instants of the swing where the clearance is checked
constexpr int kTrimSteps = 12;     // the start's delay and the end's advance in steps of MAX_TRIM / 12
constexpr double kMaxTrim = 0.6;   // the window keeps at least 40 % of the remaining swing
constexpr double kInf = std::numeric_limits<double>::infinity();

// numpy.linspace(start, stop, n)[i]
double linspace(double start, double stop, int n, int i) {
  return i == n - 1 ? stop : i * ((stop - start) / (n - 1)) + start;
}

// Candidate (delay of the start, advance of the end) as step counts, widest window first, the
// more even split first among equal widths.
std::vector<std::pair<int, int>> candidates() {
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a <= kTrimSteps; ++a)
    for (int b = 0; b <= kTrimSteps; ++b)
      if (a + b <= kTrimSteps) out.emplace_back(a, b);
  std::stable_sort(out.begin(), out.end(), [](const auto& l, const auto& r) {
    return std::make_pair(l.first + l.second, std::abs(l.first - l.second)) <
           std::make_pair(r.first + r.second, std::abs(r.first - r.second));
  });
  return out;
}

// Normalised quintic 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] (0 before, 1 after).
double rest_to_rest(double tau) {
  tau = std::min(std::max(tau, 0.0), 1.0);
  return std::pow(tau, 3.0) * (10.0 + tau * (-15.0 + 6.0 * tau));
}

}  // namespace

SoleClearance::SoleClearance(const SoleClearanceParams& p)
    : half_m_{0.5 * p.foot_length_m, 0.5 * p.foot_width_m}, margin_m_(p.margin_m), plane_(p.terrain.patches.empty()) {
  for (const Patch& patch : p.terrain.patches)
    boxes_.push_back({patch.x_m[0], patch.x_m[1], patch.y_m[0], patch.y_m[1], patch.z_m, 0.0});
  for (const Ramp& r : p.terrain.ramps)
    boxes_.push_back({r.x_m[0], r.x_m[1], r.y_m[0], r.y_m[1], r.z_m, std::tan(r.slope_deg * (M_PI / 180.0))});
  std::vector<double> heights;
  for (const auto& b : boxes_) heights.push_back(b[4]);
  for (const auto& b : boxes_) heights.push_back(b[4] + (b[1] - b[0]) * b[5]);
  if (plane_) heights.push_back(0.0);
  level_ = heights.empty() ||
           *std::max_element(heights.begin(), heights.end()) - *std::min_element(heights.begin(), heights.end()) <
               kLevelM;
}

SoleClearance::Ground SoleClearance::ground_m(const Eigen::MatrixX3d& poses) const {
  const Eigen::Index n = poses.rows();
  Ground g{Eigen::VectorXd::Constant(n, -kInf), Eigen::VectorXd::Constant(n, kInf), Eigen::VectorXd::Zero(n)};
  constexpr double eps = 1e-6;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = poses(i, 0), y = poses(i, 1), yaw = poses(i, 2);
    const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
    const double hx = c * half_m_[0] + s * half_m_[1];
    const double hy = s * half_m_[0] + c * half_m_[1];
    for (const auto& b : boxes_) {
      if (!(b[0] < x + hx - eps && b[1] > x - hx + eps && b[2] < y + hy - eps && b[3] > y - hy + eps)) continue;
      // the ground's height at both ends of the overlap of the sole's x range with the box
      const double z_a = b[4] + (std::max(x - hx, b[0]) - b[0]) * b[5];
      const double z_b = b[4] + (std::min(x + hx, b[1]) - b[0]) * b[5];
      g.high[i] = std::max(g.high[i], std::max(z_a, z_b));
      g.low[i] = std::min(g.low[i], std::min(z_a, z_b));
      g.tilt[i] = std::max(g.tilt[i], std::abs(z_b - z_a));
    }
    if (plane_) g.high[i] = std::max(g.high[i], 0.0), g.low[i] = std::min(g.low[i], 0.0);
    if (!std::isfinite(g.low[i])) g.low[i] = g.high[i];
  }
  return g;
}

Eigen::VectorXd SoleClearance::required_z_m(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                            double start_ground_z_m) const {
  Eigen::MatrixX3d poses(kPathSamples, 3);
  for (int i = 0; i < kPathSamples; ++i) {
    const double s = linspace(0.0, 1.0, kPathSamples, i);
    for (int k = 0; k < 3; ++k) poses(i, k) = start[k] + s * (goal[k] - start[k]);
  }
  const Ground g = ground_m(poses);
  const double ends_m = std::max(start_ground_z_m, g.high[kPathSamples - 1]);
  Eigen::VectorXd required(kPathSamples);
  for (int i = 0; i < kPathSamples; ++i) {
    const bool riser = (g.high[i] - g.low[i] - g.tilt[i] > kLevelM) || (g.high[i] > ends_m + kLevelM);
    required[i] = g.high[i] + (riser ? margin_m_ : 0.0);
  }
  return required;
}

std::pair<double, double> SoleClearance::move_window(double t_s, double touchdown_s, const Eigen::Vector3d& start,
                                                     const Eigen::Vector3d& goal, double start_ground_z_m,
                                                     const std::function<double(double)>& z_at) const {
  if (level_ || touchdown_s <= t_s) return {t_s, touchdown_s};
  Eigen::VectorXd required = required_z_m(start, goal, start_ground_z_m);
  const int last = kPathSamples - 1;
  // the sole is at its start and lands at its goal: the ends need no more than that
  required[0] = std::min(required[0], z_at(t_s));
  required[last] = std::min(required[last], z_at(touchdown_s));
  if (required.maxCoeff() <= std::max(required[0], required[last]) + 1e-9) return {t_s, touchdown_s};
  double times[kTimeSamples], z[kTimeSamples];
  for (int i = 0; i < kTimeSamples; ++i) {
    times[i] = linspace(t_s, touchdown_s, kTimeSamples, i);
    z[i] = z_at(times[i]);
  }
  // between two path points the sole needs the higher of their heights; at the start, its own
  Eigen::VectorXd interval(last);
  for (int i = 0; i < last; ++i) interval[i] = std::max(required[i + 1], required[i]);
  const double duration_s = touchdown_s - t_s;
  std::pair<double, double> best{t_s, touchdown_s};
  double best_slack = -kInf;
  static const std::vector<std::pair<int, int>> kCandidates = candidates();
  for (const auto& [ia, ib] : kCandidates) {
    const double a = linspace(0.0, kMaxTrim, kTrimSteps + 1, ia), b = linspace(0.0, kMaxTrim, kTrimSteps + 1, ib);
    const double t_a = t_s + a * duration_s, t_b = touchdown_s - b * duration_s;
    double slack = kInf;
    for (int i = 0; i < kTimeSamples; ++i) {
      const double s = rest_to_rest((times[i] - t_a) / (t_b - t_a));
      const int k = std::min(std::max(static_cast<int>(std::ceil(s * last - 1e-9)), 0), last);
      double need = k == 0 ? required[0] : interval[std::max(k - 1, 0)];
      if (s >= 1.0 - 1e-9) need = required[last];
      slack = std::min(slack, z[i] - need);
    }
    if (slack >= -1e-4) return {t_a, t_b};
    if (slack > best_slack) best = {t_a, t_b}, best_slack = slack;
  }
  return best;
}

}  // namespace ismpc::kinematics
