#pragma once
// Observations: what the locator actually fits. A sensor position joined with its
// arrival time and the standard deviation of that time.
//
// WHY: pickers report a quality in [0, 1], not an error bar, and both the image
// width (Eq. 19 pair likelihood) and the least-squares weights need an error bar.
// The mapping is deliberately simple and documented so a user can reason about it:
//
//   sigma_t(q) = min(sigma_full_quality_s / q, sigma_max_s),   0 < q <= 1,
//
// i.e. a pick of quality 1 is good to sigma_full_quality_s (default 0.1 us, one
// sample at 10 MHz), a pick of quality 0.5 to twice that. Quality 0 or no time at
// all means a dead channel, which is not an observation (see screening.hpp).
#include <string>
#include <vector>

#include "core/types.hpp"

namespace hvi::locate {

struct Observation {
  std::string id;
  double y_m = 0.0;
  double z_m = 0.0;
  double arrival_s = 0.0;
  double sigma_s = 0.0;  // standard deviation of arrival_s, > 0
};

struct UncertaintyOptions {
  double sigma_full_quality_s = 0.1e-6;
  double sigma_max_s = 10e-6;
};

// sigma_t(q) above; q must be in (0, 1].
double arrival_sigma_s(double quality, const UncertaintyOptions& options);

// Joins sensors and arrivals by id. Checks the inputs and throws hvi::InputError
// naming `sensors_where` / `arrivals_where` for: no sensors, non-finite
// positions, coincident sensors (closer than 1 um), an arrival whose id names no
// sensor, duplicate arrival ids, quality outside [0, 1] or non-finite times.
// Sensors with no arrival row, no time or quality 0 are returned in `dead`.
struct JoinResult {
  std::vector<Observation> live;
  std::vector<std::string> dead;  // ids, in sensor order
};
JoinResult join_observations(const std::vector<Sensor>& sensors,
                             const std::vector<Arrival>& arrivals,
                             const UncertaintyOptions& options,
                             const std::string& sensors_where = "sensors",
                             const std::string& arrivals_where = "arrivals");

}  // namespace hvi::locate
