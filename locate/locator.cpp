#include "locate/locator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "locate/events.hpp"

namespace hvi::locate {

namespace {

using clock_type = std::chrono::steady_clock;
constexpr double kMaxSensorSpan_m = 20.0;
double seconds_since(clock_type::time_point t) {
  return std::chrono::duration<double>(clock_type::now() - t).count();
}

struct Start {
  double y, z, v;
};

// (t0, s) minimising sum w (t_i - a_i - t0 - s e_i)^2 at one pixel, s clamped.
double best_offset_and_slowness(const std::vector<Observation>& obs, const TravelTimeModel& model,
                                double y, double z, double s_min, double s_max, double* s_out) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  const std::size_t n = obs.size();
  std::vector<double> a(n), e(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::hypot(y - obs[i].y_m, z - obs[i].z_m);
    a[i] = model.time_s(d, 0.0);
    e[i] = model.has_near_field() ? model.dtime_ds(d) : d;
    const double w = 1.0 / (obs[i].sigma_s * obs[i].sigma_s);
    const double t = obs[i].arrival_s - a[i];
    sw += w;
    sx += w * e[i];
    sy += w * t;
    sxx += w * e[i] * e[i];
    sxy += w * e[i] * t;
  }
  const double det = sw * sxx - sx * sx;
  double s = det > 0.0 ? (sw * sxy - sx * sy) / det : 0.5 * (s_min + s_max);
  s = std::clamp(s, s_min, s_max);
  const double t0 = (sy - s * sx) / sw;
  double rss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (obs[i].arrival_s - a[i] - t0 - s * e[i]) / obs[i].sigma_s;
    rss += r * r;
  }
  *s_out = s;
  return rss;
}

std::vector<Start> coarse_speed_starts(const std::vector<Observation>& obs, const Region& region,
                                       const Options& opt, const TravelTimeModel& model,
                                       std::size_t count) {
  const double extent = std::max(region.y_max_m - region.y_min_m, region.z_max_m - region.z_min_m);
  const Grid g = make_grid(region, extent / 128.0);
  const double s_min = 1.0 / opt.auto_speed_max_m_s, s_max = 1.0 / opt.auto_speed_min_m_s;
  Image cost;  // negative RSS, so find_peaks finds the minima
  cost.grid = g;
  cost.values.resize(g.size());
  std::vector<double> slow(g.size());
  double worst = 0.0;
  std::vector<double> rss(g.size());
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy) {
      const std::size_t k = static_cast<std::size_t>(iz) * static_cast<std::size_t>(g.ny) +
                            static_cast<std::size_t>(iy);
      rss[k] = best_offset_and_slowness(obs, model, g.y(iy), g.z(iz), s_min, s_max, &slow[k]);
      worst = std::max(worst, rss[k]);
    }
  // Map to (0, 1]: 1 / (1 + rss) keeps the ordering and makes find_peaks usable.
  for (std::size_t k = 0; k < g.size(); ++k)
    cost.values[k] = static_cast<float>(1.0 / (1.0 + rss[k]));
  std::vector<Start> out;
  for (const Peak& p : find_peaks(cost, count, 4.0 * g.pixel_m, 0.0)) {
    const std::size_t k = static_cast<std::size_t>(p.iz) * static_cast<std::size_t>(g.ny) +
                          static_cast<std::size_t>(p.iy);
    out.push_back({p.y_m, p.z_m, 1.0 / slow[k]});
  }
  return out;
}

