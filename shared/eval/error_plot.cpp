#include "shared/eval/error_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "shared/eval/error_colormap.hpp"
#include "shared/eval/plot_ticks.hpp"
#include "shared/io/atomic_file.hpp"

namespace rivermap::eval {

namespace {

// Breaks in a drawn path: samples further apart in time are not joined by a line.
constexpr double kPathBreak_s = 1.0;
// A GNSS epoch shades at most this long; a silent receiver leaves the background white.
constexpr double kMaxGnssEpoch_s = 2.0;
constexpr double kFontSize = 13.0;
constexpr double kTitleSize = 16.0;

struct Rect {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

struct Range {
  double low = 0.0, high = 1.0;
  double span() const { return high - low; }
};

// Maps data coordinates into a pixel rectangle (y up in data, down on screen).
struct Axes {
  Rect rect;
  Range x, y;
  double px(double value) const { return rect.left + (value - x.low) / x.span() * rect.width; }
  double py(double value) const { return rect.bottom() - (value - y.low) / y.span() * rect.height; }
};

using CairoSurface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using CairoContext = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void setColour(cairo_t* cr, const Rgb& colour, double alpha = 1.0) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

enum class Anchor { kLeft, kCentre, kRight };

void drawText(cairo_t* cr, const std::string& text, double x, double y, Anchor anchor, double size = kFontSize) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  double start = x - extents.x_bearing;
  if (anchor == Anchor::kCentre) start = x - extents.width / 2.0 - extents.x_bearing;
  if (anchor == Anchor::kRight) start = x - extents.width - extents.x_bearing;
  // y is the vertical centre of the text, so labels line up with the tick they belong to.
  cairo_move_to(cr, start, y - extents.height / 2.0 - extents.y_bearing);
  cairo_show_text(cr, text.c_str());
}

void drawVerticalText(cairo_t* cr, const std::string& text, double x, double y) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -0.5 * 3.14159265358979323846);  // text reads bottom to top
  drawText(cr, text, 0.0, 0.0, Anchor::kCentre);
  cairo_restore(cr);
}

void drawFrameAndTicks(cairo_t* cr, const Axes& axes, const std::string& x_label, const std::string& y_label) {
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, axes.rect.left, axes.rect.top, axes.rect.width, axes.rect.height);
  cairo_stroke(cr);
  const AxisTicks x_ticks = niceTicks(axes.x.low, axes.x.high, 6);
  for (const double value : x_ticks.values) {
    const double x = axes.px(value);
    cairo_move_to(cr, x, axes.rect.bottom());
    cairo_line_to(cr, x, axes.rect.bottom() + 5.0);
    cairo_stroke(cr);
    drawText(cr, formatTick(value, x_ticks.step), x, axes.rect.bottom() + 15.0, Anchor::kCentre);
  }
  const AxisTicks y_ticks = niceTicks(axes.y.low, axes.y.high, 6);
  for (const double value : y_ticks.values) {
    const double y = axes.py(value);
    cairo_move_to(cr, axes.rect.left - 5.0, y);
    cairo_line_to(cr, axes.rect.left, y);
    cairo_stroke(cr);
    drawText(cr, formatTick(value, y_ticks.step), axes.rect.left - 8.0, y, Anchor::kRight);
  }
  drawText(cr, x_label, axes.rect.left + axes.rect.width / 2.0, axes.rect.bottom() + 36.0, Anchor::kCentre);
  drawVerticalText(cr, y_label, axes.rect.left - 55.0, axes.rect.top + axes.rect.height / 2.0);
}

void clipTo(cairo_t* cr, const Rect& rect) {
  cairo_rectangle(cr, rect.left, rect.top, rect.width, rect.height);
  cairo_clip(cr);
}

// --- left panel: top view ---------------------------------------------------------------------------------

Range padded(Range range, double fraction) {
  const double pad = std::max(range.span() * fraction, 1.0);
  return {range.low - pad, range.high + pad};
}

