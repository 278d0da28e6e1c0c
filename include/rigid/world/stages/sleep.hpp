#pragma once
/// @file
/// Stage 8 of the step, sleeping (Box2D's b2_timeToSleep rule): a dynamic body slower than the
/// sleep speeds for time_to_sleep, in an island (bodies joined by contacts, through dynamic
/// bodies only) all of whose bodies are, falls asleep with its island, at rest.
///
/// In:  the bodies' velocities after the step, the step's constraints (the contact graph) and
///      the bodies its joints link (an island holds through joints as through contacts).
/// Out: sleep_time of every awake dynamic body; sleeping set, momenta zeroed, for islands
///      that sleep. A body deeper than sleep_max_penetration in a contact, or touching a moving
///      kinematic body, restarts its time.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/local_numbers.hpp"

namespace rigid::stages {

/// Stage 8 (the file comment), with its union-find over the awake bodies.
template <Scalar T>
class Sleep {
 public:
  /// Room for this many bodies.
  void reserve(std::size_t bodies) {
    parent_.reserve(bodies);
    island_min_.reserve(bodies);
  }

  /// The file comment's rule over the step just taken (h, s). O(awake bodies + constraints):
  /// the islands are those of the awake bodies, joined through this step's constraints to each
  /// other and to the sleeping islands they touch (which a falling-asleep island takes in).
  void update(BodyStore<T>& store, const std::vector<ContactConstraint<T>>& cache,
              const std::vector<std::pair<BodyIndex, BodyIndex>>& links, const WorldSettings<T>& settings, T h) {
    const T lin2 = settings.sleep_linear_speed * settings.sleep_linear_speed;
    const T ang2 = settings.sleep_angular_speed * settings.sleep_angular_speed;
    for (const BodyIndex i : store.awake()) {
      BodyRecord<T>& b = store.records[i];
      const Vec3<T> v = store.states[i].p_world * b.mass.inverse_mass();
      const Vec3<T> w = rigid::angular_velocity(b.mass, store.states[i]);
      b.sleep_time = (v.squaredNorm() < lin2 && w.squaredNorm() < ang2) ? b.sleep_time + h : T(0);
    }
    // Union-find over local numbers: the awake bodies first, then the sleeping ones reached.
    local_.begin(store.size());
    parent_.clear();
    const auto number = [&](BodyIndex i) {
      const std::uint32_t k = local_.number(i);
      if (k == parent_.size()) parent_.push_back(k);  // a new root
      return k;
    };
    for (const BodyIndex i : store.awake()) number(i);
    const std::size_t awake_count = local_.size();
    const std::vector<BodyIndex>& members = local_.bodies();
    auto find = [&](std::uint32_t x) {
      while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
      return x;
    };
    const auto join = [&](BodyIndex a, BodyIndex b) {
      BodyRecord<T>& ba = store.records[a];
      BodyRecord<T>& bb = store.records[b];
      if (ba.type == BodyType::dynamic && bb.type == BodyType::dynamic) {
        const std::uint32_t ra = find(number(a)), rb = find(number(b));
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      } else if (ba.type == BodyType::kinematic || bb.type == BodyType::kinematic) {
        // A moving kinematic body keeps what it touches awake.
        const BodyIndex k = ba.type == BodyType::kinematic ? a : b, d = k == a ? b : a;
        if (store.active(k) && store.records[d].type == BodyType::dynamic) store.records[d].sleep_time = T(0);
      }
    };
    for (const auto& c : cache) {
      const auto& sa = store.states[c.a];
      const auto& sb = store.states[c.b];
      const T sep = c.n.dot(c.surface_a(sa.x_world, sa.orientation) - c.surface_b(sb.x_world, sb.orientation));
      if (-sep > settings.sleep_max_penetration) store.records[c.a].sleep_time = store.records[c.b].sleep_time = T(0);
      join(c.a, c.b);
    }
    for (const auto& [a, b] : links) join(a, b);
    island_min_.assign(members.size(), std::numeric_limits<T>::infinity());
    for (std::uint32_t k = 0; k < members.size(); ++k)
      island_min_[find(k)] = std::min(island_min_[find(k)], store.records[members[k]].sleep_time);
    // The members grouped by island (a counting sort on the root: each group in local order),
    // then each island that sleeps, with the sleeping islands it touches, in the order of its
    // first awake body (ascending): deterministic.
    const std::size_t m = members.size();
    group_start_.assign(m + 1, 0);
    for (std::uint32_t k = 0; k < m; ++k) ++group_start_[find(k) + 1];
    for (std::size_t k = 0; k < m; ++k) group_start_[k + 1] += group_start_[k];
    grouped_.resize(m);
    group_fill_.assign(group_start_.begin(), group_start_.end() - 1);
    for (std::uint32_t k = 0; k < m; ++k) grouped_[group_fill_[find(k)]++] = k;
    for (std::uint32_t root = 0; root < awake_count; ++root) {
      if (find(root) != root || !(island_min_[root] >= settings.time_to_sleep)) continue;
      falling_.clear();
      merged_.clear();
      for (std::uint32_t g = group_start_[root]; g < group_start_[root + 1]; ++g) {
        const BodyRecord<T>& b = store.records[members[grouped_[g]]];
        if (!b.sleeping) falling_.push_back(members[grouped_[g]]);
        else if (std::find(merged_.begin(), merged_.end(), b.island) == merged_.end()) merged_.push_back(b.island);
      }
      store.fall_asleep(falling_, merged_);
    }
    local_.clear();
    store.sort_awake();
  }

 private:
  LocalNumbers local_;  // the bodies the pass reaches: awake ones first
  std::vector<std::uint32_t> parent_;
  std::vector<T> island_min_;
  std::vector<std::uint32_t> group_start_, group_fill_, grouped_;
  std::vector<BodyIndex> falling_;
  std::vector<IslandIndex> merged_;
};

}  // namespace rigid::stages
