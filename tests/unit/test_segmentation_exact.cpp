// Whole segmentations pinned to the last bit: a faster hueCodes, one-pass
// characteristic or robust rule must give exactly the recorded results,
// so that speed never changes an answer. Each case's Segmentation -
// characteristic, minima, every object's interval, I, mask and blob
// features, every rejected minimum and its reason - is hashed and compared
// with tests/fixtures/segmentation_digests.txt. A change meant to change
// results writes that file again with
//   FV_WRITE_DIGESTS=tests/fixtures/segmentation_digests.txt test_segmentation_exact
// and only the cases it meant to change may differ in it (docs/results.md
// says which results moved, and why).
// Cases: real photos (whole, ROIs, re-lit), the synthetic fridge under
// every light, random images; robust, paper and open-loop modes, and other
// widths and options.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "smarties_truth.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

/// FNV-1a over the bytes of everything a Segmentation holds.
class Digest {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ p[i]) * 0x100000001b3ull;
  }
  template <typename T>
  void value(const T& v) { bytes(&v, sizeof v); }  // doubles by their bits
  void text(const std::string& s) { value(s.size()); bytes(s.data(), s.size()); }
  void rect(const cv::Rect& r) { value(r.x); value(r.y); value(r.width); value(r.height); }
  void interval(const HueInterval& i) { value(i.lo); value(i.hi); }
  void mask(const cv::Mat& m) {
    value(m.rows); value(m.cols); value(m.type());
    for (int y = 0; y < m.rows; ++y) bytes(m.ptr(y), m.cols * m.elemSize());
  }
  std::uint64_t result() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

void addBlob(Digest& d, const Blob& b) {
  d.value(b.area); d.rect(b.bbox); d.value(b.centroid.x); d.value(b.centroid.y); d.value(b.dominant);
  const cv::Moments& m = b.moments;
  for (double v : {m.m00, m.m10, m.m01, m.m20, m.m11, m.m02, m.m30, m.m21, m.m12, m.m03, m.mu20, m.mu11, m.mu02,
                   m.mu30, m.mu21, m.mu12, m.mu03, m.nu20, m.nu11, m.nu02, m.nu30, m.nu21, m.nu12, m.nu03})
    d.value(v);
  for (double v : b.hu) d.value(v);
}

/// "<hash> <objects>": the hash of all of it, and the objects in words so
/// that a difference in the fixture file says where to look.
std::string digestOf(const Segmentation& s) {
  Digest d;
  d.rect(s.roi); d.value(static_cast<int>(s.mode)); d.value(s.width);
  d.value(s.gains.blue); d.value(s.gains.green); d.value(s.gains.red);
  d.value(s.limits.enabled); d.value(s.limits.minSaturation); d.value(s.limits.minIntensity);
  d.value(s.whiteLevel);
  for (const CharacteristicSample& c : s.characteristic) {
    d.value(c.increment); d.interval(c.interval); d.value(c.segmented); d.value(c.surrounded); d.value(c.uncertainty);
  }
  for (int m : s.minima) d.value(m);
  std::ostringstream words;
  for (const SegmentedObject& o : s.objects) {
    d.value(o.increment); d.interval(o.interval); d.value(o.uncertainty); d.text(o.colour); d.mask(o.mask);
    d.value(o.blobs.size());
    for (const Blob& b : o.blobs) addBlob(d, b);
    words << " " << o.colour << toString(o.interval) << ":" << o.area();
  }
  for (const RejectedMinimum& r : s.rejected) { d.value(r.increment); d.interval(r.interval); d.text(r.reason); }
  std::ostringstream out;
  out << std::hex << d.result() << std::dec << words.str() << " rejected:" << s.rejected.size();
  return out.str();
}

struct Case {
  std::string name;
  cv::Mat image;
  cv::Rect roi;
  SegmentationOptions options;
};

cv::Rect whole(const cv::Mat& image) { return {0, 0, image.cols, image.rows}; }

/// smarties.png under a lamp: brightness, gamma, channel gains (clipped).
using test::relit;

SegmentationOptions mode(SegmentationMode m) {
  SegmentationOptions o;
  o.mode = m;
  return o;
}

void addModes(std::vector<Case>& cases, const std::string& name, const cv::Mat& image, const cv::Rect& roi) {
  cases.push_back({name + "/robust", image, roi, {}});
  cases.push_back({name + "/paper", image, roi, mode(SegmentationMode::Paper)});
  cases.push_back({name + "/open-loop", image, roi, mode(SegmentationMode::OpenLoop)});
}

