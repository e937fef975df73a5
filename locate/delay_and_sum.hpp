#pragma once
// Delay-and-sum hyperbola imaging (paper section 4.1, Eq. 19).
//
// WHY: a sensor pair (i, j) with arrival difference dt_ij = t_i - t_j says the
// spot lies on one branch of a hyperbola with foci at the two sensors. Drawing
// every pair's hyperbola as a likelihood band and fusing the bands gives an
// image whose peak is a global, start-free estimate of the spot (the paper's
// "ultimate resulting image"), and whose other peaks show the pseudo-spots that
// a local solver could fall into.
//
// Maths contract. Pixel centres p on a regular grid of pitch h. Per sensor, the
// equivalent distance M_i(p) = v T(|p - s_i|; 1/v) (= |p - s_i| for Eq. 19; see
// travel_time.hpp for Eq. 18). Per pair,
//
//   dd_ij(p) = M_i(p) - M_j(p) - v dt_ij,
//   P_ij(p)  = exp(-dd_ij^2 / (2 w_ij^2)),
//   w_ij^2   = v^2 (sigma_i^2 + sigma_j^2) + h^2 / 3,
//
// where the h^2/3 term is the variance of dd over one pixel (|grad dd| <= 2, a
// uniform offset within the pixel: 4 h^2 / 12) so that a locus that crosses a
// pixel is never missed between two centres. Fusion:
//   sum     (paper):   I(p) = (1/N_pairs) sum_ij P_ij(p)           in [0, 1]
//   product (consensus): I(p) = exp(sum_ij log P_ij(p) - max_p(...)) in [0, 1]
// The sum tolerates one wrong pair (it only loses 1/N_pairs of the peak); the
// product is sharper but a single wrong arrival can move or erase its peak.
//
// Cost: one pass per row block over 8 float maps and N_pairs exps per pixel.
// exp is evaluated as 2^x with a degree-6 polynomial on the fractional part:
// relative error below 1e-6 (values below 1.2e-38 are clamped there).
// Inner loops are vectorised (AVX2/FMA clone where the CPU has it), rows are
// shared between OpenMP threads.
#include <cstddef>
#include <vector>

#include "locate/observations.hpp"
#include "locate/travel_time.hpp"

namespace hvi::locate {

struct Region {
  double y_min_m = 0.0, y_max_m = 0.0, z_min_m = 0.0, z_max_m = 0.0;
};

// The sensors' bounding box enlarged on every side by `margin` (0.2 = 20 %) of
// its extent along that axis; an axis shorter than half the larger extent (nearly
// collinear sensors) grows as if it were half of it, so the region stays 2-D.
Region default_region(const std::vector<Observation>& sensors, double margin = 0.2);

// Regular grid of pixel centres covering a region: ny columns along y, nz rows
// along z; pixel (iy, iz) has centre (y_min + (iy + 1/2) h, z_min + (iz + 1/2) h).
struct Grid {
  double y0_m = 0.0, z0_m = 0.0;  // region's lower corner
  double pixel_m = 0.0;
  int ny = 0, nz = 0;
  double y(int iy) const { return y0_m + (iy + 0.5) * pixel_m; }
  double z(int iz) const { return z0_m + (iz + 0.5) * pixel_m; }
  std::size_t size() const { return static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz); }
};
// Throws InputError("--region"/"--pixel", ...) for an empty region, a pixel <= 0
// or more than max_pixels pixels.
Grid make_grid(const Region& region, double pixel_m, std::size_t max_pixels = 25'000'000);

// Per-sensor equivalent-distance maps M_i, float, row-major (iz * ny + iy).
// Independent of the arrivals, so one set serves every speed (Eq. 19) and every
// arrival set; with a near-field model it depends on the speed.
class DistanceMaps {
 public:
  DistanceMaps(const Grid& grid, const std::vector<Observation>& sensors,
               const TravelTimeModel& model = {}, double speed_m_s = 0.0);
  const Grid& grid() const { return grid_; }
  std::size_t sensors() const { return sensors_; }
  const float* map(std::size_t sensor) const { return data_.data() + sensor * grid_.size(); }

 private:
  Grid grid_;
  std::size_t sensors_ = 0;
  std::vector<float> data_;
};

enum class Fusion { sum, product };

struct ImageOptions {
  double speed_m_s = 5300.0;
  Fusion fusion = Fusion::sum;
  int threads = 0;  // 0: OpenMP's default
};

struct Image {
  Grid grid;
  std::vector<float> values;  // row-major, iz * ny + iy, in [0, 1]
  float at(int iy, int iz) const {
    return values[static_cast<std::size_t>(iz) * static_cast<std::size_t>(grid.ny) +
                  static_cast<std::size_t>(iy)];
  }
};

struct ImageSummary {
  int pairs = 0;
  double wall_s = 0.0;
};

// The image of Eq. 19 for the observations (same order as the maps' sensors).
Image delay_and_sum(const DistanceMaps& maps, const std::vector<Observation>& observations,
                    const ImageOptions& options, ImageSummary* summary = nullptr);

struct Peak {
  double y_m = 0.0, z_m = 0.0;
  float value = 0.0f;
  int iy = 0, iz = 0;
};
// Local maxima (8-neighbourhood, plateaus count once), strongest first, at
// least min_separation_m apart, each >= min_relative * the global maximum.
std::vector<Peak> find_peaks(const Image& image, std::size_t max_peaks, double min_separation_m,
                             double min_relative = 0.2);

// 2^x, the kernel's exp (exposed for its accuracy test): relative error < 1e-6
// for -126 <= x <= 0; arguments below -126 return 2^-126 (about 1.2e-38).
float fast_exp2(float x);

}  // namespace hvi::locate
