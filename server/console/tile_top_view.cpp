#include "server/console/tile_top_view.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace rivermap::console {

namespace {

// A blue-to-yellow ramp (low: water's edge, high: the band's top), readable on a dark background.
std::uint32_t rampArgb(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = 40.0 + 215.0 * t, g = 90.0 + 140.0 * t, b = 200.0 - 160.0 * t;
  return 0xff000000u | (static_cast<std::uint32_t>(r) << 16) | (static_cast<std::uint32_t>(g) << 8) | static_cast<std::uint32_t>(b);
}

cairo_status_t appendPng(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string renderTopViewPng(const std::vector<Eigen::Vector3f>& points_map, const Eigen::Vector2d& origin_m,
                             double tile_size_m, const TopViewSettings& settings) {
  const int size = std::max(1, static_cast<int>(std::lround(tile_size_m / settings.cell_m)));
  std::vector<float> top(static_cast<std::size_t>(size) * size, -std::numeric_limits<float>::infinity());
  for (const auto& p : points_map) {
    if (!p.allFinite()) continue;
    const int col = static_cast<int>(std::floor((p.x() - origin_m.x()) / settings.cell_m));
    const int row = size - 1 - static_cast<int>(std::floor((p.y() - origin_m.y()) / settings.cell_m));  // north up
    if (col < 0 || col >= size || row < 0 || row >= size) continue;
    float& cell = top[static_cast<std::size_t>(row) * size + col];
    cell = std::max(cell, p.z());
  }
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, size, size);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo: cannot make a top view surface");
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const double span_m = std::max(1e-3, settings.z_high_m - settings.z_low_m);
  for (int row = 0; row < size; ++row) {
    auto* line = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(row) * stride);
    for (int col = 0; col < size; ++col) {
      const float z = top[static_cast<std::size_t>(row) * size + col];
      line[col] = std::isfinite(z) ? rampArgb((z - settings.z_low_m) / span_m) : 0u;  // premultiplied: 0 is transparent
    }
  }
  cairo_surface_mark_dirty(surface);
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, appendPng, &png);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(status));
  return png;
}

}  // namespace rivermap::console
