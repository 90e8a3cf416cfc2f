#include "camera/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <regex>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "base/yaml_reader.hpp"

namespace fv {
namespace {

// Written into every file so a later layout can be told from this one.
constexpr int kFormatVersion = 1;
constexpr int kMinPairs = 3;  // fewer views leave the intrinsics unconstrained

cv::Mat readGrey(const std::string& file) {
  // Checked first so the message is ours, not OpenCV's warning on stderr.
  if (!std::filesystem::is_regular_file(file)) {
    throw InvalidInput("calibration: expected an image file, '" + file + "' does not exist");
  }
  cv::Mat img = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (img.empty()) {
    throw InvalidInput("calibration: expected a readable image, cannot read '" + file + "'");
  }
  return img;
}

bool findCorners(const cv::Mat& grey, cv::Size board, std::vector<cv::Point2f>& corners) {
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, board, corners, flags)) return false;
  // Sub-pixel corners are what brings the RMS well below a pixel.
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

std::vector<cv::Point3f> boardPoints(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.innerCorners.height; ++r)
    for (int c = 0; c < board.innerCorners.width; ++c)
      points.emplace_back(static_cast<float>(c * board.squareSize),
                          static_cast<float>(r * board.squareSize), 0.0f);
  return points;
}

void checkInputs(const std::vector<std::string>& left, const std::vector<std::string>& right,
                 const ChessboardSpec& board) {
  if (left.empty() || left.size() != right.size()) {
    throw InvalidInput("calibration: expected as many left as right images (at least one), got " +
                       std::to_string(left.size()) + " left and " + std::to_string(right.size()) +
                       " right");
  }
  if (board.innerCorners.width < 2 || board.innerCorners.height < 2) {
    throw InvalidInput("calibration: expected at least 2x2 inner corners, got " +
                       sizeText(board.innerCorners));
  }
  if (!(board.squareSize > 0.0) || !std::isfinite(board.squareSize)) {
    throw InvalidInput("calibration: expected a square size > 0 m, got " +
                       std::to_string(board.squareSize));
  }
}

struct Views {
  cv::Size imageSize;
  std::vector<std::vector<cv::Point2f>> left, right;
  std::vector<std::string> skipped;
};

Views detectBoards(const std::vector<std::string>& leftFiles,
                   const std::vector<std::string>& rightFiles, cv::Size board) {
  Views views;
  for (std::size_t i = 0; i < leftFiles.size(); ++i) {
    const cv::Mat l = readGrey(leftFiles[i]);
    const cv::Mat r = readGrey(rightFiles[i]);
    if (i == 0) views.imageSize = l.size();
    if (l.size() != views.imageSize || r.size() != views.imageSize) {
      throw InvalidInput("calibration: expected every image to be " + sizeText(views.imageSize) +
                         " like '" + leftFiles[0] + "', got '" + leftFiles[i] + "' " +
                         sizeText(l.size()) + " and '" + rightFiles[i] + "' " + sizeText(r.size()));
    }
    std::vector<cv::Point2f> cl, cr;
    if (findCorners(l, board, cl) && findCorners(r, board, cr)) {
      views.left.push_back(std::move(cl));
      views.right.push_back(std::move(cr));
    } else {
      views.skipped.push_back(leftFiles[i]);
    }
  }
  return views;
}

std::string utcStamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &tm);
  return text;
}

// The left camera must see a point further right than the right camera
// does; with camera 1 = left that means T (camera 1 -> camera 2) points to -x.
void checkLeftIsLeft(const cv::Mat& T) {
  const double tx = T.at<double>(0), ty = T.at<double>(1);
  if (tx > 0 && std::abs(tx) > std::abs(ty)) {
    throw InvalidInput("calibration: the 'left' images come from the camera on the right (T = [" +
                       std::to_string(tx) + ", " + std::to_string(ty) + ", " +
                       std::to_string(T.at<double>(2)) + "]): swap the left and right lists");
  }
}

}  // namespace

cv::Size parseBoardSize(const std::string& text) {
  static const std::regex pattern(R"(\s*(\d{1,3})\s*[xX]\s*(\d{1,3})\s*)");
  std::smatch m;
  if (std::regex_match(text, m, pattern)) {
    const cv::Size s(std::stoi(m[1]), std::stoi(m[2]));
    if (s.width >= 2 && s.height >= 2) return s;
  }
  throw InvalidInput("board: expected COLSxROWS inner corners, each at least 2 (e.g. 9x6), got '" +
                     text + "'");
}

