// Speed and memory of the closed-loop segmentation (docs/results.md,
// "Segmentation speed").
//
// One deterministic synthetic 1024x768 BGR scene, the ROI the whole image:
// a grey-white background with mild noise and four shaded, noisy objects of
// distinct hues - a green bottle, a blue glass (with a white highlight), a
// red mug whose hue straddles 179 -> 0 (the wrap-around matters), a yellow
// pack. Everything runs on one core (cv::setNumThreads(1)).
//
// Benchmarks:
//   BM_HueCodes/robust, /paper              fv::hueCodes, with / without the
//                                           achromatic limits, identity gains
//   BM_NeutralGains                         fv::neutralGains (colour cast)
//   BM_CvtColor_HSV                         cv::cvtColor BGR->HSV of the scene:
//                                           the yardstick (the target: robust
//                                           segment within 3 of these)
//   BM_HueCodes_RobustWithGains             fv::hueCodes with the scene's
//                                           gains, as robust segment() calls it
//   BM_Characteristic_OnePass/<spec>        fv::characteristicOnePass
//   BM_Characteristic_ReferenceSweep/<spec> the per-increment reference sweep
//     <spec>: paper    = SweepSpec{20,false} on the robust hue codes
//             circular = SweepSpec{20,true}  on the robust hue codes
//             paper_on_paper_codes = SweepSpec{20,false} on the paper's codes
//             (no achromatic limits: every background pixel has a hue)
//   BM_LabelRegions_RobustObjects           fv::labelRegions on the ROI-sized
//                                           mask of each object robust mode
//                                           finds (it labels one per object)
//   BM_DescribeBlobs_RobustObjects          fv::describeBlobs on those labels
//   BM_Segment_Robust, _Paper, _OpenLoop    the whole fv::segment(image, roi)
//   BM_Segment_Robust_FreshPages            the same robust call after
//                                           malloc_trim(0): its buffers are
//                                           fresh pages (page-fault cost)
//
// Counters:
//   speedup          (reference only) best reference call / best one-pass
//                    batch, thread CPU time, both in the same process on
//                    the same codes; the reference also checks that both
//                    give the same I(i) (the run fails otherwise)
//   onepass_ms       (reference only) that best one-pass CPU time
//   peak_heap_MiB    heap in use at the peak of one call, above what was in
//                    use before it (malloc is counted in this executable)
//   allocs           heap allocations per call
//   maxrss_growth_MiB (BM_Segment_Robust) growth of the process's peak
//                    resident set over the first segment call, measured in
//                    main() before any benchmark ran
//   page_faults      (segment, labelling) minor page faults per call
//   objects          objects the segmentation returned
#include <malloc.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "skills/colour/colour.hpp"
#include "skills/segmentation/characteristic.hpp"
#include "skills/segmentation/segmentation.hpp"

// ---- Heap counter -------------------------------------------------------
// malloc, free and friends of this executable forward to glibc's own
// (__libc_*) and keep the bytes in use, their peak and the number of
// allocations. Shared libraries (OpenCV, libstdc++'s operator new) resolve
// malloc to these definitions, so every allocation of a segment call is
// seen. Single-threaded use; relaxed atomics keep it cheap.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace heap {
std::atomic<long long> live{0};
std::atomic<long long> peak{0};
std::atomic<long long> allocations{0};

inline void added(void* p) {
  if (!p) return;
  const long long size = static_cast<long long>(malloc_usable_size(p));
  const long long now = live.fetch_add(size, std::memory_order_relaxed) + size;
  allocations.fetch_add(1, std::memory_order_relaxed);
  long long top = peak.load(std::memory_order_relaxed);
  while (now > top && !peak.compare_exchange_weak(top, now, std::memory_order_relaxed)) {
  }
}

inline void removed(void* p) {
  if (p) live.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
}

/// Peak heap growth and allocation count over a scope.
class Scope {
 public:
  Scope()
      : base_(live.load(std::memory_order_relaxed)),
        allocations_(heap::allocations.load(std::memory_order_relaxed)) {
    peak.store(base_, std::memory_order_relaxed);
  }
  long long peakGrowth() const { return peak.load(std::memory_order_relaxed) - base_; }
  long long allocations() const {
    return heap::allocations.load(std::memory_order_relaxed) - allocations_;
  }

 private:
  long long base_;
  long long allocations_;
};
}  // namespace heap

