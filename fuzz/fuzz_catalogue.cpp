// A container catalogue entry (skills/roi/container_catalogue.hpp) through
// loadContainerSpec: an entry, or InvalidInput naming the file and key.
// OpenCV's FileStorage parses it; its own exceptions must not escape.
#include "base/errors.hpp"
#include "fuzz/fuzz_support.hpp"
#include "skills/roi/container_catalogue.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fv::fuzz::scratchFile(data, size, ".yml");
  try {
    const fv::ContainerSpec spec = fv::loadContainerSpec(path);
    if (spec.name.empty()) fv::fuzz::finding("an entry without a name was accepted");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
