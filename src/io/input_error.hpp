// The error of a bad input: a usage error, a bad file or a bad value. The command line maps
// it to exit code 2 (app/cli_error.hpp); the libraries throw it with a message that says what
// is wrong, where (file, line, column, key or flag) and how to fix it.
#pragma once

#include <stdexcept>
#include <string>

namespace pmbc::io {

//! A usage or input error: what is wrong, where, and how to fix it. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace pmbc::io
