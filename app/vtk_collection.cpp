#include "app/vtk_collection.hpp"

#include "app/atomic_file.hpp"

#include <cstdio>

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

} // namespace rolldem::vtk
