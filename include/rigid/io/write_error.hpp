#pragma once
// The exporters' error: a file that cannot be written. An InvalidArgument, since the caller
// chose the path; the message names it and the system's reason.

#include "rigid/error.hpp"

namespace rigid::io {

class WriteError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

}  // namespace rigid::io