extern "C" {
void* malloc(std::size_t size) noexcept {
  void* p = __libc_malloc(size);
  heap::added(p);
  return p;
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  void* p = __libc_calloc(count, size);
  heap::added(p);
  return p;
}
void* realloc(void* old, std::size_t size) noexcept {
  const long long before = old ? static_cast<long long>(malloc_usable_size(old)) : 0;
  void* p = __libc_realloc(old, size);
  if (p || size == 0) heap::live.fetch_sub(before, std::memory_order_relaxed);
  if (p) {
    heap::added(p);
    if (old) heap::allocations.fetch_sub(1, std::memory_order_relaxed);  // a resize
  }
  return p;
}
void free(void* p) noexcept {
  heap::removed(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  void* p = __libc_memalign(alignment, size);
  heap::added(p);
  return p;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  return memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = memalign(alignment, size);
  if (!p && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t size) noexcept { return memalign(4096, size); }
}

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

// ---- The scene ----------------------------------------------------------

struct Shape {
  cv::Mat mask;            // where the shape is (CV_8UC1, 255 inside)
  cv::Vec3d colour;        // BGR at full light
  double centreX, halfWidth;  // cylinder shading across x
};

cv::Mat shapeMask(const cv::Size& size) { return cv::Mat::zeros(size, CV_8UC1); }

/// 1024x768 BGR: a light grey-white background (a vertical gradient,
/// 3 levels of noise) and four objects shaded like cylinders (55% light at
/// their edges, 100% in the middle) with 6 levels of noise per channel.
/// The objects do not touch: robust mode gives a connected region of
/// object pixels whole to one object, which is not what is measured here.
/// Noise is drawn pixel by pixel from one seeded cv::RNG, so the scene is
/// the same bit for bit on every run and no large temporary is made (the
/// peak-RSS measurement in main() relies on that).
cv::Mat makeScene() {
  const cv::Size size(1024, 768);
  std::vector<Shape> shapes;

  {  // Green bottle: an elliptic body and a neck.
    Shape s{shapeMask(size), {40, 170, 50}, 220, 90};
    cv::ellipse(s.mask, {220, 480}, {90, 190}, 0, 0, 360, 255, cv::FILLED);
    cv::rectangle(s.mask, cv::Point(192, 190), cv::Point(248, 320), 255, cv::FILLED);
    shapes.push_back(s);
  }
  {  // Blue glass: a body with an elliptic rim.
    Shape s{shapeMask(size), {200, 110, 30}, 490, 70};
    cv::rectangle(s.mask, cv::Point(420, 330), cv::Point(560, 620), 255, cv::FILLED);
    cv::ellipse(s.mask, {490, 330}, {70, 22}, 0, 0, 360, 255, cv::FILLED);
    shapes.push_back(s);
  }
  {  // Red mug and its handle: B a little above G puts the hue just below
     // 360 degrees, so the noise spreads it over 176..179 and 0..3.
    Shape s{shapeMask(size), {34, 30, 200}, 705, 70};
    cv::rectangle(s.mask, cv::Point(635, 400), cv::Point(775, 610), 255, cv::FILLED);
    cv::ellipse(s.mask, {775, 500}, {55, 70}, 0, -90, 90, 255, 26);
    shapes.push_back(s);
  }
  {  // Yellow pack.
    Shape s{shapeMask(size), {30, 190, 225}, 935, 65};
    cv::rectangle(s.mask, cv::Point(870, 250), cv::Point(1000, 560), 255, cv::FILLED);
    shapes.push_back(s);
  }
  cv::Mat highlight = shapeMask(size);  // a white reflection on the glass
  cv::rectangle(highlight, cv::Point(450, 360), cv::Point(462, 590), 255, cv::FILLED);

  cv::RNG rng(0x5EED2024u);
  cv::Mat scene(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    cv::Vec3b* out = scene.ptr<cv::Vec3b>(y);
    const double grey = 236.0 - 36.0 * y / (size.height - 1);
    for (int x = 0; x < size.width; ++x) {
      cv::Vec3d colour(grey, grey, grey + 2.0);  // a slightly cool white
      double sigma = 3.0;
      for (const Shape& s : shapes) {
        if (!s.mask.at<std::uint8_t>(y, x)) continue;
        const double t = std::min(1.0, std::abs(x - s.centreX) / s.halfWidth);
        colour = s.colour * (0.55 + 0.45 * std::cos(t * CV_PI / 2));
        sigma = 6.0;
      }
      if (highlight.at<std::uint8_t>(y, x)) colour = {245, 245, 248};
      for (int c = 0; c < 3; ++c)
        out[x][c] = cv::saturate_cast<std::uint8_t>(colour[c] + rng.gaussian(sigma));
    }
  }
  return scene;
}

const cv::Mat& scene() {
  static const cv::Mat image = makeScene();
  return image;
}

const cv::Rect& wholeImage() {
  static const cv::Rect roi(0, 0, scene().cols, scene().rows);
  return roi;
}

enum class Codes { Robust, Paper };

const cv::Mat& codes(Codes which) {
  static const cv::Mat robust = fv::hueCodes(scene(), fv::AchromaticLimits{});
  static const cv::Mat paper = fv::hueCodes(scene(), fv::AchromaticLimits{false});
  return which == Codes::Robust ? robust : paper;
}

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Minor page faults per iteration over a scope: fresh pages the kernel
/// had to map (and zero) for the call's buffers.
class FaultScope {
 public:
  FaultScope() : start_(minorFaults()) {}
  void report(benchmark::State& state) const {
    state.counters["page_faults"] = static_cast<double>(minorFaults() - start_) /
                                    static_cast<double>(state.iterations());
  }

 private:
  long start_;
};

void reportHeap(benchmark::State& state, const heap::Scope& scope) {
  state.counters["peak_heap_MiB"] = static_cast<double>(scope.peakGrowth()) / kMiB;
  state.counters["allocs"] =
      static_cast<double>(scope.allocations()) / static_cast<double>(state.iterations());
}

void setPixels(benchmark::State& state, const cv::Mat& image) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(image.total()));
}

