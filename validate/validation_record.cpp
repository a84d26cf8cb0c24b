#include "validation_record.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rolldem::validation {

Record make_record(const std::string& case_name, const std::string& quantity, double value,
                   double reference, double tolerance, double scale) {
  if (scale == 0)
    scale = std::fabs(reference);
  if (!(scale > 0))
    throw std::invalid_argument(case_name + ": " + quantity +
                                ": a zero reference needs a stated scale");
  Record r{case_name, quantity, value, reference, scale, 0, tolerance, false};
  r.rel_error = std::fabs(value - reference) / scale;
  if (!std::isfinite(r.rel_error))
    r.rel_error = HUGE_VAL;
  r.pass = std::isfinite(value) && r.rel_error <= tolerance;
  return r;
}

namespace {

std::string json_number(double v) {
  if (!std::isfinite(v))
    return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

} // namespace

std::string to_json(const std::vector<Record>& records) {
  std::ostringstream o;
  o << "{\"records\": [";
  for (size_t k = 0; k < records.size(); ++k) {
    const Record& r = records[k];
    o << (k ? ",\n  " : "\n  ") << "{\"case\": " << json_string(r.case_name)
      << ", \"quantity\": " << json_string(r.quantity) << ", \"value\": " << json_number(r.value)
      << ", \"reference\": " << json_number(r.reference) << ", \"scale\": " << json_number(r.scale)
      << ", \"rel_error\": " << json_number(r.rel_error)
      << ", \"tolerance\": " << json_number(r.tolerance)
      << ", \"pass\": " << (r.pass ? "true" : "false") << "}";
  }
  o << "\n]}\n";
  return o.str();
}

void print_table(std::FILE* out, const std::vector<Record>& records) {
  std::fprintf(out, "%-34s %-30s %14s %14s %10s %10s  %s\n", "case", "quantity", "value",
               "reference", "rel_error", "tolerance", "");
  int passed = 0;
  for (const Record& r : records) {
    std::fprintf(out, "%-34s %-30s %14.7g %14.7g %10.2e %10.1e  %s\n", r.case_name.c_str(),
                 r.quantity.c_str(), r.value, r.reference, r.rel_error, r.tolerance,
                 r.pass ? "pass" : "FAIL");
    passed += r.pass;
  }
  std::fprintf(out, "%d of %zu passed\n", passed, records.size());
}

bool all_pass(const std::vector<Record>& records) {
  for (const Record& r : records)
    if (!r.pass)
      return false;
  return !records.empty();
}

double worst_relative_error(const std::vector<std::pair<double, double>>& value_reference) {
  double worst = 0;
  for (const auto& [value, reference] : value_reference) {
    const double e = std::fabs(value / reference - 1);
    if (!std::isfinite(e))
      return HUGE_VAL;
    worst = std::max(worst, e);
  }
  return worst;
}

} // namespace rolldem::validation
