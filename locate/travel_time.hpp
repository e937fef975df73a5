#pragma once
// Travel time from the impact spot to a sensor at distance d, with the optional
// near-field correction of the HVI-influenced area (Eq. 18).
//
// WHY: close to the spot the material is shocked and the first arrival runs
// faster than the plate wave (about 6600 m/s falling to 5300 m/s within 8 mm,
// paper Figure 3). Eq. 19 ignores that, which is exact for time *differences*
// when every sensor lies outside the influenced area (the shocked leg is common
// to all paths and cancels), but biases t0 and any sensor inside the area.
//
// Maths contract. With a shock-speed profile v_HVI(r) tabulated on
// 0 <= r <= R (linear between nodes, constant v_HVI(r_0) below the first node)
// and the plate slowness s = 1 / v_plate beyond R:
//
//   T(d; s) = A(min(d, R)) + s * max(d - R, 0),   A(x) = int_0^x dr / v_HVI(r),
//   dT/dd   = 1 / v_HVI(d) for d < R,  s for d > R;   dT/ds = max(d - R, 0).
//
// A is integrated exactly per linear segment (a logarithm). Without a profile
// (the default) R = 0 and T(d; s) = s d: Eq. 19.
#include <filesystem>
#include <vector>

namespace hvi::locate {

struct ShockSpeedProfile {
  std::vector<double> r_m;        // strictly increasing, >= 0
  std::vector<double> speed_m_s;  // > 0
};

// Reads a CSV with header `r_m,speed_m_s`; bad rows are InputErrors naming file:line.
ShockSpeedProfile read_shock_speed_profile(const std::filesystem::path& path);

class TravelTimeModel {
 public:
  TravelTimeModel() = default;  // Eq. 19: no influenced area
  // Throws InputError("shock-speed profile", ...) for an invalid table.
  explicit TravelTimeModel(const ShockSpeedProfile& profile);

  bool has_near_field() const { return !r_.empty(); }
  double radius_m() const { return r_.empty() ? 0.0 : r_.back(); }

  double time_s(double d_m, double slowness_s_m) const {
    if (r_.empty()) return slowness_s_m * d_m;
    if (d_m >= r_.back()) return a_.back() + slowness_s_m * (d_m - r_.back());
    return shocked_time_s(d_m);
  }
  double dtime_dd(double d_m, double slowness_s_m) const {
    if (r_.empty() || d_m >= r_.back()) return slowness_s_m;
    return 1.0 / speed_at(d_m);
  }
  double dtime_ds(double d_m) const { return d_m > radius_m() ? d_m - radius_m() : 0.0; }

 private:
  double shocked_time_s(double d_m) const;
  double speed_at(double d_m) const;
  std::vector<double> r_, v_, a_;  // nodes (r_[0] = 0), speeds, A(r_k)
};

}  // namespace hvi::locate
