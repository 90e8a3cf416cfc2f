#include "client/cli/command_line.hpp"

#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "base/errors.hpp"
#include "base/version.hpp"
#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "client/cli/camera_commands.hpp"
#include "client/cli/class_commands.hpp"
#include "client/cli/config_file.hpp"
#include "client/cli/demo_command.hpp"
#include "client/cli/doctor_command.hpp"
#include "client/cli/hmi_commands.hpp"
#include "client/cli/measure_command.hpp"
#include "client/cli/mount_commands.hpp"
#include "client/cli/roi_command.hpp"
#include "client/cli/run_command.hpp"
#include "client/cli/scene_commands.hpp"
#include "client/cli/segment_command.hpp"
#include "client/cli/client_options.hpp"
#include "server/serve.hpp"

namespace {

constexpr int kRuntimeFailure = 1;
constexpr int kBadInput = 2;

void addSegment(CLI::App& app, fv::SegmentRequest& request) {
  CLI::App* cmd = app.add_subcommand(
      "segment", "Closed-loop segmentation of an image ROI: one hue interval, mask and blob "
                 "features per object");
  cmd->add_option("IMAGE", request.image, "colour image (PNG, JPEG, ...)")->required();
  cmd->add_option("--roi", request.roi, "region of interest X,Y,W,H in image pixels (default: whole image)");
  auto* paper = cmd->add_flag_function(
      "--paper", [&](std::int64_t) { request.mode = fv::SegmentationMode::Paper; },
      "the paper to the letter: linear hue, grey pixels kept, one object per local minimum");
  auto* open = cmd->add_flag_function(
      "--open-loop", [&](std::int64_t) { request.mode = fv::SegmentationMode::OpenLoop; },
      "the paper's open-loop baseline: interval centred on the ROI's mean hue");
  paper->excludes(open);
  cmd->add_option("--width", request.width, "interval width in hue units (2 degrees each)")
      ->default_val(20);
  cmd->add_flag("--json", request.json, "print the result as JSON on stdout");
  cmd->add_option("--masks", request.masksDir, "write one full-size mask PNG per object into DIR");
  cmd->add_option("--report", request.reportFile, "write a one-picture report (PNG)");
  cmd->callback([&] { fv::runSegment(request, std::cout); });
}

/// CLI11 reports an unknown first word only as "a subcommand is required";
/// name it and the commands there are instead.
void requireKnownCommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::string known;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == argv[1]) return;
    known += (known.empty() ? "" : ", ") + sub->get_name();
  }
  throw fv::InvalidInput(std::string("unknown command '") + argv[1] + "' (commands: " + known + ")");
}

/// What one call may send and cost (docs/idl.md, "Limits"); the defaults
/// are the documented ones. Ranges are checked by setWireLimits at start.
void addServeLimits(CLI::App* cmd, fv::ServeRequest& request) {
  const char* group = "Limits";
  auto& l = request.limits;
  cmd->add_option("--max-image-side", l.maxImageSide, "largest side of an image or ROI a call may send")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-image-pixels", l.maxImagePixels,
                  "largest image or ROI in pixels; giopMaxMsgSize becomes 3 bytes a pixel + 8 MiB")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-objects", l.maxObjects, "most objects of a segmentation a call may send")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-blobs", l.maxBlobsPerObject, "most blobs of one object")->capture_default_str()->group(group);
  cmd->add_option("--max-mask-pixels", l.maxSegmentationMaskPixels,
                  "most pixels of all of a segmentation's object masks together")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-name-bytes", l.maxNameBytes, "longest container, class, colour or source name")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-keypoints", request.maxSceneKeypoints, "DefineROI: SIFT keypoints kept of a scene")
      ->capture_default_str()->group(group);
  cmd->add_option("--max-connection-threads", request.orb.maxConnectionThreads,
                  "a thread per connection up to this many connections, then a pool")
      ->capture_default_str()->check(CLI::Range(1u, 8192u))->group(group);
  cmd->add_option("--max-pool-threads", request.orb.maxPoolThreads, "threads of that pool")
      ->capture_default_str()->check(CLI::Range(1u, 1024u))->group(group);
  cmd->add_option("--max-connections-per-host", request.orb.maxConnectionsPerHost,
                  "connections one other host may hold at once; past it, its next is closed when accepted (0: no "
                  "limit; this host's own clients are not limited by it)")
      ->capture_default_str()->check(CLI::Range(0u, 8192u))->group(group);
}

/// `endpoint.<Skill>` of the config file, for a server of that one skill
/// started without --endpoint (friend-vision-serve@<Skill>.service).
void endpointFromConfig(fv::ServeRequest& request, const fv::ConfigFile& config) {
  if (request.orb.endpoint.empty() && request.skills.size() == 1)
    request.orb.endpoint = config.get("endpoint." + request.skills.front());
}

