// What a hostile or broken caller sends to a real `serve` (every skill and
// the WorldModel, one process), each case answered the same way: a typed
// InvalidArgument that says what is wrong, found before anything large is
// allocated or computed, the skill left IDLE, nothing stored, and the
// server still serving afterwards with its memory where it was.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <omniORB4/CORBA.h>
#include <omniORB4/callDescriptor.h>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "skills/reconstruction/class_model.hpp"
#include "half_sent_requests.hpp"
#include "proc_files.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "served_skills.hpp"
#include "test_support.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

/// Freed memory AddressSanitizer keeps resident (its quarantine, 256 MiB
/// by default) in a server of the sanitized build (scripts/test
/// --sanitize): not growth of ours, so the bounds on what stays resident
/// after a call allow it there.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kQuarantineMiB = 256.0;
#else
constexpr double kQuarantineMiB = 0.0;
#endif

double residentMiB(pid_t pid) { return test::processStatus(pid).rssMiB; }
double peakResidentMiB(pid_t pid) { return test::processStatus(pid).hwmMiB; }

/// A `side` x `side` BGR image of 8x8 tiles of random colour: legal, but
/// thousands of blobs for every hue interval (a legal but expensive crop).
cv::Mat tiledNoise(int side) {
  cv::Mat tiles((side + 7) / 8, (side + 7) / 8, CV_8UC3);
  cv::RNG(11).fill(tiles, cv::RNG::UNIFORM, 0, 256);
  cv::Mat image;
  cv::resize(tiles, image, tiles.size() * 8, 0, 0, cv::INTER_NEAREST);
  return image(cv::Rect(0, 0, side, side)).clone();
}

int threadsOf(pid_t pid) { return test::processStatus(pid).threads; }

/// A segmentation of one object in a `width` x `height` ROI, its mask one
/// run of background: small on the wire whatever size it claims.
V::Segmentation claimedSegmentation(CORBA::Long width, CORBA::Long height) {
  V::Segmentation s{};
  s.roi = {0, 0, width, height};
  s.mode = V::ROBUST;
  s.width = 20;
  s.gains[0] = s.gains[1] = s.gains[2] = 1.0;
  s.limits = {true, 0.15, 30};
  s.whiteLevel = 0;
  s.objects.length(1);
  V::SegmentedObject& o = s.objects[0];
  o.increment = 40;
  o.interval = {40, 60};
  o.uncertainty = 0.2;
  o.colour = "green";
  o.mask.width = static_cast<CORBA::ULong>(width);
  o.mask.height = static_cast<CORBA::ULong>(height);
  o.mask.runs.length(1);
  o.mask.runs[0] = static_cast<CORBA::ULong>(1ull * width * height);
  o.blobs.length(1);
  o.blobs[0].area = 1;
  o.blobs[0].bbox = {0, 0, 1, 1};
  o.blobs[0].centroid = {0.5, 0.5};
  for (int k = 0; k < 7; ++k) o.blobs[0].central[k] = o.blobs[0].hu[k] = 0.0;
  o.blobs[0].dominant = true;
  return s;
}

class HostileInput : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    port = freeLoopbackPort();
    files = new test::ScratchDir("hostile-files");
    served = new test::ServedSkills("hostile", {"--db", db(), "--endpoint", "giop:tcp:127.0.0.1:" + std::to_string(port)});
  }
  static void TearDownTestSuite() {
    delete served;
    delete files;
  }
  void SetUp() override { ASSERT_TRUE(served->ready()) << "serve did not start"; }

  static std::string db() { return (files->path() / "world.db").string(); }
  template <class T>
  typename T::_ptr_type skill(const std::string& name) { return served->resolve<T>(name); }
  ChildProcess& server() { return served->server(); }
  /// A plain TCP connection to the server's endpoint; -1 when refused.
  static int connectToServer() { return test::connectTcp("127.0.0.1", port); }
  /// `call` must raise InvalidArgument with exactly `reason`.
  template <class Call>
  void expectRefused(Call&& call, const std::string& reason) {
    try {
      call();
      ADD_FAILURE() << "expected InvalidArgument: " << reason;
    } catch (const V::InvalidArgument& e) {
      EXPECT_EQ(std::string(e.info.reason.in()), reason);
    }
  }
  V::FeatureList* extract(const V::Segmentation& s) {
    V::ExtractFeatures_var features = skill<V::ExtractFeatures>("ExtractFeatures");
    const V::ImageInput black = corba::inlineImage(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
    return features->extract(corba::inlineSegmentation(s), black, black, {0, 0, 8, 8}, {0, 0, 0, 0});
  }

  static test::ScratchDir* files;  ///< the World Model file
  static test::ServedSkills* served;
  static int port;
};

