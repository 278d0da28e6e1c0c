#pragma once
/// @file
/// The contact graph's levels for shock propagation (Guendelman, Bridson and Fedkiw 2003 §5):
/// 0 for a body the solver cannot move that has a contact, then the breadth-first distance
/// over contacts, ties broken by id order (deterministic); -1 for a body not connected to any
/// immovable one. A rule of stage 3 (stages/solve_contacts.hpp).

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/stages/local_numbers.hpp"

namespace rigid::stages {

/// The buffers of contact_levels, kept by the caller so that a step does not allocate.
struct ContactLevelScratch {
  LocalNumbers local;                          ///< the bodies the constraints reach
  std::vector<std::uint32_t> start;            ///< by local number: its first entry in adjacent
  std::vector<std::uint32_t> fill;             ///< scratch of the adjacency's construction
  std::vector<BodyIndex> adjacent;             ///< the neighbours of each body, by start
  std::vector<BodyIndex> queue;                ///< the breadth-first search's queue
};

/// Writes level[i] for every body i a constraint reaches (the file comment); other entries
/// are left as they were (level has at least as many entries as bodies). O(constraints).
template <Scalar T>
void contact_levels(const std::vector<ContactConstraint<T>>& constraints, const std::vector<SolverBody<T>>& bodies,
                    ContactLevelScratch& scratch, std::vector<int>& level) {
  // Local numbers 0..m-1 for the m bodies the constraints reach, in order of appearance.
  scratch.local.begin(bodies.size());
  for (const auto& c : constraints) scratch.local.number(c.a), scratch.local.number(c.b);
  const std::size_t m = scratch.local.size();
  scratch.start.assign(m + 1, 0);
  for (const auto& c : constraints) ++scratch.start[scratch.local[c.a] + 1], ++scratch.start[scratch.local[c.b] + 1];
  for (std::size_t k = 0; k < m; ++k) scratch.start[k + 1] += scratch.start[k];
  scratch.adjacent.resize(scratch.start[m]);
  scratch.fill.assign(scratch.start.begin(), scratch.start.end() - 1);
  for (const auto& c : constraints) {
    scratch.adjacent[scratch.fill[scratch.local[c.a]]++] = c.b;
    scratch.adjacent[scratch.fill[scratch.local[c.b]]++] = c.a;
  }
  scratch.queue.clear();
  for (const BodyIndex i : scratch.local.bodies()) {
    level[i] = -1;
    if (bodies[i].dyn.inv_mass == T(0)) level[i] = 0, scratch.queue.push_back(i);
  }
  // Breadth first: a body's level is its distance, whatever the order of the search.
  for (std::size_t q = 0; q < scratch.queue.size(); ++q) {
    const BodyIndex u = scratch.queue[q];
    const std::uint32_t lu = scratch.local[u];
    for (std::uint32_t k = scratch.start[lu]; k < scratch.start[lu + 1]; ++k) {
      const BodyIndex v = scratch.adjacent[k];
      if (level[v] < 0 && bodies[v].dyn.inv_mass > T(0)) level[v] = level[u] + 1, scratch.queue.push_back(v);
    }
  }
  scratch.local.clear();
}

}  // namespace rigid::stages
