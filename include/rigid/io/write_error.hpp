#pragma once
/// @file
/// The exporters' error: a file that cannot be written. An InvalidArgument, since the caller
/// chose the path; the message names it and the system's reason.

#include "rigid/error.hpp"

namespace rigid::io {

/// A file that cannot be written (the exporters' error); the message names the path and the reason.
class WriteError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

}  // namespace rigid::io
