// The VTK writer (app/vtk_*.hpp): the byte layout of a .vtp (every declared offset points at
// its array's size header and values in the raw appended block), its refusals, the .pvd
// collection, and a frame of a running simulation against the simulation's own state, its
// contact counts (kernels/contact_count.hpp) against a brute-force count, on every backend.
// Reading the files back with VTK itself: tests/test_vtk_roundtrip.sh.
#include "app/vtk_collection.hpp"
#include "app/vtk_frame.hpp"
#include "app/vtk_polydata.hpp"
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace rolldem;

// The arrays of a .vtp as its header declares them, read from its appended block.
struct ParsedArray {
  std::string type;
  int components = 0;
  std::vector<unsigned char> bytes;
};

std::map<std::string, ParsedArray> parse_vtp(const std::string& file) {
  const std::string marker = "<AppendedData encoding=\"raw\">\n    _";
  const size_t at = file.find(marker);
  if (at == std::string::npos)
    throw std::runtime_error("no raw appended block");
  const size_t block = at + marker.size();
  std::map<std::string, ParsedArray> out;
  const std::regex element("<DataArray type=\"(\\w+)\" Name=\"(\\w+)\" NumberOfComponents=\"(\\d+)"
                           "\"[^>]* format=\"appended\" offset=\"(\\d+)\"/>");
  const std::string header = file.substr(0, at);
  for (std::sregex_iterator it(header.begin(), header.end(), element), end; it != end; ++it) {
    const size_t offset = std::stoull((*it)[4]);
    std::uint64_t size = 0;
    std::memcpy(&size, file.data() + block + offset, sizeof size);
    ParsedArray a;
    a.type = (*it)[1];
    a.components = std::stoi((*it)[3]);
    const char* data = file.data() + block + offset + sizeof size;
    a.bytes.assign(data, data + size);
    out[(*it)[2]] = a;
  }
  return out;
}

template <class T>
std::vector<T> values(const ParsedArray& a) {
  std::vector<T> v(a.bytes.size() / sizeof(T));
  std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
  return v;
}

std::string to_string(const vtk::PolyData& d) {
  std::ostringstream out;
  vtk::write_polydata(out, d);
  return out.str();
}

} // namespace

