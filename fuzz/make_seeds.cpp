// Writes the seed inputs of the fuzz targets into fuzz/seeds/<target>/:
// real requests (the CDR of images, masks, segmentations and looks made
// from an opencv-doc photo) and the shipped data files. Run it again when
// the IDL changes (scripts/fuzz --seeds); the seeds are kept in the tree.
//   fv_fuzz_seeds SOURCE_DIR
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "camera/calibration.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "fuzz/fuzz_support.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "skills/features/object_features.hpp"
#include "skills/segmentation/segmentation.hpp"

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;
using namespace fv;

namespace {
fs::path seedsOf(const fs::path& source, const std::string& target) {
  const fs::path folder = source / "fuzz" / "seeds" / target;
  fs::create_directories(folder);
  return folder;
}

void write(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
  std::cout << file.string() << " (" << bytes.size() << " bytes)\n";
}

void copyFolder(const fs::path& from, const fs::path& to, const std::string& extension) {
  for (const auto& entry : fs::directory_iterator(from))
    if (entry.path().extension() == extension) fs::copy_file(entry.path(), to / entry.path().filename(),
                                                             fs::copy_options::overwrite_existing);
}

V::Look lookOf(const cv::Mat& image, const Segmentation& seg) {
  V::Look look{};
  look.stamp = corba::toIdl(std::chrono::system_clock::time_point(std::chrono::seconds(1765800000)));
  look.key = "seed host 1 look 1";
  look.source = "AcquireStereo";
  look.calibrationId = "synthetic";
  look.width = image.cols;
  look.height = image.rows;
  look.region.box = corba::toIdl(seg.roi);
  look.region.source = V::FROM_CONTAINER;
  look.region.container = "tray";
  look.region.method = V::CONFIRM;
  look.segmented = corba::inlineSegmentation(corba::toIdl(seg));
  const std::vector<ObjectFeatures> features = planarFeatures(seg);
  look.features.length(static_cast<CORBA::ULong>(features.size()));
  for (std::size_t k = 0; k < features.size(); ++k) look.features[k] = corba::toIdl(features[k]);
  look.classes.length(1);
  look.classes[0] = "cup";
  return look;
}

void writeRequestSeeds(const fs::path& source) {
  const cv::Mat photo = cv::imread((fs::path(sampleDir()) / "smarties.png").string());
  if (photo.empty()) throw std::runtime_error("no smarties.png in " + sampleDir() + " (run scripts/setup)");
  cv::Mat small, grey;
  cv::resize(photo, small, {64, 48}, 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
  write(seedsOf(source, "image") / "smarties-64x48-bgr", fuzz::toCdr(corba::toIdl(small)));
  write(seedsOf(source, "image") / "smarties-64x48-grey", fuzz::toCdr(corba::toIdl(grey)));

  const cv::Rect roi({0, 0}, photo.size());
  const Segmentation seg = segment(photo, roi);
  for (std::size_t k = 0; k < seg.objects.size() && k < 3; ++k) {
    const std::string size{char(roi.width & 0xff), char(roi.width >> 8), char(roi.height & 0xff),
                           char(roi.height >> 8)};  // little-endian, as fuzz_mask reads it
    write(seedsOf(source, "mask") / ("smarties-object-" + std::to_string(k)),
          size + fuzz::toCdr(corba::toIdlMask(seg.objects[k].mask)));
  }
  write(seedsOf(source, "segmentation") / "smarties-roi", fuzz::toCdr(corba::toIdl(seg)));
  write(seedsOf(source, "store_look") / "smarties-tray", fuzz::toCdr(lookOf(photo, seg)));
}

void writeFileSeeds(const fs::path& source) {
  copyFolder(source / "client" / "sequencer" / "scenarios", seedsOf(source, "scenario"), ".json");
  copyFolder(source / "skills" / "containers", seedsOf(source, "catalogue"), ".yml");
  copyFolder(source / "skills" / "classes", seedsOf(source, "class_model"), ".yml");
  copyFolder(source / "camera" / "simulator" / "scenes", seedsOf(source, "scene"), ".json");
  saveCalibration(syntheticCalibration(), (seedsOf(source, "calibration") / "synthetic.yml").string());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fv_fuzz_seeds SOURCE_DIR\n";
    return 2;
  }
  writeRequestSeeds(argv[1]);
  writeFileSeeds(argv[1]);
  return 0;
}
