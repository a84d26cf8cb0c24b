// Scene-file parser: TOML (toml++) -> validated Scene. The format is a public contract documented
// in docs/scene-file.md; every rejection is a SceneError "<source>:<line>:<col>: <key path>:
// <why>".
#include "scene/generate_particles.hpp"
#include "scene/memory_check.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"
#include "scene/toml_characters.hpp"
#include "scene/validate_geometry.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <new>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace rolldem::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Computed lengths in messages: 4 significant digits, not 17.
std::string fmt_short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Names come from the file and may hold anything; keep messages on one line.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::string:
    return "string";
  case toml::node_type::integer:
    return "integer";
  case toml::node_type::floating_point:
    return "float";
  case toml::node_type::boolean:
    return "boolean";
  case toml::node_type::array:
    return "array";
  case toml::node_type::table:
    return "table";
  case toml::node_type::date:
    return "date";
  case toml::node_type::time:
    return "time";
  case toml::node_type::date_time:
    return "date-time";
  default:
    return "nothing";
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean "x"?)" for the closest candidate within a typo's reach, else "".
template <class Range>
std::string suggestion(std::string_view given, const Range& candidates) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (std::string_view c : candidates) {
    std::size_t d = edit_distance(given, c);
    // A truncated or extended key ("friction_angle" for "friction_angle_deg") counts as close.
    if (given.size() >= 3 && (c.substr(0, given.size()) == given || given.substr(0, c.size()) == c))
      d = std::min<std::size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t reach = std::max<std::size_t>(1, std::min<std::size_t>(3, given.size() / 3));
  if (best.empty() || best_d > reach)
    return "";
  return " (did you mean " + quote(best) + "?)";
}

// Half-open / closed interval of accepted numbers, with its own wording for messages.
struct Interval {
  double lo, hi;
  bool lo_closed, hi_closed;

  bool contains(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
  std::string describe() const {
    if (hi == kInf)
      return (lo_closed ? ">= " : "> ") + fmt(lo);
    return std::string("in ") + (lo_closed ? "[" : "(") + fmt(lo) + ", " + fmt(hi) +
           (hi_closed ? "]" : ")");
  }
};

constexpr Interval kAny{-kInf, kInf, false, false};
constexpr Interval kPositive{0, kInf, false, false};
constexpr Interval kNonNegative{0, kInf, true, false};
constexpr Interval kFraction{0, 1, false, true}; // (0, 1]
constexpr Interval kAngle{0, 90, true, false};   // [0, 90) degrees
constexpr Interval kPoisson{-1, 0.5, false, false};
constexpr Interval kSkin{0, 2, false, true};
constexpr Interval kFov{0, 180, false, false};
constexpr Interval kUnit{0, 1, true, true};

class Reporter {
public:
  explicit Reporter(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::source_region* where, std::string_view path,
                         std::string_view what) const {
    std::string msg = source_;
    if (where && where->begin.line > 0)
      msg += ":" + std::to_string(where->begin.line) + ":" + std::to_string(where->begin.column);
    msg += ": ";
    if (!path.empty()) {
      msg += path;
      msg += ": ";
    }
    msg += what;
    throw SceneError(msg);
  }
  [[noreturn]] void fail(const toml::node& n, std::string_view path, std::string_view what) const {
    fail(&n.source(), path, what);
  }
  [[noreturn]] void fail(std::string_view path, std::string_view what) const {
    fail(nullptr, path, what);
  }

private:
  std::string source_;
};

// One value in the file together with its key path, so that readers can complain precisely.
struct Val {
  const Reporter& rep;
  const toml::node& node;
  std::string path;

