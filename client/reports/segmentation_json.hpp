#pragma once
// The JSON form of a segmentation, as `friend-vision segment --json` prints
// it (the keys are a contract: see docs/cli.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skills/segmentation/segmentation.hpp"

namespace fv {

nlohmann::json toJson(const Blob& blob);
nlohmann::json toJson(const CharacteristicSample& sample);
/// `maskPaths`: one per object, or empty when no masks were written.
nlohmann::json toJson(const Segmentation& segmentation,
                      const std::vector<std::string>& maskPaths = {});

}  // namespace fv
