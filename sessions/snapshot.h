#pragma once
// `pbd snapshot` (docs/rendering.md "Snapshot tests", docs/cli.md): renders a session's review views
// (exactly the images `pbd review` writes) and compares each with the team's golden image of the
// same name, writing actual and diff images for every difference — or, with `update`, makes the
// rendered images the new goldens.

#include <filesystem>
#include <string>
#include <vector>

#include "render/image_compare.h"
#include "sessions/review.h"

namespace pbd {

struct SnapshotOptions {
  ReviewOptions review;
  render::ImageCompareOptions compare;
  bool update = false;
  /// Where actual/diff images of failures go (default: <goldens>/failures).
  std::filesystem::path failure_dir;
};

struct SnapshotItem {
  std::string name;                    ///< image file name
  render::ImageCompareResult result;
  bool missing_image = false;          ///< a golden without a rendered image of that name
};

struct SnapshotReport {
  std::vector<SnapshotItem> items;
  int failures = 0;
};

/// Renders the views of the session at `session_path` and checks them against `goldens_dir`.
/// Throws InputError for a bad session or unwritable folders.
SnapshotReport RunSnapshot(const std::filesystem::path& session_path, const std::filesystem::path& goldens_dir,
                           const SnapshotOptions& options);

}  // namespace pbd