test::ScratchDir* HostileInput::files = nullptr;
test::ServedSkills* HostileInput::served = nullptr;
int HostileInput::port = 0;

TEST_F(HostileInput, ASmallRequestClaimingAHugeRoiAllocatesNothing) {
  const double before = residentMiB(server().pid());
  // 46000 x 46000: 2 GB of mask if allocated before the check.
  expectRefused([&] { V::FeatureList_var never = extract(claimedSegmentation(46000, 46000)); },
                "a segmentation's ROI 46000x46000 at 0,0 is not inside an image of the limits (8192 a side, 8388608 "
                "pixels)");
  EXPECT_LT(residentMiB(server().pid()) - before, 64.0) << "the server's memory grew";
}

/// A request to `operation` whose body is `body` byte for byte: what no
/// stub of ours would send (omniORB's own call descriptor, its arguments
/// written as raw octets).
class RawRequest : public omniCallDescriptor {
 public:
  RawRequest(const char* operation, std::string body)
      : omniCallDescriptor(nullptr, operation, std::strlen(operation) + 1, 0, nullptr, 0, 0), body_(std::move(body)) {}
  void marshalArguments(cdrStream& s) override {
    s.put_octet_array(reinterpret_cast<const CORBA::Octet*>(body_.data()), static_cast<int>(body_.size()));
  }

 private:
  std::string body_;
};

/// The CDR of an inline segmentation of `samples` characteristic samples,
/// cut short by its last 4 bytes (the count of its rejected minima): the
/// ORB reads all of it but the end and answers MARSHAL.
std::string truncatedSegmentationInput(CORBA::ULong samples) {
  V::Segmentation s = claimedSegmentation(8, 8);
  s.characteristic.length(samples);
  for (CORBA::ULong k = 0; k < samples; ++k) s.characteristic[k] = {1, {0, 20}, 1, 1, 0.0};
  V::SegmentationInput input;
  input.whole(s);
  cdrMemoryStream stream;
  input >>= stream;
  std::string bytes(static_cast<const char*>(stream.bufPtr()), stream.bufSize());
  return bytes.substr(0, bytes.size() - 4);
}

// omniORB's generated code unmarshals a union's member into a new object
// and marks the union as holding it only after: a member cut short leaked
// whole, everything read of it (issue 23: up to a message's 32 MiB each
// request). 30 requests of 3.2 MB segmentations cut short now leave the
// server's memory as they found it.
TEST_F(HostileInput, AUnionMemberCutShortOnTheWireLeaksNothing) {
  V::ExtractFeatures_var features = skill<V::ExtractFeatures>("ExtractFeatures");
  const std::string body = truncatedSegmentationInput(100000);
  const auto send = [&] {
    RawRequest call("extract", body);
    try {
      features->_PR_getobj()->_invoke(call);
      ADD_FAILURE() << "expected MARSHAL";
    } catch (const CORBA::MARSHAL&) {
    }
  };
  send();  // the server's buffers for a request of this size, once
  const double before = residentMiB(server().pid());
  for (int k = 0; k < 30; ++k) send();
  const double grown = residentMiB(server().pid()) - before;
  RecordProperty("rss_growth_mib_after_30", std::to_string(grown));
  EXPECT_LT(grown, 32.0) << "30 requests of " << body.size() << " bytes, each cut short in a union's member";
  EXPECT_TRUE(server().running());
}

TEST_F(HostileInput, ManyObjectsOfALegalRoiCannotDecodeGigabytesOfMasks) {
  // Each object's mask is two runs on the wire but a whole ROI when
  // decoded; 180 of 2896x2896 is 1.5 GB.
  V::Segmentation s = claimedSegmentation(2896, 2896);
  s.objects.length(180);
  for (CORBA::ULong k = 1; k < 180; ++k) s.objects[k] = s.objects[0];
  const double before = residentMiB(server().pid());
  expectRefused([&] { V::FeatureList_var never = extract(s); },
                "a segmentation of 180 object masks of 2896x2896 is 1509626880 mask pixels: at most 67108864");
  EXPECT_LT(residentMiB(server().pid()) - before, 64.0) << "the server's memory grew";
}

