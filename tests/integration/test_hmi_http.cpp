// The web HMI's HTTP API against the real `friend-vision hmi`,
// a real `serve` of every skill and the WorldModel, on a private omniNames:
// status codes, JSON, the image it shows, the object under a click, a
// scenario phase streamed event by event, bad requests refused with their
// reason while the server keeps serving, and a skill down said in words.
#include <gtest/gtest.h>

#include <memory>
#include <regex>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "served_skills.hpp"

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace fv {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr int kTimeoutMs = 3000;  ///< the hmi's per call: a hung skill is told in 3 s
const char* const kAllSkills = "AcquireStereo,DefineROI,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel";

class HmiHttp : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    served = new test::ServedSkills("hmi-http", {"--skills", kAllSkills, "--db", "{scratch}/world.db"});
    ASSERT_TRUE(served->ready()) << "serve did not start";
    // A skill that is down is answered after a second of healing (the
    // default's 30 s would only slow the test of the answer).
    hmi = new ChildProcess({FV_CLI, "hmi", "--naming", served->address(), "--port", "0", "--timeout-ms",
                            std::to_string(kTimeoutMs), "--heal-within", "1", "--db",
                            (served->scratch() / "world.db").string()},
                           (served->scratch() / "hmi.log").string());
    const std::string ready = hmi->waitForLine("READY", 30s);
    std::smatch port;
    ASSERT_TRUE(std::regex_search(ready, port, std::regex(R"(^READY http://127\.0\.0\.1:(\d+)/$)"))) << ready;
    hmiPort = std::stoi(port[1]);
    client = new httplib::Client("127.0.0.1", hmiPort);
    client->set_read_timeout(60, 0);
    truth = new SceneTruth(renderScene(loadBuiltinScene("fridge"), lightingByName("neutral")).truth);
  }
  static void TearDownTestSuite() {
    delete client;
    delete hmi;
    delete served;
    delete truth;
  }

  static httplib::Result postJson(const std::string& path, const std::string& body) {
    return client->Post(path.c_str(), body, "application/json");
  }
  static json jsonOf(const httplib::Result& r) { return json::parse(r->body); }
  /// The error an answer says, checking that it is one.
  static std::string errorOf(const httplib::Result& r) {
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    return jsonOf(r).value("error", std::string("(no error key)"));
  }
  static const ObjectTruth& object(const std::string& cls) {
    for (const ObjectTruth& o : truth->objects)
      if (o.cls == cls) return o;
    throw std::runtime_error("no " + cls + " in the scene");
  }
  static cv::Point centreOf(const cv::Rect& r) { return {r.x + r.width / 2, r.y + r.height / 2}; }
  /// A new image on screen: its id.
  static long newFrame() {
    auto r = client->Get("/api/frame");
    EXPECT_EQ(r->status, 200);
    return std::stol(r->get_header_value("X-Frame-Id"));
  }
  static std::string clickBody(long frame, cv::Point p) {
    return json{{"frame", frame}, {"x", p.x}, {"y", p.y}}.dump();
  }

  static test::ServedSkills* served;
  static ChildProcess* hmi;
  static httplib::Client* client;
  static SceneTruth* truth;
  static int hmiPort;
};

test::ServedSkills* HmiHttp::served = nullptr;
ChildProcess* HmiHttp::hmi = nullptr;
httplib::Client* HmiHttp::client = nullptr;
SceneTruth* HmiHttp::truth = nullptr;
int HmiHttp::hmiPort = 0;

/// `friend-vision hmi ARGS`, stopped after 20 s should it serve instead of failing.
test::CliRun hmiThatMustFail(const std::string& args, const std::filesystem::path& scratch) {
  return test::runProgram(std::string("timeout 20 ") + FV_CLI, "hmi " + args, scratch);
}

TEST_F(HmiHttp, ABadStartExitsTwoWithTheReason) {
  const test::CliRun taken =
      hmiThatMustFail("--naming " + served->address() + " --port " + std::to_string(hmiPort), served->scratch());
  EXPECT_EQ(taken.code, 2);
  EXPECT_EQ(taken.err, "friend-vision: cannot listen on 127.0.0.1:" + std::to_string(hmiPort) +
                           " (the port is in use, or the address is not one of this host)\n");
  const test::CliRun page = hmiThatMustFail("--naming " + served->address() + " --port 0 --page /nonexistent", served->scratch());
  EXPECT_EQ(page.code, 2);
  EXPECT_EQ(page.err, "friend-vision: the HMI page file /nonexistent/index.html cannot be read\n");
}

