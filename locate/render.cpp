#include "locate/render.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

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

// The 1-sigma axes of the (y, z) covariance (m; angle of the major axis from
// +y); nothing when the covariance is unusable.
struct SigmaAxes {
  double major_m = 0.0, minor_m = 0.0, angle_rad = 0.0;
};
std::optional<SigmaAxes> sigma_axes(const Summary& s) {
  if (!s.covariance_ok || !std::isfinite(s.sigma_y_m) || !std::isfinite(s.sigma_z_m))
    return std::nullopt;
  Eigen::Matrix2d c;
  c << s.sigma_y_m * s.sigma_y_m, s.cov_yz_m2, s.cov_yz_m2, s.sigma_z_m * s.sigma_z_m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  return SigmaAxes{std::sqrt(std::max(es.eigenvalues()(1), 0.0)),
                   std::sqrt(std::max(es.eigenvalues()(0), 0.0)), std::atan2(major(1), major(0))};
}

// The covariance ellipse at k sigma (k^2 = 5.991: 95 %), at least min_mm long so
// a tight one still shows.
void draw_ellipse(plot::Figure& fig, const Summary& s, double k, double min_mm,
                  const cv::Scalar& bgr, bool dashed = false) {
  const double mm = 1e3;
  const auto axes = sigma_axes(s);
  if (!axes) return;
  fig.ellipse(s.y_m * mm, s.z_m * mm, std::max(k * axes->major_m * mm, min_mm),
              std::max(k * axes->minor_m * mm, min_mm), axes->angle_rad, bgr, 2, dashed);
}

constexpr double kSigma95 = 2.4477;  // sqrt(5.991): the 95 % level of a 2-D normal

// The 95 % semi-major axis in mm (0 when unknown).
double major_95_mm(const Summary& s) {
  const auto axes = sigma_axes(s);
  return axes ? kSigma95 * axes->major_m * 1e3 : 0.0;
}

void draw_box(plot::Figure& fig, plot::Range y, plot::Range z, const cv::Scalar& bgr) {
  const std::vector<double> xs{y.lo, y.hi, y.hi, y.lo, y.lo};
  const std::vector<double> ys{z.lo, z.lo, z.hi, z.hi, z.lo};
  fig.line(xs, ys, plot::colour::black, 3);
  fig.line(xs, ys, bgr, 1);
}

// The part of the image inside [y, z] (mm) as a matrix, rows from z high to low,
// with the data rectangle it covers; empty when none of it is inside.
struct Crop {
  cv::Mat values;
  plot::Range y, z;
};
Crop crop_image(const Image& image, plot::Range y_mm, plot::Range z_mm) {
  const Grid& g = image.grid;
  const double mm = 1e3;
  const int iy0 = std::max(0, static_cast<int>(std::floor((y_mm.lo / mm - g.y0_m) / g.pixel_m)));
  const int iy1 = std::min(g.ny, static_cast<int>(std::ceil((y_mm.hi / mm - g.y0_m) / g.pixel_m)));
  const int iz0 = std::max(0, static_cast<int>(std::floor((z_mm.lo / mm - g.z0_m) / g.pixel_m)));
  const int iz1 = std::min(g.nz, static_cast<int>(std::ceil((z_mm.hi / mm - g.z0_m) / g.pixel_m)));
  if (iy1 <= iy0 || iz1 <= iz0) return {};
  Crop c;
  c.values = cv::Mat(iz1 - iz0, iy1 - iy0, CV_64F);
  for (int iz = iz0; iz < iz1; ++iz)
    for (int iy = iy0; iy < iy1; ++iy)
      c.values.at<double>(iz1 - 1 - iz, iy - iy0) = image.at(iy, iz);
  c.y = {(g.y0_m + iy0 * g.pixel_m) * mm, (g.y0_m + iy1 * g.pixel_m) * mm};
  c.z = {(g.z0_m + iz0 * g.pixel_m) * mm, (g.z0_m + iz1 * g.pixel_m) * mm};
  return c;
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
  fo.subtitle = fmt::format("{} located event{}; ellipses at 95 %", events.size(),
                            events.size() == 1 ? "" : "s");
  fo.legend_below = true;
  plot::Figure fig(xr, yr, fo);
  for (const Sensor& sn : sensors)
    fig.marker(sn.y_m * mm, sn.z_m * mm, plot::Marker::triangle, plot::colour::blue, 10, sn.id);
  const double px_mm = (xr.hi - xr.lo) / fo.width;
  for (const auto& e : events) {
    draw_ellipse(fig, *e.summary, kSigma95, 2 * px_mm, plot::colour::orange);
    fig.marker(e.summary->y_m * mm, e.summary->z_m * mm, plot::Marker::circle, plot::colour::orange,
               6, std::to_string(e.number));
  }
  fig.legend({{"sensor", plot::colour::blue, false, plot::Marker::triangle},
              {"event (number)", plot::colour::orange, false, plot::Marker::circle},
              {"95% ellipse", plot::colour::orange}});
  const double bar = nice_length((xr.hi - xr.lo) / 6.0);
  fig.scale_bar(bar, fmt::format("{:g} mm", bar));
  fig.save_png(path);
}

