#pragma once
// The one exception type for bad input: the message names the input (file, line, sentence, field) and the
// offending value, so that a user can find and fix it. Programs catch it in main() and exit non-zero.
#include <stdexcept>
#include <string>

namespace rivermap {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rivermap