TEST_F(HmiHttp, ServesThePageItsFilesAndNothingElse) {
  auto page = client->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("<h1>FRIEND II: what the robot sees</h1>"), std::string::npos);
  EXPECT_EQ(client->Get("/hmi.js")->status, 200);
  EXPECT_EQ(client->Get("/hmi.css")->get_header_value("Content-Type"), "text/css; charset=utf-8");
  for (const char* path : {"/../../etc/passwd", "/index.html/../../CMakeLists.txt", "/share/friend-vision/hmi/hmi.js", "/hmiXjs",
                           "/api/nothing"}) {
    auto r = client->Get(path);
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(errorOf(r).rfind("no such page or operation: GET /", 0), 0u) << path;
  }
}

TEST_F(HmiHttp, FrameIsTheCameraLeftImageAsJpeg) {
  auto r = client->Get("/api/frame");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_GT(std::stol(r->get_header_value("X-Frame-Id")), 0);
  const cv::Mat shown = cv::imdecode(std::vector<std::uint8_t>(r->body.begin(), r->body.end()), cv::IMREAD_COLOR);
  ASSERT_EQ(shown.size(), truth->imageSize);
  EXPECT_EQ(r->get_header_value("X-Frame-Width"), std::to_string(truth->imageSize.width));
  EXPECT_EQ(r->get_header_value("X-Frame-Height"), std::to_string(truth->imageSize.height));
  // The very scene the synthetic camera renders, up to JPEG's loss.
  const cv::Mat rendered = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral")).left;
  EXPECT_LT(cv::norm(shown, rendered, cv::NORM_L1) / shown.total() / 3, 3.0);  // grey levels a channel
}

TEST_F(HmiHttp, ClickOnTheBottleAnswersItsColourIntervalAndHeight) {
  const ObjectTruth& bottle = object("bottle");
  const cv::Point at = centreOf(bottle.bboxLeft);
  auto r = postJson("/api/click", clickBody(newFrame(), at));
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = jsonOf(r);
  const json& chosen = j["objects"][j["chosen"].get<int>()];
  EXPECT_EQ(chosen["color"], "green");
  EXPECT_EQ(chosen["class"], "bottle");
  const int lo = chosen["interval"][0], hi = chosen["interval"][1];
  EXPECT_EQ(hi - lo, 20);
  EXPECT_NEAR(chosen["metric"]["height_cm"].get<double>(), 100 * bottle.height, 0.05 * 100 * bottle.height);
  EXPECT_TRUE(j["roi"]["x"].get<int>() <= at.x && at.x < j["roi"]["x"].get<int>() + j["roi"]["width"].get<int>());
  EXPECT_FALSE(chosen["outline"].empty());
  EXPECT_EQ(j["segmentation"]["characteristic"].size(), 180u);  // I(i), n(i): robust mode, every circular hue
  EXPECT_EQ(j["answer"].get<std::string>().rfind("a green bottle, hue interval [" + std::to_string(lo), 0), 0u)
      << j["answer"];
}

