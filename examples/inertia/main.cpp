// inertia FILE.obj|FILE.stl [--density RHO] [--shell] [--json] [--weld TOL] [--flip]
//                           [--degenerate drop|reject] [--compound]
//
// Mass properties of the solid a triangle mesh bounds (or, with --shell, of a thin shell of
// uniform surface density on it): volume, mass, centre of mass, inertia tensor about the
// centre of mass in the file's axes, principal moments (ascending) and principal axes (the
// columns of a rotation matrix). Units are the file's: metres give m^3, kg, kg m^2.
//
// Reading and checking (rigid/io/read_options.hpp, rigid/mesh/validation.hpp): corners with
// identical coordinates are one vertex; --weld TOL also merges corners within TOL of each
// other (file units). Zero-area triangles are left out when the mesh is closed without them
// (--degenerate reject refuses them instead). A mesh wound inside out is refused unless
// --flip, which takes it flipped. Messages number facets (STL), faces (OBJ) and vertices as
// the file does, from 1, before welding; notes on what was dropped or flipped go to stderr.
//
// --compound reads an OBJ's o/g records as separate closed pieces (a convex decomposition, as
// V-HACD writes it), each validated on its own, so pieces may share faces; it prints the
// compound's mass properties (the exact sum of the pieces at the density) and its piece count
// (JSON key "pieces"). Not with --shell or --flip.
//
// --gltf OUT.glb writes the mesh as a glTF 2.0 binary: one fixed node, in the file's axes and
// units, no animation (there is no time here, so there is no --csv time series either).
#include <cctype>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/recording_options.hpp"
#include "rigid/collision/compound.hpp"
#include "rigid/debug/shape_mesh.hpp"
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

// "facet 3, facet 9" for the dropped triangles, as the file numbers them.
std::string input_triangles(const std::vector<std::size_t>& mesh_triangles, const rigid::MeshNumbering& numbering) {
  std::string out;
  for (std::size_t k = 0; k < mesh_triangles.size(); ++k)
    out += (k ? ", " : "") + rigid::detail::triangle_label(&numbering, mesh_triangles[k]);
  return out;
}

