#pragma once
// The two error types of friend-vision, after BehaviorTree.CPP's split:
// one for misuse (the caller broke a contract), one for run-time failure
// (the inputs were fine but the work could not be done).
#include <stdexcept>
#include <string>

namespace fv {

/// The caller passed something that breaks the contract: a non-colour image,
/// a ROI outside the image, a width out of range, an unknown name. The
/// message says what was expected and what came.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Valid inputs, but the work failed: no object found, a device that does
/// not answer, a file that cannot be written.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A RuntimeFailure meaning "looked for it and it is not there".
class NotFound : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};

}  // namespace fv