TEST_F(HostileInput, AnEmptyRoiWithABlobIsInvalidNotInternalAndTheSkillStaysIdle) {
  V::Segmentation s = claimedSegmentation(8, 8);
  s.roi = {0, 0, 0, 0};
  expectRefused([&] { V::FeatureList_var never = extract(s); },
                "a segmentation's ROI 0x0 at 0,0 is not inside an image of the limits (8192 a side, 8388608 pixels)");
  V::ExtractFeatures_var features = skill<V::ExtractFeatures>("ExtractFeatures");
  EXPECT_EQ(features->state(), V::IDLE);
}

TEST_F(HostileInput, CoordinatesThatWouldWrapAreRefused) {
  V::Segmentation s = claimedSegmentation(8, 8);
  s.objects[0].blobs[0].bbox = {2147483600, 2147483600, 400, 400};
  expectRefused([&] { V::FeatureList_var never = extract(s); },
                "rectangle 400x400 at 2147483600,2147483600 reaches past the largest pixel position");
  s = claimedSegmentation(8, 8);
  s.objects[0].blobs[0].bbox = {6, 6, 4, 4};  // legal, but not inside the 8x8 ROI
  s.objects[0].blobs[0].centroid = {7, 7};
  expectRefused([&] { V::FeatureList_var never = extract(s); }, "object 0's blob 0 lies outside the ROI");
}

TEST_F(HostileInput, BlobAreasThatGiveNaNOrOverflowAreRefused) {
  for (const CORBA::Long area : {0, std::numeric_limits<CORBA::Long>::max()}) {
    V::Segmentation s = claimedSegmentation(8, 8);
    s.objects[0].blobs[0].area = area;
    expectRefused([&] { V::FeatureList_var never = extract(s); },
                  "a blob's area must be 1 to 8388608 pixels, got " + std::to_string(area));
  }
  V::Segmentation s = claimedSegmentation(8, 8);
  s.objects[0].blobs[0].centroid = {std::nan(""), 0.5};
  expectRefused([&] { V::FeatureList_var never = extract(s); }, "blob centroid x is not a finite number");
}

