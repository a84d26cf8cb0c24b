#include "lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

namespace rolldem::scene {
namespace {

// A line of the file: its number (from 1), what precedes '#' (trimmed), what follows it.
struct Line {
  int number = 0;
  std::string content, comment;
};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\f\v");
  if (first == std::string::npos)
    return "";
  return s.substr(first, s.find_last_not_of(" \t\r\f\v") - first + 1);
}

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string t; in >> t;)
    out.push_back(t);
  return out;
}

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> lines;
  std::size_t at = 0;
  int number = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos)
      end = text.size();
    std::string raw = text.substr(at, end - at);
    at = end + 1;
    Line line;
    line.number = ++number;
    const auto hash = raw.find('#');
    if (hash != std::string::npos) {
      line.comment = trim(raw.substr(hash + 1));
      raw.resize(hash);
    }
    line.content = trim(raw);
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v)
    std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The sections rolldem skips, and why (docs/running.md).
const std::map<std::string, std::string>& skipped_sections() {
  static const std::map<std::string, std::string> m = {
      {"Masses", "atom_style sphere has no per-type mass (mass = density x volume)"},
      {"Pair Coeffs", "the contact law comes from the scene's [[materials]]"},
      {"PairIJ Coeffs", "the contact law comes from the scene's [[materials]]"},
      {"Bond Type Labels", "the file has no bonds"},
      {"Angle Type Labels", "the file has no angles"},
      {"Dihedral Type Labels", "the file has no dihedrals"},
      {"Improper Type Labels", "the file has no impropers"},
  };
  return m;
}

// The LAMMPS sections rolldem refuses, and why.
std::string unsupported_reason(const std::string& section) {
  static const std::set<std::string> topology = {"Bonds", "Angles", "Dihedrals", "Impropers"};
  static const std::set<std::string> shapes = {"Ellipsoids", "Lines", "Triangles", "Bodies"};
  if (topology.count(section))
    return "rolldem's spheres are not bonded";
  if (shapes.count(section))
    return "rolldem's particles are spheres";
  if (section.size() > 7 && section.compare(section.size() - 7, 7, " Coeffs") == 0)
    return "rolldem has no bonded force field";
  return "not a LAMMPS data file section rolldem reads (Atoms, Velocities, Atom Type Labels; "
         "skipped: Masses, Pair Coeffs, PairIJ Coeffs, type labels of bonds and their kin)";
}

class Parser {
public:
  Parser(const std::string& text, const std::string& path, const LammpsImportOptions& options)
      : lines_(split_lines(text)), options_(options) {
    data_.path = path;
  }