MapExtent map_extent(const Summary& s, const std::vector<Sensor>& sensors,
                     const RenderOptions& opt) {
  const Grid& g = s.image.grid;
  MapExtent e{g.y0_m, g.y0_m + g.ny * g.pixel_m, g.z0_m, g.z0_m + g.nz * g.pixel_m};
  const double margin = 0.06 * std::max(e.y_hi_m - e.y_lo_m, e.z_hi_m - e.z_lo_m);
  auto grow = [&](double y, double z) {
    if (!std::isfinite(y) || !std::isfinite(z)) return;
    if (y < e.y_lo_m || y > e.y_hi_m || z < e.z_lo_m || z > e.z_hi_m) {
      e.y_lo_m = std::min(e.y_lo_m, y - margin), e.y_hi_m = std::max(e.y_hi_m, y + margin);
      e.z_lo_m = std::min(e.z_lo_m, z - margin), e.z_hi_m = std::max(e.z_hi_m, z + margin);
    }
  };
  for (const Sensor& sn : sensors) grow(sn.y_m, sn.z_m);
  if (opt.true_y_m && opt.true_z_m) grow(*opt.true_y_m, *opt.true_z_m);
  for (const Candidate& c : s.candidates) grow(c.y_m, c.z_m);
  grow(s.y_m, s.z_m);
  return e;
}