// Wilson-Hilferty approximation of the chi2 quantile for standard-normal quantile zq.
double chi2_quantile(int dof, double zq) {
  const double k = dof;
  const double c = 1.0 - 2.0 / (9.0 * k) + zq * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

// chi2 at (y, z) minimised over t0 (fixed slowness) or over (t0, s), s clamped;
// no allocation, as it runs on every point of the profile grid.
double profile_chi2(const std::vector<Observation>& obs, const TravelTimeModel& model, double y,
                    double z, bool auto_speed, double s_fixed, double s_min, double s_max) {
  const bool near = model.has_near_field();
  auto terms = [&](const Observation& o, double& a, double& e) {
    const double d = std::hypot(y - o.y_m, z - o.z_m);
    a = auto_speed ? model.time_s(d, 0.0) : model.time_s(d, s_fixed);
    e = auto_speed ? (near ? model.dtime_ds(d) : d) : 0.0;
  };
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& o : obs) {
    double a = 0.0, e = 0.0;
    terms(o, a, e);
    const double w = 1.0 / (o.sigma_s * o.sigma_s), t = o.arrival_s - a;
    sw += w;
    sx += w * e;
    sy += w * t;
    sxx += w * e * e;
    sxy += w * e * t;
  }
  double s = 0.0;
  if (auto_speed) {
    const double det = sw * sxx - sx * sx;
    s = det > 0.0 ? (sw * sxy - sx * sy) / det : 0.5 * (s_min + s_max);
    s = std::clamp(s, s_min, s_max);
  }
  const double t0 = (sy - s * sx) / sw;
  double chi2 = 0.0;
  for (const auto& o : obs) {
    double a = 0.0, e = 0.0;
    terms(o, a, e);
    const double r = (o.arrival_s - a - t0 - s * e) / o.sigma_s;
    chi2 += r * r;
  }
  return chi2;
}

ProfileRegion map_profile(const std::vector<Observation>& obs, const TravelTimeModel& model,
                          const RefineSummary& fit, bool auto_speed, double s_min, double s_max,
                          double scale2, double sigma0, double* best_y, double* best_z) {
  const auto t = clock_type::now();
  ProfileRegion pr;
  constexpr int kGrid = 81;
  pr.grid = kGrid;
  double half = 4.0 * sigma0;
  const double s_fixed = 1.0 / fit.speed_m_s;
  for (int pass = 0; pass <= 8; ++pass, half *= 2.0) {
    const double step = 2.0 * half / (kGrid - 1);
    std::vector<double> chi(kGrid * kGrid);
    double lo = std::numeric_limits<double>::infinity();
    int best = 0;
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i) {
        const double y = fit.y_m - half + i * step, z = fit.z_m - half + j * step;
        const int k = j * kGrid + i;
        chi[k] = profile_chi2(obs, model, y, z, auto_speed, s_fixed, s_min, s_max);
        if (chi[k] < lo) lo = chi[k], best = k;
      }
    pr.chi2_min = std::min(lo, fit.chi2);
    *best_y = fit.y_m - half + (best % kGrid) * step;
    *best_z = fit.z_m - half + (best / kGrid) * step;
    bool edge = false;
    pr.y_lo_m = pr.y_hi_m = fit.y_m;
    pr.z_lo_m = pr.z_hi_m = fit.z_m;
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i) {
        const double d = (chi[j * kGrid + i] - pr.chi2_min) / scale2;
        if (d <= 4.0 && (i == 0 || j == 0 || i == kGrid - 1 || j == kGrid - 1)) edge = true;
        if (d > 4.0) continue;
        const double y = fit.y_m - half + i * step, z = fit.z_m - half + j * step;
        pr.y_lo_m = std::min(pr.y_lo_m, y - 0.5 * step);
        pr.y_hi_m = std::max(pr.y_hi_m, y + 0.5 * step);
        pr.z_lo_m = std::min(pr.z_lo_m, z - 0.5 * step);
        pr.z_hi_m = std::max(pr.z_hi_m, z + 0.5 * step);
      }
    pr.half_width_m = half;
    pr.unbounded = edge;
    if (!edge) break;
  }
  pr.seconds = seconds_since(t);
  return pr;
}

// Local minima of chi2_p on a 256-pixel grid over the whole region, lowest first,
// at least `min_separation` from (y0, z0): starts for other basins.
// The spread of the sensors along and across their principal line (standard
// deviations of their positions), and that line through their centroid.
struct ArrayShape {
  double cy_m = 0, cz_m = 0, uy = 1, uz = 0, along_m = 0, across_m = 0;
};
// Below this across/along ratio the array counts as a line (the ratio is a
// judgement, not a law: whether the mirror image is rejected depends on the
// pick errors, which the basin logic then weighs).
constexpr double kCollinearRatio = 0.05;