  LammpsData run() {
    if (lines_.empty())
      throw SceneError(data_.path + ":1: empty file (a LAMMPS data file starts with a title line)");
    read_title();
    std::size_t i = read_header();
    while (i < lines_.size())
      i = read_section(i);
    finish();
    return std::move(data_);
  }

private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw SceneError(data_.path + ":" + std::to_string(line) + ": " + what);
  }

  double number(const Line& line, const std::string& s, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
      fail(line.number, what + ": " + quote(s) + " is not a number");
    if (!std::isfinite(v))
      fail(line.number, what + ": " + s + " is not a finite number");
    return v;
  }

  long long whole(const Line& line, const std::string& s, const std::string& what) const {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      fail(line.number, what + ": " + quote(s) + " is not a whole number");
    return v;
  }

  // The first line is the title (LAMMPS always skips it); write_data puts "units = X" in it.
  void read_title() {
    const std::string raw = lines_[0].comment.empty()
                                ? lines_[0].content
                                : lines_[0].content + " #" + lines_[0].comment;
    data_.title = trim(raw);
    const auto at = data_.title.find("units = ");
    if (at != std::string::npos) {
      const auto t = tokens(data_.title.substr(at + 8));
      if (!t.empty()) {
        data_.units = t[0];
        while (!data_.units.empty() && data_.units.back() == ',')
          data_.units.pop_back();
      }
    }
    if (!data_.units.empty() && data_.units != "si" && !options_.scale_given)
      fail(1, "the title line says units = " + data_.units +
                  " and rolldem's units are SI (m, s, kg): give --scale, the length of the "
                  "file's distance unit in m (e.g. --scale 0.01 for cgs, --scale 1 to take the "
                  "numbers as they are), and --density-scale for its densities (1000 for g/cm^3)");
  }

  // Header lines up to the first line that begins with a letter (a section keyword).
  std::size_t read_header() {
    std::map<std::string, int> seen; // keyword -> line
    std::size_t i = 1;
    for (; i < lines_.size(); ++i) {
      const Line& line = lines_[i];
      if (line.content.empty())
        continue;
      if (std::isalpha(static_cast<unsigned char>(line.content[0])))
        break;
      const auto t = tokens(line.content);
      std::vector<std::string> values;
      std::size_t k = 0;
      for (; k < t.size() && !std::isalpha(static_cast<unsigned char>(t[k][0])); ++k)
        values.push_back(t[k]);
      std::string keyword;
      for (; k < t.size(); ++k)
        keyword += (keyword.empty() ? "" : " ") + t[k];
      if (keyword.empty())
        fail(line.number, "header line " + quote(line.content) + " has no keyword");
      const auto [it, fresh] = seen.emplace(keyword, line.number);
      if (!fresh)
        fail(line.number,
             "header keyword " + quote(keyword) + " repeats line " + std::to_string(it->second));
      auto want = [&](std::size_t n) {
        if (values.size() != n)
          fail(line.number, quote(keyword) + " takes " + std::to_string(n) + " value" +
                                (n == 1 ? "" : "s") + ", the line has " +
                                std::to_string(values.size()));
      };
      auto count = [&] {
        want(1);
        const long long n = whole(line, values[0], keyword);
        if (n < 0)
          fail(line.number, keyword + ": " + values[0] + " is negative");
        return n;
      };
      static const std::set<std::string> refused_counts = {"bonds",     "angles",     "dihedrals",
                                                           "impropers", "ellipsoids", "lines",
                                                           "triangles", "bodies"};
      static const std::set<std::string> ignored_counts = {"bond types",
                                                           "angle types",
                                                           "dihedral types",
                                                           "improper types",
                                                           "extra bond per atom",
                                                           "extra angle per atom",
                                                           "extra dihedral per atom",
                                                           "extra improper per atom",
                                                           "extra special per atom"};
      if (keyword == "atoms") {
        natoms_ = count();
        natoms_line_ = line.number;
        if (natoms_ > 1000000000LL)
          fail(line.number, "atoms: " + values[0] + " is more than rolldem imports (1e9)");
      } else if (keyword == "atom types") {
        const long long n = count();
        if (n > 100000)
          fail(line.number, "atom types: " + values[0] + " is more than rolldem imports (1e5)");
        ntypes_ = static_cast<int>(n);
        ntypes_line_ = line.number;
      } else if (keyword == "xlo xhi" || keyword == "ylo yhi" || keyword == "zlo zhi") {
        want(2);
        const int d = keyword[0] - 'x';
        const double lo = number(line, values[0], keyword.substr(0, 3));
        const double hi = number(line, values[1], keyword.substr(4, 3));
        if (!(lo < hi))
          fail(line.number,
               keyword + ": " + values[0] + " " + values[1] + " is not a box (lo must be < hi)");
        data_.box_lo[d] = lo;
        data_.box_hi[d] = hi;
        box_line_[d] = line.number;
      } else if (keyword == "xy xz yz") {
        want(3);
        for (int d = 0; d < 3; ++d)
          if (number(line, values[d], "xy xz yz") != 0)
            fail(line.number, "a triclinic box (tilt factors xy xz yz = " + values[0] + " " +
                                  values[1] + " " + values[2] +
                                  ") is not supported: rolldem's domain is an axis-aligned box");
        // All three 0: a restricted triclinic box that is orthogonal, read as such.
      } else if (keyword == "avec" || keyword == "bvec" || keyword == "cvec" ||
                 keyword == "abc origin") {
        fail(line.number, "a general triclinic box (" + keyword +
                              ") is not supported: rolldem's domain is an axis-aligned box");
      } else if (refused_counts.count(keyword)) {
        if (count() > 0)
          fail(line.number, values[0] + " " + keyword + ": " + keyword +
                                " are not supported (rolldem's particles are unbonded spheres)");
      } else if (ignored_counts.count(keyword)) {
        count();
      } else
        fail(line.number, "unknown header keyword " + quote(keyword));
    }
    return i;
  }

  // The data lines of the section whose keyword is at line i: up to the next line that begins
  // with a letter (the next keyword) or the end.
  std::size_t section_end(std::size_t i) const {
    std::size_t j = i + 1;
    for (; j < lines_.size(); ++j)
      if (!lines_[j].content.empty() &&
          std::isalpha(static_cast<unsigned char>(lines_[j].content[0])))
        break;
    return j;
  }

  std::size_t read_section(std::size_t i) {
    const Line& head = lines_[i];
    std::string keyword;
    for (const auto& t : tokens(head.content))
      keyword += (keyword.empty() ? "" : " ") + t;
    const std::size_t end = section_end(i);
    const auto [it, fresh] = sections_.emplace(keyword, head.number);
    if (!fresh)
      fail(head.number,
           "section " + quote(keyword) + " repeats line " + std::to_string(it->second));
    if (keyword == "Atoms")
      read_atoms(i, end);
    else if (keyword == "Velocities")
      read_velocities(i, end);
    else if (keyword == "Atom Type Labels")
      read_type_labels(i, end);
    else if (const auto s = skipped_sections().find(keyword); s != skipped_sections().end())
      data_.skipped.push_back(data_.path + ":" + std::to_string(head.number) + ": section " +
                              quote(keyword) + " skipped: " + s->second);
    else
      fail(head.number,
           "section " + quote(keyword) + " is not supported (" + unsupported_reason(keyword) + ")");
    return end;
  }

  template <class Each>
  void for_data_lines(std::size_t i, std::size_t end, const Each& each) {
    for (std::size_t j = i + 1; j < end; ++j)
      if (!lines_[j].content.empty())
        each(lines_[j]);
  }

  int type_of(const Line& line, const std::string& s) const {
    if (!s.empty() && std::isalpha(static_cast<unsigned char>(s[0]))) {
      const auto it = labels_.find(s);
      if (it == labels_.end())
        fail(line.number, "atom type " + quote(s) +
                              " is not a label of the Atom Type Labels section" +
                              (labels_.empty() ? " (the file has none before Atoms)" : ""));
      return it->second;
    }
    const long long t = whole(line, s, "atom-type");
    if (t < 1 || t > ntypes_)
      fail(line.number, "atom type " + s + " is not in 1.." + std::to_string(ntypes_) + " (" +
                            (ntypes_line_ ? "line " + std::to_string(ntypes_line_) + ": " +
                                                std::to_string(ntypes_) + " atom types"
                                          : "the header has no 'N atom types' line") +
                            ")");
    return static_cast<int>(t);
  }

  void read_type_labels(std::size_t i, std::size_t end) {
    std::map<int, int> type_line;
    for_data_lines(i, end, [&](const Line& line) {
      const auto t = tokens(line.content);
      if (t.size() != 2)
        fail(line.number, "an Atom Type Labels line is 'type label', this one has " +
                              std::to_string(t.size()) + " columns");
      const int type = type_of(line, t[0]);
      if (!std::isalpha(static_cast<unsigned char>(t[1][0])))
        fail(line.number, "type label " + quote(t[1]) + " does not begin with a letter");
      if (const auto [it, fresh] = type_line.emplace(type, line.number); !fresh)
        fail(line.number, "atom type " + t[0] + " has a label already (line " +
                              std::to_string(it->second) + ")");
      if (const auto [it, fresh] = labels_.emplace(t[1], type); !fresh)
        fail(line.number, "type label " + quote(t[1]) + " names type " +
                              std::to_string(it->second) + " already");
      type_label_[type] = t[1];
    });
  }

  void read_atoms(std::size_t i, std::size_t end) {
    const Line& head = lines_[i];
    atoms_line_ = head.number;
    const auto comment = tokens(head.comment);
    const std::string said = comment.empty() ? "" : comment[0];
    std::string style = options_.atom_style;
    if (!said.empty() && !style.empty() && said != style &&
        !((said == "sphere" || said == "granular") && (style == "sphere" || style == "granular")))
      fail(head.number, "the Atoms section says atom style " + quote(said) +
                            " and --atom-style says " + quote(style));
    if (style.empty())
      style = said;
    if (style.empty())
      fail(head.number,
           "the Atoms section does not say its atom style (write_data writes 'Atoms # sphere'): "
           "give --atom-style sphere if its lines are 'atom-ID atom-type diameter density x y z "
           "[ix iy iz]'");
    if (style != "sphere" && style != "granular")
      fail(head.number, "atom style " + quote(style) +
                            " is not supported (only sphere and granular: 'atom-ID atom-type "
                            "diameter density x y z [ix iy iz]')");
    data_.atom_style = style;
    if (ntypes_ < 1)
      fail(head.number, "the header has no 'N atom types' line (N >= 1)");
    if (natoms_line_ == 0)
      fail(head.number, "the header has no 'N atoms' line");
    for (int d = 0; d < 3; ++d)
      if (box_line_[d] == 0)
        fail(head.number, std::string("the header has no '") + "xyz"[d] + "lo " + "xyz"[d] +
                              "hi' line (the box)");
    data_.types.resize(static_cast<std::size_t>(ntypes_));
    for (int t = 1; t <= ntypes_; ++t)
      data_.types[t - 1].type = t;
    int first_line = 0;
    for_data_lines(i, end, [&](const Line& line) {
      const auto t = tokens(line.content);
      if (static_cast<long long>(atoms_.size()) == natoms_)
        fail(line.number, "more Atoms lines than the " + std::to_string(natoms_) +
                              " atoms of the header (line " + std::to_string(natoms_line_) + ")");
      if (t.size() != 7 && t.size() != 10)
        fail(line.number, "an Atoms line of atom style " + style + " has 7 columns (atom-ID " +
                              "atom-type diameter density x y z) or 10 (and ix iy iz), this one " +
                              "has " + std::to_string(t.size()));
      const bool images = t.size() == 10;
      if (first_line == 0) {
        first_line = line.number;
        data_.image_flags = images;
      } else if (images != data_.image_flags)
        fail(line.number, std::string("image flags (ix iy iz) on some Atoms lines only: this "
                                      "one has ") +
                              (images ? "them" : "none") + ", line " + std::to_string(first_line) +
                              (images ? " has none" : " has them"));
      Atom a;
      a.line = line.number;
      a.id = whole(line, t[0], "atom-ID");
      if (a.id < 1)
        fail(line.number, "atom-ID " + t[0] + " is not >= 1");
      if (const auto [it, fresh] = id_index_.emplace(a.id, atoms_.size()); !fresh)
        fail(line.number, "atom-ID " + t[0] + " repeats the atom of line " +
                              std::to_string(atoms_[it->second].line));
      a.type = type_of(line, t[1]);
      const double diameter = number(line, t[2], "diameter");
      if (!(diameter > 0))
        fail(line.number,
             "diameter " + t[2] + " is not > 0" +
                 (diameter == 0 ? " (a point particle: rolldem has only spheres)" : ""));
      const double density = number(line, t[3], "density");
      if (!(density > 0))
        fail(line.number, "density " + t[3] + " is not > 0");
      for (int d = 0; d < 3; ++d)
        a.p.position[d] = number(line, t[4 + d], std::string(1, "xyz"[d]));
      if (images)
        for (int d = 0; d < 3; ++d) {
          const long long n = whole(line, t[7 + d], std::string("i") + "xyz"[d]);
          if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
            fail(line.number, std::string("i") + "xyz"[d] + ": " + t[7 + d] + " is out of range");
          a.p.image[d] = static_cast<int>(n);
        }
      a.p.radius = diameter / 2;
      LammpsType& type = data_.types[a.type - 1];
      if (type.atoms == 0) {
        type.density = density;
        type.first_line = line.number;
        type_density_text_[a.type] = t[3];
      } else if (density != type.density)
        fail(line.number, "atom type " + std::to_string(a.type) + " has density " + t[3] +
                              " here and " + type_density_text_[a.type] + " at line " +
                              std::to_string(type.first_line) +
                              ": rolldem's density is per material, and each atom type becomes "
                              "one material (give atoms of another density a type of their own)");
      ++type.atoms;
      atoms_.push_back(std::move(a));
    });
    if (static_cast<long long>(atoms_.size()) < natoms_)
      fail(head.number, "the Atoms section has " + std::to_string(atoms_.size()) +
                            " lines, the header says " + std::to_string(natoms_) + " atoms (line " +
                            std::to_string(natoms_line_) + ")");
  }

  void read_velocities(std::size_t i, std::size_t end) {
    const Line& head = lines_[i];
    if (atoms_line_ == 0)
      fail(head.number, "the Velocities section comes before the Atoms section (LAMMPS reads "
                        "it after)");
    data_.velocities = true;
    std::vector<int> seen(atoms_.size(), 0); // line of each atom's velocity
    for_data_lines(i, end, [&](const Line& line) {
      const auto t = tokens(line.content);
      if (t.size() != 7)
        fail(line.number, "a Velocities line of atom style " + data_.atom_style +
                              " has 7 columns (atom-ID vx vy vz wx wy wz), this one has " +
                              std::to_string(t.size()));
      const long long id = whole(line, t[0], "atom-ID");
      const auto it = id_index_.find(id);
      if (it == id_index_.end())
        fail(line.number, "velocity of atom-ID " + t[0] + ", which the Atoms section (line " +
                              std::to_string(atoms_line_) + ") does not have");
      if (seen[it->second] != 0)
        fail(line.number, "atom-ID " + t[0] + " has a velocity already (line " +
                              std::to_string(seen[it->second]) + ")");
      seen[it->second] = line.number;
      Particle& p = atoms_[it->second].p;
      static const char* names[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
      for (int d = 0; d < 3; ++d) {
        p.velocity[d] = number(line, t[1 + d], names[d]);
        p.angular_velocity[d] = number(line, t[4 + d], names[3 + d]);
      }
    });
    for (std::size_t k = 0; k < atoms_.size(); ++k)
      if (seen[k] == 0)
        fail(head.number,
             "atom-ID " + std::to_string(atoms_[k].id) + " (line " +
                 std::to_string(atoms_[k].line) +
                 ") has no line in the Velocities section (LAMMPS needs one per atom)");
  }

  void finish() {
    if (atoms_line_ == 0)
      fail(natoms_line_ ? natoms_line_ : 1,
           natoms_ > 0 ? "the file has no Atoms section" : "the file has no atoms");
    if (atoms_.empty())
      fail(natoms_line_, "the file has no atoms");
    // Material names: --material-names, else the type labels, else "type<t>".
    if (!options_.material_names.empty() &&
        options_.material_names.size() != static_cast<std::size_t>(ntypes_))
      fail(ntypes_line_, "--material-names gives " +
                             std::to_string(options_.material_names.size()) +
                             " names and the "
                             "file has " +
                             std::to_string(ntypes_) + " atom types");
    std::map<std::string, int> taken;
    for (auto& type : data_.types) {
      type.material = !options_.material_names.empty() ? options_.material_names[type.type - 1]
                      : type_label_.count(type.type)   ? type_label_[type.type]
                                                       : "type" + std::to_string(type.type);
      const std::string& m = type.material;
      if (m.empty() || m.find_first_of(",\"\\ \t\r\n#") != std::string::npos)
        fail(ntypes_line_, "material name " + quote(m) + " of atom type " +
                               std::to_string(type.type) +
                               " must be non-empty without commas, quotes, blanks or '#'");
      if (const auto [it, fresh] = taken.emplace(m, type.type); !fresh)
        fail(ntypes_line_, "atom types " + std::to_string(it->second) + " and " +
                               std::to_string(type.type) + " would both be material " + quote(m));
      type.density *= options_.density_scale;
    }
    // Periodic axes.
    if (options_.periodic) {
      data_.periodic = *options_.periodic;
      data_.periodic_given = true;
      for (const Atom& a : atoms_)
        for (int d = 0; d < 3; ++d)
          if (a.p.image[d] != 0 && !data_.periodic[d])
            fail(a.line, std::string("image flag i") + "xyz"[d] + " = " +
                             std::to_string(a.p.image[d]) + " along " + "xyz"[d] +
                             ", which --periodic does not make periodic");
    } else
      for (const Atom& a : atoms_)
        for (int d = 0; d < 3; ++d)
          data_.periodic[d] = data_.periodic[d] || a.p.image[d] != 0;
    // Scale, order by atom-ID.
    const double L = options_.scale;
    for (int d = 0; d < 3; ++d) {
      data_.box_lo[d] *= L;
      data_.box_hi[d] *= L;
    }
    std::vector<std::size_t> order(atoms_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return atoms_[a].id < atoms_[b].id; });
    for (std::size_t k : order) {
      Atom& a = atoms_[k];
      a.p.radius *= L;
      for (int d = 0; d < 3; ++d) {
        a.p.position[d] *= L;
        a.p.velocity[d] *= L;
      }
      a.p.material = data_.types[a.type - 1].material;
      data_.particles.push_back(a.p);
      data_.ids.push_back(a.id);
      data_.lines.push_back(a.line);
    }
  }

  struct Atom {
    long long id = 0;
    int type = 0;
    int line = 0;
    Particle p;
  };

  std::vector<Line> lines_;
  const LammpsImportOptions& options_;
  LammpsData data_;
  long long natoms_ = 0;
  int natoms_line_ = 0, ntypes_ = 0, ntypes_line_ = 0, atoms_line_ = 0;
  std::array<int, 3> box_line_{};
  std::map<std::string, int> sections_;   // keyword -> line
  std::map<std::string, int> labels_;     // type label -> type
  std::map<int, std::string> type_label_; // type -> label
  std::map<int, std::string> type_density_text_;
  std::vector<Atom> atoms_;
  std::unordered_map<long long, std::size_t> id_index_;
};

} // namespace

