#include "locate/render.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "core/plot.hpp"

namespace hvi::locate {

namespace {

double nice_length(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= target) return m * p;
  return 10.0 * p;
}

// The 95 % ellipse of a located point (semi-axes sqrt(5.991 lambda)), at least
// min_mm long so a tight one still shows; nothing when the covariance is unusable.
void draw_ellipse(plot::Figure& fig, const Summary& s, double min_mm, const cv::Scalar& bgr) {
  const double mm = 1e3;
  if (!s.covariance_ok || !std::isfinite(s.sigma_y_m) || !std::isfinite(s.sigma_z_m)) return;
  Eigen::Matrix2d c;
  c << s.sigma_y_m * s.sigma_y_m, s.cov_yz_m2, s.cov_yz_m2, s.sigma_z_m * s.sigma_z_m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  const double k95 = std::sqrt(5.991);
  const double a = k95 * std::sqrt(std::max(es.eigenvalues()(1), 0.0)) * mm;
  const double b = k95 * std::sqrt(std::max(es.eigenvalues()(0), 0.0)) * mm;
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  fig.ellipse(s.y_m * mm, s.z_m * mm, std::max(a, min_mm), std::max(b, min_mm),
              std::atan2(major(1), major(0)), bgr, 2);
}

}  // namespace

void render_events_png(const std::filesystem::path& path, const std::vector<EventMark>& events,
                       const std::vector<Sensor>& sensors, const std::string& title) {
  const double mm = 1e3;
  double ylo = 1e300, yhi = -1e300, zlo = 1e300, zhi = -1e300;
  auto grow = [&](double y, double z) {
    if (!std::isfinite(y) || !std::isfinite(z)) return;
    ylo = std::min(ylo, y), yhi = std::max(yhi, y), zlo = std::min(zlo, z), zhi = std::max(zhi, z);
  };
  for (const auto& sn : sensors) grow(sn.y_m, sn.z_m);
  for (const auto& e : events) grow(e.summary->y_m, e.summary->z_m);
  const double span = std::max({yhi - ylo, zhi - zlo, 1e-3});
  const plot::Range xr{(ylo - 0.1 * span) * mm, (yhi + 0.1 * span) * mm};
  const plot::Range yr{(zlo - 0.1 * span) * mm, (zhi + 0.1 * span) * mm};
  plot::FigureOptions fo;
  fo.width = 1000;
  fo.height =
      std::clamp(static_cast<int>(780.0 * (yr.hi - yr.lo) / (xr.hi - xr.lo)) + 190, 420, 1400);
  fo.x_label = "y (mm)";
  fo.y_label = "z (mm)";
  fo.equal_aspect = true;
  fo.title = title;
  plot::Figure fig(xr, yr, fo);
  for (const Sensor& sn : sensors)
    fig.marker(sn.y_m * mm, sn.z_m * mm, plot::Marker::triangle, plot::colour::blue, 10, sn.id);
  const double px_mm = (xr.hi - xr.lo) / fo.width;
  for (const auto& e : events) {
    draw_ellipse(fig, *e.summary, 2 * px_mm, plot::colour::orange);
    fig.marker(e.summary->y_m * mm, e.summary->z_m * mm, plot::Marker::circle, plot::colour::orange,
               6, std::to_string(e.number));
  }
  fig.legend({{"sensor", plot::colour::blue}, {"event, 95% ellipse", plot::colour::orange}});
  const double bar = nice_length((xr.hi - xr.lo) / 6.0);
  fig.scale_bar(bar, fmt::format("{:g} mm", bar));
  fig.save_png(path);
}

