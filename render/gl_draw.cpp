#include "render/gl_draw.hpp"

#include "render/render_error.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace rolldem::render {

namespace {

// ---- shaders (GLSL 3.30 core) ------------------------------------------------------------------
// Per-instance attributes: center components (doubles in the View, converted by GL), radius,
// field value. Colours come from a 1D RGBA8 table by the same index rule as ColorTable.
const char* kCommonVs = R"(
#version 330 core
layout(location = 0) in float cx;
layout(location = 1) in float cy;
layout(location = 2) in float cz;
layout(location = 3) in float rad;
layout(location = 4) in float val;
uniform mat4 view;
uniform mat4 proj;
uniform bool ortho;
uniform sampler1D table;
uniform int table_size;
uniform bool continuous;
uniform float lo;
uniform float hi;
vec3 lookup(float v) {
  int i;
  if (continuous) {
    float t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    if (!(t > 0.0)) i = 0;
    else if (t >= 1.0) i = table_size - 1;
    else i = min(int(t * float(table_size)), table_size - 1);
  } else {
    int k = (isnan(v) || isinf(v)) ? 0 : int(floor(v));
    i = k - table_size * int(floor(float(k) / float(table_size)));
  }
  return texelFetch(table, i, 0).rgb;
}
)";

// Impostors: one point per sphere, its attributes read straight from the arrays, expanded by a
// geometry shader into a screen-aligned quad that covers the sphere (any projection and size).
const char* kImpostorVs = R"(
out vec3 v_center;
out float v_radius;
out vec3 v_base;
void main() {
  v_center = (view * vec4(cx, cy, cz, 1.0)).xyz;
  v_radius = rad;
  v_base = lookup(val);
  gl_Position = vec4(v_center, 1.0);
}
)";

const char* kImpostorGs = R"(
#version 330 core
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
uniform mat4 proj;
uniform bool ortho;
in vec3 v_center[];
in float v_radius[];
in vec3 v_base[];
flat out vec3 center;
flat out float radius;
flat out vec3 base;
out vec3 pos;
void main() {
  vec3 c = v_center[0];
  float r = v_radius[0];
  float z0 = c.z + r;  // the sphere's nearest depth (view space looks along -z)
  vec2 a = c.xy - vec2(r), b = c.xy + vec2(r);
  if (!ortho) {
    if (z0 >= 0.0) return;  // reaches behind the eye: not drawn
    // The quad lies in the plane z = z0; rays through the sphere cross it within this box.
    float k = z0 / (c.z - r);
    vec2 a2 = min(a, a * k), b2 = max(b, b * k);
    a = a2;
    b = b2;
  }
  for (int i = 0; i < 4; ++i) {
    pos = vec3(mix(a, b, vec2(float(i & 1), float(i >> 1))), z0);
    center = c;
    radius = r;
    base = v_base[0];
    gl_Position = proj * vec4(pos, 1.0);
    EmitVertex();
  }
  EndPrimitive();
}
)";

// The same quad from instancing: four vertices per sphere, gl_VertexID picks the corner.
// (~15% slower on llvmpipe than the geometry shader; kept for comparison.)
const char* kQuadVs = R"(
flat out vec3 center;
flat out float radius;
flat out vec3 base;
out vec3 pos;
void main() {
  vec3 c = (view * vec4(cx, cy, cz, 1.0)).xyz;
  float r = rad;
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  float z0 = c.z + r;  // the sphere's nearest depth (view space looks along -z)
  vec2 a = c.xy - vec2(r), b = c.xy + vec2(r);
  if (!ortho) {
    if (z0 >= 0.0) {  // reaches behind the eye: not drawn
      gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
      return;
    }
    // The quad lies in the plane z = z0; rays through the sphere cross it within this box.
    float k = z0 / (c.z - r);
    vec2 a2 = min(a, a * k), b2 = max(b, b * k);
    a = a2;
    b = b2;
  }
  pos = vec3(mix(a, b, corner), z0);
  center = c;
  radius = r;
  base = lookup(val);
  gl_Position = proj * vec4(pos, 1.0);
}
)";