StereoCalibration calibrateStereo(const std::vector<std::string>& leftFiles,
                                  const std::vector<std::string>& rightFiles,
                                  const ChessboardSpec& board) {
  checkInputs(leftFiles, rightFiles, board);
  Views views = detectBoards(leftFiles, rightFiles, board.innerCorners);
  const int used = static_cast<int>(views.left.size());
  if (used == 0) {
    throw NotFound("calibration: no " + sizeText(board.innerCorners) +
                   " chessboard (inner corners, COLSxROWS) found in any of the " +
                   std::to_string(leftFiles.size()) + " pairs; check --board counts inner "
                   "corners, not squares");
  }
  if (used < kMinPairs) {
    throw RuntimeFailure("calibration: the board was found in both images of only " +
                         std::to_string(used) + " pair(s); expected at least " +
                         std::to_string(kMinPairs));
  }
  const std::vector<std::vector<cv::Point3f>> object(static_cast<std::size_t>(used),
                                                     boardPoints(board));
  StereoCalibration c;
  c.imageSize = views.imageSize;
  c.board = board.innerCorners;
  c.squareSize = board.squareSize;
  c.pairsUsed = used;
  c.skipped = std::move(views.skipped);
  // Each camera alone first: stereoCalibrate from scratch converges poorly.
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(object, views.left, c.imageSize, c.K1, c.D1, rv, tv);
  cv::calibrateCamera(object, views.right, c.imageSize, c.K2, c.D2, rv, tv);
  c.rms = cv::stereoCalibrate(
      object, views.left, views.right, c.K1, c.D1, c.K2, c.D2, c.imageSize, c.R, c.T, c.E, c.F,
      cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
  checkLeftIsLeft(c.T);
  // alpha 0: every rectified pixel is a real one, no black wedges for the
  // disparity search to trip on.
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.imageSize, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
  c.baseline = cv::norm(c.T);
  c.focalPx = c.P1.at<double>(0, 0);
  c.id = "stereo-" + sizeText(c.imageSize) + "-" + utcStamp();
  return c;
}

void saveCalibration(const StereoCalibration& c, const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw RuntimeFailure("cannot open '" + path + "' for writing");
    fs << "format_version" << kFormatVersion << "calibration_id" << c.id;
    fs << "image_width" << c.imageSize.width << "image_height" << c.imageSize.height;
    fs << "board_cols" << c.board.width << "board_rows" << c.board.height;
    fs << "square_size" << c.squareSize << "rms" << c.rms << "baseline" << c.baseline;
    fs << "focal_px" << c.focalPx << "pairs_used" << c.pairsUsed;
    fs << "K1" << c.K1 << "D1" << c.D1 << "K2" << c.K2 << "D2" << c.D2;
    fs << "R" << c.R << "T" << c.T << "E" << c.E << "F" << c.F;
    fs << "R1" << c.R1 << "R2" << c.R2 << "P1" << c.P1 << "P2" << c.P2 << "Q" << c.Q;
  } catch (const cv::Exception& e) {
    throw RuntimeFailure("calibration: cannot write '" + path + "': " + e.what());
  }
}

namespace {

cv::FileNode need(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    throw InvalidInput("calibration file '" + path + "': missing key '" + key + "'");
  }
  return node;
}

double needNumber(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::FileNode node = need(fs, key, path);
  if (!node.isReal() && !node.isInt()) {
    throw InvalidInput("calibration file '" + path + "': key '" + key + "' must be a number");
  }
  return static_cast<double>(node);
}

/// A whole number of [lo, hi] (a size, a count): one past an int is
/// undefined to convert (UBSan; e.g. an image_width of 7.68e9).
int needCount(const cv::FileStorage& fs, const std::string& key, const std::string& path, int lo, int hi) {
  const double value = needNumber(fs, key, path);
  if (!(value >= lo && value <= hi) || value != std::floor(value))
    throw InvalidInput("calibration file '" + path + "': key '" + key + "' must be a whole number of " +
                       std::to_string(lo) + " to " + std::to_string(hi) + ", got " + std::to_string(value));
  return static_cast<int>(value);
}

/// OpenCV's longest distortion model (k1..k6, p1, p2, s1..s4, tx, ty).
constexpr int kMaxDistortionCoefficients = 14;

// rows x cols of doubles; cols 0 means "a row or column vector of any length".
cv::Mat needMatrix(const cv::FileStorage& fs, const std::string& key, int rows, int cols,
                   const std::string& path) {
  // The declared shape is checked before OpenCV reads the data: a matrix
  // claiming millions of rows would make the read take seconds.
  const cv::FileNode node = need(fs, key, path);
  const int declaredRows = static_cast<int>(node["rows"]), declaredCols = static_cast<int>(node["cols"]);
  const bool shapeOk = cols == 0 ? std::min(declaredRows, declaredCols) == 1 &&
                                       std::max(declaredRows, declaredCols) <= kMaxDistortionCoefficients
                                 : declaredRows == rows && declaredCols == cols;
  if (!shapeOk)
    throw InvalidInput("calibration file '" + path + "': key '" + key + "' must be a " +
                       (cols == 0 ? "vector of at most " + std::to_string(kMaxDistortionCoefficients) + " values"
                                  : std::to_string(rows) + "x" + std::to_string(cols) + " matrix") +
                       ", it says " + std::to_string(declaredRows) + "x" + std::to_string(declaredCols));
  cv::Mat m;
  node >> m;
  const bool vector = cols == 0 && !m.empty() && (m.rows == 1 || m.cols == 1);
  if (m.empty() || (!vector && (m.rows != rows || m.cols != cols))) {
    throw InvalidInput("calibration file '" + path + "': key '" + key + "' must be a " +
                       (cols == 0 ? std::string("vector") :
                                    std::to_string(rows) + "x" + std::to_string(cols)) +
                       " matrix, got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
  }
  m.convertTo(m, CV_64F);
  return m;
}

}  // namespace

