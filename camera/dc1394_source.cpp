#include "camera/dc1394_source.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <poll.h>

#include <dc1394/dc1394.h>

#include "base/rect_text.hpp"
#include "camera/calibration.hpp"
#include "camera/errors.hpp"

namespace fv {
namespace {

constexpr std::uint64_t kBayerTileRegister = 0x1040;   // ASCII tile letters
constexpr std::uint64_t kDataFormatRegister = 0x1048;  // byte order of 16-bit modes
// Presence bit + little endian: the layout Point Grey's own examples use,
// for which they read the first deinterlaced image as the right camera.
constexpr std::uint32_t kLittleEndian16 = 0x80000000u;
constexpr std::uint32_t kMonoTile = 0x59595959u;       // "YYYY"
constexpr dc1394video_mode_t kStereoMode = DC1394_VIDEO_MODE_FORMAT7_3;

const char* const kNoCamera =
    "no IIDC camera found (is the Bumblebee plugged in and powered, is the firewire-ohci module "
    "loaded, and are /dev/fw* readable by this user?)";

// libdc1394 prints its errors to stderr by default. The library keeps the
// last one instead and puts it in the exception, so a command-line tool can
// print one clear line ("no IIDC camera found") and nothing else.
thread_local std::string lastLibraryMessage;

void keepMessage(dc1394log_t, const char* message, void*) {
  lastLibraryMessage = message ? message : "";
}

void quietLibraryLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    dc1394_log_register_handler(DC1394_LOG_ERROR, keepMessage, nullptr);
    dc1394_log_register_handler(DC1394_LOG_WARNING, keepMessage, nullptr);
  });
}

std::string libraryDetail(dc1394error_t err) {
  std::string detail = dc1394_error_get_string(err);
  if (!lastLibraryMessage.empty()) detail += "; libdc1394: " + lastLibraryMessage;
  return detail;
}

// Throws CameraFailure "<step> failed: <library error>. <hint>".
void check(dc1394error_t err, const std::string& step, const std::string& hint = {}) {
  if (err == DC1394_SUCCESS) return;
  throw CameraFailure(step + " failed: " + libraryDetail(err) + (hint.empty() ? "" : ". " + hint));
}

struct ContextFree {
  void operator()(dc1394_t* d) const { dc1394_free(d); }
};
struct CameraFree {
  void operator()(dc1394camera_t* c) const { dc1394_camera_free(c); }
};
struct ListFree {
  void operator()(dc1394camera_list_t* l) const { dc1394_camera_free_list(l); }
};
using Context = std::unique_ptr<dc1394_t, ContextFree>;
using CameraHandle = std::unique_ptr<dc1394camera_t, CameraFree>;
using CameraList = std::unique_ptr<dc1394camera_list_t, ListFree>;

// Null when no backend initialises: the machine has no usable bus at all.
Context newContext() {
  quietLibraryLog();
  lastLibraryMessage.clear();
  return Context(dc1394_new());
}

CameraList enumerate(dc1394_t* context) {
  dc1394camera_list_t* raw = nullptr;
  check(dc1394_camera_enumerate(context, &raw), "listing IIDC cameras (dc1394_camera_enumerate)");
  return CameraList(raw);
}

bool isStereoModel(const std::string& model) {
  return model.find("Bumblebee") != std::string::npos || model.find("BB2") != std::string::npos ||
         model.find("XB3") != std::string::npos;
}

}  // namespace

std::vector<IidcCamera> listIidcCameras() {
  std::vector<IidcCamera> cameras;
  Context context = newContext();
  if (!context) return cameras;
  CameraList list = enumerate(context.get());
  for (std::uint32_t i = 0; list && i < list->num; ++i) {
    IidcCamera cam;
    cam.guid = list->ids[i].guid;
    cam.unit = list->ids[i].unit;
    CameraHandle handle(dc1394_camera_new_unit(context.get(), cam.guid, cam.unit));
    if (handle) {
      cam.vendor = handle->vendor ? handle->vendor : "";
      cam.model = handle->model ? handle->model : "";
      cam.stereo = isStereoModel(cam.model);
    } else {
      cam.note = "cannot open it to read vendor and model (permissions on /dev/fw*?)";
    }
    cameras.push_back(std::move(cam));
  }
  return cameras;
}