const char* kMeshVs = R"(
layout(location = 5) in vec3 unit;
flat out vec3 base;
out vec3 pos;
out vec3 normal;
void main() {
  vec3 c = (view * vec4(cx, cy, cz, 1.0)).xyz;
  normal = mat3(view) * unit;
  pos = c + rad * normal;
  base = lookup(val);
  gl_Position = proj * vec4(pos, 1.0);
}
)";

// Lighting: a head-light (diffuse, so a sphere's point facing the camera shows the table color
// exactly: 0.3 + 0.7 * 1 = 1) plus a small specular highlight from a key light 60 degrees up-left
// of the view direction, which is negligible (< 0.1 of one 8-bit level) at that point.
const char* kShadeFs = R"(
uniform mat4 proj;
uniform bool ortho;
flat in vec3 base;
out vec4 color;
vec4 shade(vec3 n, vec3 to_eye) {
  const vec3 key = vec3(-0.612372, 0.612372, 0.5);
  float diffuse = max(dot(n, to_eye), 0.0);
  vec3 h = normalize(key + to_eye);
  float spec = pow(max(dot(n, h), 0.0), 48.0);
  return vec4(base * (0.3 + 0.7 * diffuse) + vec3(0.35 * spec), 1.0);
}
)";

const char* kQuadPosFs = R"(
in vec3 pos;
vec3 view_position() { return pos; }
)";

const char* kImpostorFs = R"(
flat in vec3 center;
flat in float radius;
void main() {
  vec3 pos = view_position();
  vec3 hit, n, to_eye;
  if (ortho) {
    vec2 d = pos.xy - center.xy;
    float h2 = radius * radius - dot(d, d);
    if (h2 < 0.0) discard;
    float h = sqrt(h2);
    hit = vec3(pos.xy, center.z + h);
    n = vec3(d, h) / radius;
    to_eye = vec3(0.0, 0.0, 1.0);
  } else {
    vec3 dir = normalize(pos);
    float tc = dot(center, dir);
    vec3 off = center - tc * dir;  // from the ray's closest point to the center
    float h2 = radius * radius - dot(off, off);
    if (h2 < 0.0) discard;
    hit = (tc - sqrt(h2)) * dir;
    n = (hit - center) / radius;
    to_eye = -dir;
  }
  vec4 clip = proj * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
  color = shade(n, to_eye);
}
)";

const char* kMeshFs = R"(
in vec3 pos;
in vec3 normal;
void main() {
  color = shade(normalize(normal), ortho ? vec3(0.0, 0.0, 1.0) : normalize(-pos));
}
)";

const char* kWallVs = R"(
#version 330 core
layout(location = 0) in vec3 p;
uniform mat4 mvp;
void main() { gl_Position = mvp * vec4(p, 1.0); }
)";

const char* kWallFs = R"(
#version 330 core
uniform vec4 rgba;
out vec4 color;
void main() { color = rgba; }
)";

GLuint compile(GLenum kind, const std::string& source, const char* what) {
  const GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw RenderError(std::string("render: the ") + what + " shader does not compile: " + log);
  }
  return s;
}

GLuint link(const std::string& vs, const std::string& gs, const std::string& fs, const char* what) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, what);
  const GLuint g = gs.empty() ? 0 : compile(GL_GEOMETRY_SHADER, gs, what);
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs, what);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  if (g)
    glAttachShader(p, g);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  if (g)
    glDeleteShader(g);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw RenderError(std::string("render: the ") + what + " shader does not link: " + log);
  }
  return p;
}

// Unit icosphere: icosahedron subdivided `levels` times (2 -> 162 vertices, 320 triangles).
void icosphere(int levels, std::vector<float>& vertices, std::vector<std::uint32_t>& indices) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Eigen::Vector3f> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v)
    p.normalize();
  std::vector<std::uint32_t> f = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                  3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const auto i = static_cast<std::uint32_t>(v.size() - 1);
      mid.emplace(key, i);
      return i;
    };
    std::vector<std::uint32_t> g;
    for (std::size_t k = 0; k < f.size(); k += 3) {
      const std::uint32_t a = f[k], b = f[k + 1], c = f[k + 2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f.swap(g);
  }
  vertices.clear();
  for (const auto& p : v)
    vertices.insert(vertices.end(), {p.x(), p.y(), p.z()});
  indices = f;
}

