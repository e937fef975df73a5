#pragma once
// The location figure: what an engineer looks at first.
//
// WHY: numbers alone hide a pseudo-spot, a missing sensor or a lopsided error
// ellipse; the image shows them at a glance. Drawn with core/plot.hpp so it
// reads like every other figure of the toolkit.
//
// Contract: the fused delay-and-sum image (viridis, colour bar 0..1 labelled
// with the fusion), axes y and z in mm with equal aspect, a scale bar in mm,
// every sensor (used: white triangle with its id; rejected: red cross with its
// id), the image peak (cross), the refined point (circle) with its 95 %
// uncertainty ellipse (semi-axes sqrt(5.991 * eigenvalues) of the (y, z)
// covariance, drawn at least 2 px so it is never invisible), the true point
// when given (star), candidate solutions when ambiguous, a legend, and a title
// with the refined position and 1-sigma errors in mm. Points outside the image
// are named in a note instead of being drawn off-canvas.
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
