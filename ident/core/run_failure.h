#pragma once
// A fit or simulation that could not produce a result (diverged, did not converge, solver error).
// Library code prefers returned statuses with a reason; commands turn a failed status into this
// exception, which the command line prints and maps to exit code 3.

#include <stdexcept>
#include <string>

namespace hydroid {

class RunFailure : public std::runtime_error {
 public:
  explicit RunFailure(const std::string& reason) : std::runtime_error(reason) {}
};

}  // namespace hydroid
