#pragma once
// `friend-vision demo`, the main job: the whole distributed system on this
// machine. A private omniNames on a free loopback port, each skill server a
// process of its own, the Sequencer running serve-a-drink on the synthetic
// fridge, the answer and the features beside the ground truth and the
// paper's Table 1; the World Model file and a report are left behind, and
// every process it started is stopped by its pid, on Ctrl-C or an error too.
namespace CLI { class App; }

namespace fv {

void addDemoCommand(CLI::App& app);

}  // namespace fv