std::vector<Case> allCases() {
  std::vector<Case> cases;
  const cv::Mat smarties = test::sampleImage("smarties.png");
  addModes(cases, "smarties", smarties, whole(smarties));
  addModes(cases, "smarties-roi", smarties, {100, 80, 180, 150});
  cases.push_back({"smarties-corner", smarties, {0, 0, 3, 3}, {}});
  cases.push_back({"smarties-dim", relit(smarties, 0.5, 1.0, 1.0, 1.0), whole(smarties), {}});
  cases.push_back({"smarties-bright", relit(smarties, 1.3, 1.0, 1.0, 1.0), whole(smarties), {}});
  cases.push_back({"smarties-gamma060", relit(smarties, 1.0, 0.6, 1.0, 1.0), whole(smarties), {}});
  cases.push_back({"smarties-gamma125", relit(smarties, 1.0, 1.25, 1.0, 1.0), whole(smarties), {}});
  cases.push_back({"smarties-warm", relit(smarties, 1.0, 1.0, 1.2, 0.75), whole(smarties), {}});
  cases.push_back({"smarties-cool", relit(smarties, 1.0, 1.0, 0.8, 1.25), whole(smarties), {}});
  {
    SegmentationOptions o;
    o.width = 7;
    cases.push_back({"smarties-width7", smarties, whole(smarties), o});
    o.width = 33;
    cases.push_back({"smarties-width33", smarties, whole(smarties), o});
    o = {};
    o.removeColourCast = false;
    cases.push_back({"smarties-warm-as-is", relit(smarties, 1.0, 1.0, 1.2, 0.75), whole(smarties), o});
    o = {};
    o.achromatic.enabled = false;
    cases.push_back({"smarties-no-achromatic", smarties, whole(smarties), o});
    o = {};
    o.seed = HueInterval{100, 120};
    cases.push_back({"smarties-seed-blue", smarties, whole(smarties), o});
  }
  for (const char* name : {"aloeL.jpg", "box_in_scene.png", "baboon.jpg", "fruits.jpg", "HappyFish.jpg",
                           "building.jpg"}) {
    const cv::Mat image = test::sampleImage(name);
    cases.push_back({std::string(name) + "/robust", image, whole(image), {}});
    cases.push_back({std::string(name) + "/paper", image, whole(image), mode(SegmentationMode::Paper)});
  }
  const Scene fridge = loadBuiltinScene("fridge");
  for (const std::string& lighting : lightingNames()) {
    const RenderedScene r = renderScene(fridge, lightingByName(lighting));
    cases.push_back({"fridge-" + lighting, r.left, whole(r.left), {}});
    const cv::Rect box = r.truth.containerBoxLeft & whole(r.left);
    cases.push_back({"fridge-box-" + lighting, r.left, box, {}});
  }
  cv::RNG rng(1010);
  for (int trial = 0; trial < 6; ++trial) {
    cv::Mat small(8 + trial * 5, 10 + trial * 6, CV_8UC3), image;
    rng.fill(small, cv::RNG::UNIFORM, 0, 256);
    cv::resize(small, image, {small.cols * 9, small.rows * 9}, 0, 0, trial % 2 ? cv::INTER_NEAREST : cv::INTER_LINEAR);
    cv::Mat noise(image.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 3 + trial);
    image += noise;
    addModes(cases, "random" + std::to_string(trial), image, whole(image));
  }
  return cases;
}

std::map<std::string, std::string> readDigests(const std::string& path) {
  std::map<std::string, std::string> digests;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab != std::string::npos) digests[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return digests;
}

TEST(SegmentationExact, EveryCaseGivesTheSameSegmentationToTheLastBit) {
  const std::vector<Case> cases = allCases();
  if (const char* out = std::getenv("FV_WRITE_DIGESTS")) {
    std::ofstream file(out);
    for (const Case& c : cases) file << c.name << '\t' << digestOf(segment(c.image, c.roi, c.options)) << '\n';
    GTEST_SKIP() << "wrote " << cases.size() << " digests to " << out;
  }
  const auto expected = readDigests(test::fixture("segmentation_digests.txt"));
  ASSERT_EQ(expected.size(), cases.size()) << "the fixture is for another list of cases";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(expected.count(c.name));
    EXPECT_EQ(digestOf(segment(c.image, c.roi, c.options)), expected.at(c.name));
  }
}

}  // namespace
}  // namespace fv
