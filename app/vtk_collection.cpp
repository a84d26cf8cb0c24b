#include "app/vtk_collection.hpp"

#include "app/atomic_file.hpp"
#include "kernels/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace rolldem::vtk {

std::string collection_xml(const std::vector<CollectionEntry>& entries) {
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <Collection>\n";
  for (const CollectionEntry& e : entries) {
    char time[32];
    std::snprintf(time, sizeof time, "%.17g", e.time); // the exact double: frames stay ordered
    xml += "    <DataSet timestep=\"" + std::string(time) + "\" group=\"\" part=\"0\" file=\"" +
           e.file + "\"/>\n";
  }
  xml += "  </Collection>\n</VTKFile>\n";
  return xml;
}

void write_collection(const std::string& path, const std::vector<CollectionEntry>& entries) {
  write_file_atomic(path, collection_xml(entries));
}

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

void check_collection(const std::string& path, const std::vector<CollectionEntry>& entries) {
  const std::string again = "; run without --resume to start again";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (entries.empty())
      return; // a run stopped before its first frame
    throw checkpoint::Error(path + " is missing: the checkpoint recorded " +
                            std::to_string(entries.size()) + " frames in it" + again);
  }
  const std::string text = read_all(path);
  const std::vector<std::string> want = lines_of(collection_xml(entries)), got = lines_of(text);
  const std::size_t head = 3, n = entries.size(), foot = 2;
  auto fail = [&](std::size_t line, std::size_t column, const std::string& what) {
    throw checkpoint::Error(path + ":" + std::to_string(line + 1) + ":" + std::to_string(column) +
                            ": damaged: " + what + again);
  };
  auto differ = [&](std::size_t line, const std::string& expected) {
    const std::string& g = line < got.size() ? got[line] : std::string();
    std::size_t c = 0;
    while (c < g.size() && c < expected.size() && g[c] == expected[c])
      ++c;
    fail(line, c + 1,
         "expected \"" + expected + "\"" +
             (line < n + head && line >= head
                  ? " (frame " + std::to_string(line - head) + " of the checkpoint)"
                  : ""));
  };
  if (text.empty() || text.back() != '\n')
    fail(got.empty() ? 0 : got.size() - 1, 1, "the file does not end in a whole line");
  for (std::size_t k = 0; k < head + n; ++k)
    if (k >= got.size() || got[k] != want[k])
      differ(k, want[k]);
  std::size_t k = head + n;
  // Frames written after the checkpoint: the resumed run writes them again.
  const std::string later = "    <DataSet timestep=\"";
  while (k < got.size() && got[k].rfind(later, 0) == 0 && got[k].size() > 3 &&
         got[k].compare(got[k].size() - 3, 3, "\"/>") == 0)
    ++k;
  for (std::size_t f = 0; f < foot; ++f, ++k)
    if (k >= got.size() || got[k] != want[head + n + f])
      differ(k, want[head + n + f]);
  if (k != got.size())
    fail(k, 1, "lines after the end of the collection");
  // The frames the rewritten file will name: each a complete VTK file.
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const std::string end = "</VTKFile>\n";
  for (const CollectionEntry& e : entries) {
    const std::string file = (dir / e.file).string();
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    const auto size = in ? static_cast<long long>(in.tellg()) : -1;
    std::string tail(end.size(), '\0');
    if (size >= static_cast<long long>(end.size())) {
      in.seekg(size - static_cast<long long>(end.size()));
      in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    }
    if (size < 0)
      throw checkpoint::Error(file + " is missing: " + path +
                              " lists it (frame at t = " + std::to_string(e.time) + " s)" + again);
    if (!in || tail != end)
      throw checkpoint::Error(file + " is damaged: it does not end as a VTK file (cut short?)" +
                              again);
  }
}

} // namespace rolldem::vtk
