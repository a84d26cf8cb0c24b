// series.csv: one row per output interval, flushed row by row so an interrupted run keeps
// every complete row. Values are printed with 17 significant digits (round-trip exact).
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace rolldem {

class SeriesWriter {
public:
  // A new file with the column header.
  SeriesWriter(const std::string& path, const std::vector<std::string>& columns);
  // Continues an existing file after its first `keep_bytes` bytes (header and `rows` rows, as
  // a checkpoint recorded them): rows written after that checkpoint are cut, so a resumed run
  // neither loses nor repeats a row. Throws if the file does not start as recorded.
  SeriesWriter(const std::string& path, const std::vector<std::string>& columns,
               std::uint64_t keep_bytes, long rows);
  void write_row(const std::vector<double>& values);
  size_t columns() const { return n_columns_; }
  std::uint64_t bytes() const { return bytes_; } // written so far, header included
  long rows() const { return rows_; }

private:
  static std::string header(const std::vector<std::string>& columns);

  std::ofstream out_;
  size_t n_columns_;
  std::uint64_t bytes_ = 0;
  long rows_ = 0;
};

} // namespace rolldem
