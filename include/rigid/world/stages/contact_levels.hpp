#pragma once
/// @file
/// The contact graph's levels for shock propagation (Guendelman, Bridson and Fedkiw 2003 §5):
/// 0 for a body the solver cannot move that has a contact, then the breadth-first distance
/// over contacts, ties broken by id order (deterministic); -1 for a body not connected to any
/// immovable one. A rule of stage 3 (stages/solve_contacts.hpp).

#include <cstdint>
#include <vector>

#include "rigid/collision/contact.hpp"
#include "rigid/response/contact_solver.hpp"

namespace rigid::stages {

/// The buffers of contact_levels, kept by the caller so that a step does not allocate.
struct ContactLevelScratch {
  std::vector<std::uint32_t> start, fill;
  std::vector<BodyId> adjacent, queue;
};

// Contact levels for shock propagation: 0 for bodies the solver cannot move, then the
// breadth-first distance over contacts (ties broken by id order: deterministic); -1 if not
// connected to any immovable body.
template <Scalar T>
void contact_levels(const std::vector<ContactConstraint<T>>& constraints, const std::vector<SolverBody<T>>& bodies,
                    ContactLevelScratch& scratch, std::vector<int>& level) {
  const std::size_t n = bodies.size();
  level.assign(n, -1);
  scratch.start.assign(n + 1, 0);
  for (const auto& c : constraints) ++scratch.start[c.a + 1], ++scratch.start[c.b + 1];
  for (std::size_t i = 0; i < n; ++i) scratch.start[i + 1] += scratch.start[i];
  scratch.adjacent.resize(scratch.start[n]);
  scratch.fill.assign(scratch.start.begin(), scratch.start.end() - 1);
  for (const auto& c : constraints) scratch.adjacent[scratch.fill[c.a]++] = c.b, scratch.adjacent[scratch.fill[c.b]++] = c.a;
  scratch.queue.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (bodies[i].dyn.inv_mass == T(0) && scratch.start[i + 1] > scratch.start[i])
      level[i] = 0, scratch.queue.push_back(static_cast<BodyId>(i));
  for (std::size_t q = 0; q < scratch.queue.size(); ++q) {
    const BodyId u = scratch.queue[q];
    for (std::uint32_t k = scratch.start[u]; k < scratch.start[u + 1]; ++k) {
      const BodyId v = scratch.adjacent[k];
      if (level[v] < 0 && bodies[v].dyn.inv_mass > T(0)) level[v] = level[u] + 1, scratch.queue.push_back(v);
    }
  }
}

}  // namespace rigid::stages
