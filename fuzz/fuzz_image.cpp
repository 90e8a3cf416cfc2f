// An Image argument (every skill's inline input) through toMat: a view of
// exactly width x height pixels of its format, or InvalidInput.
#include <cstring>

#include "base/errors.hpp"
#include "fuzz/fuzz_support.hpp"
#include "idl/corba/idl_conversions.hpp"

namespace V = ::FRIEND::Vision;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto image = fv::fuzz::fromCdr<V::Image>(data, size);
  if (!image) return 0;
  try {
    const cv::Mat view = fv::corba::toMat(*image, "image");
    const int channels = image->format == V::BGR8 ? 3 : 1;
    if (view.cols != static_cast<int>(image->width) || view.rows != static_cast<int>(image->height) ||
        view.channels() != channels || view.total() * view.elemSize() != image->data.length())
      fv::fuzz::finding("toMat's view disagrees with the image it was given");
    const V::Image back = fv::corba::toIdl(view);
    if (back.data.length() != image->data.length() ||
        std::memcmp(back.data.get_buffer(), image->data.get_buffer(), back.data.length()) != 0)
      fv::fuzz::finding("toIdl(toMat(image)) is not the image");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
