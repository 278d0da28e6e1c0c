// free_bodies/double/...: see free_bodies.hpp.
#include "free_bodies.hpp"

namespace {
const bool registered = rigid::bench::register_free_bodies<rigid::MatrixOrientation<double>>("double", "matrix") &&
                        rigid::bench::register_free_bodies<rigid::QuaternionOrientation<double>>("double", "quaternion");
}