std::uint64_t parseGuid(const std::string& text) {
  std::string hex = text;
  if (hex.rfind("0x", 0) == 0 || hex.rfind("0X", 0) == 0) hex = hex.substr(2);
  const bool valid = !hex.empty() && hex.size() <= 16 &&
                     hex.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
  const std::uint64_t guid = valid ? std::stoull(hex, nullptr, 16) : 0;
  if (guid == 0) {
    throw InvalidInput("camera GUID: expected up to 16 hex digits, not all zero (e.g. "
                       "0x00b09d0100a01a9a), got '" + text + "'");
  }
  return guid;
}

std::string formatGuid(std::uint64_t guid) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(guid));
  return text;
}

/// Everything open() acquires, released in reverse order by the destructor.
struct Dc1394StereoSource::Device {
  Context context;
  CameraHandle camera;
  bool capturing = false;
  bool transmitting = false;
  BayerTile tile = BayerTile::Mono;
  cv::Size size;
  int fd = -1;

  ~Device() {
    // Errors are ignored on the way down: the camera may already be gone
    // (unplugged), and there is nothing better left to do with them.
    if (transmitting) dc1394_video_set_transmission(camera.get(), DC1394_OFF);
    if (capturing) dc1394_capture_stop(camera.get());
  }
};

namespace {

// The first camera, or the one with `guid`; CameraFailure if there is none.
CameraHandle openCamera(dc1394_t* context, std::uint64_t guid) {
  CameraList list = enumerate(context);
  const std::uint32_t n = list ? list->num : 0;
  if (n == 0) throw CameraFailure(kNoCamera);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (guid != 0 && list->ids[i].guid != guid) continue;
    CameraHandle cam(dc1394_camera_new_unit(context, list->ids[i].guid, list->ids[i].unit));
    if (!cam) {
      throw CameraFailure("cannot open IIDC camera " + formatGuid(list->ids[i].guid) +
                          ": check the permissions on /dev/fw* (udev rule or 'video' group)");
    }
    return cam;
  }
  std::string found;
  for (std::uint32_t i = 0; i < n; ++i) found += (i ? ", " : "") + formatGuid(list->ids[i].guid);
  throw CameraFailure("no IIDC camera with GUID " + formatGuid(guid) + " (found: " + found + ")");
}

// 1394b at 800 Mb/s where the camera can (the XB3 needs it), else 400.
void setBusSpeed(dc1394camera_t* cam) {
  if (cam->bmode_capable == DC1394_TRUE &&
      dc1394_video_set_operation_mode(cam, DC1394_OPERATION_MODE_1394B) == DC1394_SUCCESS &&
      dc1394_video_set_iso_speed(cam, DC1394_ISO_SPEED_800) == DC1394_SUCCESS) {
    return;
  }
  check(dc1394_video_set_operation_mode(cam, DC1394_OPERATION_MODE_LEGACY),
        "setting the 1394a operation mode");
  check(dc1394_video_set_iso_speed(cam, DC1394_ISO_SPEED_400), "setting ISO speed 400",
        "check the cable and the FireWire card");
}

BayerTile readTile(dc1394camera_t* cam, const Dc1394Options& options) {
  if (options.tile) return *options.tile;
  std::uint32_t value = 0;
  check(dc1394_get_control_register(cam, kBayerTileRegister, &value),
        "reading the Bayer tile register 0x1040",
        "this is a Point Grey register: for another camera set Dc1394Options::tile");
  if (value == kMonoTile) return BayerTile::Mono;
  try {
    return bayerTileFromRegister(value);
  } catch (const InvalidInput& e) {
    throw CameraFailure(std::string(e.what()) + ": set Dc1394Options::tile for this camera");
  }
}