void set_matrix(GLuint program, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>(); // column-major, as GL expects
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}

} // namespace

GlDrawer::GlDrawer(SphereMethod method, const ColorTable& table)
    : method_(method), continuous_(table.is_continuous()), table_size_(table.size()) {
  const std::string fs_head = std::string("#version 330 core\n") + kShadeFs;
  if (method == SphereMethod::Mesh)
    sphere_program_ = link(std::string(kCommonVs) + kMeshVs, "", fs_head + kMeshFs, "sphere mesh");
  else if (method == SphereMethod::ImpostorQuads)
    sphere_program_ = link(std::string(kCommonVs) + kQuadVs, "", fs_head + kQuadPosFs + kImpostorFs,
                           "sphere impostor (quads)");
  else
    sphere_program_ = link(std::string(kCommonVs) + kImpostorVs, kImpostorGs,
                           fs_head + kQuadPosFs + kImpostorFs, "sphere impostor");
  wall_program_ = link(kWallVs, "", kWallFs, "wall");

  std::vector<std::uint8_t> texels;
  for (const Rgb8& c : table.entries())
    texels.insert(texels.end(), {c[0], c[1], c[2], 255});
  glGenTextures(1, &table_texture_);
  glBindTexture(GL_TEXTURE_1D, table_texture_);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAX_LEVEL, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, table_size_, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               texels.data());

  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &x_buffer_);
  glGenBuffers(1, &radius_buffer_);
  glGenBuffers(1, &value_buffer_);
  if (method == SphereMethod::Mesh) {
    std::vector<float> vertices;
    std::vector<std::uint32_t> indices;
    icosphere(2, vertices, indices);
    mesh_index_count_ = static_cast<int>(indices.size());
    glBindVertexArray(vao_);
    glGenBuffers(1, &mesh_buffer_);
    glGenBuffers(1, &mesh_index_buffer_);
    glBindBuffer(GL_ARRAY_BUFFER, mesh_buffer_);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(float), vertices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(5);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_index_buffer_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
  }
  glGenVertexArrays(1, &wall_vao_);
  glGenBuffers(1, &wall_buffer_);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw RenderError("render: OpenGL error " + std::to_string(e) + " while setting up");
}

GlDrawer::~GlDrawer() {
  const GLuint buffers[] = {x_buffer_,    radius_buffer_,     value_buffer_,
                            mesh_buffer_, mesh_index_buffer_, wall_buffer_};
  glDeleteBuffers(6, buffers);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &wall_vao_);
  glDeleteTextures(1, &table_texture_);
  glDeleteProgram(sphere_program_);
  glDeleteProgram(wall_program_);
}

