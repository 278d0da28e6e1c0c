// The work-precision sweep in double with the quaternion representation (sweep.hpp).
#include "sweep.hpp"

namespace rigid::bench {
template void sweep<QuaternionOrientation<double>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
}