bool sameCharacteristic(const fv::Characteristic& a, const fv::Characteristic& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].segmented != b[i].segmented || a[i].surrounded != b[i].surrounded ||
        a[i].uncertainty != b[i].uncertainty || !(a[i].interval == b[i].interval))
      return false;
  return true;
}

// ---- Benchmarks ---------------------------------------------------------

/// With --benchmark_repetitions=N, the "min" aggregate: the repetition
/// least disturbed by other work on the machine.
double minOf(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

/// Every benchmark reports in ms and has the "min" aggregate.
void inMilliseconds(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->ComputeStatistics("min", minOf);
}

void BM_HueCodes(benchmark::State& state, bool robust) {
  const cv::Mat& image = scene();
  fv::AchromaticLimits limits;
  limits.enabled = robust;
  benchmark::DoNotOptimize(fv::hueCodes(image, limits));  // the lookup table is built once
  heap::Scope scope;
  for (auto _ : state) {
    cv::Mat c = fv::hueCodes(image, limits);
    benchmark::DoNotOptimize(c.data);
  }
  reportHeap(state, scope);
  setPixels(state, image);
}
BENCHMARK_CAPTURE(BM_HueCodes, robust, true)->Apply(inMilliseconds);
BENCHMARK_CAPTURE(BM_HueCodes, paper, false)->Apply(inMilliseconds);

void BM_NeutralGains(benchmark::State& state) {
  const cv::Mat& image = scene();
  for (auto _ : state) {
    fv::ColourGains g = fv::neutralGains(image);
    benchmark::DoNotOptimize(g);
  }
  const fv::ColourGains g = fv::neutralGains(image);
  state.counters["identity"] = g.identity() ? 1 : 0;
}
BENCHMARK(BM_NeutralGains)->Apply(inMilliseconds);

/// The yardstick of the speed target: OpenCV's own colour conversion of the same
/// frame, one core. Robust segment() should cost at most 3 of these.
void BM_CvtColor_HSV(benchmark::State& state) {
  const cv::Mat& image = scene();
  cv::Mat hsv;
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);  // its tables and the output are made once
  for (auto _ : state) {
    cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
    benchmark::DoNotOptimize(hsv.data);
  }
  setPixels(state, image);
}
BENCHMARK(BM_CvtColor_HSV)->Apply(inMilliseconds);

/// What robust segment() runs: the hue codes after the scene's colour cast
/// (its white is a little cool, so the gains are not the identity).
void BM_HueCodes_RobustWithGains(benchmark::State& state) {
  const cv::Mat& image = scene();
  const fv::ColourGains gains = fv::neutralGains(image);
  benchmark::DoNotOptimize(fv::hueCodes(image, {}, gains));
  heap::Scope scope;
  for (auto _ : state) {
    cv::Mat c = fv::hueCodes(image, {}, gains);
    benchmark::DoNotOptimize(c.data);
  }
  reportHeap(state, scope);
  setPixels(state, image);
}
BENCHMARK(BM_HueCodes_RobustWithGains)->Apply(inMilliseconds);

void BM_Characteristic_OnePass(benchmark::State& state, fv::SweepSpec spec, Codes which) {
  const cv::Mat& c = codes(which);
  heap::Scope scope;
  for (auto _ : state) {
    fv::Characteristic ch = fv::characteristicOnePass(c, spec);
    benchmark::DoNotOptimize(ch.data());
  }
  reportHeap(state, scope);
  setPixels(state, c);
}
BENCHMARK_CAPTURE(BM_Characteristic_OnePass, paper, fv::SweepSpec{20, false}, Codes::Robust)
    ->Apply(inMilliseconds);
