#include "series_writer.hpp"

#include "kernels/checkpoint.hpp"

#include <cstdio>
#include <cstdlib>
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
  hash_.add(h);
}

namespace {

// The recorded part of a series.csv (header and rows) is checked row by row: `rows` rows of
// `columns` numbers each, every row ended by a newline. Throws naming line and column.
void check_rows(const std::string& path, const std::string& text, std::size_t header_size,
                std::size_t columns, long rows) {
  auto fail = [&](long line, std::size_t column, const std::string& what) {
    throw checkpoint::Error(path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                            ": damaged: " + what + " (the checkpoint recorded " +
                            std::to_string(rows) + " rows of " + std::to_string(columns) +
                            " numbers up to byte " + std::to_string(text.size()) +
                            "); run without --resume to start again");
  };
  std::size_t at = header_size;
  long line = 1;
  for (long r = 0; r < rows; ++r) {
    ++line;
    if (at >= text.size())
      fail(line, 1, "the file has only " + std::to_string(r) + " rows");
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos)
      fail(line, text.size() - at + 1, "the row has no end of line");
    std::size_t c = 0, start = at;
    while (start <= end) {
      std::size_t stop = text.find(',', start);
      if (stop == std::string::npos || stop > end)
        stop = end;
      const std::string cell = text.substr(start, stop - start);
      char* tail = nullptr;
      std::strtod(cell.c_str(), &tail);
      if (cell.empty() || tail != cell.c_str() + cell.size())
        fail(line, start - at + 1, "\"" + cell + "\" is not a number");
      if (++c > columns)
        fail(line, start - at + 1, "more than " + std::to_string(columns) + " columns");
      start = stop + 1;
    }
    if (c != columns)
      fail(line, end - at + 1, std::to_string(c) + " columns, not " + std::to_string(columns));
    at = end + 1;
  }
  if (at != text.size())
    fail(line + 1, 1, "more bytes than the checkpoint's rows");
}

} // namespace

namespace {

// The recorded part of `path` (header and rows, as a checkpoint recorded them), checked; its
// bytes are returned.
std::string recorded_part(const std::string& path, const std::string& h, std::size_t n_columns,
                          std::uint64_t keep_bytes, long rows, std::uint64_t hash) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
    throw checkpoint::Error("cannot resume " + path + ": " + ec.message());
  if (size < keep_bytes)
    throw checkpoint::Error(path + " is damaged: it has " + std::to_string(size) +
                            " bytes, fewer than the " + std::to_string(keep_bytes) +
                            " the checkpoint recorded; run without --resume to start again");
  std::string kept(static_cast<std::size_t>(keep_bytes), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in.read(kept.data(), static_cast<std::streamsize>(kept.size())))
      throw checkpoint::Error("cannot read " + path);
  }
  if (kept.compare(0, h.size(), h) != 0) {
    std::size_t col = 0;
    while (col < h.size() && col < kept.size() && kept[col] == h[col])
      ++col;
    throw checkpoint::Error(path + ":1:" + std::to_string(col + 1) +
                            ": its column header differs from the scene's (" +
                            h.substr(0, h.size() - 1) + "); run without --resume to start again");
  }
  check_rows(path, kept, h.size(), n_columns, rows);
  Hash64 sum;
  sum.add(kept);
  if (sum.value() != hash)
    throw checkpoint::Error(path + " is damaged: its first " + std::to_string(keep_bytes) +
                            " bytes (header and " + std::to_string(rows) +
                            " rows) are not those the checkpoint recorded (checksum " +
                            Hash64::to_hex(sum.value()) + ", recorded " + Hash64::to_hex(hash) +
                            "); run without --resume to start again");
  return kept;
}

} // namespace

void SeriesWriter::check_resumable(const std::string& path, const std::vector<std::string>& columns,
                                   std::uint64_t keep_bytes, long rows, std::uint64_t hash) {
  recorded_part(path, header(columns), columns.size(), keep_bytes, rows, hash);
}

SeriesWriter::SeriesWriter(const std::string& path, const std::vector<std::string>& columns,
                           std::uint64_t keep_bytes, long rows, std::uint64_t hash)
    : n_columns_(columns.size()), bytes_(keep_bytes), rows_(rows) {
  hash_.add(recorded_part(path, header(columns), n_columns_, keep_bytes, rows, hash));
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
  hash_.add(line);
}

} // namespace rolldem