// --compound: the pieces' sum. Returns the exit code.
int print_compound(const std::string& file, const rigid::io::ReadOptions<T>& read, T density, bool reject_degenerate,
                   bool json, const std::string& gltf) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj")  // STL has no records to tell pieces apart
    throw rigid::InvalidArgument("--compound needs an OBJ file (its o/g records are the pieces), got '" + file + "'");
  const std::vector<rigid::MeshPiece<T>> pieces = rigid::io::read_obj_pieces<T>(file, read);
  rigid::PieceOptions options;
  options.degenerate = reject_degenerate ? rigid::DegeneratePolicy::reject : rigid::DegeneratePolicy::drop_if_closed;
  const rigid::Compound<T> compound = rigid::compound_from_pieces(pieces, options);
  const rigid::Shape<T> shape(compound);
  if (!gltf.empty()) {
    rigid::io::Recording rec;
    rec.add_body("compound " + std::filesystem::path(file).filename().string(), rigid::BodyType::fixed,
                 rigid::shape_mesh(shape), rigid::Pose<T>{});
    rigid::examples::write_gltf(rec, gltf);
  }
  const rigid::ShapeMassProperties<T> p = rigid::mass_properties(shape, rigid::Density<T>{density});
  const rigid::Mat3<T>& I = p.properties.I_body();
  const auto principal = rigid::principal_axes(I);
  std::size_t vertices = 0, triangles = 0, hulls = 0;
  for (const auto& c : compound.data->children) {
    const auto* hull = std::get_if<rigid::ConvexHull<T>>(&c.shape);
    hulls += hull ? 1 : 0;
    vertices += hull ? hull->data->vertices.size() : std::get<rigid::Mesh<T>>(c.shape).data->vertices.size();
    triangles += hull ? hull->data->triangles.size() : std::get<rigid::Mesh<T>>(c.shape).data->triangles.size();
  }
  if (json) {
    nlohmann::json out;
    out["pieces"] = pieces.size();
    out["convex_pieces"] = hulls;
    out["volume"] = p.volume;
    out["mass"] = p.properties.mass();
    out["com"] = {p.centre_of_mass.x(), p.centre_of_mass.y(), p.centre_of_mass.z()};
    out["inertia"] = rows(I);
    out["principal_moments"] = {principal.moments[0], principal.moments[1], principal.moments[2]};
    out["principal_axes"] = rows(principal.axes);
    out["vertices"] = vertices;  // over all pieces, after welding each
    out["triangles"] = triangles;
    std::cout << out.dump(2) << '\n';
    return 0;
  }
  std::printf("file:      %s (%zu pieces, %zu convex; %zu vertices, %zu triangles after welding)\n", file.c_str(),
              pieces.size(), hulls, vertices, triangles);
  std::printf("model:     compound of solid pieces, density %.12g kg/m^3\n", density);
  std::printf("pieces:    %zu\n", pieces.size());
  std::printf("volume:    %.15e m^3\n", p.volume);
  std::printf("mass:      %.15e kg\n", p.properties.mass());
  std::printf("com:       [% .15e % .15e % .15e] m\n", p.centre_of_mass.x(), p.centre_of_mass.y(), p.centre_of_mass.z());
  print_matrix("inertia about the centre of mass, file axes (kg m^2):", I);
  std::printf("principal moments (ascending, kg m^2): [%.15e %.15e %.15e]\n", principal.moments[0], principal.moments[1],
              principal.moments[2]);
  print_matrix("principal axes (columns, a rotation):", principal.axes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mass properties of a closed triangle mesh (OBJ or STL)"};
  app.footer(
      "Facets (STL), faces (OBJ) and vertices are named as numbered in the file: from 1, in file order,\n"
      "before welding (an STL's vertices are its corners in order: facet f has 3f-2, 3f-1, 3f).\n");
  std::string file;
  T density = 1, weld = 0;
  bool shell = false, json = false, flip = false, compound = false;
  std::string degenerate = "drop";
  rigid::examples::RecordingOptions record;
  app.add_option("FILE", file, "mesh file, .obj or .stl")->required();
  app.add_option("--density", density, "density: kg/m^3, or kg/m^2 with --shell (default 1)");
  app.add_flag("--shell", shell, "thin shell of uniform surface density instead of a solid");
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_option("--gltf", record.gltf, "write the mesh as a glTF 2.0 binary (.glb): one fixed node");
  app.add_option("--weld", weld,
                 "also merge corners closer than TOL (absolute, in the file's units, e.g. metres); default 0: "
                 "only corners with identical coordinates are one vertex")
      ->type_name("TOL");
  app.add_flag("--flip", flip,
               "accept a mesh wound inside out (negative signed volume) as if every triangle were flipped, and say "
               "so; default: refuse it. An inconsistently wound mesh is refused either way");
  app.add_option("--degenerate", degenerate,
                 "zero-area triangles: drop (default) leaves them out when the mesh stays closed and "
                 "consistently wound without them, else refuses it naming one; reject refuses any")
      ->check(CLI::IsMember({"drop", "reject"}));
  app.add_flag("--compound", compound,
               "OBJ only: each o/g record is a closed piece of its own (a convex decomposition); prints the "
               "compound's mass properties and piece count. Pieces may share faces")
      ->excludes("--shell")
      ->excludes("--flip");
  CLI11_PARSE(app, argc, argv);

  try {
    rigid::examples::require_gltf_writable(record.gltf);
    rigid::io::ReadOptions<T> read;
    read.weld_tolerance = weld;
    if (compound) return print_compound(file, read, density, degenerate == "reject", json, record.gltf);
    const rigid::io::NumberedMesh<T> input = rigid::io::read_mesh_numbered<T>(file, read);
    const rigid::TriangleMesh<T>& mesh = input.mesh;
    if (!record.gltf.empty()) {
      rigid::io::Recording rec;
      rec.add_body("mesh " + std::filesystem::path(file).filename().string(), rigid::BodyType::fixed, mesh,
                   rigid::Pose<T>{});
      rigid::examples::write_gltf(rec, record.gltf);
    }
    rigid::MeshMassOptions<T> options;
    options.density = density;
    options.distribution = shell ? rigid::MassDistribution::shell : rigid::MassDistribution::solid;
    options.inward = flip ? rigid::InwardPolicy::flip : rigid::InwardPolicy::reject;
    options.degenerate = degenerate == "reject" ? rigid::DegeneratePolicy::reject : rigid::DegeneratePolicy::drop_if_closed;
    options.numbering = &input.numbering;
    const auto p = rigid::mesh_mass_properties(mesh, options);
    const auto principal = rigid::principal_axes(p.inertia);
    if (!p.dropped.empty())
      std::fprintf(stderr, "inertia: note: left out %zu zero-area triangle%s (%s); the mesh is closed without them\n",
                   p.dropped.size(), p.dropped.size() > 1 ? "s" : "", input_triangles(p.dropped, input.numbering).c_str());
    if (p.flipped)
      std::fprintf(stderr, "inertia: note: the mesh is wound inside out (signed volume %.15e); it was taken flipped (--flip)\n",
                   p.signed_volume);

    if (json) {
      nlohmann::json out;
      out["volume"] = p.volume;
      out["mass"] = p.mass;
      out["com"] = {p.com.x(), p.com.y(), p.com.z()};
      out["inertia"] = rows(p.inertia);
      out["principal_moments"] = {principal.moments[0], principal.moments[1], principal.moments[2]};
      out["principal_axes"] = rows(principal.axes);  // row i, column j: component i of axis j
      out["vertices"] = mesh.vertices.size();        // after welding
      out["triangles"] = mesh.triangles.size();
      out["flipped"] = p.flipped;
      out["signed_volume"] = p.signed_volume;  // as wound: -volume when flipped
      nlohmann::json dropped = nlohmann::json::array();  // as the file numbers them
      for (const std::size_t t : p.dropped) dropped.push_back(input.numbering.triangle[t]);
      out["dropped_triangles"] = dropped;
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
    std::fprintf(stderr, "inertia: invalid mesh in '%s' (%s): %s%s\n", file.c_str(),
                 std::string(rigid::to_string(e.defect())).c_str(), e.what(),
                 e.defect() == rigid::MeshDefect::inward_orientation ? "; --flip takes it flipped" : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inertia: %s\n", e.what());
  }
  return 1;
}
