#include "ismpc/planner/elevation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ismpc::planner {

namespace {

constexpr double kTolM = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

}  // namespace

bool Surface::bounded() const {
  return std::isfinite(x_m[0]) && std::isfinite(x_m[1]) && std::isfinite(y_m[0]) &&
         std::isfinite(y_m[1]);
}

bool Surface::contains(double x, double y) const {
  return x_m[0] - kTolM <= x && x <= x_m[1] + kTolM && y_m[0] - kTolM <= y && y <= y_m[1] + kTolM;
}

double Surface::height_at_m(double x) const {
  if (slope_rad == 0.0) return z_m;
  return z_m + (x - x_m[0]) * std::tan(slope_rad);
}

Point footprint_half_extents_m(double yaw_rad, const FootSize& foot_size_m) {
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  const double half_l = 0.5 * foot_size_m[0], half_w = 0.5 * foot_size_m[1];
  return {c * half_l + s * half_w, s * half_l + c * half_w};
}

Corners footprint_corners_m(double x_m, double y_m, double yaw_rad, const FootSize& foot_size_m) {
  const double hx = 0.5 * foot_size_m[0], hy = 0.5 * foot_size_m[1];
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double local[4][2] = {{hx, hy}, {hx, -hy}, {-hx, -hy}, {-hx, hy}};
  Corners out{};
  for (int i = 0; i < 4; ++i) {
    const double lx = local[i][0], ly = local[i][1];
    out[i] = {lx * c + ly * (-s) + x_m, lx * s + ly * c + y_m};  // local @ [[c, s], [-s, c]]
  }
  return out;
}

ElevationMap::ElevationMap(const Terrain& terrain) : overhangs_(terrain.overhangs) {
  if (terrain.patches.empty()) surfaces_.push_back(Surface{{-kInf, kInf}, {-kInf, kInf}, 0.0, 0.0});
  for (const Patch& p : terrain.patches) surfaces_.push_back(Surface{p.x_m, p.y_m, p.z_m, 0.0});
  for (const Ramp& r : terrain.ramps)
    surfaces_.push_back(Surface{r.x_m, r.y_m, r.z_m, r.slope_deg * (kPi / 180.0)});
}

const Surface* ElevationMap::surface_at(double x, double y) const {
  const Surface* best = nullptr;
  double best_z = -kInf;
  for (const Surface& s : surfaces_) {
    if (!s.contains(x, y)) continue;
    const double z = s.height_at_m(x);
    if (z > best_z + kTolM) {
      best = &s;
      best_z = z;
    }
  }
  return best;
}

double ElevationMap::top_height_m(double x, double y) const {
  const Surface* s = surface_at(x, y);
  return s == nullptr ? -kInf : s->height_at_m(x);
}

double ElevationMap::height_at_m(double x, double y) const {
  const Surface* s = surface_at(x, y);
  if (s == nullptr) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "no ground at (%.3f, %.3f) m: it is outside every terrain patch and ramp; "
                  "extend terrain.patches or keep the gait on them",
                  x, y);
    throw PlanError(text);
  }
  return s->height_at_m(x);
}

double ElevationMap::slope_at_rad(double x, double y) const {
  const Surface* s = surface_at(x, y);
  return s == nullptr ? 0.0 : s->slope_rad;
}

const Surface* ElevationMap::footprint_surface(double x, double y, double yaw_rad,
                                               const FootSize& foot_size_m) const {
  const Corners corners = footprint_corners_m(x, y, yaw_rad, foot_size_m);
  // the ground under the foot is sampled just inside its corners: a foot flush with the riser
  // of a higher step stands on the lower patch
  const Corners inner =
      footprint_corners_m(x, y, yaw_rad, {foot_size_m[0] - 2e-6, foot_size_m[1] - 2e-6});
  double tops[4];
  for (int i = 0; i < 4; ++i) tops[i] = top_height_m(inner[i][0], inner[i][1]);
  for (const Surface& s : surfaces_) {
    bool all = true;
    for (int i = 0; i < 4 && all; ++i)
      all = s.contains(corners[i][0], corners[i][1]) &&
            s.height_at_m(inner[i][0]) >= tops[i] - kTolM;
    if (all) return &s;
  }
  return nullptr;
}

