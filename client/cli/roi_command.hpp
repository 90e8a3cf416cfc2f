#pragma once
// `friend-vision roi`: DefineROI from the command line, by a container's
// model image (skills/roi/container.hpp) or by a clicked pixel (skills/roi/roi.hpp).
#include <iosfwd>
#include <optional>
#include <string>

namespace CLI { class App; }

namespace fv {

struct RoiRequest {
  std::string scene;                 ///< the image to find the ROI in
  std::string model;                 ///< the model image; empty with `pixel`
  std::optional<std::string> pixel;  ///< "X,Y": the click ROI instead
  std::string container;             ///< catalogue entry; empty: the model alone
  std::string catalogue;             ///< catalogue folder; empty: the shipped one, fv::catalogueDir()
  bool json = false;
};

/// Prints the ROI. InvalidInput (exit 2) for a missing or unreadable image,
/// a grey scene for a click, an unknown container; NotFound (exit 1) with
/// the search's figures when the model or object is not there.
void runRoi(const RoiRequest& request, std::ostream& out);

/// Adds `roi` to the CLI.
void addRoiCommand(CLI::App& app);

}  // namespace fv