ArrayShape array_shape(const std::vector<Observation>& obs) {
  ArrayShape a;
  const double n = static_cast<double>(obs.size());
  for (const auto& o : obs) {
    a.cy_m += o.y_m / n;
    a.cz_m += o.z_m / n;
  }
  double syy = 0, szz = 0, syz = 0;
  for (const auto& o : obs) {
    syy += (o.y_m - a.cy_m) * (o.y_m - a.cy_m) / n;
    szz += (o.z_m - a.cz_m) * (o.z_m - a.cz_m) / n;
    syz += (o.y_m - a.cy_m) * (o.z_m - a.cz_m) / n;
  }
  const double mean = 0.5 * (syy + szz), half = std::hypot(0.5 * (syy - szz), syz);
  a.along_m = std::sqrt(mean + half);
  a.across_m = std::sqrt(std::max(0.0, mean - half));
  const double angle = 0.5 * std::atan2(2.0 * syz, syy - szz);
  a.uy = std::cos(angle);
  a.uz = std::sin(angle);
  return a;
}

std::vector<std::pair<double, double>> basin_starts(const std::vector<Observation>& obs,
                                                    const TravelTimeModel& model,
                                                    const Region& region, bool auto_speed,
                                                    double s_fixed, double s_min, double s_max,
                                                    double y0, double z0, double min_separation,
                                                    double chi2_limit) {
  const double extent = std::max(region.y_max_m - region.y_min_m, region.z_max_m - region.z_min_m);
  const Grid g = make_grid(region, extent / 256.0);
  std::vector<double> chi(g.size());
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy)
      chi[static_cast<std::size_t>(iz) * g.ny + iy] =
          profile_chi2(obs, model, g.y(iy), g.z(iz), auto_speed, s_fixed, s_min, s_max);
  std::vector<std::pair<double, std::pair<double, double>>> minima;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy) {
      const double c = chi[static_cast<std::size_t>(iz) * g.ny + iy];
      if (!(c <= chi2_limit)) continue;
      bool lowest = true;
      for (int dz = -1; dz <= 1 && lowest; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int jy = iy + dy, jz = iz + dz;
          if ((dy || dz) && jy >= 0 && jz >= 0 && jy < g.ny && jz < g.nz &&
              chi[static_cast<std::size_t>(jz) * g.ny + jy] < c) {
            lowest = false;
            break;
          }
        }
      if (lowest && std::hypot(g.y(iy) - y0, g.z(iz) - z0) > min_separation)
        minima.push_back({c, {g.y(iy), g.z(iz)}});
    }
  std::sort(minima.begin(), minima.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& m : minima) {
    if (out.size() >= 6) break;
    out.push_back(m.second);
  }
  return out;
}

const char* fusion_name(Fusion f) {
  return f == Fusion::sum ? "sum" : "product";
}

}  // namespace

double check_sensor_span(const std::vector<Sensor>& sensors, const std::string& where) {
  const double span = max_sensor_distance_m(sensors);
  if (span > kMaxSensorSpan_m)
    throw InputError(where, fmt::format("the sensors span {:.4g} m, more than a plate's {:g} m: "
                                        "y_m and z_m are metres (were they written in "
                                        "millimetres?)",
                                        span, kMaxSensorSpan_m));
  return span;
}

