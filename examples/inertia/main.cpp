// inertia FILE.obj|FILE.stl [--density RHO] [--shell] [--json]
//
// Mass properties of the solid a triangle mesh bounds (or, with --shell, of a thin shell of
// uniform surface density on it): volume, mass, centre of mass, inertia tensor about the
// centre of mass in the file's axes, principal moments (ascending) and principal axes (the
// columns of a rotation matrix). Units are the file's: metres give m^3, kg, kg m^2.
//
// --gltf OUT.glb writes the mesh as a glTF 2.0 binary: one static node, in the file's axes and
// units, no animation (there is no time here, so there is no --csv time series either).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/recording_options.hpp"
#include "rigid/io/mesh_reader.hpp"
#include "rigid/mesh/mass_properties.hpp"
#include "rigid/mesh/principal_axes.hpp"

namespace {

using T = double;

nlohmann::json rows(const rigid::Mat3<T>& M) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) out.push_back({M(i, 0), M(i, 1), M(i, 2)});
  return out;
}

void print_matrix(const char* title, const rigid::Mat3<T>& M) {
  std::printf("%s\n", title);
  for (int i = 0; i < 3; ++i) std::printf("  [% .12e % .12e % .12e]\n", M(i, 0), M(i, 1), M(i, 2));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mass properties of a closed triangle mesh (OBJ or STL)"};
  std::string file;
  T density = 1;
  bool shell = false, json = false;
  rigid::examples::RecordingOptions record;
  app.add_option("FILE", file, "mesh file, .obj or .stl")->required();
  app.add_option("--density", density, "density: kg/m^3, or kg/m^2 with --shell (default 1)");
  app.add_flag("--shell", shell, "thin shell of uniform surface density instead of a solid");
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_option("--gltf", record.gltf, "write the mesh as a glTF 2.0 binary (.glb): one static node");
  CLI11_PARSE(app, argc, argv);

  try {
    rigid::examples::require_gltf_writable(record.gltf);
    const rigid::TriangleMesh<T> mesh = rigid::io::read_mesh<T>(file);
    if (!record.gltf.empty()) {
      rigid::io::Recording rec;
      rec.add_body("mesh " + std::filesystem::path(file).filename().string(), rigid::BodyType::fixed, mesh,
                   rigid::Pose<T>{});
      rigid::examples::write_gltf(rec, record.gltf);
    }
    rigid::MeshMassOptions<T> options;
    options.density = density;
    options.distribution = shell ? rigid::MassDistribution::shell : rigid::MassDistribution::solid;
    const auto p = rigid::mesh_mass_properties(mesh, options);
    const auto principal = rigid::principal_axes(p.inertia);

    if (json) {
      nlohmann::json out;
      out["volume"] = p.volume;
      out["mass"] = p.mass;
      out["com"] = {p.com.x(), p.com.y(), p.com.z()};
      out["inertia"] = rows(p.inertia);
      out["principal_moments"] = {principal.moments[0], principal.moments[1], principal.moments[2]};
      out["principal_axes"] = rows(principal.axes);  // row i, column j: component i of axis j
      std::cout << out.dump(2) << '\n';
      return 0;
    }
    std::printf("file:      %s (%zu vertices, %zu triangles after welding)\n", file.c_str(), mesh.vertices.size(),
                mesh.triangles.size());
    std::printf("model:     %s, density %.12g %s\n", shell ? "thin shell" : "solid", density,
                shell ? "kg/m^2" : "kg/m^3");
    std::printf("volume:    %.15e m^3\n", p.volume);
    std::printf("area:      %.15e m^2\n", p.area);
    std::printf("mass:      %.15e kg\n", p.mass);
    std::printf("com:       [% .15e % .15e % .15e] m\n", p.com.x(), p.com.y(), p.com.z());
    print_matrix("inertia about the centre of mass, file axes (kg m^2):", p.inertia);
    std::printf("principal moments (ascending, kg m^2): [%.15e %.15e %.15e]\n", principal.moments[0],
                principal.moments[1], principal.moments[2]);
    print_matrix("principal axes (columns, a rotation):", principal.axes);
    return 0;
  } catch (const rigid::InvalidMesh& e) {
    std::fprintf(stderr, "inertia: invalid mesh in '%s' (%s): %s\n", file.c_str(),
                 std::string(rigid::to_string(e.defect())).c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inertia: %s\n", e.what());
  }
  return 1;
}