// Widens the narrower data range so one metre has the same length on both screen axes.
Axes equalAspectAxes(const Rect& rect, Range x, Range y) {
  const double metres_per_px = std::max(x.span() / rect.width, y.span() / rect.height);
  const double x_mid = 0.5 * (x.low + x.high), y_mid = 0.5 * (y.low + y.high);
  const double half_w = 0.5 * rect.width * metres_per_px, half_h = 0.5 * rect.height * metres_per_px;
  return {rect, {x_mid - half_w, x_mid + half_w}, {y_mid - half_h, y_mid + half_h}};
}

Axes topViewAxes(const Rect& rect, const Trajectory& gt, const EvaluationReport& report) {
  Range x{INFINITY, -INFINITY}, y{INFINITY, -INFINITY};
  auto extend = [&](const Eigen::Vector3d& p) {
    x = {std::min(x.low, p.x()), std::max(x.high, p.x())};
    y = {std::min(y.low, p.y()), std::max(y.high, p.y())};
  };
  for (const auto& pose : gt) extend(pose.T_map_frame.translation());
  for (const auto& sample : report.samples) extend(sample.est_position_m);
  return equalAspectAxes(rect, padded(x, 0.05), padded(y, 0.05));
}

void drawGtPath(cairo_t* cr, const Axes& axes, const Trajectory& gt) {
  cairo_set_source_rgb(cr, 0.65, 0.65, 0.65);
  cairo_set_line_width(cr, 6.0);  // wider than the estimate, so it shows beside it where they overlap
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const Eigen::Vector3d p = gt[k].T_map_frame.translation();
    const bool joined = k > 0 && gt[k].stamp_s - gt[k - 1].stamp_s < kPathBreak_s;
    if (joined)
      cairo_line_to(cr, axes.px(p.x()), axes.py(p.y()));
    else
      cairo_move_to(cr, axes.px(p.x()), axes.py(p.y()));
  }
  cairo_stroke(cr);
}

void drawColouredEstimate(cairo_t* cr, const Axes& axes, const std::vector<PoseErrorSample>& samples,
                          double scale_max_m) {
  cairo_set_line_width(cr, 2.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].stamp_s - samples[k - 1].stamp_s >= kPathBreak_s) continue;
    const double error_m = 0.5 * (samples[k].horizontal_m + samples[k - 1].horizontal_m);
    setColour(cr, errorColour(error_m / scale_max_m));
    cairo_move_to(cr, axes.px(samples[k - 1].est_position_m.x()), axes.py(samples[k - 1].est_position_m.y()));
    cairo_line_to(cr, axes.px(samples[k].est_position_m.x()), axes.py(samples[k].est_position_m.y()));
    cairo_stroke(cr);
  }
}

