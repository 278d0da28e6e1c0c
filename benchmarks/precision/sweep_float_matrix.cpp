// The work-precision sweep in float with the matrix representation (sweep.hpp).
#include "sweep.hpp"

namespace rigid::bench {
template void sweep<MatrixOrientation<float>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
}
