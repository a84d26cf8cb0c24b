//! Everything a Simulation starts from, as plain host data: no scene types, no file names.
//! setup/simulation_config.hpp makes one from a parsed scene; tests and benchmarks may build one
//! by hand.
#pragma once
#include "contact_table.hpp"
#include "periodic_box.hpp"
#include "types.hpp"
#include "walls.hpp"

#include <array>
#include <string>
#include <vector>

namespace rolldem {

using Vec3d = std::array<double, 3>;

//! The run-time watchdog's limits (kernels/watchdog_rules.hpp).
struct WatchdogSettings {
  double max_overlap_fraction = 0.1; //!< deepest overlap, as a fraction of the smaller radius
  Vec3 domain_lo{0, 0, 0}, domain_hi{0, 0, 0}; //!< box the particle centres must stay in
};

//! Initial particles in id order (id = index here), structure of arrays.
struct ParticleArrays {
  std::vector<double> radius;            //!< [m]
  std::vector<Vec3d> position;           //!< centre [m]
  std::vector<Vec3d> velocity;           //!< [m/s]
  std::vector<Vec3d> angular_velocity;   //!< [rad/s]
  std::vector<int> material;             //!< index into the contact table's materials
  std::vector<std::array<int, 3>> image; //!< periodic image counters (empty: all zero)
  //! Held in place (empty: none): inverse mass and inertia 0, at rest, no pair with another.
  std::vector<unsigned char> fixed;
  int size() const { return static_cast<int>(radius.size()); }
};

//! Names, only for messages (the watchdog names the particle and the wall it is about).
struct SimulationLabels {
  std::vector<std::string> particles; //!< by id; "" = unnamed
  std::vector<std::string> walls;
};

struct SimulationConfig {
  ParticleArrays particles;
  std::vector<double> density; //!< per material [kg/m^3]: m = rho 4/3 pi r^3, I = 2/5 m r^2
  WallSet walls{};             //!< at most kMaxWalls (unused entries zero)
  Vec3 gravity{0, 0, 0};       //!< [m/s^2]
  double dt = 0;               //!< time step [s]
  double rayleigh_time = 0;    //!< of the smallest particle at the scene's moduli [s]
  double skin_fraction = 0.25; //!< Verlet skin as a fraction of the smallest radius
  ContactTable table;          //!< pair parameters
  PeriodicBox box;             //!< periodic axes of the domain (none: walls bound the scene)
  WatchdogSettings watchdog;
  SimulationLabels labels;
};

//! One particle of a state copied to the host, in id order (Simulation::snapshot).
struct ParticleState {
  int id = 0;
  int material = 0;
  double radius = 0;
  Vec3d position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
  std::array<int, 3> image{0, 0, 0}; //!< periodic images crossed (kernels/periodic_box.hpp)
};

} // namespace rolldem
