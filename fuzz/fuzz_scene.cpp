// A scene description (camera/simulator/scene.hpp, the synthetic camera's world)
// through parseScene: a scene, or InvalidInput naming the key.
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fv::parseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz input");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
