// The work-precision sweep in float with the quaternion representation (sweep.hpp).
#include "sweep.hpp"

namespace rigid::bench {
template void sweep<QuaternionOrientation<float>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
}
