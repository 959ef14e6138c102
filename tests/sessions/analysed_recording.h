#pragma once
// A bundled recording analysed once per test process (default parameters): the pipeline's inputs,
// its results and the demonstration with the object motion filled in — the fixture of the
// sessions views' tests.
#include <map>
#include <mutex>
#include <string>

#include "sessions/pipeline.h"
#include "sessions/review.h"
#include "tests/test_support.h"

namespace pbd::testing {

struct AnalysedRecording {
  PipelineInputs inputs;
  SessionResults results;
  Demonstration demo;  ///< MakeDemonstrationWithObjectMotion of the inputs' demonstration
};

/// assets/recordings/<stem>.json, analysed on first use.
inline const AnalysedRecording& AnalyseBundledRecording(const std::string& stem) {
  static std::mutex mutex;
  static std::map<std::string, AnalysedRecording> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(stem);
  if (it == cache.end()) {
    AnalysedRecording x;
    x.inputs = LoadPipelineInputs(AssetDir() / "recordings" / (stem + ".json"));
    x.results = RunPipeline(x.inputs, {}, {}, PbdVersion());
    x.demo = MakeDemonstrationWithObjectMotion(x.inputs.demo, x.results);
    it = cache.emplace(stem, std::move(x)).first;
  }
  return it->second;
}

}  // namespace pbd::testing