  [[noreturn]] void fail(std::string_view what) const { rep.fail(node, path, what); }
  Val at(std::size_t i, const toml::node& child) const {
    return Val{rep, child, path + "[" + std::to_string(i) + "]"};
  }
};

// --- readers: Val -> C++ value, or a SceneError -------------------------------------------------

struct Number {
  Interval range = kAny;
  double operator()(const Val& v) const {
    double x = 0;
    if (const auto* i = v.node.as_integer())
      x = static_cast<double>(i->get());
    else if (const auto* f = v.node.as_floating_point())
      x = f->get();
    else
      v.fail("expected a number, got " + type_name(v.node));
    if (!std::isfinite(x))
      v.fail("must be a finite number (got " + fmt(x) + ")");
    if (!range.contains(x))
      v.fail("must be " + range.describe() + " (got " + fmt(x) + ")");
    return x;
  }
};

struct Integer {
  std::int64_t lo, hi;
  int operator()(const Val& v) const {
    const auto* i = v.node.as_integer();
    if (!i)
      v.fail("expected an integer, got " + type_name(v.node));
    const std::int64_t x = i->get();
    if (x < lo || x > hi) {
      // hi = INT_MAX is the storage limit, named only when it is what was exceeded.
      const std::string range = hi != std::numeric_limits<int>::max()
                                    ? "in " + std::to_string(lo) + ".." + std::to_string(hi)
                                : x < lo ? ">= " + std::to_string(lo)
                                         : "<= " + std::to_string(hi);
      v.fail("must be " + range + " (got " + std::to_string(x) + ")");
    }
    return static_cast<int>(x);
  }
};

// Integers that need the full TOML range (seeds).
struct Integer64 {
  std::int64_t lo;
  std::int64_t operator()(const Val& v) const {
    const auto* i = v.node.as_integer();
    if (!i)
      v.fail("expected an integer, got " + type_name(v.node));
    if (i->get() < lo)
      v.fail("must be >= " + std::to_string(lo) + " (got " + std::to_string(i->get()) + ")");
    return i->get();
  }
};

struct String {
  bool non_empty = false;
  std::string operator()(const Val& v) const {
    const auto* s = v.node.as_string();
    if (!s)
      v.fail("expected a string, got " + type_name(v.node));
    if (non_empty && s->get().empty())
      v.fail("must not be empty");
    return s->get();
  }
};
const String kName{true};

struct Bool {
  bool operator()(const Val& v) const {
    const auto* b = v.node.as_boolean();
    if (!b)
      v.fail("expected true or false, got " + type_name(v.node));
    return b->get();
  }
};

// A string from a fixed set of spellings.
struct Choice {
  std::vector<std::string_view> options;
  std::string operator()(const Val& v) const {
    const std::string s = String{}(v);
    if (std::find(options.begin(), options.end(), s) != options.end())
      return s;
    std::string list;
    for (std::string_view o : options)
      list += (list.empty() ? "" : ", ") + quote(o);
    const char* intro = options.size() == 1 ? "must be " : "must be one of ";
    v.fail(intro + list + " (got " + quote(s) + ")" + suggestion(s, options));
  }
};

struct RollingModelReader {
  RollingModel operator()(const Val& v) const {
    const std::string s = Choice{{"none", "cdt", "epsd"}}(v);
    return s == "cdt" ? RollingModel::Cdt : s == "epsd" ? RollingModel::Epsd : RollingModel::None;
  }
};

const toml::array& array_of(const Val& v, std::size_t length, std::string_view what) {
  const auto* a = v.node.as_array();
  if (!a)
    v.fail("expected an array of " + std::to_string(length) + " " + std::string(what) + ", got " +
           type_name(v.node));
  if (a->size() != length)
    v.fail("expected an array of " + std::to_string(length) + " " + std::string(what) + ", got " +
           std::to_string(a->size()) + " element" + (a->size() == 1 ? "" : "s"));
  return *a;
}

struct Vec3 {
  Interval range = kAny;
  bool non_zero = false;
  Vec3d operator()(const Val& v) const {
    const toml::array& a = array_of(v, 3, "numbers");
    Vec3d out{};
    for (std::size_t k = 0; k < 3; ++k)
      out[k] = Number{range}(v.at(k, *a.get(k)));
    if (non_zero && out[0] == 0 && out[1] == 0 && out[2] == 0)
      v.fail("must be a non-zero vector");
    return out;
  }
};

// Unit vector along v, computed without overflow or underflow for any finite non-zero v.
Vec3d normalised(const Vec3d& v) {
  const double m = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  const Vec3d s{v[0] / m, v[1] / m, v[2] / m};
  const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  return {s[0] / len, s[1] / len, s[2] / len};
}

bool parallel(const Vec3d& u, const Vec3d& v) {
  const Vec3d a = normalised(u), b = normalised(v);
  const Vec3d c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) < 1e-6;
}

// --- tables --------------------------------------------------------------------------------------

// A TOML table with a fixed set of allowed keys; unknown keys are rejected on construction.
class Fields {
public:
  Fields(const Reporter& rep, const toml::table& table, std::string path,
         std::initializer_list<std::string_view> known)
      : rep_(rep), table_(table), path_(std::move(path)) {
    // Report the unknown key that comes first in the file, not first in toml++'s map order.
    const toml::key* first = nullptr;
    for (auto&& [key, value] : table) {
      if (std::find(known.begin(), known.end(), key.str()) != known.end())
        continue;
      if (!first || key.source().begin < first->source().begin)
        first = &key;
    }
    if (first)
      rep.fail(&first->source(), sub(first->str()),
               "unknown key" + suggestion(first->str(), known));
  }

  std::string sub(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  bool has(std::string_view key) const { return table_.get(key) != nullptr; }
  Val need(std::string_view key) const {
    const toml::node* n = table_.get(key);
    // Points at the table's header (or inline table) when it has one: "particles[8123]" alone
    // is hard to find in a big file.
    if (!n)
      rep_.fail(&table_.source(), sub(key), "required key missing");
    return Val{rep_, *n, sub(key)};
  }
  std::optional<Val> maybe(std::string_view key) const {
    if (const toml::node* n = table_.get(key))
      return Val{rep_, *n, sub(key)};
    return std::nullopt;
  }

  template <class Reader>
  auto req(std::string_view key, const Reader& read) const {
    return read(need(key));
  }
  // Assigns only when the key is present, so `out` keeps its documented default otherwise.
  template <class T, class Reader>
  void opt(std::string_view key, T& out, const Reader& read) const {
    if (auto v = maybe(key))
      out = read(*v);
  }

private:
  const Reporter& rep_;
  const toml::table& table_;
  std::string path_;
};

const toml::table& table_of(const Val& v) {
  const auto* t = v.node.as_table();
  if (!t)
    v.fail("expected a table, got " + type_name(v.node));
  return *t;
}

// Entries of an array of tables ([[key]] or key = [{...}, ...]); empty when the key is absent.
std::vector<std::pair<const toml::table*, std::string>> table_array(const Fields& parent,
                                                                    std::string_view key) {
  std::vector<std::pair<const toml::table*, std::string>> out;
  const auto v = parent.maybe(key);
  if (!v)
    return out;
  const auto* a = v->node.as_array();
  if (!a)
    v->fail("expected an array of tables ([[" + std::string(key) + "]]), got " +
            type_name(v->node));
  out.reserve(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    const Val e = v->at(i, *a->get(i));
    out.emplace_back(&table_of(e), e.path);
  }
  return out;
}

// Remembers where each name was defined so duplicates and dangling references can be reported.
class NameIndex {
public:
  explicit NameIndex(std::string kind) : kind_(std::move(kind)) {}

