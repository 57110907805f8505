// errors.hpp: the exceptions clshade throws. The library never prints and never exits;
// the CLI maps InputError to exit code 2 and DeviceError to exit code 3.
#pragma once

#include <stdexcept>
#include <string>

namespace clshade {

// Any clshade failure.
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Bad input: a scene, a mesh or a value. The message names the file, the JSON path or
// the value, and what is allowed.
class InputError : public Error {
  public:
    using Error::Error;
};

// An OpenCL or device failure. The message names the OpenCL call and the error name.
class DeviceError : public Error {
  public:
    using Error::Error;
};

// A kernel program failed to build; carries the build options and the build log.
class KernelBuildError : public DeviceError {
  public:
    KernelBuildError(const std::string& message, std::string options, std::string log)
        : DeviceError(message), options_(std::move(options)), log_(std::move(log)) {}
    const std::string& options() const { return options_; }
    const std::string& log() const { return log_; }

  private:
    std::string options_, log_;
};

}  // namespace clshade