void setFormat7(dc1394camera_t* cam, BayerTile tile,
                int packetSize, cv::Size& size) {
  check(dc1394_video_set_mode(cam, kStereoMode), "selecting Format7 mode 3 (stereo)",
        "is this a Bumblebee2/XB3? Other cameras do not send both sensors in mode 3");
  std::uint32_t w = 0, h = 0;
  check(dc1394_format7_get_max_image_size(cam, kStereoMode, &w, &h),
        "reading the Format7 mode 3 image size");
  const dc1394color_coding_t coding =
      tile == BayerTile::Mono ? DC1394_COLOR_CODING_MONO16 : DC1394_COLOR_CODING_RAW16;
  // Position before size, inside the mode's limits: the order Format7 wants.
  check(dc1394_format7_set_roi(cam, kStereoMode, coding,
                               packetSize > 0 ? packetSize : DC1394_USE_RECOMMENDED, 0, 0,
                               static_cast<std::int32_t>(w), static_cast<std::int32_t>(h)),
        "setting the Format7 ROI and packet size",
        "use packetSize 0 (recommended) or a multiple of the camera's packet unit");
  size = cv::Size(static_cast<int>(w), static_cast<int>(h));
}

}  // namespace

Dc1394StereoSource::Dc1394StereoSource(Dc1394Options options) : options_(std::move(options)) {
  if (options_.timeoutMs <= 0 || options_.ringSize < 2) {
    throw InvalidInput("dc1394 source: expected timeoutMs > 0 and ringSize >= 2, got " +
                       std::to_string(options_.timeoutMs) + " and " +
                       std::to_string(options_.ringSize));
  }
}

Dc1394StereoSource::~Dc1394StereoSource() { close(); }

bool Dc1394StereoSource::isOpen() const { return device_ != nullptr; }

void Dc1394StereoSource::open() {
  if (device_) return;
  auto dev = std::make_unique<Device>();
  dev->context = newContext();
  if (!dev->context) {
    // No backend at all (no FireWire stack): to the user, no camera.
    throw CameraFailure(std::string(kNoCamera) +
                        (lastLibraryMessage.empty() ? "" : "; libdc1394: " + lastLibraryMessage));
  }
  dev->camera = openCamera(dev->context.get(), options_.guid);
  dc1394camera_t* cam = dev->camera.get();
  if (options_.resetOnOpen) {
    dc1394_iso_release_all(cam);  // fails harmlessly when nothing was held
    check(dc1394_camera_reset(cam), "resetting the camera");
  }
  setBusSpeed(cam);
  dev->tile = readTile(cam, options_);
  setFormat7(cam, dev->tile, options_.packetSize, dev->size);
  check(dc1394_set_control_register(cam, kDataFormatRegister, kLittleEndian16),
        "setting the 16-bit data format (register 0x1048)");
  check(dc1394_capture_setup(cam, static_cast<std::uint32_t>(options_.ringSize),
                             DC1394_CAPTURE_FLAGS_DEFAULT),
        "setting up capture (ISO channel and bandwidth)",
        "lower packetSize, free the bus of other cameras, or, if a crashed process left the "
        "camera streaming, open with resetOnOpen");
  dev->capturing = true;
  check(dc1394_video_set_transmission(cam, DC1394_ON), "starting transmission");
  dev->transmitting = true;
  dev->fd = dc1394_capture_get_fileno(cam);
  sequence_ = 0;
  device_ = std::move(dev);
}

void Dc1394StereoSource::close() noexcept { device_.reset(); }

