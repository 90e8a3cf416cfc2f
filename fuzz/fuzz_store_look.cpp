// A Look to the World Model's storeLook, the one remote write: stored whole
// or answered InvalidArgument / StoreFailed, and never anything else (no
// INTERNAL, no std::exception escaping the servant). The World Model is a
// real SQLite file in the scratch folder, replaced now and then so that a
// long run does not grow it without end.
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "fuzz/fuzz_support.hpp"
#include "server/world_model_servant.hpp"

namespace V = ::FRIEND::Vision;

namespace {
constexpr int kStoresPerFile = 2000;

/// A World Model file of this process, replaced every kStoresPerFile
/// stores and removed when the process ends normally.
class ScratchWorldModel {
 public:
  fv::corba::WorldModelServant& get() {
    if (!servant_ || ++stores_ % kStoresPerFile == 0) {
      servant_.reset();
      removeFiles();
      servant_ = std::make_unique<fv::corba::WorldModelServant>(path_);
    }
    return *servant_;
  }
  ~ScratchWorldModel() {
    servant_.reset();
    removeFiles();
  }

 private:
  void removeFiles() {
    std::error_code ignored;
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix, ignored);
  }
  std::string path_ =
      (std::filesystem::temp_directory_path() / ("fv-fuzz-wm-" + std::to_string(getpid()) + ".sqlite")).string();
  std::unique_ptr<fv::corba::WorldModelServant> servant_;
  int stores_ = 0;
};

fv::corba::WorldModelServant& worldModel() {
  static ScratchWorldModel scratch;
  return scratch.get();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto look = fv::fuzz::fromCdr<V::Look>(data, size);
  // A held segmentation names a peer to fetch it from: a fuzzer sends
  // nothing to an address its bytes chose. The inline form is the input.
  if (!look || look->segmented._d() != V::INLINE_SEGMENTATION) return 0;
  try {
    V::StoredLook_var stored = worldModel().storeLook(*look);
    if (stored->objects.length() > look->segmented.whole().objects.length())
      fv::fuzz::finding("more objects stored than the look holds");
  } catch (const V::InvalidArgument&) {
  } catch (const V::FrameGone&) {
  } catch (const V::StoreFailed&) {
  }
  return 0;
}