BENCHMARK_CAPTURE(BM_Characteristic_OnePass, circular, fv::SweepSpec{20, true}, Codes::Robust)
    ->Apply(inMilliseconds);
BENCHMARK_CAPTURE(BM_Characteristic_OnePass, paper_on_paper_codes, fv::SweepSpec{20, false},
                  Codes::Paper)
    ->Apply(inMilliseconds);

/// CPU time of this thread, in seconds: unlike the wall clock it does not
/// count the time other processes had the core (the speed ratio is taken
/// on it, so that a busy machine does not skew one side of it).
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU time of one one-pass call: the best mean of 10 batches of at least
/// 30 ms each. The best batch is the one least disturbed by other work on
/// the machine, as the best reference iteration is (see below).
double onePassSeconds(const cv::Mat& c, const fv::SweepSpec& spec) {
  benchmark::DoNotOptimize(fv::characteristicOnePass(c, spec).data());  // warm
  double best = 1e9;
  for (int batch = 0; batch < 10; ++batch) {
    const double start = threadCpuSeconds();
    int calls = 0;
    double elapsed = 0.0;
    do {
      fv::Characteristic ch = fv::characteristicOnePass(c, spec);
      benchmark::DoNotOptimize(ch.data());
      ++calls;
      elapsed = threadCpuSeconds() - start;
    } while (elapsed < 0.03);
    best = std::min(best, elapsed / calls);
  }
  return best;
}

void BM_Characteristic_ReferenceSweep(benchmark::State& state, fv::SweepSpec spec, Codes which) {
  const cv::Mat& c = codes(which);
  fv::Characteristic reference;
  heap::Scope scope;
  // Each call's CPU time is also taken here (calls of 0.1 s and more: the
  // clock's own cost is nothing), so that the speed ratio needs no second
  // run: best reference call against best one-pass batch.
  double referenceSeconds = 1e9;
  for (auto _ : state) {
    const double start = threadCpuSeconds();
    reference = fv::characteristicReferenceSweep(c, spec);
    benchmark::DoNotOptimize(reference.data());
    referenceSeconds = std::min(referenceSeconds, threadCpuSeconds() - start);
  }
  reportHeap(state, scope);
  setPixels(state, c);
  if (!sameCharacteristic(reference, fv::characteristicOnePass(c, spec))) {
    state.SkipWithError("one-pass and reference characteristics differ");
    return;
  }
  const double onePass = onePassSeconds(c, spec);
  state.counters["onepass_ms"] = onePass * 1e3;
  state.counters["speedup"] = referenceSeconds / onePass;
}
BENCHMARK_CAPTURE(BM_Characteristic_ReferenceSweep, paper, fv::SweepSpec{20, false}, Codes::Robust)
    ->Apply(inMilliseconds)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Characteristic_ReferenceSweep, circular, fv::SweepSpec{20, true},
                  Codes::Robust)
    ->Apply(inMilliseconds)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Characteristic_ReferenceSweep, paper_on_paper_codes, fv::SweepSpec{20, false},
                  Codes::Paper)
    ->Apply(inMilliseconds)
    ->Iterations(3);

// The masks of the objects robust mode finds in the scene, ROI-sized: the
// inputs of the labelling and description steps it runs once per object.
const std::vector<cv::Mat>& objectMasks() {
  static const std::vector<cv::Mat> masks = [] {
    std::vector<cv::Mat> out;
    for (const fv::SegmentedObject& o : fv::segment(scene(), wholeImage(), {}).objects)
      out.push_back(o.mask);
    return out;
  }();
  return masks;
}

void BM_LabelRegions_RobustObjects(benchmark::State& state) {
  const std::vector<cv::Mat>& masks = objectMasks();
  heap::Scope scope;
  FaultScope faults;
  for (auto _ : state)
    for (const cv::Mat& mask : masks) {
      fv::Regions r = fv::labelRegions(mask);
      benchmark::DoNotOptimize(r.labels.data);
    }
  faults.report(state);
  reportHeap(state, scope);
  state.counters["masks"] = static_cast<double>(masks.size());
}
BENCHMARK(BM_LabelRegions_RobustObjects)->Apply(inMilliseconds);