TEST(VtkPolyData, EveryOffsetPointsAtItsArray) {
  vtk::PolyData d;
  d.points = {0, 1, 2, 3, 4, 5.5};
  d.time = 0.25;
  d.vertex_per_point();
  d.point_data.push_back(vtk::make_array("radius", std::vector<double>{0.5, 0.75}));
  d.point_data.push_back(vtk::make_array("material", std::vector<std::int32_t>{3, -1}));
  d.point_data.push_back(vtk::make_array("velocity", std::vector<double>{1, 2, 3, 4, 5, 6}, 3));
  d.active_scalars = "radius";
  const std::string file = to_string(d);
  EXPECT_EQ(file.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
                       "byte_order=\"LittleEndian\" header_type=\"UInt64\">",
                       0),
            0u);
  EXPECT_NE(file.find("<Piece NumberOfPoints=\"2\" NumberOfVerts=\"2\""), std::string::npos);
  EXPECT_NE(file.find("<PointData Scalars=\"radius\">"), std::string::npos);
  const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
  EXPECT_EQ(file.substr(file.size() - tail.size()), tail);

  const auto a = parse_vtp(file);
  ASSERT_EQ(a.size(), 7u); // TimeValue, 3 point arrays, Points, connectivity, offsets
  EXPECT_EQ(values<double>(a.at("TimeValue")), std::vector<double>{0.25});
  EXPECT_EQ(a.at("Points").type, "Float64");
  EXPECT_EQ(a.at("Points").components, 3);
  EXPECT_EQ(values<double>(a.at("Points")), d.points);
  EXPECT_EQ(values<double>(a.at("radius")), (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(a.at("material").type, "Int32");
  EXPECT_EQ(values<std::int32_t>(a.at("material")), (std::vector<std::int32_t>{3, -1}));
  EXPECT_EQ(a.at("velocity").components, 3);
  EXPECT_EQ(values<double>(a.at("velocity")), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(a.at("connectivity").type, "Int64");
  EXPECT_EQ(values<std::int64_t>(a.at("connectivity")), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(values<std::int64_t>(a.at("offsets")), (std::vector<std::int64_t>{1, 2}));

  // The blocks are back to back: the last one ends where the closing tags start.
  size_t end = 0;
  const size_t block = file.find("encoding=\"raw\">\n    _") + 21;
  for (const auto& [name, arr] : a) {
    const size_t at = file.find("Name=\"" + name + "\"");
    const size_t offset = std::stoull(file.substr(file.find("offset=\"", at) + 8));
    end = std::max(end, offset + 8 + arr.bytes.size());
  }
  EXPECT_EQ(block + end, file.size() - tail.size());
}

TEST(VtkPolyData, PolygonsAndEmptyFiles) {
  vtk::PolyData quad;
  quad.polygons = true;
  quad.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  quad.connectivity = {0, 1, 2, 3};
  quad.offsets = {4};
  quad.cell_data.push_back(vtk::make_array("wall", std::vector<std::int32_t>{2}));
  const std::string file = to_string(quad);
  EXPECT_NE(file.find("NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                      "NumberOfPolys=\"1\""),
            std::string::npos);
  EXPECT_NE(file.find("<Polys>"), std::string::npos);
  EXPECT_EQ(file.find("<Verts>"), std::string::npos);
  EXPECT_EQ(values<std::int32_t>(parse_vtp(file).at("wall")), std::vector<std::int32_t>{2});

  vtk::PolyData empty; // no particles or no walls in the box: still a valid file
  empty.vertex_per_point();
  EXPECT_EQ(parse_vtp(to_string(empty)).at("Points").bytes.size(), 0u);
}

TEST(VtkPolyData, RefusesArraysOfTheWrongLength) {
  vtk::PolyData d;
  d.points = {0, 0, 0, 1, 1, 1};
  d.vertex_per_point();
  d.point_data.push_back(vtk::make_array("radius", std::vector<double>{1, 2, 3}));
  std::ostringstream out;
  EXPECT_THROW(vtk::write_polydata(out, d), std::invalid_argument);
  d.point_data.clear();
  d.cell_data.push_back(vtk::make_array("v", std::vector<double>{1, 2, 3}, 3));
  EXPECT_THROW(vtk::write_polydata(out, d), std::invalid_argument);
  d.cell_data.clear();
  d.points.push_back(7); // not 3 per point
  EXPECT_THROW(vtk::write_polydata(out, d), std::invalid_argument);
}

TEST(VtkCollection, ListsEachFileWithItsExactTime) {
  const std::string xml =
      vtk::collection_xml({{0, "vtk/particles_00000.vtp"}, {0.1 + 0.2, "vtk/particles_00001.vtp"}});
  EXPECT_EQ(xml, "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n"
                 "    <DataSet timestep=\"0\" group=\"\" part=\"0\" "
                 "file=\"vtk/particles_00000.vtp\"/>\n"
                 "    <DataSet timestep=\"0.30000000000000004\" group=\"\" part=\"0\" "
                 "file=\"vtk/particles_00001.vtp\"/>\n"
                 "  </Collection>\n"
                 "</VTKFile>\n");
}

// A frame of a running simulation: a jittered, slightly squeezed lattice of spheres on a floor
// between two walls, stepped under gravity with frequent spatial sorts (memory order != id order),
// in any precision (Float64 in the file whatever the simulation's scalars).
template <class Sim>
void check_frame() {
  using State = typename Sim::Particles::state_type;
  const double r = 0.001;
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", 0.5, 20, 0),
                                            validation::glass_material("b", 0.5, 20, 0)},
                                           {0, 0, -9.81});
  s.walls = {validation::plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass"),
             validation::plane_wall("left", {-0.995 * r, 0, 0}, {1, 0, 0}, "glass"),
             validation::plane_wall("right", {14.96 * r, 0, 0}, {-1, 0, 0}, "glass")};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.02 * r, 0.02 * r);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 8; ++i)
        s.particles.push_back(validation::ball(
            r, {i * 1.995 * r + jitter(rng), j * 1.995 * r + jitter(rng), (0.995 + k * 1.995) * r},
            {0, 0, 0}, (i + j + k) % 2 ? "b" : "glass"));
  std::shuffle(s.particles.begin(), s.particles.end(), rng); // ids out of spatial order
  Sim sim(simulation_config(s));
  sim.set_sort_interval(5);
  for (int step = 0; step < 300; ++step)
    sim.step();
  const std::vector<int> index = sim.index_of_ids();
  ASSERT_FALSE(std::is_sorted(index.begin(), index.end())); // the sort renumbered them

  VtkFrame<Sim> frame(4);
  const vtk::PolyData d = frame.particles(sim);
  const auto a = parse_vtp(to_string(d));
  const auto state = sim.snapshot(); // id order
  const int n = static_cast<int>(state.size());
  ASSERT_EQ(static_cast<int>(d.n_points()), n);
  const auto points = values<double>(a.at("Points"));
  const auto velocity = values<double>(a.at("velocity"));
  const auto omega = values<double>(a.at("angular_velocity"));
  const auto disp = values<double>(a.at("displacement"));
  const auto radius = values<double>(a.at("radius"));
  const auto id = values<std::int32_t>(a.at("id"));
  const auto material = values<std::int32_t>(a.at("material"));
  const auto layer = values<std::int32_t>(a.at("initial_layer"));
  const auto contacts = values<std::int32_t>(a.at("contact_count"));
  // The reference (the initial positions) as the simulation holds it.
  const auto ref = [&](int id, int c) {
    return static_cast<double>(static_cast<State>(s.particles[id].position[c]));
  };
  double zmin = 1e300, zmax = -1e300;
  for (int id = 0; id < n; ++id) {
    zmin = std::min(zmin, ref(id, 2));
    zmax = std::max(zmax, ref(id, 2));
  }
  long total = 0;
  for (int k = 0; k < n; ++k) {
    const auto& q = state[k];
    EXPECT_EQ(id[k], q.id);
    EXPECT_EQ(radius[k], q.radius);
    EXPECT_EQ(material[k], q.material);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(points[3 * k + c], q.position[c]);
      EXPECT_EQ(velocity[3 * k + c], q.velocity[c]);
      EXPECT_EQ(omega[3 * k + c], q.angular_velocity[c]);
      EXPECT_EQ(disp[3 * k + c], q.position[c] - ref(q.id, c));
    }
    // The renderer's bands of the reference height (x_ref = the initial positions here).
    const int band = static_cast<int>((ref(q.id, 2) - zmin) * (4 / (zmax - zmin)));
    EXPECT_EQ(layer[k], std::min(band, 3));
    int expected = 0;
    for (int m = 0; m < n; ++m) {
      if (m == k)
        continue;
      double d2 = 0;
      for (int c = 0; c < 3; ++c)
        d2 += std::pow(q.position[c] - state[m].position[c], 2);
      expected += d2 < std::pow(q.radius + state[m].radius, 2);
    }
    for (const auto& w : s.walls) {
      double dist = 0;
      for (int c = 0; c < 3; ++c)
        dist += (q.position[c] - w.point[c]) * w.normal[c];
      expected += dist < q.radius;
    }
    EXPECT_EQ(contacts[k], expected) << "particle " << q.id;
    total += expected;
  }
  EXPECT_GT(total, n); // a packed lattice: the count is not trivially zero

  // Walls: each plane clipped to the box is a quad on its plane.
  const vtk::PolyData w = VtkFrame<Sim>::walls(sim, {-0.001, -0.001, -0.001}, {0.02, 0.01, 0.02});
  ASSERT_EQ(w.n_cells(), 3u);
  EXPECT_EQ(w.offsets, (std::vector<std::int64_t>{4, 8, 12}));
  for (size_t c = 0; c < 3; ++c)
    for (int v = 0; v < 4; ++v) {
      double dist = 0;
      for (int k = 0; k < 3; ++k)
        dist += (w.points[3 * (4 * c + v) + k] - s.walls[c].point[k]) * s.walls[c].normal[k];
      EXPECT_NEAR(dist, 0, 1e-15);
    }
  // A box that the floor and the left wall miss: only the right wall has a polygon.
  const vtk::PolyData right = VtkFrame<Sim>::walls(sim, {0.001, 0, 0.001}, {0.02, 0.01, 0.01});
  ASSERT_EQ(right.n_cells(), 1u);
  EXPECT_EQ(right.cell_data[0].bytes, vtk::make_array("wall", std::vector<std::int32_t>{2}).bytes);
}

template <class Space>
class VtkFrameTest : public ::testing::Test {};
TYPED_TEST_SUITE(VtkFrameTest, rolldem::test::Backends, BackendNames);

TYPED_TEST(VtkFrameTest, FieldsAreTheSimulationsAndContactsAreCounted) {
  check_frame<Simulation<TypeParam>>();
}

#ifdef ROLLDEM_WITH_MIXED
TYPED_TEST(VtkFrameTest, MixedPrecision) {
  check_frame<Simulation<TypeParam, MixedPrecision>>();
}
#endif

#ifdef ROLLDEM_WITH_FLOAT
TYPED_TEST(VtkFrameTest, FloatPrecision) {
  check_frame<Simulation<TypeParam, FloatPrecision>>();
}
#endif
