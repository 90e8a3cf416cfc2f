#pragma once
// Where friend-vision's data is at run time, found relative to the running
// program, never through a source path compiled in, so that a build tree,
// an installed copy and a copied binary all find the same files.
//
//   build tree:  build/friend-vision, build/tests/test_*  -> build/share/friend-vision
//   installed:   PREFIX/bin/friend-vision                 -> PREFIX/share/friend-vision
//
// The build copies skills/containers, skills/classes, client/sequencer/scenarios and camera/simulator/scenes
// there (the fv_data target); `cmake --install` puts them beside the program.
#include <string>

namespace fv {

/// The data folder: $FRIEND_VISION_SHARE when it is set and not empty (it
/// must then be a folder: it is never silently ignored), else the first
/// existing of <folder of the program>/share/friend-vision and <folder of
/// the program>/../share/friend-vision. RuntimeFailure naming every folder
/// tried, and the variable, when there is none.
std::string shareDir();

/// shareDir()/containers: the container catalogue of DefineROI.
std::string catalogueDir();

/// shareDir()/classes: the class models the World Model holds.
std::string classDir();

/// shareDir()/scenarios: the Sequencer's shipped scenarios.
std::string scenarioDir();

/// $FRIEND_VISION_SCENES when set and not empty, else shareDir()/scenes:
/// the built-in synthetic scenes.
std::string sceneDir();

/// $FRIEND_VISION_DATA when set and not empty, else the folder where
/// scripts/setup puts Debian's opencv-doc sample photos (the FV_SAMPLE_DIR
/// CMake cache variable, /var/cache/friend-vision/opencv-doc by default)
/// when it exists, else shareDir()/models: the model images of the
/// catalogue (box.png), copied there by the build for an installed copy.
std::string sampleDir();

}  // namespace fv
