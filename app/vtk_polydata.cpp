#include "app/vtk_polydata.hpp"

#include <sstream>
#include <stdexcept>

namespace rolldem::vtk {
namespace {

// The XML element of one appended array; `offset` advances past its size header and bytes.
void declare(std::ostringstream& xml, const Array& a, std::uint64_t& offset, const char* indent,
             const std::string& extra = "") {
  xml << indent << "<DataArray type=\"" << a.type << "\" Name=\"" << a.name
      << "\" NumberOfComponents=\"" << a.components << "\"" << extra
      << " format=\"appended\" offset=\"" << offset << "\"/>\n";
  offset += sizeof(std::uint64_t) + a.bytes.size();
}

std::size_t element_size(const Array& a) {
  return a.type == "Float64" || a.type == "Int64" ? 8 : 4;
}

void check_tuples(const Array& a, std::size_t tuples, const char* what) {
  const std::size_t per_tuple = element_size(a) * static_cast<std::size_t>(a.components);
  if (a.components < 1 || a.bytes.size() != tuples * per_tuple)
    throw std::invalid_argument("vtk: " + std::string(what) + " array \"" + a.name + "\" has " +
                                std::to_string(a.bytes.size() / per_tuple) + " tuples, not " +
                                std::to_string(tuples));
}

void append(std::ostream& out, const Array& a) {
  std::uint64_t size = a.bytes.size();
  if (!host_is_little_endian())
    std::reverse(reinterpret_cast<unsigned char*>(&size),
                 reinterpret_cast<unsigned char*>(&size) + sizeof size);
  out.write(reinterpret_cast<const char*>(&size), sizeof size);
  out.write(reinterpret_cast<const char*>(a.bytes.data()),
            static_cast<std::streamsize>(a.bytes.size()));
}

std::string attributes(const std::string& scalars, const std::string& vectors) {
  std::string s;
  if (!scalars.empty())
    s += " Scalars=\"" + scalars + "\"";
  if (!vectors.empty())
    s += " Vectors=\"" + vectors + "\"";
  return s;
}

} // namespace

void PolyData::vertex_per_point() {
  const std::size_t n = n_points();
  connectivity.resize(n);
  offsets.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  polygons = false;
}

void write_polydata(std::ostream& out, const PolyData& d) {
  const std::size_t n = d.n_points(), cells = d.n_cells();
  if (d.points.size() != 3 * n)
    throw std::invalid_argument("vtk: points must hold 3 coordinates per point");
  if (!d.offsets.empty() && static_cast<std::size_t>(d.offsets.back()) != d.connectivity.size())
    throw std::invalid_argument("vtk: the last cell offset must be the connectivity's length");
  for (const Array& a : d.point_data)
    check_tuples(a, n, "point");
  for (const Array& a : d.cell_data)
    check_tuples(a, cells, "cell");

  // The appended block's order: field data, point data, cell data, points, cells.
  std::vector<const Array*> block;
  const Array time = make_array("TimeValue", std::vector<double>{d.time});
  const Array points = make_array("Points", d.points, 3);
  const Array connectivity = make_array("connectivity", d.connectivity);
  const Array offsets = make_array("offsets", d.offsets);

  std::ostringstream xml;
  std::uint64_t offset = 0;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <FieldData>\n";
  declare(xml, time, offset, "      ", " NumberOfTuples=\"1\"");
  block.push_back(&time);
  xml << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << (d.polygons ? 0 : cells)
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << (d.polygons ? cells : 0)
      << "\">\n";
  xml << "      <PointData" << attributes(d.active_scalars, d.active_vectors) << ">\n";
  for (const Array& a : d.point_data) {
    declare(xml, a, offset, "        ");
    block.push_back(&a);
  }
  xml << "      </PointData>\n      <CellData>\n";
  for (const Array& a : d.cell_data) {
    declare(xml, a, offset, "        ");
    block.push_back(&a);
  }
  xml << "      </CellData>\n      <Points>\n";
  declare(xml, points, offset, "        ");
  block.push_back(&points);
  const char* cell_tag = d.polygons ? "Polys" : "Verts";
  xml << "      </Points>\n      <" << cell_tag << ">\n";
  declare(xml, connectivity, offset, "        ");
  declare(xml, offsets, offset, "        ");
  block.push_back(&connectivity);
  block.push_back(&offsets);
  xml << "      </" << cell_tag << ">\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "  <AppendedData encoding=\"raw\">\n    _";
  out << xml.str();
  for (const Array* a : block)
    append(out, *a);
  out << "\n  </AppendedData>\n</VTKFile>\n";
}

} // namespace rolldem::vtk
