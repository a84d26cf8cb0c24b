#include "pack_io.hpp"

#include "checksum.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace rolldem::scene {
namespace {

constexpr const char* kMagic = "# rolldem pack v1";
constexpr const char* kHeader = "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz";
// With periodic image counters (written only when one is non-zero): three columns more.
constexpr const char* kHeaderImages = "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz";
constexpr const char* kChecksum = "# checksum rolldem-hash64 ";
constexpr const char* kColumns[16] = {"id", "name", "material", "radius", "x",  "y",  "z",  "vx",
                                      "vy", "vz",   "wx",       "wy",     "wz", "ix", "iy", "iz"};

bool any_image(const std::vector<Particle>& particles) {
  for (const auto& p : particles)
    if (p.image[0] != 0 || p.image[1] != 0 || p.image[2] != 0)
      return true;
  return false;
}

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
  const bool images = any_image(pack.particles);
  out << (images ? kHeaderImages : kHeader) << "\n";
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
    if (images)
      for (int n : p.image)
        out << ',' << n;
    out << '\n';
  }
  const std::string body = out.str();
  const std::string text = body + kChecksum + Hash64::to_hex(hash64(body)) + "\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f)
      throw SceneError("cannot write pack " + tmp);
    f << text;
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

std::string pack_place(const Pack& pack, std::size_t k, int field) {
  if (k >= pack.rows.size())
    return pack.path;
  return pack.path + ":" + std::to_string(pack.rows[k].line) + ":" +
         std::to_string(pack.rows[k].column[field]);
}

Pack read_pack(const std::string& path) {
  // A directory, a FIFO or a device (/dev/zero) would never end or never parse.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SceneError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(path + ": cannot open pack file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Pack pack;
  pack.path = path;
  int lineno = 0;
  auto fail_at = [&](std::size_t column, const std::string& what) {
    throw SceneError(path + ":" + std::to_string(lineno) + ":" + std::to_string(column) + ": " +
                     what);
  };
  auto fail = [&](const std::string& what) { fail_at(1, what); };
  size_t expected = 0;
  bool header = false, checksum = false, counted = false;
  std::size_t ncols = 13;                     // 16 with the image counters' header
  std::unordered_map<long long, int> id_line; // id -> line of its row
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t line_start = at;
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos)
      end = text.size();
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++lineno;
    if (checksum)
      fail("a line after the \"# checksum\" line (it must be the last)");
    if (line.rfind(kChecksum, 0) == 0) {
      const std::string stored = line.substr(std::string(kChecksum).size());
      const std::string computed = Hash64::to_hex(hash64(text.data(), line_start));
      if (stored != computed)
        fail_at(std::string(kChecksum).size() + 1,
                "checksum " + stored + " does not match the file's contents (" + computed +
                    "): the pack was changed or damaged after it was written (a hand edit: "
                    "delete this line to accept it)");
      checksum = true;
      continue;
    }
    if (lineno == 1) {
      if (line != kMagic)
        fail("not a rolldem pack (first line must be \"" + std::string(kMagic) + "\")");
      continue;
    }
    if (!header) {
      if (line.rfind("# scene ", 0) == 0)
        pack.scene_name = line.substr(8);
      else if (line.rfind("# time ", 0) == 0)
        pack.time = header_number(line.substr(7), [&](const std::string& w) { fail_at(8, w); });
      else if (line.rfind("# recipe ", 0) == 0)
        pack.recipe = line.substr(9);
      else if (line.rfind("# particles ", 0) == 0) {
        const double n =
            header_number(line.substr(12), [&](const std::string& w) { fail_at(13, w); });
        if (!(n >= 0 && n <= 1e15 && n == std::floor(n)))
          fail_at(13, "malformed particle count \"" + line + "\"");
        expected = static_cast<size_t>(n);
        counted = true;
      } else if (line.rfind("# wall ", 0) == 0) {
        std::istringstream ws(line.substr(7));
        std::pair<std::string, Vec3d> w;
        if (!(ws >> w.first >> w.second[0] >> w.second[1] >> w.second[2]))
          fail("malformed wall line \"" + line + "\"");
        for (double v : w.second)
          if (!std::isfinite(v))
            fail("wall " + w.first + ": a coordinate that is not a finite number");
        pack.walls.push_back(w);
      } else if (line == kHeader || line == kHeaderImages) {
        if (!counted)
          fail("the column header comes before a \"# particles N\" line (N = the number of rows)");
        header = true;
        ncols = line == kHeader ? 13 : 16;
      } else
        fail("unexpected header line \"" + line + "\"");
      continue;
    }
    // The 13 (or 16) fields and where each starts.
    std::vector<std::string> cols;
    PackRow row;
    row.line = lineno;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      if (cols.size() < row.column.size())
        row.column[cols.size()] = static_cast<int>(start + 1);
      cols.push_back(
          line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos)
        break;
      start = comma + 1;
    }
    if (cols.size() != ncols)
      fail_at(cols.size() > ncols
                  ? static_cast<std::size_t>(row.column[ncols - 1]) + cols[ncols - 1].size() + 1
                  : line.size() + 1,
              "expected " + std::to_string(ncols) + " columns, got " + std::to_string(cols.size()));
    Particle p;
    p.name = cols[1];
    p.material = cols[2];
    // strtod, not stod: stod throws on subnormals, which write_pack may legitimately write.
    auto num = [&](int c) {
      const std::string& s = cols[c];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size())
        fail_at(row.column[c], std::string(kColumns[c]) + ": malformed number \"" + s + "\"");
      if (!std::isfinite(v))
        fail_at(row.column[c], std::string(kColumns[c]) + ": " + s + " is not a finite number");
      return v;
    };
    {
      const std::string& s = cols[0];
      char* end = nullptr;
      const long long id = std::strtoll(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size() || id < 0)
        fail_at(row.column[0], "id: \"" + s + "\" is not a whole number >= 0");
      const auto [it, fresh] = id_line.emplace(id, lineno);
      if (!fresh)
        fail_at(row.column[0], "id: " + s + " repeats the id of line " +
                                   std::to_string(it->second) + " (ids must be unique)");
    }
    p.radius = num(3);
    for (int d = 0; d < 3; ++d) {
      p.position[d] = num(4 + d);
      p.velocity[d] = num(7 + d);
      p.angular_velocity[d] = num(10 + d);
    }
    if (!(p.radius > 0))
      fail_at(row.column[3], "radius: must be > 0 (got " + cols[3] + ")");
    for (std::size_t c = 13; c < ncols; ++c) {
      const std::string& s = cols[c];
      char* end = nullptr;
      errno = 0;
      const long n = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE ||
          n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
        fail_at(row.column[c], std::string(kColumns[c]) + ": \"" + s +
                                   "\" is not a whole number (an image counter)");
      p.image[c - 13] = static_cast<int>(n);
    }
    pack.particles.push_back(std::move(p));
    pack.rows.push_back(row);
  }
  if (!header)
    fail("missing column header \"" + std::string(kHeader) + "\" (or \"" +
         std::string(kHeaderImages) + "\")");
  if (pack.particles.size() != expected)
    throw SceneError(path + ":" + std::to_string(lineno + 1) + ":1: header says " +
                     std::to_string(expected) + " particles, file has " +
                     std::to_string(pack.particles.size()) + " (truncated?)");
  return pack;
}

} // namespace rolldem::scene
