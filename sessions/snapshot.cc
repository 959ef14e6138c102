#include "sessions/snapshot.h"

#include <unistd.h>

#include <algorithm>
#include <set>
#include <system_error>

#include "core/error.h"
#include "render/image.h"

namespace pbd {

SnapshotReport RunSnapshot(const std::filesystem::path& session_path, const std::filesystem::path& goldens_dir,
                           const SnapshotOptions& options) {
  std::error_code ec;
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("pbd-snapshot-" + std::to_string(::getpid()));
  std::filesystem::remove_all(work, ec);
  const ReviewResult review = WriteReviewReport(session_path, work, options.review);
  const std::filesystem::path failures = options.failure_dir.empty() ? goldens_dir / "failures" : options.failure_dir;
  std::filesystem::create_directories(goldens_dir, ec);
  if (ec) throw InputError("cannot create " + goldens_dir.string() + ": " + ec.message());
  SnapshotReport report;
  std::set<std::string> rendered;
  std::vector<std::filesystem::path> images = review.images;
  std::sort(images.begin(), images.end());
  for (const std::filesystem::path& image : images) {
    SnapshotItem item;
    item.name = image.filename().string();
    rendered.insert(item.name);
    item.result = render::CheckSnapshot(render::LoadImageFile(image), goldens_dir / item.name, failures,
                                        options.compare, options.update);
    if (!item.result.matches) ++report.failures;
    report.items.push_back(std::move(item));
  }
  if (!options.update) {
    std::vector<std::filesystem::path> goldens;
    for (const auto& entry : std::filesystem::directory_iterator(goldens_dir, ec)) {
      if (entry.is_regular_file() && entry.path().extension() == ".png") goldens.push_back(entry.path());
    }
    std::sort(goldens.begin(), goldens.end());
    for (const std::filesystem::path& g : goldens) {
      if (rendered.count(g.filename().string()) != 0) continue;
      SnapshotItem item;
      item.name = g.filename().string();
      item.missing_image = true;
      item.result.message = "golden " + g.string() + " has no rendered image of that name (the session has fewer views)";
      ++report.failures;
      report.items.push_back(std::move(item));
    }
  }
  std::filesystem::remove_all(work, ec);
  return report;
}

}  // namespace pbd
