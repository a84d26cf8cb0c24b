// One VTK XML PolyData file (.vtp, VTK file format version 1.0) written by hand: points, vertex
// or polygon cells, point and cell data, every array in one raw appended block (UInt64 size
// headers, little-endian). Raw appended is the fastest form VTK reads: no base64, no
// compression, the bytes of the host arrays as they are. Debian's libvtk9-dev would bring about
// 300 MB of packages for this (measured: docs/design.md), so rolldem writes the format itself and
// tests its files with VTK's own reader (tests/test_vtk_roundtrip.sh).
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

namespace rolldem::vtk {

//! One DataArray: its VTK type name, components and the raw bytes of its values.
struct Array {
  std::string name;
  std::string type; // "Float64", "Int32", "Int64"
  int components = 1;
  std::vector<unsigned char> bytes;
};

template <class T>
const char* type_name();
template <>
inline const char* type_name<double>() {
  return "Float64";
}
template <>
inline const char* type_name<float>() {
  return "Float32";
}
template <>
inline const char* type_name<std::int32_t>() {
  return "Int32";
}
template <>
inline const char* type_name<std::int64_t>() {
  return "Int64";
}

//! True on little-endian hosts (every host rolldem runs on; others get their bytes swapped).
inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

//! An array of `values` (components per tuple), copied into little-endian bytes.
template <class T>
Array make_array(const std::string& name, const std::vector<T>& values, int components = 1) {
  Array a{name, type_name<T>(), components, {}};
  a.bytes.resize(values.size() * sizeof(T));
  if (!values.empty())
    std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  if (!host_is_little_endian())
    for (std::size_t k = 0; k < a.bytes.size(); k += sizeof(T))
      std::reverse(a.bytes.begin() + k, a.bytes.begin() + k + sizeof(T));
  return a;
}

//! A PolyData piece: fill it, then write it. Points are Float64 (x, y, z per point).
struct PolyData {
  std::vector<double> points;                      // 3 per point
  std::vector<std::int64_t> connectivity, offsets; // cells: offsets are each cell's end
  bool polygons = false;                           // cells are Polys (else Verts)
  std::vector<Array> point_data, cell_data;        // one tuple per point / per cell
  double time = 0;                                 // FieldData TimeValue (one file alone)
  std::string active_scalars, active_vectors;      // point data ParaView shows first

  std::size_t n_points() const { return points.size() / 3; }
  std::size_t n_cells() const { return offsets.size(); }
  //! One vertex cell per point (particles as points, drawn with a Glyph or Point Gaussian).
  void vertex_per_point();
};

//! The whole file: XML header with each array's offset into the appended block, then the block.
//! Throws std::invalid_argument if an array's tuple count does not match its points or cells.
void write_polydata(std::ostream& out, const PolyData& data);

} // namespace rolldem::vtk
