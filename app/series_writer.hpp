// series.csv: one row per output interval, flushed row by row so an interrupted run keeps
// every complete row. Values are printed with 17 significant digits (round-trip exact).
// The writer keeps the rolldem-hash64 (scene/checksum.hpp) of what it wrote, which checkpoints
// record: a resumed run continues the file only if its recorded part is unchanged.
#pragma once
#include "scene/checksum.hpp"

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace rolldem {

class SeriesWriter {
public:
  // A new file with the column header.
  SeriesWriter(const std::string& path, const std::vector<std::string>& columns);
  // Continues an existing file after its first `keep_bytes` bytes (header and `rows` rows whose
  // rolldem-hash64 is `hash`, as a checkpoint recorded them): rows written after that
  // checkpoint are cut, so a resumed run neither loses nor repeats a row. Throws
  // checkpoint::Error, the file unchanged, if it does not start as recorded: a message
  // "PATH:LINE:COLUMN: ..." where a row is malformed, else naming the file as damaged.
  SeriesWriter(const std::string& path, const std::vector<std::string>& columns,
               std::uint64_t keep_bytes, long rows, std::uint64_t hash);
  //! The checks of the continuing constructor alone (the file unchanged): a resumed run checks
  //! every file it continues before it cuts any.
  static void check_resumable(const std::string& path, const std::vector<std::string>& columns,
                              std::uint64_t keep_bytes, long rows, std::uint64_t hash);
  void write_row(const std::vector<double>& values);
  size_t columns() const { return n_columns_; }
  std::uint64_t bytes() const { return bytes_; } // written so far, header included
  long rows() const { return rows_; }
  std::uint64_t hash() const { return hash_.value(); } // of the bytes() written so far

private:
  static std::string header(const std::vector<std::string>& columns);

  std::ofstream out_;
  size_t n_columns_;
  std::uint64_t bytes_ = 0;
  long rows_ = 0;
  Hash64 hash_;
};

} // namespace rolldem