namespace {

// Returns a dequeued frame, or throws once `timeoutMs` has passed without one.
dc1394video_frame_t* awaitFrame(dc1394camera_t* cam, int fd, int timeoutMs) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeoutMs);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p{fd, POLLIN, 0};
    const int ready = left.count() > 0 ? ::poll(&p, 1, static_cast<int>(left.count())) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) throw CameraFailure(std::string("waiting for a frame: ") + std::strerror(errno));
    if (ready == 0) {
      throw CameraFailure("no frame within " + std::to_string(timeoutMs) +
                          " ms: check the cable and power, that no other process uses the "
                          "camera, and the bus speed (an XB3 needs 1394b)");
    }
    dc1394video_frame_t* frame = nullptr;
    check(dc1394_capture_dequeue(cam, DC1394_CAPTURE_POLICY_POLL, &frame), "dequeuing a frame");
    if (frame) return frame;  // else: woken without a whole frame; wait on
  }
}

// Hands the DMA buffer back to the ring whatever happens while decoding.
struct Requeue {
  dc1394camera_t* cam;
  dc1394video_frame_t* frame;
  ~Requeue() { dc1394_capture_enqueue(cam, frame); }
};

}  // namespace

StereoFrame Dc1394StereoSource::grab() {
  if (!device_) throw InvalidInput("dc1394 source: grab() called before open()");
  dc1394camera_t* cam = device_->camera.get();
  const cv::Size size = device_->size;
  for (;;) {
    dc1394video_frame_t* raw = awaitFrame(cam, device_->fd, options_.timeoutMs);
    Requeue requeue{cam, raw};
    // A frame the bus damaged is dropped; the next one follows in ~50 ms.
    if (dc1394_capture_is_frame_corrupt(cam, raw) == DC1394_TRUE) continue;
    const std::uint64_t need = static_cast<std::uint64_t>(size.area()) * 2;
    if (raw->size[0] != static_cast<std::uint32_t>(size.width) ||
        raw->size[1] != static_cast<std::uint32_t>(size.height) || raw->image_bytes < need) {
      throw CameraFailure("camera sent a " + std::to_string(raw->size[0]) + "x" +
                          std::to_string(raw->size[1]) + " frame of " +
                          std::to_string(raw->image_bytes) + " bytes, expected " +
                          sizeText(size) + " RAW16");
    }
    const cv::Mat bytes(size.height, size.width, CV_8UC2, raw->image, raw->stride);
    const Raw16Decoding decoding{device_->tile, options_.method, /*firstIsLeft=*/options_.swapLeftRight};
    StereoPair pair = decodeRaw16Stereo(bytes, decoding);
    StereoFrame frame;
    // Kept (copied off the DMA ring): a client on another host takes these
    // 1.5 MB and decodes them itself instead of 4.7 MB of BGR.
    frame.raw = std::make_shared<const RawStereo>(RawStereo{bytes.clone(), toString(decoding.tile),
                                                            toString(decoding.method), decoding.firstIsLeft});
    frame.left = std::move(pair.left);
    frame.right = std::move(pair.right);
    // One bus frame carries both sensors: one stamp (unix microseconds).
    frame.stamp = std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(
            std::chrono::microseconds(raw->timestamp)));
    frame.sequence = sequence_++;
    frame.calibration = options_.calibration;
    if (frame.calibration) frame.calibrationId = frame.calibration->id;
    return frame;
  }
}

std::string Dc1394StereoSource::description() const {
  if (!device_) {
    return "IIDC stereo camera " +
           (options_.guid ? formatGuid(options_.guid) : std::string("(first found)")) +
           ", not open";
  }
  const dc1394camera_t* cam = device_->camera.get();
  return std::string(cam->vendor ? cam->vendor : "") + " " + (cam->model ? cam->model : "") +
         " " + formatGuid(cam->guid) + ", " + sizeText(device_->size) + " " +
         toString(device_->tile) + ", " + toString(options_.method);
}

std::uint64_t Dc1394StereoSource::guid() const {
  return device_ ? device_->camera->guid : options_.guid;
}

BayerTile Dc1394StereoSource::tile() const {
  if (!device_) throw InvalidInput("dc1394 source: tile() called before open()");
  return device_->tile;
}

cv::Size Dc1394StereoSource::imageSize() const {
  return device_ ? device_->size : cv::Size();
}

}  // namespace fv
