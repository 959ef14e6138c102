#pragma once
// Video out through OpenCV's VideoWriter (docs/rendering.md "Video"): the replays and execution
// sequences of the review report. WebM with VP8 (plays in every browser, no network, no
// proprietary codec); Motion-JPEG in AVI when the path ends in ".avi".

#include <filesystem>
#include <memory>

#include "render/image.h"

namespace pbd::render {

class VideoWriter {
 public:
  /// Opens `path` (.webm: VP8; .avi: MJPG) for frames of width × height at `fps` (> 0). Throws
  /// InputError "<path>: cannot write video (...)" for another extension, a bad size or rate, or
  /// when the encoder cannot be opened.
  static std::unique_ptr<VideoWriter> Make(const std::filesystem::path& path, double fps, int width, int height);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame. Throws InputError when its size differs from the video's.
  void Write(const Image& frame);
  /// Finishes the file (also done by the destructor). Returns the frames written.
  int Close();

  struct Impl;

 private:
  explicit VideoWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbd::render