void drawColourBar(cairo_t* cr, const Rect& bar, double scale_max_m) {
  constexpr int kSteps = 100;
  for (int i = 0; i < kSteps; ++i) {
    const double fraction = (i + 0.5) / kSteps;
    setColour(cr, errorColour(fraction));
    const double y = bar.bottom() - (i + 1) * bar.height / kSteps;
    cairo_rectangle(cr, bar.left, y, bar.width, bar.height / kSteps + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, bar.left, bar.top, bar.width, bar.height);
  cairo_stroke(cr);
  const Axes axes{bar, {0.0, 1.0}, {0.0, scale_max_m}};
  const AxisTicks ticks = niceTicks(0.0, scale_max_m, 6);
  for (const double value : ticks.values) {
    const double y = axes.py(value);
    cairo_move_to(cr, bar.right(), y);
    cairo_line_to(cr, bar.right() + 5.0, y);
    cairo_stroke(cr);
    drawText(cr, formatTick(value, ticks.step), bar.right() + 8.0, y, Anchor::kLeft);
  }
  drawVerticalText(cr, "horizontal error [m]", bar.right() + 45.0, bar.top + bar.height / 2.0);
}

double colourScaleMax_m(const std::vector<PoseErrorSample>& samples) {
  double max_m = 0.0;
  for (const auto& sample : samples) max_m = std::max(max_m, sample.horizontal_m);
  return max_m > 0.0 ? max_m : 0.01;  // a perfect estimate still gets a readable scale
}

void drawTopView(cairo_t* cr, const Rect& rect, const Rect& bar, const Trajectory& gt,
                 const EvaluationReport& report) {
  const Axes axes = topViewAxes(rect, gt, report);
  const double scale_max_m = colourScaleMax_m(report.samples);
  cairo_save(cr);
  clipTo(cr, rect);
  drawGtPath(cr, axes, gt);
  drawColouredEstimate(cr, axes, report.samples, scale_max_m);
  cairo_restore(cr);
  drawFrameAndTicks(cr, axes, "x (east) [m]", "y (north) [m]");
  drawColourBar(cr, bar, scale_max_m);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  drawText(cr, "Top view: estimate coloured by horizontal error, ground truth grey",
           rect.left + rect.width / 2.0, rect.top - 22.0, Anchor::kCentre, kTitleSize);
}

// --- right panel: error against time ----------------------------------------------------------------------

Rgb qualityColour(GnssQuality quality) {
  switch (quality) {
    case GnssQuality::kRtkFixed: return {0.30, 0.75, 0.30};
    case GnssQuality::kRtkFloat: return {0.95, 0.85, 0.20};
    case GnssQuality::kCode: return {0.97, 0.55, 0.15};
    case GnssQuality::kNone: return {0.90, 0.20, 0.20};
  }
  return {1.0, 1.0, 1.0};
}

struct Shade {
  double begin_s, end_s;
  GnssQuality quality;
};

// Runs of epochs of one quality become one interval: fewer, larger rectangles leave no seams between epochs.
std::vector<Shade> gnssShades(const GnssTimeline& gnss) {
  std::vector<Shade> shades;
  for (std::size_t k = 0; k < gnss.size(); ++k) {
    if (!std::isfinite(gnss[k].stamp_s)) continue;
    double end_s = gnss[k].stamp_s + kMaxGnssEpoch_s;
    if (k + 1 < gnss.size() && std::isfinite(gnss[k + 1].stamp_s)) end_s = std::min(end_s, gnss[k + 1].stamp_s);
    const GnssQuality quality = qualityOf(gnss[k].kind);
    if (!shades.empty() && shades.back().quality == quality && shades.back().end_s >= gnss[k].stamp_s)
      shades.back().end_s = end_s;
    else
      shades.push_back({gnss[k].stamp_s, end_s, quality});
  }
  return shades;
}

void shadeGnss(cairo_t* cr, const Axes& axes, const GnssTimeline& gnss, double t0_s) {
  for (const Shade& shade : gnssShades(gnss)) {
    // Whole pixels, so neighbouring intervals meet without a blended seam.
    const double x0 = std::round(axes.px(shade.begin_s - t0_s)), x1 = std::round(axes.px(shade.end_s - t0_s));
    setColour(cr, qualityColour(shade.quality), 0.30);
    cairo_rectangle(cr, x0, axes.rect.top, x1 - x0, axes.rect.height);
    cairo_fill(cr);
  }
}

void drawSeries(cairo_t* cr, const Axes& axes, const std::vector<PoseErrorSample>& samples, double t0_s,
                double PoseErrorSample::*value_m, const Rgb& colour) {
  setColour(cr, colour);
  cairo_set_line_width(cr, 1.5);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double x = axes.px(samples[k].stamp_s - t0_s), y = axes.py(samples[k].*value_m);
    if (k > 0 && samples[k].stamp_s - samples[k - 1].stamp_s < kPathBreak_s)
      cairo_line_to(cr, x, y);
    else
      cairo_move_to(cr, x, y);
  }
  cairo_stroke(cr);
}

struct LegendEntry {
  std::string text;
  Rgb colour;
  bool is_line;  // a line sample (series) or a filled box (background)
};

void drawLegend(cairo_t* cr, double left, double y, const std::vector<LegendEntry>& entries) {
  double x = left;
  for (const auto& entry : entries) {
    if (entry.is_line) {
      setColour(cr, entry.colour);
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + 22.0, y);
      cairo_stroke(cr);
    } else {
      setColour(cr, entry.colour, 0.30);
      cairo_rectangle(cr, x, y - 7.0, 22.0, 14.0);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      cairo_set_line_width(cr, 0.8);
      cairo_rectangle(cr, x, y - 7.0, 22.0, 14.0);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    drawText(cr, entry.text, x + 28.0, y, Anchor::kLeft);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, entry.text.c_str(), &extents);
    x += 28.0 + extents.x_advance + 18.0;
  }
}