void addServe(CLI::App& app, fv::ServeRequest& request, const fv::ConfigFile& config) {
  CLI::App* cmd = app.add_subcommand(
      "serve", "Serve skills over CORBA: bind them in the naming service, print READY, serve until SIGTERM");
  cmd->add_option("--skills", request.skills, "skills to serve (default: all)")->delimiter(',');
  cmd->add_option("--naming", request.orb.naming, "naming service, corbaname::HOST:PORT")->required();
  cmd->add_option("--endpoint", request.orb.endpoint,
                  "where this server listens, giop:tcp:HOST:PORT or, with --tls-ca, giop:ssl:HOST:PORT "
                  "(default: 127.0.0.1, a free port)");
  fv::addTlsOptions(*cmd, request.orb.tls);
  cmd->add_option("--root", request.orb.root, "first naming context")->default_val("FRIEND");
  cmd->add_option("--source", request.source, "camera source of AcquireStereo (see docs/operations.md)")
      ->default_val("synthetic");
  cmd->add_option("--calibration", request.calibration, "stereo calibration YAML for the source");
  cmd->add_option("--mount", request.mount,
                  "camera mount YAML (calibrate-mount) for the source's pairs (default: the source's own, else a "
                  "level camera at the base's origin)");
  cmd->add_option("--db", request.db, "World Model file: serve the WorldModel too");
  cmd->add_option("--frames", request.frames,
                  "AcquireStereo's ring: how many pairs it holds for the other skills (2-64; cycles lease all but one)")
      ->capture_default_str()
      ->check(CLI::Range(fv::FrameStore::kMinCapacity, fv::FrameStore::kMaxCapacity));
  cmd->add_option_function<long>(
         "--grab-ahead", [&](long ms) { request.grabAhead = std::chrono::milliseconds(ms); },
         "AcquireStereo grabs the next pair as it answers one, and answers it if it is at most MS old "
         "(0: grab each pair when asked; docs/operations.md)")
      ->default_str("0")
      ->check(CLI::Range(0l, static_cast<long>(fv::GrabAhead::kMaxAge.count())));
  cmd->add_flag("--remote-writers", request.remoteWriters,
               "without TLS, let any host that reaches the WorldModel store looks (default: this host's own clients only)");
  cmd->add_option("--db-max-pages", request.dbMaxPages,
                  "quota on the World Model file, in SQLite pages of 4 KiB (0: none); a store past it fails with StoreFailed")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos
                       ? ""
                       : "a number of pages, 0 or more, is expected; got '" + text + "'";
          },
          "PAGES"));
  cmd->add_option("--catalogue", request.catalogue,
                  "container catalogue folder of DefineROI (default: the shipped one, share/friend-vision/containers beside the program)");
  auto* every = cmd->add_option_function<double>(
      "--rebind-every", [&](double s) {
        if (!(s > 0)) throw fv::InvalidInput("--rebind-every must be above 0 seconds");
        request.orb.rebindEvery = std::chrono::milliseconds(static_cast<long>(s * 1000));
      },
      "seconds between re-registrations in the naming service (default 2)");
  (void)every;
  addServeLimits(cmd, request);
  fv::addRetentionOptions(*cmd, request.retention);
  cmd->callback([&] {
    endpointFromConfig(request, config);
    fv::runServe(request, std::cout);
  });
}

}  // namespace

namespace fv {

int runCommandLine(int argc, char** argv) {
  // The measurements in docs/results.md are per core; OpenCV's own threads
  // would only add noise to a ROI this size.
  cv::setNumThreads(1);
  CLI::App app{"friend-vision: machine vision of the FRIEND II assistive robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("friend-vision ") + fv::version());
  // Read before parsing (configFromArguments): its values are the options' defaults.
  std::string configFile;  // read by configFromArguments, before parsing
  app.add_option("--config", configFile, "configuration file (default: $FRIEND_VISION_CONFIG, else "
                             "/etc/friend-vision/friend-vision.conf when it exists)");
  app.fallthrough();
  fv::SegmentRequest segment;
  addSegment(app, segment);
  fv::addCameraCommands(app);
  fv::addMountCommands(app);
  fv::addSceneCommands(app);
  fv::addClassCommands(app);
  fv::addRoiCommand(app);
  fv::addMeasureCommand(app);
  fv::addRunCommand(app);
  fv::addHmiCommands(app);
  fv::addDemoCommand(app);
  fv::addDoctorCommand(app);
  fv::ServeRequest serve;
  fv::ConfigFile config;
  addServe(app, serve, config);
  try {
    config = fv::configFromArguments(argc, argv);
    fv::applyConfig(app, config);
    requireKnownCommand(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "friend-vision: " << e.what() << " (see --help)\n";
    return kBadInput;
  } catch (const fv::InvalidInput& e) {
    std::cerr << "friend-vision: " << e.what() << "\n";
    return kBadInput;
  } catch (const fv::RuntimeFailure& e) {
    std::cerr << "friend-vision: " << e.what() << "\n";
    return kRuntimeFailure;
  } catch (const std::exception& e) {
    std::cerr << "friend-vision: internal error: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  return 0;
}

}  // namespace fv