  void add(const Val& name_val, const std::string& name, std::size_t index,
           const std::string& owner_path) {
    const auto [it, inserted] = index_.emplace(name, Def{index, owner_path});
    if (!inserted)
      name_val.fail("duplicate name " + quote(name) + " (already used by " + it->second.path + ")");
  }
  std::size_t resolve(const Val& ref, const std::string& name) const {
    const auto it = index_.find(name);
    if (it == index_.end()) {
      std::vector<std::string_view> names;
      names.reserve(index_.size());
      for (const auto& [n, def] : index_)
        names.push_back(n);
      ref.fail("unknown " + kind_ + " " + quote(name) + suggestion(name, names));
    }
    return it->second.index;
  }
  // Where `name` was defined, or nullptr.
  const std::string* owner(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? nullptr : &it->second.path;
  }
  std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    out.reserve(index_.size());
    for (const auto& [n, def] : index_)
      out.push_back(n);
    return out;
  }

private:
  struct Def {
    std::size_t index;
    std::string path;
  };
  std::string kind_;
  std::unordered_map<std::string, Def> index_;
};

// Wall and probe names prefix series.csv column names: keep the CSV header parseable.
void check_column_prefix(const Val& v, const std::string& name) {
  if (name.find_first_of(",\"\r\n") != std::string::npos)
    v.fail("must not contain commas, quotes or line breaks (it names series.csv columns)");
}

// Names that become folder or file names in the output folder (run, stage, variant, pack file).
void check_path_safe(const Val& v, const std::string& name, std::string_view kind) {
  const bool control = std::any_of(name.begin(), name.end(),
                                   [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (name.find_first_of("/\\") != std::string::npos || control || name == "." || name == "..")
    v.fail("must be usable as a " + std::string(kind) +
           " name: no '/', '\\', control characters, \".\" or \"..\" (got " + quote(name) + ")");
}

// --- the [quick] overlay -------------------------------------------------------------------------

// Deep-merges [quick] onto the document. Values are moved, so they keep their place in the file and
// later messages about them point into [quick].
class QuickOverlay {
public:
  explicit QuickOverlay(const Reporter& rep) : rep_(rep) {}

  // Removes [quick] from `root`; merges it first when `apply`.
  void apply(toml::table& root, bool apply) const {
    toml::node* q = root.get("quick");
    if (!q)
      return;
    if (!q->is_table())
      rep_.fail(*q, "quick", "expected a table, got " + type_name(*q));
    toml::table overlay = std::move(*q->as_table());
    root.erase("quick");
    if (!apply)
      return;
    if (const toml::node* nested = overlay.get("quick"))
      rep_.fail(*nested, "quick.quick", "[quick] cannot contain another [quick]");
    merge_table(root, overlay, "quick");
  }

private:
  static bool is_table_array(const toml::node& n) {
    const auto* a = n.as_array();
    return a && !a->empty() &&
           std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_table(); });
  }

  // `path`: where the overlay's values are, for messages ("quick.stages[0]").
  void merge_table(toml::table& dst, toml::table& src, const std::string& path) const {
    for (auto&& [key, value] : src) {
      const std::string sub = path + "." + std::string(key.str());
      toml::node* d = dst.get(key.str());
      if (d && d->is_table() && value.is_table()) {
        merge_table(*d->as_table(), *value.as_table(), sub);
      } else if (is_table_array(value) && (!d || d->is_array())) {
        merge_by_name(d ? d->as_array() : nullptr, *value.as_array(), sub, std::string(key.str()));
      } else {
        dst.insert_or_assign(key, std::move(value));
      }
    }
  }

  // Each overlay entry changes the entry of `dst` with the same "name"; `what` names `dst`.
  void merge_by_name(toml::array* dst, toml::array& src, const std::string& path,
                     const std::string& what) const {
    for (std::size_t i = 0; i < src.size(); ++i) {
      const std::string epath = path + "[" + std::to_string(i) + "]";
      toml::table& entry = *src.get(i)->as_table();
      const toml::node* name = entry.get("name");
      if (!name)
        rep_.fail(&entry.source(), epath + ".name",
                  "required key missing (an array of tables under [quick] changes the entry of "
                  "the same name)");
      if (!name->is_string())
        rep_.fail(*name, epath + ".name", "expected a string, got " + type_name(*name));
      const std::string& wanted = name->as_string()->get();
      toml::table* target = nullptr;
      std::vector<std::string_view> names;
      for (std::size_t k = 0; dst && k < dst->size() && !target; ++k) {
        toml::table* t = dst->get(k)->as_table();
        const toml::node* n = t ? t->get("name") : nullptr;
        if (!n || !n->is_string())
          continue;
        if (n->as_string()->get() == wanted)
          target = t;
        else
          names.push_back(n->as_string()->get());
      }
      if (!target)
        rep_.fail(*name, epath + ".name",
                  "no " + what + " entry is named " + quote(wanted) + suggestion(wanted, names));
      merge_table(*target, entry, epath);
    }
  }

  const Reporter& rep_;
};

// --- the scene -----------------------------------------------------------------------------------

class SceneParser {
public:
  SceneParser(const toml::table& root, std::string source)
      : rep_(source), root_(root), source_(std::move(source)) {}

