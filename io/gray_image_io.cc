#include "io/gray_image_io.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/file_util.h"

namespace pbd {

GrayImage DecodeGrayImage(std::string_view bytes, const std::string& source) {
  if (bytes.empty()) throw InputError(source + ": expected an image, got an empty file");
  cv::Mat m;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    m = cv::imdecode(buf, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception&) {
    m = cv::Mat();
  }
  if (m.empty() || m.cols < 1 || m.rows < 1) throw InputError(source + ": expected an image OpenCV can decode (PNG, TIFF, ...)");
  if (m.depth() != CV_8U && m.depth() != CV_16U) throw InputError(source + ": expected an 8- or 16-bit image");
  if (m.channels() == 3) {
    cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  } else if (m.channels() == 4) {
    cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
  } else if (m.channels() != 1) {
    throw InputError(source + ": expected a grey or colour image, got " + std::to_string(m.channels()) + " channels");
  }
  const double scale = m.depth() == CV_8U ? 1.0 / 255.0 : 1.0 / 65535.0;
  cv::Mat f;
  m.convertTo(f, CV_32F, scale);
  GrayImage out;
  out.width = f.cols;
  out.height = f.rows;
  out.pixels.resize(static_cast<std::size_t>(f.cols) * static_cast<std::size_t>(f.rows));
  for (int v = 0; v < f.rows; ++v) std::copy(f.ptr<float>(v), f.ptr<float>(v) + f.cols, out.pixels.begin() + static_cast<std::ptrdiff_t>(v) * f.cols);
  return out;
}

GrayImage LoadGrayImage(const std::filesystem::path& path) { return DecodeGrayImage(ReadFileBytes(path), path.string()); }

void SaveGrayImage(const GrayImage& image, const std::filesystem::path& path) {
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw InputError(path.string() + ": expected an image of width × height pixels");
  }
  cv::Mat m(image.height, image.width, CV_8U);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float x = image.at(u, v);
      m.at<unsigned char>(v, u) = static_cast<unsigned char>(std::lround(std::clamp(std::isfinite(x) ? x : 0.0f, 0.0f, 1.0f) * 255.0f));
    }
  }
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", m, bytes)) throw InputError(path.string() + ": cannot encode the PNG");
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace pbd
