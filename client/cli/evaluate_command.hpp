#pragma once
// `friend-vision evaluate`: the paper's Table 1 on the synthetic FRIEND
// scenes. The vision cycle (container ROI, closed-loop segmentation, metric
// features) against the scenes' ground truth, under every lighting: in
// process, or with `--naming` through the skills of a naming service by the
// Sequencer's own calls (client/skill_client/skill_calls.hpp). Both compute each step
// with the one definition of skills/cycle/vision_cycle.hpp, so they print the
// same table.
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/skill_client/skills_address.hpp"

namespace fv {

struct EvaluateRequest {
  std::vector<std::string> scenes;     ///< empty: every built-in scene
  std::vector<std::string> lightings;  ///< empty: every lighting
  bool json = false;
  /// Also the JSON into this file ("": none), beside the table: one
  /// evaluation, both forms.
  std::string jsonFile;
  /// Its naming service: compute every cycle by the skills served there;
  /// empty: in process.
  SkillsAddress address;
  int timeoutMs = 20000;        ///< per skill call
  /// The objects as their classes' shapes in the robot's frame against
  /// the truth (Reconstruct), every scene straight and from the rack,
  /// instead of Table 1.
  bool shapes = false;
};

/// One object's reconstruction against its truth, base frame.
struct ShapeEvaluation {
  std::string scene, lighting, object, cls, shape;
  bool reconstructed = false;
  std::string failure;               ///< why not, or the range it fails
  double positionErrorMm = 0;        ///< the shape frame's origin
  double axisErrorDegrees = 0;
  std::vector<double> dimensions, truthDimensions;  ///< metres
  double worstPointErrorMm = 0;      ///< the class's feature points
  int parameters = 0, withinTwoSigma = 0;  ///< position x y z, dimensions, axis
};

/// The shapes' table: in process, or with `naming` over CORBA.
std::vector<ShapeEvaluation> evaluateShapes(const EvaluateRequest& request);
void printShapeTable(const std::vector<ShapeEvaluation>& rows, std::ostream& out);

/// One target object of one rendered scene.
struct Evaluation {
  std::string scene, lighting, object, cls;
  std::string measure;         ///< "height" or "length" (a handle lies down)
  bool found = false;
  std::string colour;
  int lo = 0, hi = 0;          ///< the interval found
  int sizePx = 0;              ///< the dominant blob's box height (or width)
  double sizeCm = 0.0;         ///< from stereo; 0 when not measured
  double truthCm = 0.0;
  std::string truthColour;
  double distance = 0.0;       ///< truth depth, metres
  double errorPercent() const;
};

struct ObjectTruth;

/// A row with only the truth filled in: the object, its class, the measure
/// (a handle's length, else the height) and its true size and colour.
Evaluation truthOf(const ObjectTruth& truth);
/// The objects a scenario looks for (not clutter, not the tray itself).
bool isEvaluationTarget(const ObjectTruth& object);

std::vector<Evaluation> evaluateScenes(const EvaluateRequest& request);
nlohmann::json toJson(const std::vector<Evaluation>& results);
void runEvaluate(const EvaluateRequest& request, std::ostream& out);
/// The table runEvaluate prints, with its summary lines.
void printEvaluationTable(const std::vector<Evaluation>& results, std::ostream& out);

}  // namespace fv
