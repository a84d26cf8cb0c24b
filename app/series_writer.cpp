#include "series_writer.hpp"

#include <cstdio>
#include <stdexcept>

namespace rolldem {

SeriesWriter::SeriesWriter(const std::string& path, const std::vector<std::string>& columns)
    : out_(path, std::ios::trunc), n_columns_(columns.size()) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  for (size_t c = 0; c < columns.size(); ++c) out_ << (c ? "," : "") << columns[c];
  out_ << '\n';
  out_.flush();
}

void SeriesWriter::write_row(const std::vector<double>& values) {
  if (values.size() != n_columns_) throw std::logic_error("series row has the wrong width");
  std::string line;
  char buf[32];
  for (size_t c = 0; c < values.size(); ++c) {
    std::snprintf(buf, sizeof buf, "%s%.17g", c ? "," : "", values[c]);
    line += buf;
  }
  line += '\n';
  out_ << line;
  out_.flush();
}

}  // namespace rolldem
