#include "idl/corba/wire_error.hpp"

namespace fv::corba {

WireRefusal::WireRefusal(V::ErrorCode code, std::string field, std::string limit, const std::string& reason)
    : InvalidInput(reason), code_(code), field_(std::move(field)), limit_(std::move(limit)) {}

bool retryable(V::ErrorCode code) {
  switch (code) {
    case V::CAMERA_FAILED:  // a camera that missed a frame may deliver the next
    case V::SKILL_BUSY:     // another caller's grab ends
    case V::PAIRS_LEASED:   // a cycle releases its pair, or its lease runs out
    case V::STORE_FAILED:   // the file may have room, or be unlocked, later
      return true;
    default:
      return false;
  }
}

std::string capped(const std::string& text, std::size_t maxBytes) {
  if (text.size() <= maxBytes) return text;
  // Cut at a character's first byte, never inside a UTF-8 sequence (its
  // continuation bytes are 10xxxxxx): a reader that checks UTF-8 (the HMI's
  // JSON) must get a whole text.
  std::size_t cut = maxBytes - 3;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

V::ErrorInfo errorInfo(V::ErrorCode code, const std::string& reason, const std::string& field,
                       const std::string& limit) {
  V::ErrorInfo info;
  info.code = code;
  info.field = capped(field, kMaxFieldBytes).c_str();
  info.limit = capped(limit, kMaxFieldBytes).c_str();
  info.retryable = retryable(code);
  info.reason = capped(reason, kMaxReasonBytes).c_str();
  return info;
}

V::ErrorInfo invalidInputInfo(const InvalidInput& e) {
  if (const auto* refusal = dynamic_cast<const WireRefusal*>(&e))
    return errorInfo(refusal->code(), refusal->what(), refusal->field(), refusal->limit());
  return errorInfo(V::BAD_VALUE, e.what());
}

}  // namespace fv::corba
