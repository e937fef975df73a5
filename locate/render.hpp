#pragma once
// The location figure: what an engineer looks at first.
//
// WHY: numbers alone hide a pseudo-spot, a missing sensor or a lopsided error
// ellipse; the image shows them at a glance. Drawn with core/plot.hpp so it
// reads like every other figure of the toolkit.
//
// Contract: a map and, beside it, a zoom on the refined point. The map: the
// fused delay-and-sum image (viridis, colour bar 0..1 labelled
// with the fusion), axes y and z in mm with equal aspect, a scale bar in mm,
// every sensor (used: white triangle with its id; rejected: red cross with its
// id), the image peak (cross), the refined point (circle) with its 95 %
// uncertainty ellipse (semi-axes sqrt(5.991 * eigenvalues) of the (y, z)
// covariance, drawn at least 2 px so it is never invisible), the true point
// when given (star), candidate solutions when ambiguous, a legend below it, a
// title with the refined position and a caption with the 1-sigma errors, the
// ellipse level and the error from the true point. The region grows to hold
// every sensor (map_extent). The zoom: the 95 % and (dashed) 1-sigma ellipses,
// the true point and the image peak, with the error in mm in its caption.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "locate/locator.hpp"

namespace hvi::locate {

struct RenderOptions {
  std::optional<double> true_y_m, true_z_m;
  int width_px = 1000;
  int height_px = 0;  // 0: from the region's aspect ratio
  std::string title;  // empty: a title from the result
};

// The region the map shows: the image's, grown (with a margin) to hold every
// sensor, the true point, the candidates and the refined point.
struct MapExtent {
  double y_lo_m = 0.0, y_hi_m = 0.0, z_lo_m = 0.0, z_hi_m = 0.0;
};
MapExtent map_extent(const Summary& summary, const std::vector<Sensor>& sensors,
                     const RenderOptions& options = {});

// Writes the PNG atomically; `sensors` is the full layout (used and rejected).
void render_png(const std::filesystem::path& path, const Summary& summary,
                const std::vector<Sensor>& sensors, const RenderOptions& options = {});

// Every located event of a test over the sensor layout (events.png): each
// event's point with its number and 95 % ellipse (as above), sensors as
// triangles; the region covers the sensors and the events, 10 % margin.
struct EventMark {
  int number = 0;
  const Summary* summary = nullptr;
};
void render_events_png(const std::filesystem::path& path, const std::vector<EventMark>& events,
                       const std::vector<Sensor>& sensors, const std::string& title);

}  // namespace hvi::locate
