//! The toolkit the section readers are written with: a Reporter that turns a problem into the
//! SceneError "<source>:<line>:<col>: <key path>: <why>", typed readers of TOML values (numbers in
//! an Interval, integers, strings, choices, vectors), tables that reject unknown keys with an
//! edit-distance suggestion, name indexes for duplicates and dangling references, and the checks
//! of names that end up in output paths or CSV headers. Internal to scene/.
#pragma once
#include "scene/scene.hpp"
#include "scene/source_locations.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace rolldem::scene::reader {

// --- message text
// ---------------------------------------------------------------------------------

//! Shortest text that reads back as `v` (std::to_chars).
std::string fmt(double v);
//! Computed lengths in messages: 4 significant digits, not 17.
std::string fmt_short(double v);
//! Names come from the file and may hold anything: quoted, escaped, on one line.
std::string quote(std::string_view s);
//! "string", "integer", ... as messages name a node's type.
std::string type_name(const toml::node& n);
//! "stages[2] \"trim\"" or "walls[0] (unnamed)": how messages name an entry of an array.
std::string label(std::string_view kind, std::size_t i, const std::string& name);
//! Case-insensitive Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b);

//! " (did you mean "x"?)" for the closest candidate within a typo's reach, else "". On a tie the
//! first candidate in `candidates`' order wins.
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

// --- where, and the Reporter ------------------------------------------------------------------

Location where(const toml::source_region& region);
inline Location where(const toml::node& n) {
  return where(n.source());
}

//! Throws SceneError("<source>[:<line>:<col>]: [<path>: ]<what>"); no position for line 0.
class Reporter {
public:
  explicit Reporter(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(Location at, std::string_view path, std::string_view what) const;
  [[noreturn]] void fail(const toml::source_region* at, std::string_view path,
                         std::string_view what) const {
    fail(at ? where(*at) : Location{}, path, what);
  }
  [[noreturn]] void fail(const toml::node& n, std::string_view path, std::string_view what) const {
    fail(where(n), path, what);
  }
  [[noreturn]] void fail(std::string_view path, std::string_view what) const {
    fail(Location{}, path, what);
  }

private:
  std::string source_;
};

// --- intervals --------------------------------------------------------------------------------

inline constexpr double kInf = std::numeric_limits<double>::infinity();

//! Open or closed interval of accepted numbers, with its own wording for messages.
struct Interval {
  double lo, hi;
  bool lo_closed, hi_closed;

  bool contains(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
  std::string describe() const; //!< "> 0", "in (0, 1]"
};

inline constexpr Interval kAny{-kInf, kInf, false, false};
inline constexpr Interval kPositive{0, kInf, false, false};
inline constexpr Interval kNonNegative{0, kInf, true, false};
inline constexpr Interval kFraction{0, 1, false, true}; // (0, 1]
inline constexpr Interval kAngle{0, 90, true, false};   // [0, 90) degrees
inline constexpr Interval kPoisson{-1, 0.5, false, false};
inline constexpr Interval kSkin{0, 2, false, true};
inline constexpr Interval kFov{0, 180, false, false};
inline constexpr Interval kUnit{0, 1, true, true};

// --- values -----------------------------------------------------------------------------------

//! One value in the file together with its key path, so that readers can complain precisely.
struct Val {
  const Reporter& rep;
  const toml::node& node;
  std::string path;