  Scene parse() {
    const Fields top(rep_, root_, "",
                     {"simulation", "output", "materials", "interactions", "walls", "particles",
                      "generate", "pack", "probes", "render", "stages", "variants", "quick"});
    scene_.source = source_;
    scene_.name = std::filesystem::path(source_).stem().string();
    simulation(top);
    output(top);
    materials(top);
    interactions(top);
    walls(top);
    particles(top);
    generate(top);
    pack(top);
    if (scene_.particles.empty()) {
      if (auto v = top.maybe("particles"))
        v->fail("scene has no particles");
      rep_.fail("particles", "scene has no particles");
    }
    if (const std::string why = memory_shortfall(static_cast<double>(scene_.particles.size()));
        !why.empty())
      rep_.fail("particles", why);
    probes(top);
    render(top);
    stages(top);
    variants(top);
    if (!top.has("output"))
      scene_.output.every = scene_.simulation.duration / 1000;
    geometry();
    return std::move(scene_);
  }

private:
  // A missing section reads as an empty table, so its first required key is what gets reported.
  const toml::table& section(const Fields& top, std::string_view key) {
    if (auto v = top.maybe(key))
      return table_of(*v);
    return empty_;
  }

  void simulation(const Fields& top) {
    const Fields f(rep_, section(top, "simulation"), "simulation",
                   {"name", "duration", "dt", "dt_fraction", "gravity", "skin_fraction",
                    "max_overlap_fraction", "domain_min", "domain_max"});
    Simulation& s = scene_.simulation;
    if (auto v = f.maybe("name")) {
      scene_.name = kName(*v);
      check_path_safe(*v, scene_.name, "folder"); // the app's default output folder is out/<name>/
    }
    // [[stages]] carry their own durations; without them the run is one stage of this length.
    const auto stages = top.maybe("stages");
    const bool has_stages =
        stages && !(stages->node.is_array() && stages->node.as_array()->empty());
    duration_given_ = f.has("duration");
    if (has_stages)
      f.opt("duration", s.duration, Number{kPositive});
    else
      s.duration = f.req("duration", Number{kPositive});
    if (auto v = f.maybe("dt")) {
      if (v->node.is_string()) {
        if (const std::string word = String{}(*v); word != "auto")
          v->fail("expected \"auto\" or a number of seconds (got " + quote(word) + ")");
      } else {
        if (!v->node.is_number())
          v->fail("expected \"auto\" or a number of seconds, got " + type_name(v->node));
        s.dt = Number{kPositive}(*v);
      }
    }
    f.opt("dt_fraction", s.dt_rayleigh_fraction, Number{kFraction});
    f.opt("gravity", s.gravity, Vec3{});
    f.opt("skin_fraction", s.skin_fraction, Number{kSkin});
    f.opt("max_overlap_fraction", s.max_overlap_fraction, Number{kFraction});
    // The watchdog's domain: both corners or neither (then it is automatic).
    const auto lo = f.maybe("domain_min"), hi = f.maybe("domain_max");
    if (lo && !hi)
      f.need("domain_max");
    if (hi && !lo)
      f.need("domain_min");
    if (lo && hi) {
      s.domain_min = Vec3{}(*lo);
      s.domain_max = Vec3{}(*hi);
      for (int k = 0; k < 3; ++k)
        if (!((*s.domain_max)[k] > (*s.domain_min)[k]))
          hi->fail("must be > simulation.domain_min in every component (component " +
                   std::to_string(k) + ": " + fmt((*s.domain_max)[k]) +
                   " <= " + fmt((*s.domain_min)[k]) + ")");
      domain_node_ = &hi->node;
    }
  }

  // Without [output], every = duration / 1000, set once stages() has fixed the duration.
  void output(const Fields& top) {
    if (!top.has("output"))
      return;
    const Fields f(rep_, section(top, "output"), "output",
                   {"every", "checkpoint_every", "checkpoint_wall_seconds"});
    scene_.output.every = f.req("every", Number{kPositive});
    f.opt("checkpoint_every", scene_.output.checkpoint_every, Number{kNonNegative});
    f.opt("checkpoint_wall_seconds", scene_.output.checkpoint_wall_seconds, Number{kNonNegative});
  }

