// series.csv: one row per output interval, flushed row by row so an interrupted run keeps
// every complete row. Values are printed with 17 significant digits (round-trip exact).
#pragma once
#include <fstream>
#include <string>
#include <vector>

namespace rolldem {

class SeriesWriter {
public:
  SeriesWriter(const std::string& path, const std::vector<std::string>& columns);
  void write_row(const std::vector<double>& values);
  size_t columns() const { return n_columns_; }

private:
  std::ofstream out_;
  size_t n_columns_;
};

}  // namespace rolldem
