#pragma once
// What a user of FRIEND II's HMI can ask, in one home for both faces of the
// HMI: the CLI (`ask`, `click`) and the web page (`hmi`, client/hmi/hmi_server.hpp).
//   - the object under a pixel of the left image: DefineROI.fromPixel, the
//     closed-loop segmentation of that ROI, and the objects' features
//     (size in cm when stereo measured them);
//   - what the World Model knows: "is there a bottle in the fridge?".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "client/cycle/cycle_skills.hpp"
#include "client/sequencer/scenario.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "idl/friend_vision.hh"

namespace fv {

/// One click's answer: the ROI DefineROI defined around the pixel, its
/// segmentation, and per segmented object its features (same order; the
/// list may be shorter when ExtractFeatures found fewer).
struct ClickResult {
  cv::Point pixel;
  ClickRoi roi;
  CycleSegmentation segmentation;
  std::vector<ObjectFeatures> features;
  std::vector<std::string> classes;  ///< per feature, "" when no class fits
};

/// The object under `pixel` of `pair`'s left image (DefineROI.fromPixel,
/// segment, extract through `skills`), classified with
/// `classes` (a scenario's object classes). NotFound when nothing
/// is there; InvalidInput when the pixel is outside the image.
ClickResult clickObject(CycleSkills& skills, const CyclePair& pair, cv::Point pixel,
                        const std::vector<ObjectClass>& classes, const CallBudget& budget);

/// The object of `click` under its pixel (its mask holds the pixel), else
/// its first object; -1 when nothing was segmented.
int objectUnderClick(const ClickResult& click);

/// `click` for the page: ROI, the segmentation as `segment --json` prints
/// it (the characteristic I(i), n(i) of the paper's Figure 5 included), and
/// per object its outline, box, label, interval, colour, class and size.
nlohmann::json toJson(const ClickResult& click);

/// The stored objects of `objectClass` the World Model servant knows, in
/// `container` ("" for anywhere), at most `limit`.
FRIEND::Vision::StoredObjects storedObjectsOfClass(SkillDirectory& skills, const std::string& objectClass,
                                                   const std::string& container, int limit,
                                                   const CallBudget& budget);

/// "a green bottle is in the fridge at (x, y, z) m, 27.6 cm high, seen 3 s ago"
std::string sentence(const FRIEND::Vision::StoredObject& o, const std::string& where);
nlohmann::json toJson(const FRIEND::Vision::StoredObject& o);

/// The object classes of a scenario (shipped name or file): what a click
/// is classified by (serve-a-drink's for the fridge; the shipped scenarios'
/// classes overlap, a green book and a green bottle, so one is chosen).
std::vector<ObjectClass> objectClassesOf(const std::string& scenario);

}  // namespace fv
