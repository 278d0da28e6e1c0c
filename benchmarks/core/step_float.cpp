// free_bodies/float/...: see free_bodies.hpp.
#include "free_bodies.hpp"

namespace {
const bool registered = rigid::bench::register_free_bodies<rigid::MatrixOrientation<float>>("float", "matrix") &&
                        rigid::bench::register_free_bodies<rigid::QuaternionOrientation<float>>("float", "quaternion");
}