void render_png(const std::filesystem::path& path, const Summary& s,
                const std::vector<Sensor>& sensors, const RenderOptions& opt) {
  const Grid& g = s.image.grid;
  const double mm = 1e3;
  const plot::Range xr{g.y0_m * mm, (g.y0_m + g.ny * g.pixel_m) * mm};
  const plot::Range yr{g.z0_m * mm, (g.z0_m + g.nz * g.pixel_m) * mm};
  plot::FigureOptions fo;
  fo.width = opt.width_px;
  // Equal aspect: size the canvas to the region so the map fills it.
  const double aspect = (yr.hi - yr.lo) / (xr.hi - xr.lo);
  fo.height = opt.height_px > 0
                  ? opt.height_px
                  : std::clamp(static_cast<int>(0.78 * opt.width_px * aspect) + 190, 420, 1400);
  fo.x_label = "y (mm)";
  fo.y_label = "z (mm)";
  fo.equal_aspect = true;
  fo.colour_bar = true;
  fo.colour_bar_label = s.fusion == Fusion::sum ? "pair likelihood, mean of pairs"
                                                : "pair likelihood, product (normalised)";
  if (!opt.title.empty()) {
    fo.title = opt.title;
  } else {
    fo.title =
        fmt::format("impact at y = {:.2f} +- {:.2f} mm, z = {:.2f} +- {:.2f} mm, v = {:.0f} m/s{}",
                    s.y_m * mm, s.sigma_y_m * mm, s.z_m * mm, s.sigma_z_m * mm, s.speed_m_s,
                    s.speed_estimated ? " (fitted)" : "");
  }
  plot::Figure fig(xr, yr, fo);

  // Rows from z max (row 0) down to z min.
  cv::Mat values(g.nz, g.ny, CV_64F);
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy) values.at<double>(g.nz - 1 - iz, iy) = s.image.at(iy, iz);
  fig.heat_map(values, {0.0, 1.0}, cv::COLORMAP_VIRIDIS);

  std::vector<std::string> outside;
  auto inside = [&](double y, double z) { return fig.inside(y * mm, z * mm); };

  for (const Sensor& sn : sensors) {
    const bool rejected = std::find(s.sensors_rejected.begin(), s.sensors_rejected.end(), sn.id) !=
                          s.sensors_rejected.end();
    if (!inside(sn.y_m, sn.z_m)) {
      outside.push_back("sensor " + sn.id);
      continue;
    }
    fig.marker(sn.y_m * mm, sn.z_m * mm, rejected ? plot::Marker::cross : plot::Marker::triangle,
               rejected ? plot::colour::red : plot::colour::white, 10,
               rejected ? sn.id + " (rejected)" : sn.id);
  }
  for (std::size_t k = 1; k < s.candidates.size(); ++k) {
    const Candidate& c = s.candidates[k];
    if (inside(c.y_m, c.z_m))
      fig.marker(c.y_m * mm, c.z_m * mm, plot::Marker::square, plot::colour::purple, 8,
                 "other solution");
    else
      outside.push_back("other solution");
  }
  if (inside(s.image_peak.y_m, s.image_peak.z_m))
    fig.marker(s.image_peak.y_m * mm, s.image_peak.z_m * mm, plot::Marker::cross,
               plot::colour::cyan, 9);
  if (opt.true_y_m && opt.true_z_m) {
    if (inside(*opt.true_y_m, *opt.true_z_m))
      fig.marker(*opt.true_y_m * mm, *opt.true_z_m * mm, plot::Marker::star, plot::colour::green,
                 10);
    else
      outside.push_back("true point");
  }
  if (inside(s.y_m, s.z_m)) {
    // At least 2 px on screen: a 10-um ellipse on a 400-mm map must still show.
    draw_ellipse(fig, s, 2 * (xr.hi - xr.lo) / opt.width_px, plot::colour::orange);
    fig.marker(s.y_m * mm, s.z_m * mm, plot::Marker::circle, plot::colour::orange, 6);
  } else {
    outside.push_back("refined point");
  }

  std::vector<std::pair<std::string, cv::Scalar>> legend = {
      {"sensor", plot::colour::white},
      {"image peak", plot::colour::cyan},
      {"refined point, 95% ellipse", plot::colour::orange}};
  if (opt.true_y_m && opt.true_z_m) legend.push_back({"true point", plot::colour::green});
  if (!s.sensors_rejected.empty()) legend.push_back({"rejected sensor", plot::colour::red});
  fig.legend(legend);
  const double bar = nice_length((xr.hi - xr.lo) / 6.0);
  fig.scale_bar(bar, fmt::format("{:g} mm", bar));
  if (!outside.empty()) {
    std::string note = "outside the image: ";
    for (std::size_t k = 0; k < outside.size(); ++k) note += (k ? ", " : "") + outside[k];
    fig.text(xr.lo + 0.02 * (xr.hi - xr.lo), yr.hi - 0.04 * (yr.hi - yr.lo), note,
             plot::colour::white, 0.5);
  }
  fig.save_png(path);
}

}  // namespace hvi::locate