void GlDrawer::draw(const SphereArrays& s, const Camera& camera, float lo, float hi,
                    const std::array<double, 3>& background, const std::vector<WallOutline>& walls,
                    float wall_line_px) {
  // GL's row 0 is the bottom one; flipping y in clip space makes glReadPixels return the image
  // top row first, so no CPU flip is needed. Triangle winding flips with it.
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1;
  const Eigen::Matrix4d proj = flip * camera.projection();
  const bool ortho = camera.projection_kind() == Projection::Orthographic;

  glClearColor(static_cast<float>(background[0]), static_cast<float>(background[1]),
               static_cast<float>(background[2]), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // Wall planes first, translucent and without depth writes: particles always cover them.
  std::vector<float> wall_vertices;
  std::vector<std::pair<int, int>> wall_ranges;
  for (const auto& w : walls) {
    wall_ranges.emplace_back(static_cast<int>(wall_vertices.size() / 3),
                             static_cast<int>(w.polygon.size()));
    for (const auto& p : w.polygon)
      wall_vertices.insert(
          wall_vertices.end(),
          {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  const bool dark_bg =
      0.2126 * background[0] + 0.7152 * background[1] + 0.0722 * background[2] < 0.5;
  const float wall_gray = dark_bg ? 0.8f : 0.25f;
  if (!wall_vertices.empty()) {
    glUseProgram(wall_program_);
    set_matrix(wall_program_, "mvp", proj * camera.view());
    glBindVertexArray(wall_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, wall_buffer_);
    glBufferData(GL_ARRAY_BUFFER, wall_vertices.size() * sizeof(float), wall_vertices.data(),
                 GL_STREAM_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE); // keep alpha 1
    glDisable(GL_DEPTH_TEST);
    glUniform4f(glGetUniformLocation(wall_program_, "rgba"), wall_gray, wall_gray, wall_gray,
                0.08f);
    for (const auto& [first, count] : wall_ranges)
      if (count >= 3)
        glDrawArrays(GL_TRIANGLE_FAN, first, count);
    glDisable(GL_BLEND);
  }

  // Spheres.
  if (s.n > 0) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glUseProgram(sphere_program_);
    set_matrix(sphere_program_, "view", camera.view());
    set_matrix(sphere_program_, "proj", proj);
    glUniform1i(glGetUniformLocation(sphere_program_, "ortho"), ortho ? 1 : 0);
    glUniform1i(glGetUniformLocation(sphere_program_, "table"), 0);
    glUniform1i(glGetUniformLocation(sphere_program_, "table_size"), table_size_);
    glUniform1i(glGetUniformLocation(sphere_program_, "continuous"), continuous_ ? 1 : 0);
    glUniform1f(glGetUniformLocation(sphere_program_, "lo"), lo);
    glUniform1f(glGetUniformLocation(sphere_program_, "hi"), hi);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_1D, table_texture_);
    glBindVertexArray(vao_);

    const GLuint divisor = method_ == SphereMethod::Impostor ? 0 : 1; // per point / per instance
    // Centres straight from the View's memory: GL converts the doubles to float on fetch.
    const std::ptrdiff_t last = (s.n - 1) * s.x_stride_i + 2 * s.x_stride_k;
    glBindBuffer(GL_ARRAY_BUFFER, x_buffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>((last + 1) * sizeof(double)), s.x,
                 GL_STREAM_DRAW);
    for (int k = 0; k < 3; ++k) {
      glVertexAttribPointer(k, 1, GL_DOUBLE, GL_FALSE,
                            static_cast<GLsizei>(s.x_stride_i * sizeof(double)),
                            reinterpret_cast<const void*>(k * s.x_stride_k * sizeof(double)));
      glVertexAttribDivisor(k, divisor);
      glEnableVertexAttribArray(k);
    }
    glBindBuffer(GL_ARRAY_BUFFER, radius_buffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.n * sizeof(double)), s.radius,
                 GL_STREAM_DRAW);
    glVertexAttribPointer(3, 1, GL_DOUBLE, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(3, divisor);
    glEnableVertexAttribArray(3);
    glBindBuffer(GL_ARRAY_BUFFER, value_buffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.n * sizeof(float)), s.value,
                 GL_STREAM_DRAW);
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(4, divisor);
    glEnableVertexAttribArray(4);

    if (method_ == SphereMethod::Mesh) {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      glFrontFace(GL_CW); // counter-clockwise outward faces, seen through the y flip
      glDrawElementsInstanced(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr, s.n);
      glDisable(GL_CULL_FACE);
    } else if (method_ == SphereMethod::ImpostorQuads) {
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, s.n);
    } else {
      glDrawArrays(GL_POINTS, 0, s.n);
    }
    glBindVertexArray(0);
  }

  // Wall outlines on top, depth-tested: the edges in front of particles stay visible.
  if (!wall_vertices.empty()) {
    glUseProgram(wall_program_);
    glBindVertexArray(wall_vao_);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glLineWidth(wall_line_px);
    glUniform4f(glGetUniformLocation(wall_program_, "rgba"), wall_gray, wall_gray, wall_gray, 1.0f);
    for (const auto& [first, count] : wall_ranges)
      if (count >= 2)
        glDrawArrays(GL_LINE_LOOP, first, count);
    glDepthMask(GL_TRUE);
    glBindVertexArray(0);
  }
  glFinish();
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw RenderError("render: OpenGL error " + std::to_string(e) + " while drawing");
}

void GlDrawer::read_pixels(std::uint8_t* rgba, int width, int height) {
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

} // namespace rolldem::render