  void materials(const Fields& top) {
    const auto entries = table_array(top, "materials");
    if (entries.empty()) {
      if (auto v = top.maybe("materials"))
        v->fail("at least one [[materials]] entry is required");
      rep_.fail("materials", "at least one [[materials]] entry is required");
    }
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path,
                     {"name", "density", "youngs_modulus", "poisson_ratio", "restitution",
                      "friction_angle_deg", "rolling_angle_deg", "rolling_model",
                      "rolling_damping_ratio"});
      Material m;
      const Val name = f.need("name");
      m.name = kName(name);
      material_names_.add(name, m.name, scene_.materials.size(), path);
      m.density = f.req("density", Number{kPositive});
      m.youngs_modulus = f.req("youngs_modulus", Number{kPositive});
      m.poisson_ratio = f.req("poisson_ratio", Number{kPoisson});
      m.restitution = f.req("restitution", Number{kFraction});
      m.friction_angle_deg = f.req("friction_angle_deg", Number{kAngle});
      f.opt("rolling_angle_deg", m.rolling_angle_deg, Number{kAngle});
      f.opt("rolling_model", m.rolling_model, RollingModelReader{});
      f.opt("rolling_damping_ratio", m.rolling_damping_ratio, Number{kNonNegative});
      scene_.materials.push_back(std::move(m));
    }
  }

  void interactions(const Fields& top) {
    std::map<std::pair<std::size_t, std::size_t>, std::string> seen; // pair -> first entry's path
    for (const auto& [table, path] : table_array(top, "interactions")) {
      const Fields f(
          rep_, *table, path,
          {"materials", "friction_angle_deg", "rolling_angle_deg", "restitution", "rolling_model"});
      Interaction in;
      const Val mats = f.need("materials");
      const toml::array& a = array_of(mats, 2, "material names");
      std::size_t idx[2];
      for (std::size_t k = 0; k < 2; ++k) {
        const Val e = mats.at(k, *a.get(k));
        in.materials[k] = kName(e);
        idx[k] = material_names_.resolve(e, in.materials[k]);
      }
      const auto key = std::minmax(idx[0], idx[1]);
      const auto [it, inserted] = seen.emplace(key, path);
      if (!inserted)
        mats.fail("pair (" + quote(in.materials[0]) + ", " + quote(in.materials[1]) +
                  ") is already given in " + it->second);
      f.opt("friction_angle_deg", in.friction_angle_deg, Number{kAngle});
      f.opt("rolling_angle_deg", in.rolling_angle_deg, Number{kAngle});
      f.opt("restitution", in.restitution, Number{kFraction});
      f.opt("rolling_model", in.rolling_model, RollingModelReader{});
      scene_.interactions.push_back(std::move(in));
    }
  }

  void walls(const Fields& top) {
    NameIndex& names = wall_names_;
    for (const auto& [table, path] : table_array(top, "walls")) {
      const Fields f(rep_, *table, path,
                     {"name", "type", "point", "normal", "material", "velocity"});
      Wall w;
      const Val name = f.need("name");
      w.name = kName(name);
      check_column_prefix(name, w.name);
      names.add(name, w.name, scene_.walls.size(), path);
      w.type = f.req("type", Choice{{"plane"}});
      w.point = f.req("point", Vec3{});
      w.normal = normalised(f.req("normal", Vec3{kAny, true}));
      const Val mat = f.need("material");
      w.material = kName(mat);
      material_names_.resolve(mat, w.material);
      f.opt("velocity", w.velocity, Vec3{});
      scene_.walls.push_back(std::move(w));
    }
  }

  void particles(const Fields& top) {
    const auto entries = table_array(top, "particles");
    scene_.particles.reserve(entries.size());
    position_nodes_.reserve(entries.size());
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path,
                     {"name", "radius", "position", "velocity", "angular_velocity", "material"});
      Particle p;
      if (auto name = f.maybe("name")) {
        p.name = kName(*name);
        particle_names_.add(*name, p.name, scene_.particles.size(), path);
      }
      p.radius = f.req("radius", Number{kPositive});
      const Val pos = f.need("position");
      p.position = Vec3{}(pos);
      position_nodes_.push_back(&pos.node);
      f.opt("velocity", p.velocity, Vec3{});
      f.opt("angular_velocity", p.angular_velocity, Vec3{});
      const Val mat = f.need("material");
      p.material = kName(mat);
      material_names_.resolve(mat, p.material);
      scene_.particles.push_back(std::move(p));
    }
  }

  void generate(const Fields& top) {
    if (!top.has("generate"))
      return;
    const toml::table& table = section(top, "generate");
    const Fields f(rep_, table, "generate",
                   {"material", "count", "seed", "diameter", "region_min", "region_max"});
    Generate& g = scene_.generate;
    g.enabled = true;
    const Val mat = f.need("material");
    g.material = kName(mat);
    material_names_.resolve(mat, g.material);
    const Val count = f.need("count");
    g.count = Integer{1, std::numeric_limits<int>::max()}(count);
    if (const std::string why = memory_shortfall(g.count); !why.empty())
      count.fail(why);
    if (auto v = f.maybe("seed"))
      g.seed = static_cast<unsigned long long>(Integer64{0}(*v));
    const Val d = f.need("diameter");
    const toml::array& a = array_of(d, 2, "numbers");
    g.diameter_min = Number{kPositive}(d.at(0, *a.get(0)));
    g.diameter_max = Number{kPositive}(d.at(1, *a.get(1)));
    if (!(g.diameter_min <= g.diameter_max))
      d.fail("min must be <= max (got [" + fmt(g.diameter_min) + ", " + fmt(g.diameter_max) + "])");
    g.region_min = f.req("region_min", Vec3{});
    const Val rmax = f.need("region_max");
    g.region_max = Vec3{}(rmax);
    for (int k = 0; k < 3; ++k)
      if (!(g.region_max[k] > g.region_min[k]))
        rmax.fail("must be > region_min in every component (component " + std::to_string(k) + ": " +
                  fmt(g.region_max[k]) + " <= " + fmt(g.region_min[k]) + ")");
    // generate_particles counts the cells in integers: keep that count representable.
    double cells = 1;
    for (int k = 0; k < 3; ++k)
      cells *= std::floor((g.region_max[k] - g.region_min[k]) / (1.02 * g.diameter_max));
    if (!(cells <= 0x1p62))
      rep_.fail(&table.source(), "generate",
                "the region holds more than 2^62 cells of edge 1.02 * diameter_max; make it "
                "smaller (it is filled from region_min, x fastest, then y, then z)");
    std::vector<Particle> cloud;
    try {
      cloud = generate_particles(g);
    } catch (const SceneError& e) {
      std::string_view what = e.what();
      if (what.rfind("generate: ", 0) == 0)
        what.remove_prefix(10);
      rep_.fail(&table.source(), "generate", what);
    } catch (const std::bad_alloc&) {
      rep_.fail(&table.source(), "generate",
                "not enough memory for count = " + std::to_string(g.count) + " particles");
    }
    generate_source_ = &table.source();
    n_generated_ = cloud.size();
    scene_.particles.insert(scene_.particles.end(), std::make_move_iterator(cloud.begin()),
                            std::make_move_iterator(cloud.end()));
  }

  void pack(const Fields& top) {
    if (!top.has("pack"))
      return;
    const Fields f(rep_, section(top, "pack"), "pack", {"file"});
    const Val file = f.need("file");
    const std::string given = kName(file);
    scene_.pack_file = (std::filesystem::path(source_).parent_path() / given).string();
    Pack pk;
    try {
      pk = read_pack(scene_.pack_file);
    } catch (const SceneError& e) {
      file.fail(e.what()); // already "<pack file>:<line>: <what>"
    }
    pack_node_ = &file.node;
    pack_first_ = scene_.particles.size();
    const std::string in_file = " (pack file " + scene_.pack_file + ")";
    for (std::size_t k = 0; k < pk.particles.size(); ++k) {
      const Particle& p = pk.particles[k];
      const std::string who = "pack particle " + std::to_string(k);
      if (material_names_.owner(p.material) == nullptr)
        file.fail(who + " has material " + quote(p.material) + ", which the scene does not define" +
                  suggestion(p.material, material_names_.names()) + in_file);
      bool finite = std::isfinite(p.radius);
      for (int d = 0; d < 3; ++d)
        finite = finite && std::isfinite(p.position[d]) && std::isfinite(p.velocity[d]) &&
                 std::isfinite(p.angular_velocity[d]);
      if (!finite)
        file.fail(who + " has a value that is not a finite number" + in_file);
      if (!p.name.empty()) {
        if (const std::string* other = particle_names_.owner(p.name))
          file.fail(who + " is named " + quote(p.name) + ", like " + *other +
                    "; particle names must be unique" + in_file);
        particle_names_.add(file, p.name, pack_first_ + k, who);
      }
    }
    scene_.particles.insert(scene_.particles.end(), std::make_move_iterator(pk.particles.begin()),
                            std::make_move_iterator(pk.particles.end()));
  }

  // [[stages.materials]] / [[variants.materials]]: partial material settings.
  std::vector<MaterialOverride> overrides(const Fields& parent) {
    std::vector<MaterialOverride> out;
    NameIndex seen("material");
    for (const auto& [table, path] : table_array(parent, "materials")) {
      const Fields f(
          rep_, *table, path,
          {"name", "friction_angle_deg", "rolling_angle_deg", "restitution", "rolling_model"});
      MaterialOverride o;
      const Val name = f.need("name");
      o.name = kName(name);
      material_names_.resolve(name, o.name);
      seen.add(name, o.name, out.size(), path);
      f.opt("friction_angle_deg", o.friction_angle_deg, Number{kAngle});
      f.opt("rolling_angle_deg", o.rolling_angle_deg, Number{kAngle});
      f.opt("restitution", o.restitution, Number{kFraction});
      f.opt("rolling_model", o.rolling_model, RollingModelReader{});
      if (!o.friction_angle_deg && !o.rolling_angle_deg && !o.restitution && !o.rolling_model)
        rep_.fail(&table->source(), path,
                  "changes nothing: give at least one of friction_angle_deg, rolling_angle_deg, "
                  "restitution, rolling_model");
      out.push_back(std::move(o));
    }
    return out;
  }

  void stages(const Fields& top) {
    NameIndex names("stage");
    std::map<std::string, std::string> packs; // save_pack -> the stage's path
    for (const auto& [table, path] : table_array(top, "stages")) {
      const Fields f(rep_, *table, path,
                     {"name", "until", "duration", "settle_ratio", "frictionless", "modulus_scale",
                      "damping_rate", "skin_fraction", "remove_above", "save_pack",
                      "reset_reference", "move_wall", "wall_velocity", "ramp_time", "distance",
                      "materials"});
      Stage st;
      const Val name = f.need("name");
      st.name = kName(name);
      check_path_safe(name, st.name, "folder");
      names.add(name, st.name, scene_.stages.size(), path);
      const auto until = f.maybe("until");
      if (until) {
        const std::string u = Choice{{"time", "settled", "wall_displacement"}}(*until);
        st.until = u == "settled"             ? Stage::Until::Settled
                   : u == "wall_displacement" ? Stage::Until::WallDisplacement
                                              : Stage::Until::Time;
      }
      st.duration = f.req("duration", Number{kPositive});
      if (auto v = f.maybe("settle_ratio")) {
        if (st.until != Stage::Until::Settled)
          v->fail("only allowed with until = \"settled\"");
        st.settle_ratio = Number{kPositive}(*v);
      }
      f.opt("frictionless", st.frictionless, Bool{});
      f.opt("modulus_scale", st.modulus_scale, Number{kFraction});
      f.opt("damping_rate", st.damping_rate, Number{kNonNegative});
      if (auto v = f.maybe("skin_fraction")) st.skin_fraction = Number{kSkin}(*v);
      f.opt("remove_above", st.remove_above, Number{});
      if (auto v = f.maybe("save_pack")) {
        st.save_pack = kName(*v);
        check_path_safe(*v, st.save_pack, "file");
        const auto [it, inserted] = packs.emplace(st.save_pack, path);
        if (!inserted)
          v->fail("file " + quote(st.save_pack) + " is already saved by " + it->second);
      }
      f.opt("reset_reference", st.reset_reference, Bool{});
      if (auto v = f.maybe("move_wall")) {
        st.move_wall = kName(*v);
        wall_names_.resolve(*v, st.move_wall);
        st.wall_velocity = f.req("wall_velocity", Vec3{kAny, true});
        f.opt("ramp_time", st.ramp_time, Number{kNonNegative});
      } else {
        for (const char* key : {"wall_velocity", "ramp_time"})
          if (auto w = f.maybe(key))
            w->fail("only allowed with move_wall");
      }
      if (st.until == Stage::Until::WallDisplacement) {
        if (st.move_wall.empty())
          until->fail("until = \"wall_displacement\" needs move_wall (the wall whose travel ends "
                      "the stage)");
        st.distance = f.req("distance", Number{kPositive});
      } else if (auto v = f.maybe("distance")) {
        v->fail("only allowed with until = \"wall_displacement\"");
      }
      st.materials = overrides(f);
      scene_.stages.push_back(std::move(st));
    }
    if (!duration_given_ && !scene_.stages.empty()) {
      double total = 0;
      for (const Stage& st : scene_.stages)
        total += st.duration;
      scene_.simulation.duration = total;
    }
  }

  void variants(const Fields& top) {
    const auto entries = table_array(top, "variants");
    if (entries.empty())
      return;
    const toml::source_region* first = &entries.front().first->source();
    int last = -1; // the last stage that saves a pack: variants branch after it
    for (std::size_t i = 0; i < scene_.stages.size(); ++i)
      if (!scene_.stages[i].save_pack.empty())
        last = static_cast<int>(i);
    if (last < 0)
      rep_.fail(first, "variants",
                "variants start from a pack saved by a stage, but no [[stages]] entry has "
                "save_pack");
    if (static_cast<std::size_t>(last) + 1 == scene_.stages.size())
      rep_.fail(first, "variants",
                "each variant runs the stages after " +
                    label("stages", static_cast<std::size_t>(last), scene_.stages[last].name) +
                    " (the last with save_pack), but there are none");
    NameIndex names("variant");
    for (const auto& [table, path] : entries) {
      const Fields f(rep_, *table, path, {"name", "materials"});
      Variant v;
      const Val name = f.need("name");
      v.name = kName(name);
      check_path_safe(name, v.name, "folder"); // results go to <out>/<variant name>/
      names.add(name, v.name, scene_.variants.size(), path);
      for (std::size_t i = 0; i < scene_.stages.size(); ++i)
        if (scene_.stages[i].save_pack == v.name)
          name.fail("name " + quote(v.name) + " is also the save_pack file of " +
                    label("stages", i, scene_.stages[i].name) +
                    " (both live in the output folder)");
      v.materials = overrides(f);
      scene_.variants.push_back(std::move(v));
    }
  }

  void probes(const Fields& top) {
    const Choice field_name{{"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"}};
    NameIndex names("probe");
    for (const auto& [table, path] : table_array(top, "probes")) {
      const Fields f(rep_, *table, path, {"name", "particle", "fields"});
      Probe pr;
      const Val name = f.need("name");
      pr.name = kName(name);
      check_column_prefix(name, pr.name);
      names.add(name, pr.name, scene_.probes.size(), path);
      // Wall loads are written as "<wall>.fx" etc., so a probe of the same name could clash.
      for (const Wall& w : scene_.walls)
        if (w.name == pr.name)
          name.fail("name " + quote(pr.name) + " is also a wall's; series.csv columns would clash");
      const Val particle = f.need("particle");
      pr.particle = kName(particle);
      particle_names_.resolve(particle, pr.particle);
      const Val fields = f.need("fields");
      const auto* a = fields.node.as_array();
      if (!a)
        fields.fail("expected an array of field names, got " + type_name(fields.node));
      if (a->empty())
        fields.fail("must list at least one field");
      for (std::size_t k = 0; k < a->size(); ++k) {
        const Val e = fields.at(k, *a->get(k));
        std::string field = field_name(e);
        if (std::find(pr.fields.begin(), pr.fields.end(), field) != pr.fields.end())
          e.fail("duplicate field " + quote(field));
        pr.fields.push_back(std::move(field));
      }
      scene_.probes.push_back(std::move(pr));
    }
  }

  void render(const Fields& top) {
    if (!top.has("render"))
      return;
    const Fields f(rep_, section(top, "render"), "render",
                   {"every", "field", "colormap", "range", "width", "height", "layers",
                    "projection", "view_direction", "up", "target", "fov_deg", "margin",
                    "background", "draw_walls"});
    RenderSection& r = scene_.render;
    r.enabled = true;
    r.every = f.req("every", Number{kPositive});
    f.opt("field", r.field,
          Choice{{"ux", "uy", "uz", "u", "speed", "omega", "material", "layers"}});
    f.opt("colormap", r.colormap, Choice{{"gray", "viridis"}});
    if (auto v = f.maybe("range")) {
      if (v->node.is_string()) {
        if (const std::string word = String{}(*v); word != "auto")
          v->fail("expected \"auto\" or [lo, hi] (got " + quote(word) + ")");
      } else {
        if (!v->node.is_array())
          v->fail("expected \"auto\" or [lo, hi], got " + type_name(v->node));
        const toml::array& a = array_of(*v, 2, "numbers");
        const std::array<double, 2> lh{Number{}(v->at(0, *a.get(0))),
                                       Number{}(v->at(1, *a.get(1)))};
        if (!(lh[0] < lh[1]))
          v->fail("lo must be < hi (got [" + fmt(lh[0]) + ", " + fmt(lh[1]) + "])");
        r.range = lh;
      }
    }
    f.opt("width", r.width, Integer{16, 8192});
    if (auto v = f.maybe("height")) {
      r.height = Integer{0, 8192}(*v);
      if (r.height != 0 && r.height < 16)
        v->fail("must be 0 (auto) or in 16..8192 (got " + std::to_string(r.height) + ")");
    }
    f.opt("layers", r.layers, Integer{1, std::numeric_limits<int>::max()});
    f.opt("projection", r.projection, Choice{{"orthographic", "perspective"}});
    f.opt("view_direction", r.view_direction, Vec3{kAny, true});
    f.opt("up", r.up, Vec3{kAny, true});
    if (parallel(r.view_direction, r.up)) {
      if (auto v = f.maybe("up"))
        v->fail("must not be parallel to render.view_direction");
      f.need("view_direction").fail("must not be parallel to render.up");
    }
    f.opt("target", r.target, Vec3{});
    f.opt("fov_deg", r.fov_deg, Number{kFov});
    f.opt("margin", r.margin, Number{kNonNegative});
    f.opt("background", r.background, Vec3{kUnit});
    f.opt("draw_walls", r.draw_walls, Bool{});
  }

  std::string label(std::string_view kind, std::size_t i, const std::string& name) const {
    std::string s = std::string(kind) + "[" + std::to_string(i) + "]";
    return name.empty() ? s + " (unnamed)" : s + " " + quote(name);
  }

  // Where particle i came from, for geometry messages: [[particles]], [generate] or [pack].
  struct Origin {
    const toml::source_region* where;
    std::string path;  // key path of the message
    std::string label; // how the message names the particle
    std::string note;  // appended to the message
  };
  Origin origin(std::size_t i) const {
    const std::size_t n_file = position_nodes_.size();
    if (i < n_file)
      return {&position_nodes_[i]->source(), "particles[" + std::to_string(i) + "].position",
              label("particles", i, scene_.particles[i].name), ""};
    if (i < n_file + n_generated_)
      return {generate_source_, "generate", "generated particle " + std::to_string(i - n_file),
              " (region_min and region_max must keep the cloud clear of walls and other "
              "particles)"};
    const Particle& p = scene_.particles[i];
    return {&pack_node_->source(), "pack.file",
            "pack particle " + std::to_string(i - pack_first_) +
                (p.name.empty() ? "" : " " + quote(p.name)),
            " (pack file " + scene_.pack_file + ")"};
  }

  void geometry() {
    const auto& ps = scene_.particles;
    if (const auto& lo = scene_.simulation.domain_min) {
      const auto& hi = *scene_.simulation.domain_max;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const auto& x = ps[i].position;
        bool inside = true;
        for (int k = 0; k < 3; ++k)
          inside = inside && x[k] >= (*lo)[k] && x[k] <= hi[k];
        if (inside)
          continue;
        const Origin o = origin(i);
        rep_.fail(o.where, o.path,
                  o.label + ": centre (" + fmt_short(x[0]) + ", " + fmt_short(x[1]) + ", " +
                      fmt_short(x[2]) +
                      ") m lies outside the domain simulation.domain_min .. domain_max (line " +
                      std::to_string(domain_node_->source().begin.line) + ")" + o.note);
      }
    }
    if (const auto w = detail::find_wall_overlap(scene_)) {
      const Particle& p = ps[w->particle];
      const Origin o = origin(w->particle);
      rep_.fail(o.where, o.path,
                o.label + " overlaps wall " + label("walls", w->wall, scene_.walls[w->wall].name) +
                    ": centre is " + fmt_short(w->distance) +
                    " m from the plane, less than 0.99 * radius " + fmt_short(p.radius) + " m" +
                    o.note);
    }
    if (const auto o = detail::find_pair_overlap(ps)) {
      const Particle &a = ps[o->first], &b = ps[o->second];
      const Origin later = origin(o->second);
      rep_.fail(later.where, later.path,
                later.label + " overlaps " + origin(o->first).label + " by " +
                    fmt_short(o->overlap) + " m, more than 1% of the smaller radius " +
                    fmt_short(std::min(a.radius, b.radius)) + " m" + later.note);
    }
  }

  Reporter rep_;
  const toml::table& root_;
  std::string source_;
  Scene scene_;
  toml::table empty_;
  NameIndex material_names_{"material"};
  NameIndex particle_names_{"particle"};
  NameIndex wall_names_{"wall"};
  bool duration_given_ = false;
  std::vector<const toml::node*> position_nodes_; // [[particles]] positions, for geometry messages
  const toml::source_region* generate_source_ = nullptr; // [generate] table
  std::size_t n_generated_ = 0;
  const toml::node* pack_node_ = nullptr; // [pack] file value
  const toml::node* domain_node_ = nullptr; // simulation.domain_max
  std::size_t pack_first_ = 0;            // index of the first pack particle
};

} // namespace

Scene parse_scene_string(const std::string& text, const std::string& source_name, bool quick) {
  const Reporter rep(source_name);
  toml::table root;
  check_toml_characters(text, source_name); // before toml++: see toml_characters.hpp
  try {
    root = toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    rep.fail(&e.source(), "", "TOML syntax error: " + std::string(e.description()));
  }
  QuickOverlay(rep).apply(root, quick);
  return SceneParser(root, source_name).parse();
}

Scene parse_scene_file(const std::string& path, bool quick) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(path + ": cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw SceneError(path + ": cannot read scene file");
  return parse_scene_string(text.str(), path, quick);
}

int Scene::material_index(const std::string& material_name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == material_name)
      return static_cast<int>(i);
  return -1;
}

} // namespace rolldem::scene
