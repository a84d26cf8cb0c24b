//! The scene-file reading toolkit (toml_reader.hpp).
#include "scene/toml_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace rolldem::scene::reader {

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

std::string label(std::string_view kind, std::size_t i, const std::string& name) {
  std::string s = std::string(kind) + "[" + std::to_string(i) + "]";
  return name.empty() ? s + " (unnamed)" : s + " " + quote(name);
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

Location where(const toml::source_region& region) {
  return {region.begin.line, region.begin.column};
}

void Reporter::fail(Location at, std::string_view path, std::string_view what) const {
  std::string msg = source_;
  if (at.line > 0)
    msg += ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
  msg += ": ";
  if (!path.empty()) {
    msg += path;
    msg += ": ";
  }
  msg += what;
  throw SceneError(msg);
}

std::string Interval::describe() const {
  if (hi == kInf)
    return (lo_closed ? ">= " : "> ") + fmt(lo);
  return std::string("in ") + (lo_closed ? "[" : "(") + fmt(lo) + ", " + fmt(hi) +
         (hi_closed ? "]" : ")");
}

double Number::operator()(const Val& v) const {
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

int Integer::operator()(const Val& v) const {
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

std::int64_t Integer64::operator()(const Val& v) const {
  const auto* i = v.node.as_integer();
  if (!i)
    v.fail("expected an integer, got " + type_name(v.node));
  if (i->get() < lo)
    v.fail("must be >= " + std::to_string(lo) + " (got " + std::to_string(i->get()) + ")");
  return i->get();
}

std::string String::operator()(const Val& v) const {
  const auto* s = v.node.as_string();
  if (!s)
    v.fail("expected a string, got " + type_name(v.node));
  if (non_empty && s->get().empty())
    v.fail("must not be empty");
  return s->get();
}

bool Bool::operator()(const Val& v) const {
  const auto* b = v.node.as_boolean();
  if (!b)
    v.fail("expected true or false, got " + type_name(v.node));
  return b->get();
}

std::string Choice::operator()(const Val& v) const {
  const std::string s = String{}(v);
  if (std::find(options.begin(), options.end(), s) != options.end())
    return s;
  std::string list;
  for (std::string_view o : options)
    list += (list.empty() ? "" : ", ") + quote(o);
  const char* intro = options.size() == 1 ? "must be " : "must be one of ";
  v.fail(intro + list + " (got " + quote(s) + ")" + suggestion(s, options));
}

RollingModel RollingModelReader::operator()(const Val& v) const {
  const std::string s = Choice{{"none", "cdt", "epsd"}}(v);
  return s == "cdt" ? RollingModel::Cdt : s == "epsd" ? RollingModel::Epsd : RollingModel::None;
}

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

Vec3d Vec3::operator()(const Val& v) const {
  const toml::array& a = array_of(v, 3, "numbers");
  Vec3d out{};
  for (std::size_t k = 0; k < 3; ++k)
    out[k] = Number{range}(v.at(k, *a.get(k)));
  if (non_zero && out[0] == 0 && out[1] == 0 && out[2] == 0)
    v.fail("must be a non-zero vector");
  return out;
}

Vec3d normalized(const Vec3d& v) {
  const double m = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  const Vec3d s{v[0] / m, v[1] / m, v[2] / m};
  const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  return {s[0] / len, s[1] / len, s[2] / len};
}

bool parallel(const Vec3d& u, const Vec3d& v) {
  const Vec3d a = normalized(u), b = normalized(v);
  const Vec3d c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) < 1e-6;
}

Fields::Fields(const Reporter& rep, const toml::table& table, std::string path,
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
    rep.fail(&first->source(), sub(first->str()), "unknown key" + suggestion(first->str(), known));
}

std::string Fields::sub(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

Val Fields::need(std::string_view key) const {
  const toml::node* n = table_.get(key);
  // Points at the table's header (or inline table) when it has one: "particles[8123]" alone
  // is hard to find in a big file.
  if (!n)
    rep_.fail(&table_.source(), sub(key), "required key missing");
  return Val{rep_, *n, sub(key)};
}

std::optional<Val> Fields::maybe(std::string_view key) const {
  if (const toml::node* n = table_.get(key))
    return Val{rep_, *n, sub(key)};
  return std::nullopt;
}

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

void NameIndex::add(const Val& name_val, const std::string& name, std::size_t index,
                    const std::string& owner_path) {
  const auto [it, inserted] = index_.emplace(name, Def{index, owner_path});
  if (!inserted)
    name_val.fail("duplicate name " + quote(name) + " (already used by " + it->second.path + ")");
}

bool NameIndex::insert(const std::string& name, std::size_t index, const std::string& owner_path) {
  return index_.emplace(name, Def{index, owner_path}).second;
}

std::size_t NameIndex::resolve(const Val& ref, const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end())
    ref.fail(unknown(name));
  return it->second.index;
}

std::string NameIndex::unknown(const std::string& name) const {
  return "unknown " + kind_ + " " + quote(name) + suggestion(name, names());
}

const std::string* NameIndex::owner(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &it->second.path;
}

std::vector<std::string_view> NameIndex::names() const {
  std::vector<std::string_view> out;
  out.reserve(index_.size());
  for (const auto& [n, def] : index_)
    out.push_back(n);
  return out;
}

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

} // namespace rolldem::scene::reader
