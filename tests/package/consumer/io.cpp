// rigid::io as a user sees it: a tetrahedron read from OBJ text.
#include <cstdio>

#include <rigid/io/obj_reader.hpp>

int main() {
  const auto mesh = rigid::io::parse_obj<double>("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  if (mesh.vertices.size() != 4 || mesh.triangles.size() != 4) {
    std::printf("consumer_io: %zu vertices, %zu triangles\n", mesh.vertices.size(), mesh.triangles.size());
    return 1;
  }
  std::printf("consumer_io: ok (%zu triangles)\n", mesh.triangles.size());
  return 0;
}