void render_png(const std::filesystem::path& path, const Summary& s,
                const std::vector<Sensor>& sensors, const RenderOptions& opt) {
  const Grid& g = s.image.grid;
  const double mm = 1e3;
  const bool have_true = opt.true_y_m && opt.true_z_m;
  const plot::Range image_y{g.y0_m * mm, (g.y0_m + g.ny * g.pixel_m) * mm};
  const plot::Range image_z{g.z0_m * mm, (g.z0_m + g.nz * g.pixel_m) * mm};
  const MapExtent extent = map_extent(s, sensors, opt);
  const double ylo = extent.y_lo_m, yhi = extent.y_hi_m, zlo = extent.z_lo_m, zhi = extent.z_hi_m;
  const plot::Range xr{ylo * mm, yhi * mm};
  const plot::Range yr{zlo * mm, zhi * mm};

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
  fo.legend_below = true;
  fo.colour_bar_label = s.fusion == Fusion::sum ? "pair likelihood, mean of pairs"
                                                : "pair likelihood, product (normalised)";
  if (!opt.title.empty()) {
    fo.title = opt.title;
  } else {
    fo.title = fmt::format("impact at y = {:.2f} mm, z = {:.2f} mm, v = {:.0f} m/s{}", s.y_m * mm,
                           s.z_m * mm, s.speed_m_s, s.speed_estimated ? " (fitted)" : "");
  }
  const bool have_sigma = major_95_mm(s) > 0.0;
  fo.subtitle = have_sigma
                    ? fmt::format("1 sigma: {:.2f} mm in y, {:.2f} mm in z; ellipse at 95 %",
                                  s.sigma_y_m * mm, s.sigma_z_m * mm)
                    : std::string("uncertainty not determined (see the warnings in the JSON)");
  const double error_mm =
      have_true ? std::hypot(s.y_m - *opt.true_y_m, s.z_m - *opt.true_z_m) * mm : 0.0;
  if (have_true) fo.subtitle += fmt::format("; error {:.3g} mm from the true point", error_mm);
  plot::Figure fig(xr, yr, fo);

  // Rows from z max (row 0) down to z min.
  cv::Mat values(g.nz, g.ny, CV_64F);
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy) values.at<double>(g.nz - 1 - iz, iy) = s.image.at(iy, iz);
  fig.heat_map(values, {0.0, 1.0}, cv::COLORMAP_VIRIDIS, image_y, image_z);

  // The zoom window: the 95 % ellipse, the true point and the image peak with
  // room around them, never less than four image pixels.
  const double cy = s.y_m * mm, cz = s.z_m * mm;
  double half = std::max({1.4 * major_95_mm(s), 2.0 * g.pixel_m * mm, 0.5});
  if (have_true)
    half = std::max(
        half, 1.3 * std::max(std::abs(*opt.true_y_m * mm - cy), std::abs(*opt.true_z_m * mm - cz)));
  if (std::isfinite(s.image_peak.y_m))
    half = std::max(half, 1.3 * std::max(std::abs(s.image_peak.y_m * mm - cy),
                                         std::abs(s.image_peak.z_m * mm - cz)));
  const plot::Range zoom_y{cy - half, cy + half}, zoom_z{cz - half, cz + half};
  const bool zoomed = 2 * half < 0.25 * (xr.hi - xr.lo);

  for (const Sensor& sn : sensors) {
    const bool rejected = std::find(s.sensors_rejected.begin(), s.sensors_rejected.end(), sn.id) !=
                          s.sensors_rejected.end();
    fig.marker(sn.y_m * mm, sn.z_m * mm, rejected ? plot::Marker::cross : plot::Marker::triangle,
               rejected ? plot::colour::red : plot::colour::white, 10,
               rejected ? sn.id + " (rejected)" : sn.id);
  }
  for (std::size_t k = 1; k < s.candidates.size(); ++k)
    fig.marker(s.candidates[k].y_m * mm, s.candidates[k].z_m * mm, plot::Marker::square,
               plot::colour::purple, 8, "other solution");
  auto draw_points = [&](plot::Figure& f, double px_mm, bool with_sigma) {
    if (std::isfinite(s.image_peak.y_m))
      f.marker(s.image_peak.y_m * mm, s.image_peak.z_m * mm, plot::Marker::cross,
               plot::colour::cyan, 9);
    if (have_true)
      f.marker(*opt.true_y_m * mm, *opt.true_z_m * mm, plot::Marker::star, plot::colour::green, 10);
    // At least 2 px on screen: a 10-um ellipse on a 400-mm map must still show.
    draw_ellipse(f, s, kSigma95, 2 * px_mm, plot::colour::orange);
    if (with_sigma) draw_ellipse(f, s, 1.0, px_mm, plot::colour::orange, true);
    f.marker(cy, cz, plot::Marker::circle, plot::colour::orange, 6);
  };
  const double px_mm = (xr.hi - xr.lo) / fig.plot_area().width;
  draw_points(fig, px_mm, false);
  if (zoomed) draw_box(fig, zoom_y, zoom_z, plot::colour::white);

  std::vector<plot::Figure::LegendEntry> legend = {
      {"sensor", plot::colour::white, false, plot::Marker::triangle},
      {"image peak", plot::colour::cyan, false, plot::Marker::cross},
      {"refined point", plot::colour::orange, false, plot::Marker::circle},
      {"95% ellipse", plot::colour::orange},
      {"1-sigma ellipse (zoom)", plot::colour::orange, true}};
  if (have_true) legend.push_back({"true point", plot::colour::green, false, plot::Marker::star});
  if (!s.sensors_rejected.empty())
    legend.push_back({"rejected sensor", plot::colour::red, false, plot::Marker::cross});
  if (s.candidates.size() > 1)
    legend.push_back({"other solution", plot::colour::purple, false, plot::Marker::square});
  fig.legend(legend);
  const double bar = nice_length((xr.hi - xr.lo) / 6.0);
  fig.scale_bar(bar, fmt::format("{:g} mm", bar));
  cv::Mat map = fig.render();

  // The zoom panel beside the map, as tall as the map's plot.
  plot::FigureOptions zo;
  zo.width = 470;
  zo.height = std::min(fo.height, 560);
  zo.x_label = "y (mm)";
  zo.y_label = "z (mm)";
  zo.equal_aspect = true;
  zo.title = "zoom on the refined point";
  zo.subtitle = have_true    ? fmt::format("error {:.3g} mm", error_mm)
                : have_sigma ? fmt::format("95 % semi-major axis {:.3g} mm", major_95_mm(s))
                             : std::string("no ellipse: uncertainty not determined");
  plot::Figure zoom(zoom_y, zoom_z, zo);
  if (const Crop c = crop_image(s.image, zoom_y, zoom_z); !c.values.empty())
    zoom.heat_map(c.values, {0.0, 1.0}, cv::COLORMAP_VIRIDIS, c.y, c.z);
  draw_points(zoom, 2 * half / zoom.plot_area().width, true);
  const double zbar = nice_length(2 * half / 5.0);
  zoom.scale_bar(zbar, fmt::format("{:g} mm", zbar));
  plot::save_png(path, plot::side_by_side({map, zoom.render()}));
}

}  // namespace hvi::locate