LammpsData parse_lammps_data(const std::string& text, const std::string& path,
                             const LammpsImportOptions& options) {
  return Parser(text, path, options).run();
}

LammpsData read_lammps_data(const std::string& path, const LammpsImportOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SceneError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(path + ": cannot open LAMMPS data file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_lammps_data(text, path, options);
}

std::string lammps_scene_snippet(const LammpsData& data, const std::string& pack_file) {
  std::ostringstream out;
  auto vec = [&](const Vec3d& v) {
    return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + "]";
  };
  out << "# From " << data.path << " (" << data.particles.size() << " atoms, atom_style "
      << data.atom_style << "): paste into the scene and complete each material.\n";
  out << "[simulation]\n";
  out << "domain_min = " << vec(data.box_lo) << "\n";
  out << "domain_max = " << vec(data.box_hi) << "\n";
  std::string axes;
  for (int d = 0; d < 3; ++d)
    if (data.periodic[d])
      axes += std::string(axes.empty() ? "" : ", ") + "\"" + "xyz"[d] + "\"";
  if (!axes.empty())
    out << "periodic = [" << axes << "]"
        << (data.periodic_given ? "" : " # the axes along which an atom has a non-zero image flag")
        << "\n";
  else
    out << "# no periodic axis (no atom has a non-zero image flag; --periodic x,y,z says "
           "otherwise)\n";
  for (const auto& type : data.types) {
    out << "\n";
    if (type.atoms == 0) {
      out << "# atom type " << type.type << " (" << type.material << ") has no atoms\n";
      continue;
    }
    out << "[[materials]]\n";
    out << "name = \"" << type.material << "\" # LAMMPS atom type " << type.type << ", "
        << type.atoms << " atoms\n";
    out << "density = " << number_text(type.density) << "\n";
    out << "# youngs_modulus = ...\n# poisson_ratio = ...\n# restitution = ...\n"
           "# friction_angle_deg = ...\n";
  }
  out << "\n[pack]\nfile = \"" << pack_file << "\" # relative to the scene file's folder\n";
  return out.str();
}

} // namespace rolldem::scene
