// A container catalogue entry (skills/container_catalogue.hpp) through
// loadContainerSpec: an entry, or InvalidInput naming the file and key.
// OpenCV's FileStorage parses it; its own exceptions must not escape.
#include "fuzz/fuzz_support.hpp"
#include "skills/container_catalogue.hpp"
#include "skills/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fv::fuzz::scratchFile(data, size, ".yml");
  try {
    const fv::ContainerSpec spec = fv::loadContainerSpec(path);
    if (spec.name.empty()) fv::fuzz::finding("an entry without a name was accepted");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
