// The work-precision sweep in double with the matrix representation (sweep.hpp).
#include "sweep.hpp"

namespace rigid::bench {
template void sweep<MatrixOrientation<double>>(const SweepRequest&, const std::string&, const std::string&, std::vector<SweepPoint>&);
}