bool ElevationMap::fits(double x, double y, double yaw_rad, const FootSize& foot_size_m) const {
  return footprint_surface(x, y, yaw_rad, foot_size_m) != nullptr;
}

std::optional<Point> ElevationMap::fit_toward(double x, double y, double yaw_rad,
                                              const Point& toward, const FootSize& foot_size_m) const {
  const Corners corners = footprint_corners_m(x, y, yaw_rad, foot_size_m);
  const double d[2] = {toward[0] - x, toward[1] - y};
  double lows[2] = {kInf, kInf}, highs[2] = {-kInf, -kInf};
  for (const Point& c : corners)
    for (int a = 0; a < 2; ++a) {
      lows[a] = std::min(lows[a], c[a]);
      highs[a] = std::max(highs[a], c[a]);
    }
  std::vector<std::pair<double, double>> candidates;
  for (const Surface& s : surfaces_) {
    double a_lo = 0.0, a_hi = 1.0;
    const Interval* bounds[2] = {&s.x_m, &s.y_m};
    for (int axis = 0; axis < 2; ++axis) {
      // s_lo <= low + a d and high + a d <= s_hi; fits() allows kTolM more
      const double lo_gap = (*bounds[axis])[0] - lows[axis];
      const double hi_gap = (*bounds[axis])[1] - highs[axis];
      if (std::abs(d[axis]) < 1e-15) {
        if (lo_gap > kTolM || hi_gap < -kTolM) a_lo = 2.0;
        continue;
      }
      if (d[axis] > 0) {
        a_lo = std::max(a_lo, lo_gap / d[axis]);
        a_hi = std::min(a_hi, hi_gap / d[axis]);
      } else {
        a_lo = std::max(a_lo, hi_gap / d[axis]);
        a_hi = std::min(a_hi, lo_gap / d[axis]);
      }
    }
    if (a_lo <= a_hi) candidates.emplace_back(a_lo, a_hi);
  }
  std::sort(candidates.begin(), candidates.end());
  const double length = std::hypot(d[0], d[1]);
  for (const auto& [a_lo, a_hi] : candidates) {
    // the first point inside the rectangle; scan on if another surface lies above it there
    const long num = std::max(2L, static_cast<long>(length * (a_hi - a_lo) / 0.005) + 1);
    const double step = (a_hi - a_lo) / static_cast<double>(num - 1);  // numpy.linspace
    for (long i = 0; i < num; ++i) {
      const double a = i == num - 1 ? a_hi : static_cast<double>(i) * step + a_lo;
      const double px = x + a * d[0], py = y + a * d[1];
      if (fits(px, py, yaw_rad, foot_size_m)) return Point{px, py};
    }
  }
  return std::nullopt;
}

std::optional<Region> ElevationMap::footstep_region(double x, double y, double yaw_rad,
                                                    const FootSize& foot_size_m) const {
  const Surface* s = footprint_surface(x, y, yaw_rad, foot_size_m);
  if (s == nullptr) s = surface_at(x, y);
  if (s == nullptr || !s->bounded()) return std::nullopt;
  const Point h = footprint_half_extents_m(yaw_rad, foot_size_m);
  return Region{std::min(s->x_m[0] + h[0], x), std::max(s->x_m[1] - h[0], x),
                std::min(s->y_m[0] + h[1], y), std::max(s->y_m[1] - h[1], y)};
}

std::optional<double> ElevationMap::overhang_bottom_m(double x_min, double x_max, double y_min,
                                                      double y_max) const {
  std::optional<double> bottom;
  for (const Overhang& o : overhangs_)
    if (o.x_m[0] <= x_max && o.x_m[1] >= x_min && o.y_m[0] <= y_max && o.y_m[1] >= y_min)
      bottom = bottom ? std::min(*bottom, o.z_m[0]) : o.z_m[0];
  return bottom;
}

}  // namespace ismpc::planner
