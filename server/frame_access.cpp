#include "server/frame_access.hpp"

#include <opencv2/imgproc.hpp>

#include "server/idl_conversions.hpp"
#include "skills/rect_text.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

namespace {

/// 64-bit arithmetic: a remote x of 2^31 - 50 must not wrap into the image.
void requireInside(const cv::Rect& r, const cv::Size& size, const char* image) {
  const long long right = 1ll * r.x + r.width, bottom = 1ll * r.y + r.height;
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || right > size.width || bottom > size.height)
    throw InvalidInput("region " + toString(r) + " is not inside the " + std::to_string(size.width) + "x" +
                       std::to_string(size.height) + " " + image + " image");
}

const char* sideName(V::ImageSide side) { return side == V::LEFT ? "left" : "right"; }

}  // namespace

HeldPixels heldRegion(const FrameStore& store, std::uint64_t handle, V::ImageSide side, const cv::Rect& region,
                      V::PixelFormat format) {
  if (side != V::LEFT && side != V::RIGHT) throw InvalidInput("unknown image side " + std::to_string(int(side)));
  if (format != V::BGR8 && format != V::GRAY8)
    throw InvalidInput("unknown pixel format " + std::to_string(int(format)));
  std::shared_ptr<const StereoFrame> frame = store.get(handle);
  const cv::Mat& image = side == V::LEFT ? frame->left : frame->right;
  requireInside(region, image.size(), sideName(side));
  if (format == V::BGR8) return {image(region), std::move(frame)};
  cv::Mat grey;
  cv::cvtColor(image(region), grey, cv::COLOR_BGR2GRAY);
  return {grey, nullptr};
}

cv::Rect FrameAccess::regionOf(const V::ImageInput& input) {
  if (input._d() == V::HELD_REGION) return toRect(input.held().region);
  const V::Image& image = input.pixels();
  return {0, 0, static_cast<int>(std::min<unsigned long>(image.width, kMaxImageSide)),
          static_cast<int>(std::min<unsigned long>(image.height, kMaxImageSide))};
}

HeldPixels FrameAccess::resolve(const V::ImageInput& input, const char* what) const {
  if (input._d() == V::INLINE_IMAGE) return {toMat(input.pixels(), what), nullptr};
  if (input._d() != V::HELD_REGION) throw InvalidInput(std::string(what) + ": unknown image kind " + std::to_string(int(input._d())));
  const V::HeldRegion& held = input.held();
  const cv::Rect region = toRect(held.region);
  if (local_ && local_->id() == held.frame.store.in())
    return heldRegion(*local_, held.frame.id, held.side, region, held.format);
  // Another process holds the pair: fetch only the region, once.
  const std::string frame = "frame " + std::to_string(held.frame.id) + " of " + held.frame.store.in();
  if (CORBA::is_nil(held.frame.source)) throw FrameGone(std::string(what) + ": " + frame + " names no holder");
  try {
    omniORB::setClientCallTimeout(held.frame.source.in(), 10000);
    std::shared_ptr<V::Image> pixels(held.frame.source->pixels(held.frame, held.side, held.region, held.format));
    const cv::Mat image = toMat(*pixels, what);
    if (image.size() != region.size() || (held.format == V::GRAY8) != (image.channels() == 1))
      throw InvalidInput(std::string(what) + ": the holder of " + frame + " answered a " +
                         std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image for " +
                         toString(region));
    return {image, std::move(pixels)};
  } catch (const V::FrameGone& e) {
    throw FrameGone(std::string(what) + ": " + e.reason.in());
  } catch (const V::InvalidArgument& e) {
    throw InvalidInput(std::string(what) + ": " + e.reason.in());
  } catch (const CORBA::SystemException& e) {
    throw FrameGone(std::string(what) + ": the AcquireStereo holding " + frame + " cannot be reached (" +
                    e._name() + ")");
  }
}

}  // namespace fv::corba