namespace {
StereoCalibration readCalibration(const cv::FileStorage& fs, const std::string& path);
}  // namespace

StereoCalibration loadCalibration(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InvalidInput("calibration file '" + path + "' does not exist");
  }
  const cv::FileStorage fs = openYaml(path, "calibration file");
  // OpenCV's reader asserts on nodes of the wrong kind (a sequence where a
  // matrix belongs, a matrix without a type): a malformed file, not a bug.
  try {
    return readCalibration(fs, path);
  } catch (const cv::Exception& e) {
    throw InvalidInput("calibration file '" + path + "' is malformed: " + e.err);
  }
}

namespace {

StereoCalibration readCalibration(const cv::FileStorage& fs, const std::string& path) {
  const int version = needCount(fs, "format_version", path, 0, 1000);
  if (version != kFormatVersion) {
    throw InvalidInput("calibration file '" + path + "': expected format_version " +
                       std::to_string(kFormatVersion) + ", got " + std::to_string(version));
  }
  StereoCalibration c;
  c.id = static_cast<std::string>(need(fs, "calibration_id", path));
  // A camera's image: 1 to 32767 a side, the largest OpenCV's maps take.
  c.imageSize = {needCount(fs, "image_width", path, 1, 32767), needCount(fs, "image_height", path, 1, 32767)};
  c.board = {needCount(fs, "board_cols", path, 0, 1000), needCount(fs, "board_rows", path, 0, 1000)};
  c.squareSize = needNumber(fs, "square_size", path);
  c.rms = needNumber(fs, "rms", path);
  c.baseline = needNumber(fs, "baseline", path);
  c.focalPx = needNumber(fs, "focal_px", path);
  c.pairsUsed = needCount(fs, "pairs_used", path, 0, 1000000);
  c.K1 = needMatrix(fs, "K1", 3, 3, path);
  c.D1 = needMatrix(fs, "D1", 1, 0, path);
  c.K2 = needMatrix(fs, "K2", 3, 3, path);
  c.D2 = needMatrix(fs, "D2", 1, 0, path);
  c.R = needMatrix(fs, "R", 3, 3, path);
  c.T = needMatrix(fs, "T", 3, 1, path);
  c.E = needMatrix(fs, "E", 3, 3, path);
  c.F = needMatrix(fs, "F", 3, 3, path);
  c.R1 = needMatrix(fs, "R1", 3, 3, path);
  c.R2 = needMatrix(fs, "R2", 3, 3, path);
  c.P1 = needMatrix(fs, "P1", 3, 4, path);
  c.P2 = needMatrix(fs, "P2", 3, 4, path);
  c.Q = needMatrix(fs, "Q", 4, 4, path);
  return c;
}

}  // namespace

RectificationMaps makeRectificationMaps(const StereoCalibration& c) {
  if (c.K1.empty() || c.R1.empty() || c.P1.empty() || c.imageSize.area() <= 0) {
    throw InvalidInput("rectification: expected a complete calibration (K1, R1, P1, ..., image "
                       "size), got an incomplete one ('" + c.id + "')");
  }
  RectificationMaps maps;
  maps.imageSize = c.imageSize;
  // Fixed-point maps: about twice as fast to remap with as float ones.
  cv::initUndistortRectifyMap(c.K1, c.D1, c.R1, c.P1, c.imageSize, CV_16SC2, maps.leftX,
                              maps.leftY);
  cv::initUndistortRectifyMap(c.K2, c.D2, c.R2, c.P2, c.imageSize, CV_16SC2, maps.rightX,
                              maps.rightY);
  return maps;
}

StereoPair rectifyPair(const cv::Mat& left, const cv::Mat& right, const RectificationMaps& maps) {
  if (left.size() != maps.imageSize || right.size() != maps.imageSize) {
    throw InvalidInput("rectification: expected a " + sizeText(maps.imageSize) +
                       " pair (the calibration's size), got left " + sizeText(left.size()) +
                       " and right " + sizeText(right.size()));
  }
  StereoPair out;
  cv::remap(left, out.left, maps.leftX, maps.leftY, cv::INTER_LINEAR);
  cv::remap(right, out.right, maps.rightX, maps.rightY, cv::INTER_LINEAR);
  return out;
}

}  // namespace fv
