// The swing leg's angular momentum in the ZMP: the moving constraint centre of each walking
// single support offset by -k a_sw(t), a_sw the swing foot's planned horizontal acceleration
// (the kinematic controller's quintic from footstep j - 1 to j + 1 over the single support of j).
// The Python twin, ismpc/fmus/mpc/swing_momentum.py, has the model and its measurement.
#include <algorithm>

#include "ismpc/mpc/stages.hpp"

namespace ismpc::mpc {

MatrixXd swing_zmp_offset(const Timeline& tl, double gain_m_per_mps2, const MatrixXd& xy_m,
                          const Support* previous_support) {
  const Eigen::Index n_samples = tl.t_s.size();
  MatrixXd out = MatrixXd::Zero(n_samples, 2);
  if (gain_m_per_mps2 == 0.0) return out;
  const WindowArrays& w = tl.window;
  const int n = static_cast<int>(w.start.size());
  const int j0 = tl.step[0];
  const double t_end_s = tl.t_s[n_samples - 1];
  for (Eigen::Index i = 0; i < n_samples; ++i) {
    const int j = tl.step[i];
    // the swing's target must be a footstep of the preview (mpc.fmu's window need not hold later ones)
    if (tl.phase[i] != SINGLE || j + 1 >= n - 1 || w.run[static_cast<std::size_t>(j)] ||
        w.start[j + 1] > t_end_s + 1e-9)
      continue;
    double x_prev, y_prev;
    int side_prev;
    bool run_prev;
    if (j == j0) {  // the lift-off point of the current swing: the MPC's memory (not in mpc.fmu's window)
      if (previous_support == nullptr) continue;
      x_prev = previous_support->x_m;
      y_prev = previous_support->y_m;
      side_prev = previous_support->side;
      run_prev = previous_support->run;
    } else {
      x_prev = xy_m(j - 1 - j0, 0);
      y_prev = xy_m(j - 1 - j0, 1);
      side_prev = w.side[j - 1];
      run_prev = w.run[static_cast<std::size_t>(j - 1)];
    }
    if (run_prev || w.side[j] == SIDE_BOTH || side_prev == SIDE_BOTH) continue;
    const double T = w.ss[j];
    if (T <= 1e-6) continue;
    const double s = std::min(std::max((tl.t_s[i] - w.start[j]) / T, 0.0), 1.0);
    const double d2 = (60.0 * s - 180.0 * s * s + 120.0 * s * s * s) / (T * T);
    out(i, 0) = -gain_m_per_mps2 * (xy_m(j + 1 - j0, 0) - x_prev) * d2;
    if (w.side[j + 1] != SIDE_BOTH) out(i, 1) = -gain_m_per_mps2 * (xy_m(j + 1 - j0, 1) - y_prev) * d2;
  }
  return out;
}

}  // namespace ismpc::mpc
