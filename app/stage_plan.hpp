//! One stage's program for the step loop: which wall it moves, how fast (with its start-up
//! ramp), and when it ends (time, wall displacement; "settled" is judged on output rows).
#pragma once
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"
#include "setup/stage_physics.hpp"

namespace rolldem {

struct StagePlan {
  const scene::Stage& stage;
  int wall = -1;            //!< index of the moved wall, -1 if none
  Vec3 velocity{0, 0, 0};   //!< its full velocity
  double speed = 0;         //!< |velocity|
  double t0 = 0;            //!< simulated time at the stage's start
  double end_time = 0;      //!< t0 + duration: the stage ends at the latest then
  Vec3 wall_start{0, 0, 0}; //!< the moved wall's point at the stage's start

  StagePlan(const scene::Scene& scene, const scene::Stage& st, double start_time, Vec3 start_point)
      : stage(st), t0(start_time), end_time(start_time + st.duration), wall_start(start_point) {
    for (size_t w = 0; w < scene.walls.size(); ++w)
      if (!st.move_wall.empty() && scene.walls[w].name == st.move_wall)
        wall = static_cast<int>(w);
    velocity = {st.wall_velocity[0], st.wall_velocity[1], st.wall_velocity[2]};
    speed = norm(velocity);
  }

  bool settles() const { return stage.until == scene::Stage::Until::Settled; }

  //! The moved wall's velocity for the coming step: the ramp at the step's midpoint.
  template <class E, class P>
  void drive_wall(Simulation<E, P>& sim) const {
    if (wall >= 0)
      sim.set_wall_velocity(wall, ramp_factor(sim.time() - t0 + 0.5 * sim.dt(), stage.ramp_time) *
                                      velocity);
  }

  //! Decided before stepping, so that the last step records loads: the end time or, for
  //! until = "wall_displacement", the wall's travel is reached after the coming step.
  template <class E, class P>
  bool last_step(const Simulation<E, P>& sim) const {
    bool last = sim.time() + sim.dt() >= end_time - 1e-12;
    if (stage.until == scene::Stage::Until::WallDisplacement && wall >= 0) {
      const auto& w = sim.walls().w[wall];
      last |= norm(w.point + sim.dt() * w.velocity - wall_start) >= stage.distance;
    }
    return last;
  }

  //! Steps left until the end time, and (-1 if the stage does not end on it) until the wall
  //! has travelled its distance at full speed: for the progress line.
  template <class E, class P>
  double steps_left(const Simulation<E, P>& sim) const {
    return (end_time - sim.time()) / sim.dt();
  }
  template <class E, class P>
  double wall_steps_left(const Simulation<E, P>& sim) const {
    if (stage.until != scene::Stage::Until::WallDisplacement || !(speed > 0))
      return -1;
    const double displacement = wall >= 0 ? norm(sim.walls().w[wall].point - wall_start) : 0;
    return (stage.distance - displacement) / speed / sim.dt();
  }
};

} // namespace rolldem
