#include "render/video.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "core/error.h"

namespace pbd::render {

struct VideoWriter::Impl {
  std::filesystem::path path;
  int width = 0, height = 0;
  int frames = 0;
  cv::VideoWriter writer;
};

VideoWriter::VideoWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

VideoWriter::~VideoWriter() { Close(); }

std::unique_ptr<VideoWriter> VideoWriter::Make(const std::filesystem::path& path, double fps, int width, int height) {
  const std::string ext = path.extension().string();
  int fourcc = 0;
  if (ext == ".webm") {
    fourcc = cv::VideoWriter::fourcc('V', 'P', '8', '0');
  } else if (ext == ".avi") {
    fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  } else {
    throw InputError(path.string() + ": cannot write video (expected a .webm or .avi path)");
  }
  if (!(fps > 0) || !std::isfinite(fps) || width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) {
    throw InputError(path.string() + ": cannot write video (expected fps > 0 and an even size ≥ 2×2, got " +
                     FormatNumber(fps) + " fps, " + std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->width = width;
  impl->height = height;
  // The WebM muxer has no codec tags, so OpenCV's FFmpeg backend prints "tag ... is not supported"
  // straight to stderr (fprintf, not its logger) before it uses the VP8 codec it found for the tag.
  // Keep that off the user's terminal: stderr goes to /dev/null while the writer opens.
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int null_fd = ::open("/dev/null", O_WRONLY);
  if (saved >= 0 && null_fd >= 0) ::dup2(null_fd, 2);
  const bool ok = impl->writer.open(path.string(), cv::CAP_FFMPEG, fourcc, fps, cv::Size(width, height));
  std::fflush(stderr);
  if (saved >= 0) {
    ::dup2(saved, 2);
    ::close(saved);
  }
  if (null_fd >= 0) ::close(null_fd);
  if (!ok || !impl->writer.isOpened()) throw InputError(path.string() + ": cannot write video (encoder not available)");
  return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(impl)));
}

void VideoWriter::Write(const Image& frame) {
  if (frame.width != impl_->width || frame.height != impl_->height) {
    throw InputError(impl_->path.string() + ": frame " + std::to_string(impl_->frames) + " is " +
                     std::to_string(frame.width) + "x" + std::to_string(frame.height) + ", expected " +
                     std::to_string(impl_->width) + "x" + std::to_string(impl_->height));
  }
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  impl_->writer.write(bgr);
  ++impl_->frames;
}

int VideoWriter::Close() {
  if (impl_ != nullptr && impl_->writer.isOpened()) impl_->writer.release();
  return impl_ != nullptr ? impl_->frames : 0;
}

}  // namespace pbd::render