const Rgb kHorizontalColour{0.10, 0.20, 0.75};
const Rgb kVerticalColour{0.65, 0.10, 0.60};

void drawErrorOverTime(cairo_t* cr, const Rect& rect, const EvaluationReport& report, const GnssTimeline& gnss) {
  const auto& samples = report.samples;
  const double t0_s = samples.front().stamp_s;
  double max_m = 0.0;
  for (const auto& sample : samples) max_m = std::max({max_m, sample.horizontal_m, sample.vertical_m});
  const Axes axes{rect, {0.0, std::max(samples.back().stamp_s - t0_s, 1.0)}, {0.0, max_m > 0.0 ? 1.1 * max_m : 0.01}};
  cairo_save(cr);
  clipTo(cr, rect);
  shadeGnss(cr, axes, gnss, t0_s);
  drawSeries(cr, axes, samples, t0_s, &PoseErrorSample::horizontal_m, kHorizontalColour);
  drawSeries(cr, axes, samples, t0_s, &PoseErrorSample::vertical_m, kVerticalColour);
  cairo_restore(cr);
  drawFrameAndTicks(cr, axes, "time since start of estimate [s]", "position error [m]");
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  drawText(cr, "Position error over time, background: GNSS solution", rect.left + rect.width / 2.0,
           rect.top - 22.0, Anchor::kCentre, kTitleSize);
  std::vector<LegendEntry> legend = {{"horizontal", kHorizontalColour, true}, {"vertical", kVerticalColour, true}};
  if (!gnss.empty()) {
    legend.push_back({"rtk_fixed", qualityColour(GnssQuality::kRtkFixed), false});
    legend.push_back({"rtk_float", qualityColour(GnssQuality::kRtkFloat), false});
    legend.push_back({"dgps/single", qualityColour(GnssQuality::kCode), false});
    legend.push_back({"none", qualityColour(GnssQuality::kNone), false});
  }
  drawLegend(cr, rect.left, rect.bottom() + 62.0, legend);
}

// --- output -----------------------------------------------------------------------------------------------

cairo_status_t appendToStream(void* closure, const unsigned char* data, unsigned int length) {
  auto& stream = *static_cast<std::ofstream*>(closure);
  stream.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
  return stream ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

void writePngAtomically(const std::filesystem::path& path, cairo_surface_t* surface) {
  io::AtomicFile file(path);  // the PNG goes to a temporary beside `path` and is renamed on commit
  if (cairo_surface_write_to_png_stream(surface, appendToStream, &file.stream()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write PNG " + path.string());
  file.commit();
}

}  // namespace

void writeErrorPlot(const std::filesystem::path& path, const Trajectory& gt, const EvaluationReport& report,
                    const GnssTimeline& gnss, PlotSize size) {
  if (report.samples.empty()) throw std::runtime_error("cannot plot " + path.string() + ": no matched poses");
  CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width_px, size.height_px),
                       &cairo_surface_destroy);
  CairoContext context(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Layout in fractions of the image so other sizes keep the proportions; margins leave room for labels.
  const double w = size.width_px, h = size.height_px;
  const double top = 60.0, bottom = h - 110.0;
  const Rect top_view{85.0, top, 0.40 * w - 85.0, bottom - top};
  const Rect colour_bar{top_view.right() + 20.0, top, 18.0, bottom - top};
  const Rect over_time{0.40 * w + 205.0, top, w - 0.40 * w - 235.0, bottom - top};
  drawTopView(cr, top_view, colour_bar, gt, report);
  drawErrorOverTime(cr, over_time, report, gnss);
  cairo_surface_flush(surface.get());
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot render plot " + path.string());
  writePngAtomically(path, surface.get());
}

}  // namespace rivermap::eval
