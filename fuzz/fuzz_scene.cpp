// A scene description (camera/scene.hpp, the synthetic camera's world)
// through parseScene: a scene, or InvalidInput naming the key.
#include "camera/scene.hpp"
#include "fuzz/fuzz_support.hpp"
#include "skills/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fv::parseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz input");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