void BM_DescribeBlobs_RobustObjects(benchmark::State& state) {
  std::vector<fv::Regions> regions;
  for (const cv::Mat& mask : objectMasks()) regions.push_back(fv::labelRegions(mask));
  const fv::BlobFilter filter{30, 0.1};
  heap::Scope scope;
  for (auto _ : state)
    for (const fv::Regions& r : regions) {
      cv::Mat kept;
      std::vector<fv::Blob> blobs = fv::describeBlobs(r, filter, {}, &kept);
      benchmark::DoNotOptimize(blobs.data());
    }
  reportHeap(state, scope);
  state.counters["masks"] = static_cast<double>(regions.size());
}
BENCHMARK(BM_DescribeBlobs_RobustObjects)->Apply(inMilliseconds);

// Measured in main() before any benchmark, see measureRssGrowth().
double gMaxRssGrowthMiB = -1.0;

void runSegment(benchmark::State& state, fv::SegmentationMode mode) {
  const cv::Mat& image = scene();
  fv::SegmentationOptions options;
  options.mode = mode;
  std::size_t objects = 0;
  heap::Scope scope;
  FaultScope faults;
  for (auto _ : state) {
    fv::Segmentation s = fv::segment(image, wholeImage(), options);
    objects = s.objects.size();
    benchmark::DoNotOptimize(s.objects.data());
  }
  faults.report(state);
  reportHeap(state, scope);
  setPixels(state, image);
  state.counters["objects"] = static_cast<double>(objects);
  if (mode == fv::SegmentationMode::Robust && gMaxRssGrowthMiB >= 0.0)
    state.counters["maxrss_growth_MiB"] = gMaxRssGrowthMiB;
}

void BM_Segment_Robust(benchmark::State& state) { runSegment(state, fv::SegmentationMode::Robust); }
void BM_Segment_Paper(benchmark::State& state) { runSegment(state, fv::SegmentationMode::Paper); }
void BM_Segment_OpenLoop(benchmark::State& state) {
  runSegment(state, fv::SegmentationMode::OpenLoop);
}
/// The same call when the process's free heap went back to the kernel
/// before it (malloc_trim, untimed): every buffer of the call is a fresh
/// page that the kernel maps and zeroes, as in a process that does other
/// work between segmentations or whose allocator trims (glibc's defaults
/// do, for blocks this large). BM_Segment_Robust is the other case: main()
/// tells the allocator to keep the pages, and each call reuses the last's.
void BM_Segment_Robust_FreshPages(benchmark::State& state) {
  const cv::Mat& image = scene();
  FaultScope faults;
  for (auto _ : state) {
    state.PauseTiming();
    malloc_trim(0);
    state.ResumeTiming();
    fv::Segmentation s = fv::segment(image, wholeImage(), {});
    benchmark::DoNotOptimize(s.objects.data());
  }
  faults.report(state);
}

BENCHMARK(BM_Segment_Robust)->Apply(inMilliseconds);
BENCHMARK(BM_Segment_Robust_FreshPages)->Apply(inMilliseconds);
BENCHMARK(BM_Segment_Paper)->Apply(inMilliseconds);
BENCHMARK(BM_Segment_OpenLoop)->Apply(inMilliseconds);

double maxRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

/// Peak-RSS growth over the first robust segment call of the process: the
/// scene exists, the hue table is built, nothing else large was ever
/// allocated, so the growth is (at most) the call's own working set.
std::string measureRssGrowth() {
  const cv::Mat& image = scene();
  benchmark::DoNotOptimize(fv::hueCodes(image(cv::Rect(0, 0, 3, 3)), {}).data);
  const double before = maxRssMiB();
  const fv::Segmentation s = fv::segment(image, wholeImage(), {});
  const double after = maxRssMiB();
  gMaxRssGrowthMiB = after - before;
  std::string objects;
  for (const fv::SegmentedObject& o : s.objects)
    objects += (objects.empty() ? "" : " ") + o.colour + fv::toString(o.interval) + ":" +
               std::to_string(o.area());
  return objects;
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core
  // Keep freed memory in the process (no mmap for big blocks, no trimming),
  // so that every benchmark but BM_Segment_Robust_FreshPages measures the
  // calls with their pages already mapped. With glibc's defaults, whether a
  // call reuses pages or faults fresh ones depends on the allocation
  // history (which benchmarks ran before), and a page fault costs ~10 us on
  // this virtual machine: the figures would depend on the filter.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const std::string objects = measureRssGrowth();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("scene", "synthetic 1024x768 BGR, seed 0x5EED2024, ROI: whole image");
  benchmark::AddCustomContext("robust_objects", objects);
  benchmark::AddCustomContext("cv_threads", std::to_string(cv::getNumThreads()));
  benchmark::AddCustomContext("segment_robust_maxrss_growth_MiB", std::to_string(gMaxRssGrowthMiB));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