TEST_F(HostileInput, AGeometryNoCameraHasIsRefused) {
  V::ExtractFeatures_var features = skill<V::ExtractFeatures>("ExtractFeatures");
  const V::Segmentation s = claimedSegmentation(8, 8);
  expectRefused(
      [&] {
        const V::ImageInput black = corba::inlineImage(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
        V::FeatureList_var never = features->extract(corba::inlineSegmentation(s), black, black, {0, 0, 8, 8}, {1e-300, 4, 4, 0.12});
      },
      "focal length (px) must be 1 to 100000, got 1e-300");
}

TEST_F(HostileInput, NonsenseThatPassedTheRangesIsRefused) {
  // Found by a probe (issue 23): each was taken, and gave nonsense later.
  V::ExtractFeatures_var features = skill<V::ExtractFeatures>("ExtractFeatures");
  const V::ImageInput black = corba::inlineImage(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
  const V::Segmentation good = claimedSegmentation(8, 8);
  expectRefused(
      [&] { V::FeatureList_var never = features->extract(corba::inlineSegmentation(good), black, black, {0, 0, 8, 8}, {800, 1e5, -1e5, 0.12}); },
      "principal point x must be 0 to 8192, got 100000");
  for (const auto& [gains, reason] : std::vector<std::pair<std::array<double, 3>, std::string>>{
           {{0, 0, 0}, "colour gain must be 0.0625 to 16, got 0"}, {{-1e308, 1, 1}, "colour gain must be 0.0625 to 16, got -1e+308"}}) {
    V::Segmentation s = good;
    for (int c = 0; c < 3; ++c) s.gains[c] = gains[c];
    expectRefused([&] { V::FeatureList_var never = extract(s); }, reason);
  }
  V::ClosedLoopSegment_var segment = skill<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat crop(8, 8, CV_8UC3, cv::Scalar(0, 200, 0));
  for (const V::Rect& region : {V::Rect{-10, 0, 8, 8}, V::Rect{100000, 0, 8, 8}, V::Rect{-2147483647 - 1, 0, 8, 8}})
    expectRefused([&] { V::HeldSegmentation_var never = segment->segment(corba::inlineImage(crop), region, {V::ROBUST, 20, false, {0, 0}, false}); },
                  "the region to segment 8x8 at " + std::to_string(region.x) +
                      ",0 is not inside an image of the limits (8192 a side, 8388608 pixels)");
  EXPECT_EQ(segment->state(), V::IDLE);
}

/// Reconstruct of the claimed segmentation with `mount`, one class, `models`.
V::ObjectShapes* fitShapes(V::Reconstruct_ptr reconstruct, const V::Mount& mount, const V::ClassModelList& models,
                           CORBA::ULong classes) {
  const V::ImageInput black = corba::inlineImage(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
  V::FeatureList features;
  features.length(1);
  features[0] = corba::toIdl(ObjectFeatures{});
  V::Strings names;
  names.length(classes);
  for (CORBA::ULong k = 0; k < classes; ++k) names[k] = "bottle";
  return reconstruct->fitShapes(corba::inlineSegmentation(claimedSegmentation(8, 8)), black, black, {0, 0, 8, 8},
                                {800, 4, 4, 0.12}, mount, features, names, models);
}

TEST_F(HostileInput, AMountThatIsNotRigidAModelThatIsNotOneAndListsThatDisagreeAreRefusedByReconstruct) {
  V::Reconstruct_var reconstruct = skill<V::Reconstruct>("Reconstruct");
  V::ClassModelList models;
  models.length(1);
  models[0] = corba::toIdl(loadClassModel(classDir() + "/bottle.yml"));
  V::Mount scaled = corba::toIdl(levelCameraMount());
  for (double& r : scaled.rotation) r *= 2;
  expectRefused([&] { V::ObjectShapes_var never = fitShapes(reconstruct, scaled, models, 1); },
                "camera mount: the rotation is not orthonormal (R^T R differs from I by 3.000000): a mount is rigid, "
                "without scale or shear");
  V::ClassModelList impossible = models;
  impossible[0].sizes[0].min = 1.0;  // above its max
  expectRefused([&] { V::ObjectShapes_var never = fitShapes(reconstruct, corba::toIdl(levelCameraMount()), impossible, 1); },
                "class model 'bottle': its radius range is not 0 < min <= max <= 10 m");
  expectRefused([&] { V::ObjectShapes_var never = fitShapes(reconstruct, corba::toIdl(levelCameraMount()), models, 2); },
                "classes: expected one per feature set (1), got 2");
  EXPECT_EQ(reconstruct->state(), V::IDLE);
}

TEST_F(HostileInput, ASceneOfTooManyOrUnknownContainersIsRefused) {
  V::WorldModel_var world = skill<V::WorldModel>("WorldModel");
  V::Strings names;
  names.length(65);
  for (CORBA::ULong k = 0; k < names.length(); ++k) names[k] = "fridge";
  expectRefused([&] { V::PlanningScene_var never = world->scene(names); }, "a scene of 65 containers asked, at most 64");
  names.length(1);
  names[0] = "a\nfridge";
  try {
    V::PlanningScene_var never = world->scene(names);
    ADD_FAILURE() << "a name with a line break was taken";
  } catch (const V::InvalidArgument&) {
  }
}

TEST_F(HostileInput, AStampPastTheClocksRangeIsRefusedAndNothingIsStored) {
  V::WorldModel_var world = skill<V::WorldModel>("WorldModel");
  V::Look look{};
  look.stamp = {std::numeric_limits<CORBA::LongLong>::max(), 0};
  look.source = "hostile";
  look.calibrationId = "";
  look.width = 8;
  look.height = 8;
  look.region.box = {0, 0, 8, 8};
  look.region.source = V::FROM_PIXEL;
  look.region.container = "fridge";
  look.region.method = V::UNSTATED;
  look.segmented = corba::inlineSegmentation(claimedSegmentation(8, 8));
  expectRefused([&] { V::StoredLook_var never = world->storeLook(look); },
                "a time stamp of 9223372036854775807 s and 0 ns: expected 0 to 9e9 s and under 1e9 ns");
  WorldModelOptions readOnly;
  readOnly.readOnly = true;
  EXPECT_EQ(WorldModel(db(), readOnly).stats().frames, 0);
}

TEST_F(HostileInput, AMegabyteNameIsRefusedWithItsLengthNotEchoed) {
  const std::string huge(1 << 20, 'x');
  V::DefineROI_var roi = skill<V::DefineROI>("DefineROI");
  expectRefused([&] { roi->forgetPose(huge.c_str()); }, "a container name of 1048576 bytes: at most 256");
  V::WorldModel_var world = skill<V::WorldModel>("WorldModel");
  expectRefused([&] { V::StoredObjects_var never = world->latestInContainer(huge.c_str(), "", 10); },
                "a container name of 1048576 bytes: at most 256");
  expectRefused([&] { V::StoredObjects_var never = world->latestOfClass(huge.c_str(), 10); },
                "an object class of 1048576 bytes: at most 256");
  // A held frame's store name came back whole in FrameGone's reason (a
  // probe's 30 MB, issue 23): refused by its length now.
  V::HeldRegion held;
  held.frame.store = huge.c_str();
  held.frame.id = 1;
  held.side = V::LEFT;
  held.region = {0, 0, 8, 8};
  held.format = V::BGR8;
  V::ImageInput crop;
  crop.held(held);
  V::ClosedLoopSegment_var segment = skill<V::ClosedLoopSegment>("ClosedLoopSegment");
  expectRefused([&] { V::HeldSegmentation_var never = segment->segment(crop, held.region, {V::ROBUST, 20, false, {0, 0}, false}); },
                "a held frame's store of 1048576 bytes: at most 256");
}

TEST_F(HostileInput, AnImagePastThePixelLimitIsRefusedBeforeAnyWork) {
  V::DefineROI_var roi = skill<V::DefineROI>("DefineROI");
  const cv::Mat scene(4096, 4096, CV_8UC1, cv::Scalar(7));
  expectRefused(
      [&] {
        V::ROI_var never = roi->fromContainer(corba::inlineImage(scene), {0, 0, 0, 0}, "fridge", V::Points());
      },
      "scene is 4096x4096, larger than the limit of 8192 a side and 8388608 pixels");
  EXPECT_EQ(roi->state(), V::IDLE);
}

TEST_F(HostileInput, ConnectionsDoNotEachGetAThreadPastTheLimit) {
  const corba::OrbConfig defaults;
  const int threadLimit = static_cast<int>(defaults.maxConnectionThreads), pool = static_cast<int>(defaults.maxPoolThreads);
  rlimit files{};
  ::getrlimit(RLIMIT_NOFILE, &files);
  files.rlim_cur = files.rlim_max;  // this test's own end of the connections
  ::setrlimit(RLIMIT_NOFILE, &files);
  const int before = threadsOf(server().pid());
  std::vector<int> sockets;
  for (int k = 0; k < threadLimit + 100; ++k) {
    const int fd = connectToServer();
    ASSERT_GE(fd, 0) << "connection " << k;
    sockets.push_back(fd);
  }
  // Waits for the server to take the connections up (a thread for each up
  // to the limit, within the ORB's own accept time: at least the limit at
  // which omniORB goes back from its pool), then keeps the most seen.
  const int takenUp = threadLimit * 3 / 4;
  int during = threadsOf(server().pid());
  for (auto until = std::chrono::steady_clock::now() + 60s;
       during - before < takenUp && std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(10ms))
    during = threadsOf(server().pid());
  for (int k = 0; k < 50; ++k, std::this_thread::sleep_for(10ms)) during = std::max(during, threadsOf(server().pid()));
  for (int fd : sockets) ::close(fd);
  // A thread for each of the first 1024 connections, then the pool's.
  EXPECT_LE(during - before, threadLimit + pool) << before << " threads before, " << during << " with "
                                                 << sockets.size() << " connections";
  RecordProperty("threads_with_connections_past_the_limit", during - before);
  EXPECT_GE(during - before, takenUp) << before << " threads before, " << during << ": the connections were not served";
}

// Slowloris (issue 23, finding 3): 200 connections that each send the
// start of a request (half a header, or a header and part of its body)
// and never its rest. A new client's call, on a connection of its own as
// a freshly started `ask` makes, is answered before the server's idle
// close (5 s) could have freed a thread for it: each half-sent request
// blocks a connection thread of its own, and there are 1024
// (idl/corba/orb_runtime.cpp). With 64, the call timed out at 10 s, and
// with the idle close it was answered after 4-5 s: past this test's 3 s.
TEST_F(HostileInput, TwoHundredHalfSentRequestsDoNotKeepANewClientsCallFromAnAnswer) {
  const int kThreadsBefore = threadsOf(server().pid());
  std::vector<int> sockets;
  for (int k = 0; k < 200; ++k) {
    const int fd = connectToServer();
    ASSERT_GE(fd, 0) << "connection " << k;
    const std::string start = test::halfSentRequest(1u << 20, 64).substr(0, k % 2 ? 6 : 76);  // in the header, or its body
    ASSERT_EQ(::send(fd, start.data(), start.size(), MSG_NOSIGNAL), static_cast<ssize_t>(start.size()));
    sockets.push_back(fd);
  }
  // The moment: the server has taken them up, a thread of its own for
  // each, every one blocked
  // reading a rest that never comes (the thread count stops growing).
  int threads = 0;
  for (int still = 0, k = 0; still < 10 && k < 1500; ++k, std::this_thread::sleep_for(20ms)) {
    const int now = threadsOf(server().pid());
    still = now == threads ? still + 1 : 0;
    threads = now;
  }
  RecordProperty("threads_blocked", threads - kThreadsBefore);
  const auto started = std::chrono::steady_clock::now();
  const test::CliRun asked = served->cli("ask bottle --heal-within 0 --timeout-ms 3000 --naming " + served->address());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  for (int fd : sockets) ::close(fd);
  RecordProperty("ask_beside_200_half_sent_requests_s", std::to_string(seconds));
  EXPECT_EQ(asked.err.find("did not answer"), std::string::npos) << asked.err;
  EXPECT_EQ(asked.err.find("TIMEOUT"), std::string::npos) << asked.err;
  EXPECT_TRUE(asked.code == 0 || asked.err.find("no bottle") != std::string::npos) << asked.err << " after " << seconds << " s";
  std::cout << "[ measured ] ask beside 200 half-sent requests answered after " << seconds << " s, "
            << threads - kThreadsBefore << " threads blocked\n";
}

TEST_F(HostileInput, ACropOfThousandsOfBlobsAnObjectIsRefusedAsTooComplexWithinBoundedMemory) {
  V::ClosedLoopSegment_var segment = skill<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat noise = tiledNoise(2800);  // 7.8 Mpx, under the 8 Mpx limit
  const V::ImageInput crop = corba::inlineImage(noise);
  const V::Rect region = corba::toIdl(cv::Rect({0, 0}, noise.size()));
  const double before = residentMiB(server().pid()), peakBefore = peakResidentMiB(server().pid());
  for (const V::SegmentationMode mode : {V::PAPER, V::ROBUST}) {
    try {
      V::HeldSegmentation_var never = segment->segment(crop, region, {mode, 20, false, {0, 0}, false});
      ADD_FAILURE() << "expected InvalidArgument: too complex";
    } catch (const V::InvalidArgument& e) {
      const std::string reason = e.info.reason.in();
      EXPECT_EQ(reason.rfind("the ROI is too complex to segment: the object of [", 0), 0u) << reason;
      EXPECT_NE(reason.find(" blobs, more than the limit of 4096 an object"), std::string::npos) << reason;
    }
    EXPECT_EQ(segment->state(), V::IDLE);
  }
  // Without the bound, paper mode would describe 30 objects of 8400 blobs each
  // (1.4 GB in process). The crop (23.5 MB), its hue codes, one labelling
  // (31 MB of labels and its runs) and robust mode's candidates' regions
  // are what may be held at once.
  const double peakGrowth = peakResidentMiB(server().pid()) - std::max(peakBefore, before);
  EXPECT_LT(peakGrowth, 512.0) << "serve's peak memory grew by " << peakGrowth << " MiB";
  EXPECT_LT(residentMiB(server().pid()) - before, 128.0 + kQuarantineMiB) << "serve's memory stayed up";
  RecordProperty("peak_growth_mib", std::to_string(peakGrowth));
  EXPECT_TRUE(server().running());
}

TEST_F(HostileInput, AfterAllOfItTheServerStillAnswersAGoodCall) {
  V::ClosedLoopSegment_var segment = skill<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");
  V::HeldSegmentation_var result = segment->segment(corba::inlineImage(image), corba::toIdl(cv::Rect({0, 0}, image.size())),
                                                {V::ROBUST, 20, false, {0, 0}, false});
  EXPECT_EQ(result->segmented.objects.length(), 5u);
  EXPECT_TRUE(server().running());
}

}  // namespace
}  // namespace fv