TEST_F(HmiHttp, BadRequestsGet400WithTheReasonAndTheServerKeepsServing) {
  const long frame = newFrame();
  const std::vector<std::pair<std::string, std::string>> cases{
      {"{\"frame\": 1, \"x\": 1", "the body is not valid JSON"},
      {"[1, 2]", "the body must be a JSON object, got array"},
      {"{\"x\": 1, \"y\": 2}", "'frame' is missing"},
      {"{\"frame\": " + std::to_string(frame) + ", \"x\": \"a\", \"y\": 2}", "'x' must be an integer, got \"a\""},
      {clickBody(999999, {10, 10}), "no image 999999 is on screen"},
      {clickBody(frame, {1024, 10}), "pixel (1024, 10) is not inside the 1024x768 image"},
      {clickBody(frame, {-1, 10}), "pixel (-1, 10) is not inside the 1024x768 image"},
      {"{\"frame\": 0, \"x\": 1, \"y\": 1}", "'frame' must be an image id from /api/frame, got 0"}};
  for (const auto& [body, reason] : cases) {
    auto r = postJson("/api/click", body);
    EXPECT_EQ(r->status, 400) << body;
    EXPECT_EQ(errorOf(r).rfind(reason, 0), 0u) << body << " -> " << r->body;
  }
  auto form = client->Post("/api/click", "x=1&y=2", "application/x-www-form-urlencoded");
  EXPECT_EQ(form->status, 400);
  EXPECT_EQ(errorOf(form).rfind("expected a JSON body (Content-Type: application/json)", 0), 0u);
  // No scenario files, no paths: shipped scenarios by name only.
  auto path = postJson("/api/run", R"({"scenario": "../../etc/passwd", "phase": "monitor"})");
  EXPECT_EQ(path->status, 400);
  EXPECT_EQ(errorOf(path), "'scenario' must be 1 to 40 of a-z, 0-9 and '-', got '../../etc/passwd'");
  auto unknown = postJson("/api/run", R"({"scenario": "make-tea", "phase": "monitor"})");
  EXPECT_EQ(errorOf(unknown), "no shipped scenario 'make-tea' (shipped: library, prepare-a-meal, serve-a-drink)");
  auto phase = postJson("/api/run", R"({"scenario": "library", "phase": "monitor"})");
  EXPECT_EQ(errorOf(phase), "scenario 'library' has no phase 'monitor' (phases: survey)");
  auto ask = client->Get("/api/ask?class=bottle");
  EXPECT_EQ(ask->status, 400);
  EXPECT_EQ(errorOf(ask), "the query parameter 'container' is missing");
  EXPECT_EQ(client->Post("/api/click", std::string(100 * 1024, ' '), "application/json")->status, 413);
  EXPECT_EQ(client->Get("/api/scenarios")->status, 200);
  EXPECT_TRUE(hmi->running());
  // Every skill back for the tests that come after (in any order).
  served->restartServer({"--skills", kAllSkills, "--db", "{scratch}/world.db"});
  ASSERT_TRUE(served->ready());
}

/// The events of a server-sent event stream, in order: (name, data).
std::vector<std::pair<std::string, json>> sseEvents(const std::string& body) {
  std::vector<std::pair<std::string, json>> out;
  const std::regex block(R"(event: (\w+)\ndata: (.*)\n\n)");
  for (std::sregex_iterator it(body.begin(), body.end(), block), end; it != end; ++it)
    out.emplace_back((*it)[1], json::parse((*it)[2].str()));
  return out;
}

