// A scenario file (task knowledge as data, client/sequencer/scenario.hpp) through
// loadScenario: a scenario whose every event leads somewhere, or
// InvalidInput naming the file.
#include "base/errors.hpp"
#include "client/sequencer/scenario.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fv::fuzz::scratchFile(data, size, ".json");
  try {
    const fv::Scenario s = fv::loadScenario(path);
    for (const fv::Phase& p : s.phases) {
      if (!p.operations.count(p.start)) fv::fuzz::finding("a phase starts at an operation it does not have");
      for (const auto& [id, op] : p.operations)
        for (const auto& [event, target] : op.next)
          if (target != fv::kSucceed && target != fv::kFail && !p.operations.count(target))
            fv::fuzz::finding("an event leads to an operation the phase does not have");
    }
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
