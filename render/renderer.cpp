#include "render/renderer.hpp"

#include "render/gl_context.hpp"
#include "render/legend.hpp"
#include "render/text.hpp"
#include "render/walls.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace rolldem::render {

struct Renderer::Impl {
  RenderSettings settings;
  RenderOptions options;
  FieldInfo info;
  ColorTable table;
  std::optional<std::array<double, 2>> range;
  std::array<double, 3> lo, hi;
  Camera camera;    // the image's view
  Camera gl_camera; // the same view at supersample x the resolution (what GL draws)
  int ss = 1;
  std::vector<std::uint8_t> ss_buffer; // the supersampled frame, before averaging
  Image frame; // the last frame: reused, so a frame costs no allocation (page faults)
  int legend_px = 0;
  std::unique_ptr<GlContext> gl;
  std::unique_ptr<GlDrawer> drawer;
  std::unique_ptr<Font> font;
  std::vector<WallOutline> walls;
  std::array<double, 2> last_range{0, 1};
  FrameTimings timings;
};

namespace {
CameraSettings camera_settings(const RenderSettings& s) {
  CameraSettings c;
  c.projection = s.projection;
  c.view_direction = s.view_direction;
  c.up = s.up;
  c.target = s.target;
  c.fov_deg = s.fov_deg;
  c.margin = s.margin;
  return c;
}

ColorTable table_for(const FieldInfo& info, Colormap colormap) {
  if (info.field == Field::Material)
    return ColorTable::categorical_materials();
  if (info.field == Field::Layers)
    return ColorTable::categorical_layers(colormap);
  return ColorTable::continuous(colormap);
}

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

Renderer::Renderer(const RenderSettings& settings, const std::array<double, 3>& lo,
                   const std::array<double, 3>& hi, const std::vector<WallPlane>& walls,
                   const RenderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.settings = settings;
  m.options = options;
  m.info = field_info(settings.field);
  m.table = table_for(m.info, settings.colormap);
  m.range = settings.range;
  if (m.range && !((*m.range)[1] > (*m.range)[0]))
    throw RenderError("render: range must be [lo, hi] with lo < hi");
  if (m.info.field == Field::Layers && settings.layers < 1)
    throw RenderError("render: layers must be >= 1");
  for (double c : settings.background)
    if (!(c >= 0 && c <= 1))
      throw RenderError("render: background components must be in [0, 1]");
  m.lo = lo;
  m.hi = hi;
  if (settings.width <= 0)
    throw RenderError("render: width must be > 0");
  m.legend_px = options.legend ? legend_height(settings.width) : 0;
  int view_h = 0;
  if (settings.height > 0) {
    view_h = settings.height - m.legend_px;
    if (view_h < 1)
      throw RenderError("render: height " + std::to_string(settings.height) +
                        " leaves no room above the colour bar (" + std::to_string(m.legend_px) +
                        " px)");
  }
  m.camera = Camera::fit(camera_settings(settings), lo, hi, settings.width, view_h);
  if (options.legend)
    m.font = std::make_unique<Font>(options.font_path);
  if (options.supersample < 1 || options.supersample > 4)
    throw RenderError("render: supersample must be 1, 2, 3 or 4");
  m.ss = options.supersample;
  m.gl_camera = Camera::fit(camera_settings(settings), lo, hi, m.ss * m.camera.width(),
                            m.ss * m.camera.height());
  m.gl = std::make_unique<GlContext>(m.gl_camera.width(), m.gl_camera.height(), options.gl_major,
                                     options.gl_minor);
  m.drawer = std::make_unique<GlDrawer>(options.spheres, m.table);
  set_walls(walls);
}

Renderer::~Renderer() {
  if (impl_ && impl_->gl) {
    try {
      impl_->gl->make_current();
    } catch (...) {
    }
    impl_->drawer.reset();
  }
}

void Renderer::set_walls(const std::vector<WallPlane>& walls) {
  impl_->walls.clear();
  if (!impl_->settings.draw_walls)
    return;
  for (const auto& w : walls) {
    WallOutline o;
    o.polygon = clip_plane_to_box(w.point, w.normal, impl_->lo, impl_->hi);
    if (o.polygon.size() >= 2)
      impl_->walls.push_back(std::move(o));
  }
}

void Renderer::set_range(const std::optional<std::array<double, 2>>& range) {
  if (range && !((*range)[1] > (*range)[0]))
    throw RenderError("render: range must be [lo, hi] with lo < hi");
  impl_->range = range;
}

int Renderer::width() const {
  return impl_->camera.width();
}
int Renderer::height() const {
  return impl_->camera.height() + impl_->legend_px;
}
int Renderer::view_height() const {
  return impl_->camera.height();
}
const Camera& Renderer::camera() const {
  return impl_->camera;
}
const FieldInfo& Renderer::field() const {
  return impl_->info;
}
const ColorTable& Renderer::colors() const {
  return impl_->table;
}
std::array<double, 2> Renderer::last_range() const {
  return impl_->last_range;
}
const FrameTimings& Renderer::last_timings() const {
  return impl_->timings;
}
const std::string& Renderer::gl_description() const {
  return impl_->gl->description();
}
int Renderer::layers() const {
  return impl_->settings.layers;
}

const Image& Renderer::render_host_arrays(const SphereArrays& spheres, double time) {
  float vmin = 0, vmax = 0;
  bool any = false;
  for (int i = 0; i < spheres.n; ++i) {
    const float v = spheres.value[i];
    if (!std::isfinite(v))
      continue;
    vmin = any ? std::min(vmin, v) : v;
    vmax = any ? std::max(vmax, v) : v;
    any = true;
  }
  return draw(spheres, vmin, vmax, time, 0);
}

const Image& Renderer::draw(const SphereArrays& spheres, float vmin, float vmax, double time,
                            double field_ms) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();

