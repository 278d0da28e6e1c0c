#pragma once
// What every fuzz target does with a mesh it obtained: validation, mass properties in each
// configuration and the principal frame, with the invariants an accepted mesh must satisfy.
// Internal to fuzz/.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <typeinfo>

#include "rigid/error.hpp"
#include "rigid/mesh/all.hpp"

namespace rigid::fuzz::detail {

// A finding: print what was wrong and abort, so that libFuzzer (or the driver's caller)
// records the input.
[[noreturn]] inline void fail(const char* what, const char* detail = "") {
  std::fprintf(stderr, "rigid fuzz finding: %s %s\n", what, detail);
  std::fflush(stderr);
  std::abort();
}
#define RIGID_FUZZ_REQUIRE(condition) \
  do {                                \
    if (!(condition)) ::rigid::fuzz::detail::fail("invariant broken:", #condition); \
  } while (false)

// Runs f; rejection with the library's InvalidArgument or NumericalError is an answer, any
// other exception is a finding. Returns whether f completed.
template <typename F>
bool accepted(F&& f) {
  try {
    f();
    return true;
  } catch (const LogicError& e) {
    fail("LogicError (an internal check failed):", e.what());
  } catch (const InvalidArgument&) {
    return false;
  } catch (const NumericalError&) {
    return false;
  } catch (const std::exception& e) {
    fail(typeid(e).name(), e.what());
  } catch (...) {
    fail("a non-standard exception");
  }
}

template <Scalar T>
void check_mesh(const TriangleMesh<T>& mesh) {
  for (const InwardPolicy policy : {InwardPolicy::reject, InwardPolicy::flip}) {
    MeshValidation<T> v;
    if (!accepted([&] { v = validate_solid(mesh, policy); })) continue;
    RIGID_FUZZ_REQUIRE(std::isfinite(v.signed_volume) && std::abs(v.signed_volume) > v.volume_tolerance);
    RIGID_FUZZ_REQUIRE(v.inward == (v.signed_volume < T(0)));
    RIGID_FUZZ_REQUIRE(policy == InwardPolicy::flip || !v.inward);
    // Reversing every triangle negates each tetrahedron's a.(b x c) exactly (the cross
    // product's two products swap places), so the flipped mesh has exactly the opposite
    // signed volume.
    MeshValidation<T> w;
    RIGID_FUZZ_REQUIRE(accepted([&] { w = validate_solid(flipped(mesh), InwardPolicy::flip); }));
    RIGID_FUZZ_REQUIRE(w.signed_volume == -v.signed_volume);
    for (const MassDistribution distribution : {MassDistribution::solid, MassDistribution::shell}) {
      MeshMassOptions<T> options;
      options.inward = policy;
      options.distribution = distribution;
      MeshMassProperties<T> p;
      if (!accepted([&] { p = mesh_mass_properties(mesh, options); })) continue;
      RIGID_FUZZ_REQUIRE(p.volume > T(0) && p.flipped == v.inward);
      // An overflowing mesh may give non-finite moments; then the body must be refused.
      MassProperties<T> body = MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
      if (accepted([&] { body = p.mass_properties(); })) {
        RIGID_FUZZ_REQUIRE(std::isfinite(body.mass()) && body.mass() > T(0) && body.I_body().allFinite());
      }
      std::optional<PrincipalBody<T>> principal;
      if (accepted([&] { principal.emplace(make_principal_body(mesh, options)); })) {
        RIGID_FUZZ_REQUIRE(principal->mesh.triangles.size() == mesh.triangles.size());
        RIGID_FUZZ_REQUIRE(principal->mass_properties.mass() > T(0));
      }
    }
  }
}

}  // namespace rigid::fuzz::detail