TEST_F(HmiHttp, MonitorPhaseStreamsEachEventThenTheAnswerWhichTheWorldModelThenKnows) {
  // The "No" of a container nothing here looks into (the tests share one
  // World Model; none of them depends on another having run first).
  auto before = client->Get("/api/ask?class=bottle&container=box");
  ASSERT_EQ(before->status, 200) << before->body;
  EXPECT_FALSE(jsonOf(before)["found"].get<bool>());
  EXPECT_EQ(jsonOf(before)["answer"],
            "No: the World Model knows of no bottle in the box (run a phase that looks into it first).");

  auto run = postJson("/api/run", R"({"scenario": "serve-a-drink", "phase": "monitor"})");
  ASSERT_EQ(run->status, 200) << run->body;
  EXPECT_EQ(run->get_header_value("Content-Type"), "text/event-stream");
  const auto events = sseEvents(run->body);
  ASSERT_GE(events.size(), 3u) << run->body;
  EXPECT_EQ(events.front().first, "phase");
  EXPECT_EQ(events.front().second["question"], "is there a bottle in the fridge?");
  // Every operation of the monitor phase started and succeeded, in order.
  std::vector<std::string> succeeded;
  for (const auto& [name, data] : events)
    if (name == "event" && data["kind"] == "succeeded") succeeded.push_back(data["operation"]);
  EXPECT_EQ(succeeded, (std::vector<std::string>{"acquire", "find-fridge", "segment", "features", "classify",
                                                 "reconstruct", "store", "answer"}));
  EXPECT_EQ(events.back().first, "answer");
  EXPECT_TRUE(events.back().second["succeeded"].get<bool>());
  EXPECT_EQ(events.back().second["answer"].get<std::string>().rfind("a green bottle is in the fridge at (", 0), 0u);

  auto after = client->Get("/api/ask?class=bottle&container=fridge");
  const json known = jsonOf(after);
  EXPECT_TRUE(known["found"].get<bool>());
  EXPECT_EQ(known["answer"].get<std::string>().rfind("Yes: a green bottle is in the fridge at (", 0), 0u);
  EXPECT_NEAR(known["objects"][0]["height_cm"].get<double>(), 100 * object("bottle").height, 1.5);
  auto world = jsonOf(client->Get("/api/world"));
  bool bottleInFridge = false;
  for (const json& c : world["containers"])
    for (const json& o : c["objects"]) bottleInFridge |= c["container"] == "fridge" && o["class"] == "bottle";
  EXPECT_TRUE(bottleInFridge) << world.dump();

  // The scene of that look, as the page's two downloads.
  auto moveit = client->Get("/api/scene.scene");
  ASSERT_EQ(moveit->status, 200) << moveit->body;
  EXPECT_EQ(moveit->get_header_value("Content-Disposition"), "attachment; filename=\"friend-vision.scene\"");
  EXPECT_EQ(moveit->body.rfind("friend-vision\n* fridge/left_wall\n", 0), 0u) << moveit->body.substr(0, 200);
  for (const char* object : {"\n* bottle-", "\n* glass-", "\n* handle-"})
    EXPECT_NE(moveit->body.find(object), std::string::npos) << object;
  auto glb = client->Get("/api/scene.glb");
  ASSERT_EQ(glb->status, 200) << glb->body;
  EXPECT_EQ(glb->get_header_value("Content-Type"), "model/gltf-binary");
  EXPECT_EQ(glb->body.substr(0, 4), "glTF");

  // The same scene for the page: the bottle's shape drawn on the image on
  // screen where the renderer drew the bottle, and the 3D view's camera.
  const long frame = newFrame();
  const json shown = jsonOf(client->Get("/api/scene.json?frame=" + std::to_string(frame)));
  ASSERT_TRUE(shown["image"]["drawn"].get<bool>()) << shown["image"].dump();
  EXPECT_EQ(shown["image"]["camera"]["width"], truth->imageSize.width);
  const json* drawnBottle = nullptr;
  for (const json& o : shown["objects"])
    if (o["class"] == "bottle") drawnBottle = &o;
  ASSERT_NE(drawnBottle, nullptr) << shown.dump();
  EXPECT_EQ((*drawnBottle)["shape"], "standing cylinder");
  EXPECT_EQ((*drawnBottle)["dimensions"][1]["name"], "height");
  EXPECT_NEAR((*drawnBottle)["dimensions"][1]["m"].get<double>(), object("bottle").height, 0.02 * object("bottle").height);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const json& line : (*drawnBottle)["outline"])
    for (const json& p : line) {
      x0 = std::min(x0, p[0].get<double>()), x1 = std::max(x1, p[0].get<double>());
      y0 = std::min(y0, p[1].get<double>()), y1 = std::max(y1, p[1].get<double>());
    }
  const cv::Rect& rendered = object("bottle").projectedBoxLeft;
  EXPECT_NEAR(x0, rendered.x, 8);
  EXPECT_NEAR(y0, rendered.y, 8);
  EXPECT_NEAR(x1, rendered.br().x, 8);
  EXPECT_NEAR(y1, rendered.br().y, 8);
  const json unseen = jsonOf(client->Get("/api/scene.json"));
  EXPECT_FALSE(unseen["image"]["drawn"].get<bool>());
  EXPECT_EQ(unseen["image"]["reason"], "no image named (ask with ?frame=ID of an image from /api/frame)");
  EXPECT_FALSE(unseen["objects"][0].contains("outline"));
  for (const auto& [query, reason] : std::vector<std::pair<std::string, std::string>>{
           {"?frame=abc", "'frame' must be an image id from /api/frame, got 'abc'"},
           {"?frame=99999999", "no image 99999999 is on screen"}}) {
    auto bad = client->Get("/api/scene.json" + query);
    EXPECT_EQ(bad->status, 400) << query;
    EXPECT_EQ(errorOf(bad).rfind(reason, 0), 0u) << bad->body;
  }
}

/// The detail of the first event of `operation` of `kind`, "" when there is none.
std::string detailOf(const std::vector<std::pair<std::string, json>>& events, const std::string& operation,
                     const std::string& kind) {
  for (const auto& [name, data] : events)
    if (name == "event" && data["operation"] == operation && data["kind"] == kind) return data["detail"];
  return "";
}