Summary locate(const std::vector<Sensor>& sensors, const std::vector<Arrival>& arrivals,
               const Options& opt) {
  const auto t_total = clock_type::now();
  Summary out;
  out.fusion = opt.fusion;
  const bool auto_speed = !opt.speed_m_s.has_value();
  if (!auto_speed) {
    const double v = *opt.speed_m_s;
    if (!std::isfinite(v) || v < 10.0 || v > 1e5)
      throw InputError("--speed",
                       fmt::format("{} m/s is not a plate-wave speed: give a value between 10 and "
                                   "100000 m/s, or 'auto'",
                                   v));
  } else if (!(opt.auto_speed_min_m_s > 0.0) ||
             !(opt.auto_speed_max_m_s > opt.auto_speed_min_m_s)) {
    throw InputError("--speed", "auto speed search range is empty");
  }
  if (!std::isfinite(opt.loss_scale) || !(opt.loss_scale > 0.0))
    throw InputError("--loss-scale", "must be positive");

  if (sensors.size() > opt.max_sensors)
    throw InputError(opt.sensors_where,
                     fmt::format("{} sensors, more than the {} a location is bounded to (the work "
                                 "grows as their square: 300 take ~5 s); give --force",
                                 sensors.size(), opt.max_sensors));
  const double span = check_sensor_span(sensors, opt.sensors_where);
  JoinResult joined =
      join_observations(sensors, arrivals, opt.uncertainty, opt.sensors_where, opt.arrivals_where);
  for (const auto& id : joined.dead) {
    out.rejections.push_back({id, "dead", 0.0, 0.0});
    out.sensors_rejected.push_back(id);
  }
  // Times a wave could take: absolute times within 1e8 s (double keeps 0.1 ns
  // there) and a spread no wave slower than 10 m/s could exceed across the array.
  if (!joined.live.empty()) {
    double lo = joined.live.front().arrival_s, hi = lo;
    for (const auto& o : joined.live) {
      if (std::abs(o.arrival_s) > 1e8)
        throw InputError(opt.arrivals_where,
                         fmt::format("arrival of '{}' at {:.4g} s: times must be within 1e8 s "
                                     "(subtract the test's start)",
                                     o.id, o.arrival_s));
      lo = std::min(lo, o.arrival_s), hi = std::max(hi, o.arrival_s);
    }
    const double longest = std::max(span, 1e-3) / 10.0;
    if (hi - lo > longest)
      throw InputError(opt.arrivals_where,
                       fmt::format("arrivals spread over {:.4g} s, more than any wave slower than "
                                   "10 m/s needs across the sensors ({:.3g} s): not one event",
                                   hi - lo, longest));
  }
  const std::size_t p = auto_speed ? 4 : 3;
  if (joined.live.size() < 3 || joined.live.size() < p) {
    std::string dead;
    for (const auto& id : joined.dead) dead += (dead.empty() ? "" : ", ") + id;
    throw InputError(
        opt.arrivals_where,
        fmt::format("only {} usable sensor(s){}; at least {} are needed to locate{}",
                    joined.live.size(), dead.empty() ? std::string() : " (dead: " + dead + ")", p,
                    auto_speed ? " with --speed auto (3 with a known speed)" : ""));
  }
  if (joined.live.size() == p)
    out.warnings.push_back(fmt::format(
        "only {} usable sensors for {} unknowns: the fit is exact and the solution may be "
        "ambiguous; see 'candidates'",
        p, p));

  const std::vector<Observation>& live = joined.live;
  const Region region = opt.region ? *opt.region : default_region(live, 0.2);
  const double extent = std::max(region.y_max_m - region.y_min_m, region.z_max_m - region.z_min_m);
  const double pixel = opt.pixel_m ? *opt.pixel_m : extent / 500.0;
  const Grid grid = make_grid(region, pixel);
  const TravelTimeModel model =
      opt.near_field ? TravelTimeModel(*opt.near_field) : TravelTimeModel();

  RefineOptions ro;
  ro.estimate_speed = auto_speed;
  ro.loss = opt.loss;
  ro.loss_scale = opt.loss_scale;
  ro.model = model;

  double refine_s = 0.0;
  auto run_refine = [&](const std::vector<Observation>& obs, double y, double z, double v,
                        bool cov) {
    RefineOptions r = ro;
    r.speed_m_s = v;
    const auto t = clock_type::now();
    RefineSummary f = refine(obs, {y, z}, r, cov);
    refine_s += seconds_since(t);
    return f;
  };
  auto better = [](const RefineSummary& a, const RefineSummary& b) {
    return a.cost < b.cost * (1.0 - 1e-9) - 1e-300;
  };

  // Speed for the image.
  double v_image = auto_speed ? 0.0 : *opt.speed_m_s;
  RefineSummary best;
  bool have_best = false;
  if (auto_speed) {
    for (const Start& s : coarse_speed_starts(live, region, opt, model, opt.max_starts)) {
      RefineSummary f = run_refine(live, s.y, s.z, s.v, false);
      if (!have_best || better(f, best)) {
        best = f;
        have_best = true;
      }
    }
    v_image = std::clamp(best.speed_m_s, opt.auto_speed_min_m_s, opt.auto_speed_max_m_s);
  }

  auto make_image = [&](const std::vector<Observation>& obs, double v) {
    const auto t = clock_type::now();
    DistanceMaps maps(grid, obs, model, v);
    ImageOptions io;
    io.speed_m_s = v;
    io.fusion = opt.fusion;
    io.threads = opt.threads;
    Image img = delay_and_sum(maps, obs, io);
    out.image_s += seconds_since(t);
    return img;
  };
  Image image = make_image(live, v_image);
  const double separation = std::max(4.0 * grid.pixel_m, 0.01 * extent);
  std::vector<Peak> peaks = find_peaks(image, opt.max_starts, separation, 0.2);
  for (const Peak& pk : peaks) {
    RefineSummary f = run_refine(live, pk.y_m, pk.z_m, v_image, false);
    if (!have_best || better(f, best)) {
      best = f;
      have_best = true;
    }
  }
  if (!have_best) throw NumericalError("locate: no start point for the refinement");

  // Screening, then the final fit with covariance.
  ScreeningSummary screened = screen_outliers(live, best, ro, opt.screening);
  for (const Rejection& r : screened.rejected) {
    out.rejections.push_back(r);
    out.sensors_rejected.push_back(r.id);
    out.warnings.push_back(fmt::format(
        "sensor '{}' rejected as an outlier: its arrival is {:.3g} us off the fit of the others "
        "({:.1f} sigma)",
        r.id, r.error_s * 1e6, r.z_score));
  }
  out.used = screened.used;
  RefineSummary fin =
      run_refine(out.used, screened.fit.y_m, screened.fit.z_m, screened.fit.speed_m_s, true);
  if (!fin.converged && std::isfinite(fin.cost))
    out.warnings.push_back("the refinement did not converge within its iteration limit");

  // Other basins of the likelihood over the whole region (see the header): a
  // better one replaces the fit, those within 2 sigma are kept as alternatives.
  std::vector<RefineSummary> alternatives;
  {
    const double s_lo = 1.0 / opt.auto_speed_max_m_s, s_hi = 1.0 / opt.auto_speed_min_m_s;
    const double scale0 =
        fin.dof >= 1 && fin.chi2 > chi2_quantile(fin.dof, 3.0902) ? fin.chi2 / fin.dof : 1.0;
    const double lin = std::max({std::isfinite(fin.sigma_y_m) ? fin.sigma_y_m : 0.0,
                                 std::isfinite(fin.sigma_z_m) ? fin.sigma_z_m : 0.0});
    const double apart = std::max(3.0 * lin, 0.02 * extent);
    const auto t = clock_type::now();
    // The grid's chi2 sits above the basin's floor by up to ~1/4 per observation.
    const double limit = fin.chi2 + 4.0 * scale0 + 0.25 * static_cast<double>(out.used.size());
    auto starts = basin_starts(out.used, model, region, auto_speed, 1.0 / fin.speed_m_s, s_lo, s_hi,
                               fin.y_m, fin.z_m, apart, limit);
    // Sensors on (or near) one line cannot tell a spot from its mirror image
    // across that line, wherever the region ends: that image is always tried.
    const ArrayShape shape = array_shape(out.used);
    if (shape.across_m < kCollinearRatio * shape.along_m) {
      const double dy = fin.y_m - shape.cy_m, dz = fin.z_m - shape.cz_m;
      const double along = dy * shape.uy + dz * shape.uz;
      starts.emplace_back(shape.cy_m + 2.0 * along * shape.uy - dy,
                          shape.cz_m + 2.0 * along * shape.uz - dz);
      out.warnings.push_back(fmt::format(
          "the {} sensors lie nearly on one line ({:.3g} mm across it, {:.3g} mm along it): the "
          "side of the line the spot is on is poorly determined, so its mirror image was tried "
          "as a second solution",
          out.used.size(), shape.across_m * 1e3, shape.along_m * 1e3));
    }
    refine_s += seconds_since(t);
    for (const auto& [y, z] : starts) {
      RefineSummary f = run_refine(out.used, y, z, fin.speed_m_s, true);
      if (!std::isfinite(f.chi2) || !(f.chi2 <= fin.chi2 + 4.0 * scale0)) continue;
      if (std::hypot(f.y_m - fin.y_m, f.z_m - fin.z_m) <= apart) continue;
      bool is_new = true;
      for (const auto& a : alternatives)
        if (std::hypot(f.y_m - a.y_m, f.z_m - a.z_m) <= apart) is_new = false;
      if (!is_new) continue;
      if (f.chi2 < fin.chi2 - 1e-6) std::swap(f, fin);
      alternatives.push_back(f);
    }
  }

  // The profile likelihood around the fit (see the header); a clearly better
  // point restarts the fit there.
  const double s_min = 1.0 / opt.auto_speed_max_m_s, s_max = 1.0 / opt.auto_speed_min_m_s;
  const double sigma0 =
      std::max({std::isfinite(fin.sigma_y_m) ? fin.sigma_y_m : 0.0,
                std::isfinite(fin.sigma_z_m) ? fin.sigma_z_m : 0.0, 2.0 * grid.pixel_m});
  const double pre_scale2 =
      fin.dof >= 1 && fin.chi2 > chi2_quantile(fin.dof, 3.0902) ? fin.chi2 / fin.dof : 1.0;
  for (int restart = 0; restart < 3; ++restart) {
    double by = fin.y_m, bz = fin.z_m;
    out.profile =
        map_profile(out.used, model, fin, auto_speed, s_min, s_max, pre_scale2, sigma0, &by, &bz);
    refine_s += out.profile.seconds;
    if (!(out.profile.chi2_min < fin.chi2 - 1.0)) break;
    RefineSummary again = run_refine(out.used, by, bz, fin.speed_m_s, true);
    if (!(again.chi2 < fin.chi2)) break;
    fin = again;
  }

  // Final image: without rejected sensors, at the final speed.
  if (!screened.rejected.empty() ||
      (auto_speed && std::abs(fin.speed_m_s - v_image) > 1e-3 * v_image)) {
    v_image = std::clamp(fin.speed_m_s, 10.0, 1e5);
    image = make_image(out.used, v_image);
    peaks = find_peaks(image, opt.max_starts, separation, 0.2);
  }
  if (!peaks.empty()) out.image_peak = peaks.front();

  // Ambiguity: all exact solutions reachable from image peaks and a grid of starts.
  if (out.used.size() == p) {
    std::vector<std::pair<double, double>> starts;
    for (const Peak& pk : peaks) starts.emplace_back(pk.y_m, pk.z_m);
    const double cy = 0.5 * (region.y_min_m + region.y_max_m);
    const double cz = 0.5 * (region.z_min_m + region.z_max_m);
    for (int a = -3; a <= 3; ++a)
      for (int b = -3; b <= 3; ++b)
        starts.emplace_back(cy + a * 0.5 * (region.y_max_m - region.y_min_m),
                            cz + b * 0.5 * (region.z_max_m - region.z_min_m));
    double sigma_mean = 0.0;
    for (const auto& o : out.used) sigma_mean += o.sigma_s / static_cast<double>(out.used.size());
    std::vector<Candidate> cands = {
        {fin.y_m, fin.z_m, fin.t0_s, fin.speed_m_s, fin.rms_residual_s}};
    for (const auto& [y, z] : starts) {
      RefineSummary f = run_refine(out.used, y, z, fin.speed_m_s, false);
      if (!(f.rms_residual_s < 1e-3 * sigma_mean)) continue;
      bool is_new = true;
      for (const Candidate& c : cands)
        if (std::hypot(c.y_m - f.y_m, c.z_m - f.z_m) < std::max(1e-4, 1e-3 * extent))
          is_new = false;
      if (is_new) cands.push_back({f.y_m, f.z_m, f.t0_s, f.speed_m_s, f.rms_residual_s});
    }
    out.candidates = cands;
    if (cands.size() > 1)
      out.warnings.push_back(fmt::format(
          "{} exact solutions fit the arrivals equally well; the reported one is the one the "
          "image peak leads to",
          cands.size()));
  }

  if (!alternatives.empty() && out.candidates.empty())
    out.candidates.push_back({fin.y_m, fin.z_m, fin.t0_s, fin.speed_m_s, fin.rms_residual_s});
  for (const auto& a : alternatives)
    out.candidates.push_back({a.y_m, a.z_m, a.t0_s, a.speed_m_s, a.rms_residual_s});
  out.y_m = fin.y_m;
  out.z_m = fin.z_m;
  out.t0_s = fin.t0_s;
  out.speed_m_s = fin.speed_m_s;
  out.speed_estimated = auto_speed;
  if (auto_speed && (fin.speed_m_s <= 1.01 * opt.auto_speed_min_m_s ||
                     fin.speed_m_s >= 0.99 * opt.auto_speed_max_m_s))
    out.warnings.push_back(fmt::format(
        "the fitted speed {:.0f} m/s is at the search bound ({:.0f} to {:.0f} m/s): the arrivals "
        "do not determine it; give --speed",
        fin.speed_m_s, opt.auto_speed_min_m_s, opt.auto_speed_max_m_s));
  out.rms_residual_s = fin.rms_residual_s;
  out.residuals_s = fin.residuals_s;
  out.chi2 = fin.chi2;
  out.dof = fin.dof;
  out.covariance_ok = fin.covariance_ok;
  double scale2 = 1.0;
  if (fin.dof >= 1 && fin.chi2 > chi2_quantile(fin.dof, 3.0902)) {
    scale2 = fin.chi2 / fin.dof;
    out.warnings.push_back(fmt::format(
        "residuals are {:.1f} x larger than the stated arrival uncertainty (chi2 {:.1f} for {} "
        "dof): error bars inflated accordingly",
        std::sqrt(scale2), fin.chi2, fin.dof));
  }
  out.uncertainty_scale = std::sqrt(scale2);
  out.sigma_y_m = fin.sigma_y_m * out.uncertainty_scale;
  out.sigma_z_m = fin.sigma_z_m * out.uncertainty_scale;
  if (std::isfinite(out.sigma_y_m) && std::isfinite(out.sigma_z_m)) {
    const ProfileRegion& pr = out.profile;
    const double lin_y = out.sigma_y_m, lin_z = out.sigma_z_m;
    // Half the reach of the 2-sigma region: a skewed valley's long side counts.
    const double py = 0.5 * std::max(pr.y_hi_m - fin.y_m, fin.y_m - pr.y_lo_m);
    const double pz = 0.5 * std::max(pr.z_hi_m - fin.z_m, fin.z_m - pr.z_lo_m);
    out.sigma_y_m = std::max(lin_y, py);
    out.sigma_z_m = std::max(lin_z, pz);
    if (out.sigma_y_m > 1.5 * lin_y || out.sigma_z_m > 1.5 * lin_z)
      out.warnings.push_back(fmt::format(
          "the likelihood is a curved valley here (source beside or outside the array, where "
          "range trades off with time{}): sigmas from the profile likelihood, {:.3g} x {:.3g} mm "
          "instead of {:.3g} x {:.3g} mm",
          auto_speed ? " and speed" : "", out.sigma_y_m * 1e3, out.sigma_z_m * 1e3, lin_y * 1e3,
          lin_z * 1e3));
    for (const auto& a : alternatives) {
      // 2 sigma reach the other solution and its own scatter.
      out.sigma_y_m = std::max(out.sigma_y_m, 0.5 * std::abs(a.y_m - fin.y_m) + lin_y);
      out.sigma_z_m = std::max(out.sigma_z_m, 0.5 * std::abs(a.z_m - fin.z_m) + lin_z);
      out.warnings.push_back(fmt::format(
          "another solution fits within 2 sigma (chi2 {:.2f} vs {:.2f}): ({:.4f}, {:.4f}) m{}; "
          "the sigmas cover both",
          a.chi2, fin.chi2, a.y_m, a.z_m,
          auto_speed ? fmt::format(" at {:.0f} m/s", a.speed_m_s) : std::string()));
    }
    if (pr.unbounded)
      out.warnings.push_back(fmt::format(
          "the arrivals do not bound the position: the 2-sigma region reaches {:.3g} m from the "
          "fit",
          pr.half_width_m));
  }
  out.cov_yz_m2 = fin.covariance_ok ? fin.covariance(0, 1) * scale2 : 0.0;
  out.sigma_t0_s = fin.sigma_t0_s * out.uncertainty_scale;
  out.sigma_speed_m_s = auto_speed ? fin.sigma_speed_m_s * out.uncertainty_scale : 0.0;
  if (!fin.covariance_ok)
    out.warnings.push_back(
        "the geometry does not determine the spot in every direction (rank-deficient "
        "covariance, e.g. the spot on the line of collinear sensors): sigmas are undetermined");
  for (const auto& o : out.used) out.sensors_used.push_back(o.id);
  out.image = std::move(image);
  out.refine_s = refine_s;
  out.total_s = seconds_since(t_total);
  return out;
}

