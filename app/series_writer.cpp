#include "series_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace rolldem {

std::string SeriesWriter::header(const std::vector<std::string>& columns) {
  std::string h;
  for (size_t c = 0; c < columns.size(); ++c)
    h += (c ? "," : "") + columns[c];
  return h + '\n';
}

SeriesWriter::SeriesWriter(const std::string& path, const std::vector<std::string>& columns)
    : out_(path, std::ios::binary | std::ios::trunc), n_columns_(columns.size()) {
  if (!out_)
    throw std::runtime_error("cannot write " + path);
  const std::string h = header(columns);
  out_ << h;
  out_.flush();
  bytes_ = h.size();
}

SeriesWriter::SeriesWriter(const std::string& path, const std::vector<std::string>& columns,
                           std::uint64_t keep_bytes, long rows)
    : n_columns_(columns.size()), bytes_(keep_bytes), rows_(rows) {
  const std::string h = header(columns);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
    throw std::runtime_error("cannot resume " + path + ": " + ec.message());
  if (size < keep_bytes)
    throw std::runtime_error("cannot resume " + path + ": it has " + std::to_string(size) +
                             " bytes, fewer than the " + std::to_string(keep_bytes) +
                             " the checkpoint recorded");
  {
    std::ifstream in(path, std::ios::binary);
    std::string first(h.size(), '\0');
    if (!in.read(first.data(), static_cast<std::streamsize>(first.size())) || first != h)
      throw std::runtime_error("cannot resume " + path + ": its column header differs");
  }
  std::filesystem::resize_file(path, keep_bytes);
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_)
    throw std::runtime_error("cannot write " + path);
}

void SeriesWriter::write_row(const std::vector<double>& values) {
  if (values.size() != n_columns_)
    throw std::logic_error("series row has the wrong width");
  std::string line;
  char buf[32];
  for (size_t c = 0; c < values.size(); ++c) {
    std::snprintf(buf, sizeof buf, "%s%.17g", c ? "," : "", values[c]);
    line += buf;
  }
  line += '\n';
  out_ << line;
  out_.flush();
  if (!out_)
    throw std::runtime_error("error writing series.csv");
  bytes_ += line.size();
  ++rows_;
}

} // namespace rolldem