  // Colour range: fixed, or this frame's min/max (widened when all values are equal).
  double lo = 0, hi = 1;
  if (m.info.categorical) {
    lo = 0;
    hi = m.table.size();
  } else if (m.range) {
    lo = (*m.range)[0];
    hi = (*m.range)[1];
  } else if (spheres.n > 0 && vmax >= vmin) {
    lo = vmin;
    hi = vmax;
    if (!(hi > lo)) {
      const double unit = 1 / m.info.display_scale; // one display unit, e.g. 1 mm
      const bool nonnegative =
          m.info.field == Field::U || m.info.field == Field::Speed || m.info.field == Field::Omega;
      if (nonnegative && lo <= 0.5 * unit) {
        lo = 0;
        hi = unit;
      } else {
        lo -= 0.5 * unit;
        hi += 0.5 * unit;
      }
    }
  }
  m.last_range = {lo, hi};

  const double cpu0 = cpu_ms();
  m.gl->make_current();
  m.drawer->draw(spheres, m.gl_camera, static_cast<float>(lo), static_cast<float>(hi),
                 m.settings.background, m.walls,
                 static_cast<float>(m.ss * std::max(1.0, std::round(m.camera.width() / 800.0))));
  const double draw_ms = ms_since(t0), draw_cpu_ms = cpu_ms() - cpu0;

  const auto t1 = std::chrono::steady_clock::now();
  auto to8 = [](double c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255));
  };
  const Rgba bg = {to8(m.settings.background[0]), to8(m.settings.background[1]),
                   to8(m.settings.background[2]), 255};
  Image& image = m.frame;
  if (image.width != width() || image.height != height())
    image = Image(width(), height(), bg);
  else // the view's rows are all overwritten below; the legend band below them is not
    for (std::size_t i = static_cast<std::size_t>(width()) * m.camera.height() * 4;
         i < image.rgba.size(); i += 4)
      std::copy(bg.begin(), bg.end(), image.rgba.begin() + static_cast<std::ptrdiff_t>(i));
  if (m.ss == 1) {
    m.drawer->read_pixels(image.rgba.data(), m.camera.width(), m.camera.height());
  } else { // box filter: each image pixel is the mean of ss x ss drawn pixels
    const int gw = m.gl_camera.width(), ss = m.ss;
    m.ss_buffer.resize(static_cast<std::size_t>(gw) * m.gl_camera.height() * 4);
    m.drawer->read_pixels(m.ss_buffer.data(), gw, m.gl_camera.height());
    const unsigned n = static_cast<unsigned>(ss * ss);
    for (int y = 0; y < m.camera.height(); ++y)
      for (int x = 0; x < m.camera.width(); ++x) {
        unsigned sum[4] = {0, 0, 0, 0};
        for (int j = 0; j < ss; ++j) {
          const std::uint8_t* q =
              m.ss_buffer.data() + (static_cast<std::size_t>(y * ss + j) * gw + x * ss) * 4;
          for (int i = 0; i < ss * 4; ++i)
            sum[i & 3] += q[i];
        }
        std::uint8_t* d = image.px(x, y);
        for (int k = 0; k < 4; ++k)
          d[k] = static_cast<std::uint8_t>((sum[k] + n / 2) / n);
      }
  }
  if (m.font) {
    LegendSpec spec;
    spec.title = m.info.label;
    spec.table = &m.table;
    spec.time_text = format_time(time);
    if (m.info.field == Field::Layers) {
      spec.kind = LegendSpec::Kind::Bands;
      spec.count = m.settings.layers;
    } else if (m.info.field == Field::Material) {
      spec.kind = LegendSpec::Kind::Categorical;
      spec.count = spheres.n > 0 ? std::max(1, static_cast<int>(std::floor(vmax)) + 1) : 1;
    } else {
      spec.kind = LegendSpec::Kind::Continuous;
      spec.lo = lo * m.info.display_scale;
      spec.hi = hi * m.info.display_scale;
    }
    draw_legend(image, m.camera.height(), spec, *m.font, m.settings.background);
  }
  m.timings = {field_ms, draw_ms, draw_cpu_ms, ms_since(t1)};
  return image;
}

} // namespace rolldem::render