nlohmann::json to_json(const Summary& s) {
  using nlohmann::json;
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["y_m"] = s.y_m;
  j["z_m"] = s.z_m;
  j["sigma_y_m"] = num(s.sigma_y_m);
  j["sigma_z_m"] = num(s.sigma_z_m);
  j["speed_m_s"] = s.speed_m_s;
  j["rms_residual_s"] = s.rms_residual_s;
  j["sensors_used"] = s.sensors_used;
  j["sensors_rejected"] = s.sensors_rejected;
  j["image_peak"] = {{"y_m", s.image_peak.y_m}, {"z_m", s.image_peak.z_m}};
  // Extensions.
  j["t0_s"] = s.t0_s;
  j["sigma_t0_s"] = num(s.sigma_t0_s);
  j["speed_estimated"] = s.speed_estimated;
  j["sigma_speed_m_s"] = num(s.sigma_speed_m_s);
  j["cov_yz_m2"] = num(s.cov_yz_m2);
  j["covariance_ok"] = s.covariance_ok;
  j["uncertainty_scale"] = s.uncertainty_scale;
  j["chi2"] = s.chi2;
  j["dof"] = s.dof;
  json res = json::array();
  for (std::size_t i = 0; i < s.used.size() && i < s.residuals_s.size(); ++i)
    res.push_back(
        {{"id", s.used[i].id}, {"residual_s", s.residuals_s[i]}, {"sigma_s", s.used[i].sigma_s}});
  j["residuals"] = res;
  json rej = json::array();
  for (const auto& r : s.rejections) {
    json o = {{"id", r.id}, {"reason", r.reason}};
    if (r.reason == "outlier") {
      o["z_score"] = r.z_score;
      o["error_s"] = r.error_s;
    }
    rej.push_back(o);
  }
  j["rejections"] = rej;
  if (!s.candidates.empty()) {
    json c = json::array();
    for (const auto& k : s.candidates)
      c.push_back({{"y_m", k.y_m},
                   {"z_m", k.z_m},
                   {"t0_s", k.t0_s},
                   {"speed_m_s", k.speed_m_s},
                   {"rms_residual_s", k.rms_residual_s}});
    j["candidates"] = c;
  }
  j["warnings"] = s.warnings;
  j["fusion"] = fusion_name(s.fusion);
  const Grid& g = s.image.grid;
  j["pixel_m"] = g.pixel_m;
  j["region"] = {{"y_min_m", g.y0_m},
                 {"y_max_m", g.y0_m + g.ny * g.pixel_m},
                 {"z_min_m", g.z0_m},
                 {"z_max_m", g.z0_m + g.nz * g.pixel_m}};
  j["image_peak"]["value"] = s.image_peak.value;
  j["timing_s"] = {{"image", s.image_s}, {"refine", s.refine_s}, {"total", s.total_s}};
  j["profile"] = {{"y_range_m", {s.profile.y_lo_m, s.profile.y_hi_m}},
                  {"z_range_m", {s.profile.z_lo_m, s.profile.z_hi_m}},
                  {"half_width_m", s.profile.half_width_m},
                  {"unbounded", s.profile.unbounded},
                  {"chi2_min", s.profile.chi2_min}};
  return j;
}

}  // namespace hvi::locate