TEST_F(HmiHttp, GraspFollowsTheMonitorAndTheLibraryRunsToo) {
  const auto monitor = sseEvents(postJson("/api/run", R"({"scenario": "serve-a-drink", "phase": "monitor"})")->body);
  ASSERT_FALSE(monitor.empty());
  ASSERT_TRUE(monitor.back().second["succeeded"].get<bool>()) << monitor.back().second.dump();
  const auto grasp = sseEvents(postJson("/api/run", R"({"scenario": "serve-a-drink", "phase": "grasp"})")->body);
  ASSERT_FALSE(grasp.empty());
  EXPECT_EQ(grasp.back().first, "answer");
  EXPECT_TRUE(grasp.back().second["succeeded"].get<bool>()) << grasp.back().second.dump();
  // recall: the interval the monitor just stored, from the World Model the page's runs share.
  EXPECT_NE(detailOf(grasp, "recall", "succeeded").find("the search starts there"), std::string::npos);
  // The default scene is the fridge: no book shelf in it, so the survey looks at the whole view.
  const auto surveyed = postJson("/api/run", R"({"scenario": "library", "phase": "survey"})");
  ASSERT_TRUE(surveyed);
  const auto survey = sseEvents(surveyed->body);
  ASSERT_FALSE(survey.empty()) << surveyed->status << " " << surveyed->body;
  EXPECT_EQ(survey.back().first, "answer");
  EXPECT_EQ(detailOf(survey, "whole-view", "succeeded").rfind("fallback path: the whole view", 0), 0u);
}

TEST_F(HmiHttp, AHungSkillIsATimeoutSaid504InWords) {
  const long frame = newFrame();
  served->server().pause();  // the skills' process stops answering, its connections stay open
  auto r = postJson("/api/click", clickBody(frame, centreOf(object("bottle").bboxLeft)));
  served->server().resume();
  EXPECT_EQ(r->status, 504) << r->body;
  EXPECT_EQ(errorOf(r), "DefineROI did not answer within 3000 ms");  // the skill and the bound it missed
  EXPECT_EQ(postJson("/api/click", clickBody(frame, centreOf(object("bottle").bboxLeft)))->status, 200);
}

TEST_F(HmiHttp, AnImageTheCameraNoLongerHoldsIsSaid410) {
  const long shown = newFrame();
  served->restartServer({"--skills", kAllSkills, "--db", "{scratch}/world.db"});  // its ring starts empty
  ASSERT_TRUE(served->ready());
  auto r = postJson("/api/click", clickBody(shown, centreOf(object("bottle").bboxLeft)));
  EXPECT_EQ(r->status, 410) << r->body;
  EXPECT_EQ(errorOf(r).rfind("the image on screen has left the camera's ring (frame gone: ", 0), 0u) << r->body;
  EXPECT_EQ(postJson("/api/click", clickBody(newFrame(), centreOf(object("bottle").bboxLeft)))->status, 200);
}

TEST_F(HmiHttp, ASkillDownOrNoCameraIsSaid503InWords) {
  served->restartServer({"--skills", "AcquireStereo,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel", "--db",
                         "{scratch}/world.db"});
  ASSERT_TRUE(served->ready());
  auto r = postJson("/api/click", clickBody(newFrame(), centreOf(object("bottle").bboxLeft)));
  EXPECT_EQ(r->status, 503) << r->body;
  const std::regex healedFor(R"(^(DefineROI|AcquireStereo) is unreachable after \d+ attempts in 1\.\d s: TRANSIENT)");
  EXPECT_TRUE(std::regex_search(errorOf(r), healedFor)) << r->body;
  EXPECT_EQ(errorOf(r).rfind("DefineROI", 0), 0u) << r->body;

  served->restartServer({"--skills", "DefineROI,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel", "--db",
                         "{scratch}/world.db"});
  ASSERT_TRUE(served->ready());
  auto frame = client->Get("/api/frame");
  EXPECT_EQ(frame->status, 503);
  EXPECT_TRUE(std::regex_search(errorOf(frame), healedFor)) << frame->body;
  EXPECT_EQ(errorOf(frame).rfind("AcquireStereo", 0), 0u) << frame->body;
  EXPECT_EQ(client->Get("/api/scenarios")->status, 200);
  EXPECT_TRUE(hmi->running());
  // Every skill back for the tests that come after (in any order).
  served->restartServer({"--skills", kAllSkills, "--db", "{scratch}/world.db"});
  ASSERT_TRUE(served->ready());
}

}  // namespace
}  // namespace fv
