// One line of `rolldem validate`'s table and of validate.json: a measured quantity against its
// reference. rel_error = |value - reference| / scale, where scale = |reference| (the issue's
// relative error) unless the reference is zero (no creep, no drift): then scale is a stated
// physical scale of the case (a radius, a speed, the starting energy), so that every error is
// dimensionless and comparable with its tolerance. pass = rel_error <= tolerance; a value that
// is not finite (the case never reached its event) fails.
#pragma once
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace rolldem::validation {

struct Record {
  std::string case_name; //!< e.g. "rolling sphere cdt psi=15"
  std::string quantity;  //!< e.g. "stop distance [m]"
  double value = 0;
  double reference = 0;
  double scale = 0; //!< the denominator of rel_error
  double rel_error = 0;
  double tolerance = 0;
  bool pass = false;
};

//! scale = 0 means |reference| (which must then be non-zero).
Record make_record(const std::string& case_name, const std::string& quantity, double value,
                   double reference, double tolerance, double scale = 0);

//! {"records": [{"case": ..., "quantity": ..., "value": ..., "reference": ..., "scale": ...,
//! "rel_error": ..., "tolerance": ..., "pass": true|false}, ...]}; non-finite numbers as null.
std::string to_json(const std::vector<Record>& records);

//! The human-readable table, one line per record, and a last line "N of M passed".
void print_table(std::FILE* out, const std::vector<Record>& records);

bool all_pass(const std::vector<Record>& records);

//! The largest |value / reference - 1| over the pairs; HUGE_VAL if any value is not finite or
//! not positive-definite (a sphere that never stopped, a contact that never ended), so that a
//! failed measurement can never look accurate.
double worst_relative_error(const std::vector<std::pair<double, double>>& value_reference);

} // namespace rolldem::validation
