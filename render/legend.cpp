#include "render/legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rolldem::render {

namespace {
int font_size(int width) {
  return std::clamp(static_cast<int>(std::lround(width * 0.0135)), 10, 48);
}

void fill_rect(Image& im, int x0, int y0, int x1, int y1, const Rgb8& c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, im.width);
  y1 = std::min(y1, im.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = im.px(x, y);
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
      p[3] = 255;
    }
}

void frame_rect(Image& im, int x0, int y0, int x1, int y1, const Rgb8& c) {
  fill_rect(im, x0, y0, x1, y0 + 1, c);
  fill_rect(im, x0, y1 - 1, x1, y1, c);
  fill_rect(im, x0, y0, x0 + 1, y1, c);
  fill_rect(im, x1 - 1, y0, x1, y1, c);
}
} // namespace

int legend_height(int width) {
  return static_cast<int>(std::lround(font_size(width) * 4.6));
}

std::vector<double> nice_ticks(double lo, double hi, int max_ticks, double* step_out) {
  std::vector<double> ticks;
  if (!(hi > lo) || max_ticks < 1)
    return ticks;
  const double raw = (hi - lo) / max_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm <= 1 ? 1 : norm <= 2 ? 2 : norm <= 5 ? 5 : 10) * mag;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) {
    double v = k * step;
    if (std::abs(v) < 1e-9 * step)
      v = 0;
    ticks.push_back(v);
  }
  if (step_out)
    *step_out = step;
  return ticks;
}

std::string format_tick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals))
    value = 0; // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 12), std::abs(value));
  return (value < 0 ? "\xE2\x88\x92" : "") + std::string(buf); // U+2212 minus sign
}

std::string format_time(double seconds) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.4f s", seconds);
  return buf;
}

void draw_legend(Image& im, int top, const LegendSpec& spec, Font& font,
                 const std::array<double, 3>& bg) {
  const int f = font_size(im.width);
  const double lum = 0.2126 * bg[0] + 0.7152 * bg[1] + 0.0722 * bg[2];
  const std::array<std::uint8_t, 3> ink = lum > 0.5 ? std::array<std::uint8_t, 3>{25, 25, 25}
                                                    : std::array<std::uint8_t, 3>{235, 235, 235};
  const Rgb8 line = {ink[0], ink[1], ink[2]};
  const int band = legend_height(im.width);

  // Time, left, vertically centred.
  {
    const auto e = font.measure(spec.time_text, f);
    font.draw(im, spec.time_text, f, top + (band + e.ascent - e.descent) / 2, f, ink);
  }

  // Bar geometry: title row, bar, tick marks, label row.
  const int x0 = static_cast<int>(std::lround(im.width * 0.32));
  const int x1 = static_cast<int>(std::lround(im.width * 0.94));
  const int title_base = top + static_cast<int>(std::lround(1.45 * f));
  const int bar_top = title_base + static_cast<int>(std::lround(0.45 * f));
  const int bar_bottom = bar_top + static_cast<int>(std::lround(0.9 * f));
  const int tick_len = std::max(2, static_cast<int>(std::lround(0.3 * f)));
  const int label_base = bar_bottom + tick_len + static_cast<int>(std::lround(1.05 * f));
  {
    const auto e = font.measure(spec.title, f);
    font.draw(im, spec.title, (x0 + x1 - e.width) / 2, title_base, f, ink);
  }
  auto label_at = [&](const std::string& s, int x, int align) { // align: -1 left, 0 centre, 1 right
    const auto e = font.measure(s, f);
    const int left = align < 0 ? x : align > 0 ? x - e.width : x - e.width / 2;
    font.draw(im, s, std::clamp(left, 0, std::max(0, im.width - e.width)), label_base, f, ink);
  };
  const ColorTable& table = *spec.table;
  const int w = x1 - x0;

  if (spec.kind == LegendSpec::Kind::Continuous) {
    for (int x = x0; x < x1; ++x) {
      const double t = (x - x0 + 0.5) / w;
      fill_rect(im, x, bar_top, x + 1, bar_bottom, table.at(ColorTable::index_of(t, table.size())));
    }
    frame_rect(im, x0, bar_top, x1, bar_bottom, line);
    double step = 1;
    const auto ticks = nice_ticks(spec.lo, spec.hi, 6, &step);
    for (double v : ticks) {
      const int x =
          x0 + static_cast<int>(std::lround((v - spec.lo) / (spec.hi - spec.lo) * (w - 1)));
      fill_rect(im, x, bar_bottom, x + 1, bar_bottom + tick_len, line);
      label_at(format_tick(v, step), x, 0);
    }
  } else if (spec.kind == LegendSpec::Kind::Categorical) {
    const int n = std::clamp(spec.count, 1, 32);
    const int sw = std::min(w / n, 3 * f);
    const int left = x0 + (w - n * sw) / 2; // the swatches centred under the title
    for (int i = 0; i < n; ++i) {
      const int a = left + i * sw, b = a + sw - std::max(1, f / 4);
      fill_rect(im, a, bar_top, b, bar_bottom, table.at(i % table.size()));
      frame_rect(im, a, bar_top, b, bar_bottom, line);
      label_at(std::to_string(i), (a + b) / 2, 0);
    }
  } else { // Bands: the stripes bottom (left) to top (right)
    const int n = std::max(1, spec.count);
    for (int i = 0; i < n; ++i) {
      const int a = x0 + w * i / n, b = x0 + w * (i + 1) / n;
      fill_rect(im, a, bar_top, b, bar_bottom, table.at(i % table.size()));
    }
    frame_rect(im, x0, bar_top, x1, bar_bottom, line);
    label_at("bottom", x0, -1);
    label_at("top", x1, 1);
  }
}

} // namespace rolldem::render
