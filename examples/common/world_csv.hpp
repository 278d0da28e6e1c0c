#pragma once
// The --csv time series of the world examples: one row per state, from t = 0 to the end.
//
//   t,kinetic_energy,potential_energy,total_energy,px,py,pz,Lx,Ly,Lz,contacts,max_penetration
//
// Energies and momenta are those of StepDiagnostics (dynamic bodies; potential -m g.x, zero at
// the origin; L about the origin), in J, kg m/s and kg m^2/s. `contacts` and `max_penetration`
// (m) are the contacts at that row's state: the world detects them at the start of the next
// step, so each row is written one step late, and the last row leaves them empty (no step
// detected at the final state).

#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "rigid/world/world.hpp"

namespace rigid::examples {

class WorldCsv {
 public:
  explicit WorldCsv(const std::string& path) : file_(path) {
    if (!file_) throw std::runtime_error("cannot write CSV file '" + path + "'");
    file_.precision(17);
    file_ << "t,kinetic_energy,potential_energy,total_energy,px,py,pz,Lx,Ly,Lz,contacts,max_penetration\n";
  }

  // The state before the first step.
  template <typename W>
  void start(const W& world) {
    StepDiagnostics<typename W::Scalar> d;
    d.time = world.time();
    d.kinetic_energy = world.kinetic_energy();
    d.potential_energy = world.potential_energy();
    for (const BodyId id : world.body_ids()) {
      if (world.type(id) != BodyType::dynamic) continue;
      const auto& s = world.state(id);
      d.linear_momentum += s.p_world;
      d.angular_momentum += s.x_world.cross(s.p_world) + s.L_world;
    }
    pending_ = Row::of(d);
  }

  // After each step: completes the previous row with the contacts detected at its state.
  template <typename W>
  void after_step(const W& world) {
    const auto& d = world.diagnostics();
    if (pending_) write(*pending_, std::to_string(d.contact_count), d.max_penetration);
    pending_ = Row::of(d);
  }

  void finish() {
    if (pending_) write(*pending_, "", std::nullopt);
    pending_.reset();
    file_.flush();
    if (!file_) throw std::runtime_error("writing the CSV file failed");
  }

 private:
  struct Row {
    double t, kinetic, potential;
    double p[3], L[3];
    template <typename D>
    static Row of(const D& d) {
      return {double(d.time), double(d.kinetic_energy), double(d.potential_energy),
              {double(d.linear_momentum.x()), double(d.linear_momentum.y()), double(d.linear_momentum.z())},
              {double(d.angular_momentum.x()), double(d.angular_momentum.y()), double(d.angular_momentum.z())}};
    }
  };

  template <typename P>
  void write(const Row& r, const std::string& contacts, const P& penetration) {
    file_ << r.t << ',' << r.kinetic << ',' << r.potential << ',' << r.kinetic + r.potential;
    for (double v : r.p) file_ << ',' << v;
    for (double v : r.L) file_ << ',' << v;
    file_ << ',' << contacts << ',';
    if constexpr (!std::is_same_v<P, std::nullopt_t>) file_ << double(penetration);
    file_ << '\n';
  }

  std::ofstream file_;
  std::optional<Row> pending_;
};

}  // namespace rigid::examples
