#pragma once
// Bad user input (configuration, URDF, meshes, recordings): always names the file, the
// field, what was expected and what was found. Thrown only at load time, never in the cycle.
#include <stdexcept>
#include <string>

namespace cellguard {

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cellguard
