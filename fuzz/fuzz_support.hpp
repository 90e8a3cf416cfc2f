#pragma once
// What every fuzz target (fuzz/fuzz_*.cpp) shares: decoding the fuzzer's
// bytes as a request argument the way the ORB decodes it from the wire, and
// a file for the loaders, which read paths.
//
// The oracle of every target is the same: the code under test either
// returns a value that satisfies the target's checks, or throws the one
// typed error of its contract. Anything else (another exception, a
// sanitizer report, a failed check) escapes LLVMFuzzerTestOneInput and
// ends the process, which libFuzzer records as a crash and the replay
// test (fuzz/replay_main.cpp) as a failure.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <omniORB4/CORBA.h>

namespace fv::fuzz {

/// The ORB's run-time (code sets for strings) without any endpoint; once a
/// process, by fromCdr and toCdr themselves.
void initOrb();

/// A request body as the ORB's network stream holds it: a sequence length
/// is checked against the bytes there are before anything is allocated.
/// cdrMemoryStream's own check multiplies in 32 bits, so 2^30 four-byte
/// elements pass as 0 bytes and the decoder would allocate 4 GiB (a crafted
/// Segmentation or Look claims that many); on the wire a
/// message is bounded by giopMaxMsgSize in any case.
class RequestBody : public cdrMemoryStream {
 public:
  RequestBody(void* bytes, std::size_t size) : cdrMemoryStream(bytes, size) {}
  CORBA::Boolean checkInputOverrun(CORBA::ULong itemSize, CORBA::ULong nItems, omni::alignment_t align) override {
    const omni::ptr_arith_t at = omni::align_to(reinterpret_cast<omni::ptr_arith_t>(pd_inb_mkr), align);
    const omni::ptr_arith_t end = reinterpret_cast<omni::ptr_arith_t>(pd_inb_end);
    return at <= end && 1ull * itemSize * nItems <= end - at;
  }
};

/// `data` as the CDR encoding of T, as the ORB decodes an argument of a
/// request; nullopt when the ORB itself refuses it (MARSHAL, BAD_PARAM), as
/// it would before any servant saw the request.
template <class T>
std::optional<T> fromCdr(const std::uint8_t* data, std::size_t size) {
  initOrb();
  // CDR aligns to the buffer's address: copy to an 8-aligned one.
  std::vector<std::uint64_t> aligned(size / 8 + 1);
  std::memcpy(aligned.data(), data, size);
  RequestBody stream(aligned.data(), size);
  T value;
  try {
    value <<= stream;
  } catch (const CORBA::MARSHAL&) {
    return std::nullopt;
  } catch (const CORBA::BAD_PARAM&) {
    return std::nullopt;
  }
  return value;
}

/// The CDR encoding of `value` (the seeds of fuzz/make_seeds.cpp).
template <class T>
std::string toCdr(const T& value) {
  initOrb();
  cdrMemoryStream stream;
  value >>= stream;
  return std::string(static_cast<const char*>(stream.bufPtr()), stream.bufSize());
}

/// Writes `data` to this process's scratch file ending in `suffix` (the
/// loaders choose their parser by it) and returns its path.
std::string scratchFile(const std::uint8_t* data, std::size_t size, const std::string& suffix);

/// Ends the process naming the broken property: a finding.
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what);
  std::abort();
}

}  // namespace fv::fuzz
