#pragma once
// What an IDL exception says besides its words (ErrorInfo, docs/idl.md,
// Errors): a code a program acts on, the field and the limit concerned,
// and whether the same call later can succeed. Checks of what came from
// the wire throw WireRefusal; the servants put every failure on the wire
// with errorInfo(), and clients read the code, never the words.
#include <cstddef>
#include <string>

#include "base/errors.hpp"
#include "idl/friend_vision.hh"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// Bad input from the wire, with its code, the field it was found in and
/// the limit it broke ("" when none).
class WireRefusal : public InvalidInput {
 public:
  WireRefusal(V::ErrorCode code, std::string field, std::string limit, const std::string& reason);
  V::ErrorCode code() const { return code_; }
  const std::string& field() const { return field_; }
  const std::string& limit() const { return limit_; }

 private:
  V::ErrorCode code_;
  std::string field_, limit_;
};

/// Whether a retry of the same call, later, can help: one answer a code.
bool retryable(V::ErrorCode code);

/// The ErrorInfo of a failure; every text is capped, so a value of a
/// megabyte that came from the wire is never echoed back whole.
V::ErrorInfo errorInfo(V::ErrorCode code, const std::string& reason, const std::string& field = "",
                       const std::string& limit = "");
/// The ErrorInfo of bad input: a WireRefusal's own code, field and limit;
/// BAD_VALUE for a check of the algorithms' (an unknown container, a crop
/// too complex to segment, a geometry that is not one).
V::ErrorInfo invalidInputInfo(const InvalidInput& e);

/// `text`, cut to at most `maxBytes` (a cut one ends in "...").
std::string capped(const std::string& text, std::size_t maxBytes);

/// Longest texts an ErrorInfo carries.
constexpr std::size_t kMaxReasonBytes = 1024;
constexpr std::size_t kMaxFieldBytes = 128;

}  // namespace fv::corba
