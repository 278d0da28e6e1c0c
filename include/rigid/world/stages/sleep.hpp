#pragma once
/// @file
/// Stage 8 of the step, sleeping (Box2D's b2_timeToSleep rule): a dynamic body slower than the
/// sleep speeds for time_to_sleep, in an island (bodies joined by contacts, through dynamic
/// bodies only) all of whose bodies are, falls asleep with its island, at rest.
///
/// In:  the bodies' velocities after the step, the step's constraints (the contact graph).
/// Out: sleep_time of every awake dynamic body; sleeping set, momenta zeroed, for islands
///      that sleep. A body deeper than sleep_max_penetration in a contact, or touching a moving
///      kinematic body, restarts its time.

#include <algorithm>
#include <limits>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"

namespace rigid::stages {

template <Scalar T>
class Sleep {
 public:
  void reserve(std::size_t bodies) {
    parent_.reserve(bodies);
    island_min_.reserve(bodies);
  }

  /// The file comment's rule over the step just taken (h, s).
  void update(BodyStore<T>& store, const std::vector<ContactConstraint<T>>& cache, const WorldSettings<T>& settings, T h) {
    const std::size_t n = store.size();
    const T lin2 = settings.sleep_linear_speed * settings.sleep_linear_speed;
    const T ang2 = settings.sleep_angular_speed * settings.sleep_angular_speed;
    parent_.resize(n);
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<BodyId>(i);
    auto find = [&](BodyId x) {
      while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
      return x;
    };
    for (std::size_t i = 0; i < n; ++i) {
      BodyRecord<T>& b = store.records[i];
      if (b.type != BodyType::dynamic || b.sleeping) continue;
      const Vec3<T> v = store.states[i].p_world * b.mass.inverse_mass();
      const Vec3<T> w = rigid::angular_velocity(b.mass, store.states[i]);
      b.sleep_time = (v.squaredNorm() < lin2 && w.squaredNorm() < ang2) ? b.sleep_time + h : T(0);
    }
    for (const auto& c : cache) {
      BodyRecord<T>& ba = store.records[c.a];
      BodyRecord<T>& bb = store.records[c.b];
      const auto& sa = store.states[c.a];
      const auto& sb = store.states[c.b];
      const T sep = c.n.dot(c.surface_a(sa.x_world, sa.orientation) - c.surface_b(sb.x_world, sb.orientation));
      if (-sep > settings.sleep_max_penetration) ba.sleep_time = bb.sleep_time = T(0);
      if (ba.type == BodyType::dynamic && bb.type == BodyType::dynamic) {
        const BodyId ra = find(c.a), rb = find(c.b);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      } else if (ba.type == BodyType::kinematic || bb.type == BodyType::kinematic) {
        // A moving kinematic body keeps what it touches awake.
        const BodyId k = ba.type == BodyType::kinematic ? c.a : c.b, d = k == c.a ? c.b : c.a;
        if (store.active(k) && store.records[d].type == BodyType::dynamic) store.records[d].sleep_time = T(0);
      }
    }
    island_min_.assign(n, std::numeric_limits<T>::infinity());
    for (std::size_t i = 0; i < n; ++i)
      if (store.records[i].type == BodyType::dynamic) {
        const BodyId r = find(static_cast<BodyId>(i));
        island_min_[r] = std::min(island_min_[r], store.records[i].sleep_time);
      }
    for (std::size_t i = 0; i < n; ++i) {
      BodyRecord<T>& b = store.records[i];
      if (b.type != BodyType::dynamic || b.sleeping) continue;
      if (island_min_[find(static_cast<BodyId>(i))] >= settings.time_to_sleep) {
        b.sleeping = true;
        store.states[i].p_world.setZero();
        store.states[i].L_world.setZero();
      }
    }
  }

 private:
  std::vector<BodyId> parent_;
  std::vector<T> island_min_;
};

}  // namespace rigid::stages
