#include "pack_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rolldem::scene {
namespace {

constexpr const char* kMagic = "# rolldem pack v1";
constexpr const char* kHeader = "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz";

std::string field(const std::string& s) {
  // Names are written as given; commas would break the CSV, so they are refused.
  if (s.find(',') != std::string::npos || s.find('\n') != std::string::npos)
    throw SceneError("pack: name \"" + s + "\" contains a comma or newline");
  return s;
}

} // namespace

void write_pack(const std::string& path, const Pack& pack) {
  std::ostringstream out;
  out << kMagic << "\n";
  out << "# scene " << pack.scene_name << "\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", pack.time);
  out << "# time " << buf << "\n";
  for (const auto& [name, point] : pack.walls) {
    out << "# wall " << field(name);
    for (double v : point) {
      std::snprintf(buf, sizeof buf, " %.17g", v);
      out << buf;
    }
    out << "\n";
  }
  if (!pack.recipe.empty())
    out << "# recipe " << field(pack.recipe) << "\n";
  out << "# particles " << pack.particles.size() << "\n";
  out << kHeader << "\n";
  for (size_t i = 0; i < pack.particles.size(); ++i) {
    const auto& p = pack.particles[i];
    out << i << ',' << field(p.name) << ',' << field(p.material);
    auto num = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out << buf;
    };
    num(p.radius);
    for (double v : p.position)
      num(v);
    for (double v : p.velocity)
      num(v);
    for (double v : p.angular_velocity)
      num(v);
    out << '\n';
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f)
      throw SceneError("cannot write pack " + tmp);
    f << out.str();
    if (!f.flush())
      throw SceneError("error writing pack " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw SceneError("cannot rename " + tmp + " to " + path);
}

namespace {

// A header value: a whole, finite number (std::stod would throw std::invalid_argument, which is
// not a SceneError, on "# time abc").
template <class Fail>
double header_number(const std::string& s, const Fail& fail) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    fail("malformed number \"" + s + "\"");
  return v;
}

} // namespace

Pack read_pack(const std::string& path) {
  // A directory, a FIFO or a device (/dev/zero) would never end or never parse.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SceneError(path + ": not a regular file");
  std::ifstream in(path);
  if (!in)
    throw SceneError(path + ": cannot open pack file");
  Pack pack;
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    throw SceneError(path + ":" + std::to_string(lineno) + ": " + what);
  };
  size_t expected = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1) {
      if (line != kMagic)
        fail("not a rolldem pack (first line must be \"" + std::string(kMagic) + "\")");
      continue;
    }
    if (!header) {
      if (line.rfind("# scene ", 0) == 0)
        pack.scene_name = line.substr(8);
      else if (line.rfind("# time ", 0) == 0)
        pack.time = header_number(line.substr(7), fail);
      else if (line.rfind("# recipe ", 0) == 0)
        pack.recipe = line.substr(9);
      else if (line.rfind("# particles ", 0) == 0) {
        const double n = header_number(line.substr(12), fail);
        if (!(n >= 0 && n <= 1e15 && n == std::floor(n)))
          fail("malformed particle count \"" + line + "\"");
        expected = static_cast<size_t>(n);
      } else if (line.rfind("# wall ", 0) == 0) {
        std::istringstream ws(line.substr(7));
        std::pair<std::string, Vec3d> w;
        if (!(ws >> w.first >> w.second[0] >> w.second[1] >> w.second[2]))
          fail("malformed wall line \"" + line + "\"");
        pack.walls.push_back(w);
      } else if (line == kHeader)
        header = true;
      else
        fail("unexpected header line \"" + line + "\"");
      continue;
    }
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ','))
      cols.push_back(c);
    if (!line.empty() && line.back() == ',')
      cols.push_back("");
    if (cols.size() != 13)
      fail("expected 13 columns, got " + std::to_string(cols.size()));
    Particle p;
    p.name = cols[1];
    p.material = cols[2];
    try {
      // strtod, not stod: stod throws on subnormals, which write_pack may legitimately write.
      auto num = [&](const std::string& s) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size())
          throw std::invalid_argument(s);
        return v;
      };
      p.radius = num(cols[3]);
      for (int d = 0; d < 3; ++d) {
        p.position[d] = num(cols[4 + d]);
        p.velocity[d] = num(cols[7 + d]);
        p.angular_velocity[d] = num(cols[10 + d]);
      }
    } catch (const std::exception&) {
      fail("malformed number");
    }
    if (!(p.radius > 0))
      fail("radius must be > 0");
    pack.particles.push_back(std::move(p));
  }
  if (!header)
    fail("missing column header \"" + std::string(kHeader) + "\"");
  if (pack.particles.size() != expected)
    throw SceneError(path + ": header says " + std::to_string(expected) + " particles, file has " +
                     std::to_string(pack.particles.size()) + " (truncated?)");
  return pack;
}

} // namespace rolldem::scene