  [[noreturn]] void fail(std::string_view what) const { rep.fail(node, path, what); }
  Val at(std::size_t i, const toml::node& child) const {
    return Val{rep, child, path + "[" + std::to_string(i) + "]"};
  }
};

// Readers: Val -> C++ value, or a SceneError.

//! A finite integer or float within `range`.
struct Number {
  Interval range = kAny;
  double operator()(const Val& v) const;
};

//! An integer in lo..hi (hi = INT_MAX is the storage limit).
struct Integer {
  std::int64_t lo, hi;
  int operator()(const Val& v) const;
};

//! Integers that need the full TOML range (seeds).
struct Integer64 {
  std::int64_t lo;
  std::int64_t operator()(const Val& v) const;
};

struct String {
  bool non_empty = false;
  std::string operator()(const Val& v) const;
};
inline const String kName{true};

struct Bool {
  bool operator()(const Val& v) const;
};

//! A string from a fixed set of spellings.
struct Choice {
  std::vector<std::string_view> options;
  std::string operator()(const Val& v) const;
};

//! A name from a table of Named<E> (render/render_settings.hpp) -> its enum, as Choice words it.
template <class E>
struct NamedChoice {
  template <std::size_t N>
  explicit NamedChoice(const std::array<render::Named<E>, N>& table) {
    for (const auto& n : table)
      entries.push_back(n);
  }
  std::vector<render::Named<E>> entries;
  E operator()(const Val& v) const {
    std::vector<std::string_view> names;
    for (const auto& n : entries)
      names.push_back(n.name);
    const std::string s = Choice{names}(v);
    for (const auto& n : entries)
      if (n.name == s)
        return n.value;
    return entries.front().value; // not reached: Choice accepted s
  }
};

struct RollingModelReader {
  RollingModel operator()(const Val& v) const;
};

//! The array at `v`, which must hold exactly `length` elements ("numbers", "material names").
const toml::array& array_of(const Val& v, std::size_t length, std::string_view what);

//! [x, y, z], each a Number in `range`; non_zero rejects [0, 0, 0].
struct Vec3 {
  Interval range = kAny;
  bool non_zero = false;
  Vec3d operator()(const Val& v) const;
};

//! Unit vector along v, computed without overflow or underflow for any finite non-zero v.
Vec3d normalized(const Vec3d& v);
//! Whether two non-zero vectors are parallel (or anti-parallel) to 1e-6.
bool parallel(const Vec3d& u, const Vec3d& v);

// --- tables -----------------------------------------------------------------------------------

//! A TOML table with a fixed set of allowed keys; unknown keys are rejected on construction
//! (the one first in the file, with a suggestion).
class Fields {
public:
  Fields(const Reporter& rep, const toml::table& table, std::string path,
         std::initializer_list<std::string_view> known);

  //! The key path of `key` in this table ("materials[0].density").
  std::string sub(std::string_view key) const;

  bool has(std::string_view key) const { return table_.get(key) != nullptr; }
  //! The value, or "required key missing" at the table's header.
  Val need(std::string_view key) const;
  std::optional<Val> maybe(std::string_view key) const;

  template <class Reader>
  auto req(std::string_view key, const Reader& read) const {
    return read(need(key));
  }
  //! Assigns only when the key is present, so `out` keeps its documented default otherwise.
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

const toml::table& table_of(const Val& v);

//! Entries of an array of tables ([[key]] or key = [{...}, ...]) with their key paths
//! ("stages[2]"); empty when the key is absent.
std::vector<std::pair<const toml::table*, std::string>> table_array(const Fields& parent,
                                                                    std::string_view key);

// --- names ------------------------------------------------------------------------------------

//! Remembers where each name was defined so duplicates and dangling references can be reported.
//! Suggestions list the names in the index's own (deterministic) order.
class NameIndex {
public:
  explicit NameIndex(std::string kind) : kind_(std::move(kind)) {}

  //! Fails at `name_val` if `name` is already defined.
  void add(const Val& name_val, const std::string& name, std::size_t index,
           const std::string& owner_path);
  //! Adds `name` unless it is already defined; false then.
  bool insert(const std::string& name, std::size_t index, const std::string& owner_path);
  //! The index `name` was defined with, or "unknown <kind> ..." at `ref`.
  std::size_t resolve(const Val& ref, const std::string& name) const;
  //! "unknown <kind> "<name>"" with a suggestion.
  std::string unknown(const std::string& name) const;
  //! Where `name` was defined, or nullptr.
  const std::string* owner(const std::string& name) const;
  std::vector<std::string_view> names() const;

private:
  struct Def {
    std::size_t index;
    std::string path;
  };
  std::string kind_;
  std::unordered_map<std::string, Def> index_;
};

//! Wall and probe names prefix series.csv column names: keep the CSV header parseable.
void check_column_prefix(const Val& v, const std::string& name);

//! Names that become folder or file names in the output folder (run, stage, variant, pack file):
//! no '/', '\\', control characters, "." or "..". `kind` is "folder" or "file".
void check_path_safe(const Val& v, const std::string& name, std::string_view kind);

} // namespace rolldem::scene::reader
