// PUMA 560 arm kinematics (core/puma560.h) and damped least-squares IK on its RobotModel
// (core/chain_ik.h). Acceptance (issue 7): all-solutions closed-form IK < 2 µs.
// Results in docs/performance.md "Translator — arm kinematics".

#include <benchmark/benchmark.h>

#include <vector>

#include "core/chain_ik.h"
#include "core/puma560.h"
#include "core/seeded_random.h"

namespace pbd {
namespace {

std::vector<Puma560Vector> RandomConfigurations(const Puma560Params& p, int n) {
  SeededRandom random(42);
  std::vector<Puma560Vector> out;
  for (int i = 0; i < n; ++i) {
    Puma560Vector q;
    for (int j = 0; j < 6; ++j) q[j] = random.Uniform(p.lower[j], p.upper[j]);
    out.push_back(q);
  }
  return out;
}

Puma560Params BenchParams() {
  Puma560Params p;
  p.d6 = 0.05625;
  return p;
}

void BM_Puma560Fk(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d X = CalcPuma560Fk(p, qs[i++ % qs.size()]);
    benchmark::DoNotOptimize(X.translation());
  }
}
BENCHMARK(BM_Puma560Fk);

// All (up to 8) solutions with limit status. Arg 0: only within-limit solutions kept (default);
// 1: all 8 kept with their limit flags.
void BM_Puma560IkAllSolutions(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 256);
  std::vector<Eigen::Isometry3d> poses;
  for (const Puma560Vector& q : qs) poses.push_back(CalcPuma560Fk(p, q));
  Puma560IkOptions options;
  options.keep_out_of_limits = state.range(0) == 1;
  std::size_t i = 0;
  long solutions = 0;
  for (auto _ : state) {
    const Puma560IkSolutions s = CalcPuma560Ik(p, poses[i++ % poses.size()], options);
    solutions += s.count;
    benchmark::DoNotOptimize(s.solutions[0].q);
  }
  state.counters["solutions_per_call"] =
      benchmark::Counter(static_cast<double>(solutions) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_Puma560IkAllSolutions)->Arg(0)->Arg(1);

void BM_Puma560SelectNearest(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 256);
  std::vector<Puma560IkSolutions> all;
  for (const Puma560Vector& q : qs) all.push_back(CalcPuma560Ik(p, CalcPuma560Fk(p, q)));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % all.size();
    const std::optional<Puma560Solution> s = SelectNearestPuma560Solution(all[k], qs[k]);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Puma560SelectNearest);

// The per-waypoint cost of following a path: IK + nearest selection.
void BM_Puma560IkNearest(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 256);
  std::vector<Eigen::Isometry3d> poses;
  for (const Puma560Vector& q : qs) poses.push_back(CalcPuma560Fk(p, q));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % poses.size();
    const std::optional<Puma560Solution> s = SelectNearestPuma560Solution(CalcPuma560Ik(p, poses[k]), qs[k]);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Puma560IkNearest);

// Generic machinery on the same arm: RobotModel FK of all links, and DLS pose IK of the flange
// from a start 0.05 rad per joint away (Arg 0) or from the mid posture (Arg 1, may not converge).
void BM_Puma560ModelFk(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const RobotModel model = MakePuma560RobotModel(p);
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::vector<Eigen::Isometry3d> X = model.CalcLinkPoses(qs[i++ % qs.size()]);
    benchmark::DoNotOptimize(X.back().translation());
  }
}
BENCHMARK(BM_Puma560ModelFk);

void BM_Puma560DlsIk(benchmark::State& state) {
  const Puma560Params p = BenchParams();
  const RobotModel model = MakePuma560RobotModel(p);
  const std::vector<Puma560Vector> qs = RandomConfigurations(p, 64);
  SeededRandom random(7);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<Eigen::VectorXd> starts;
  for (const Puma560Vector& q : qs) {
    poses.push_back(CalcPuma560Fk(p, q));
    Eigen::VectorXd q0 = model.MidPositions();
    if (state.range(0) == 0) {
      q0 = q;
      for (int j = 0; j < 6; ++j) q0[j] += random.Uniform(-0.05, 0.05);
    }
    starts.push_back(q0);
  }
  const int flange = model.arm()->flange_link;
  const Eigen::Isometry3d X_LF = model.arm()->X_LF;
  std::size_t i = 0;
  long converged = 0, iterations = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % poses.size();
    const ChainIkResult r = SolveChainIkPose(model, flange, X_LF, poses[k], starts[k]);
    converged += r.converged ? 1 : 0;
    iterations += r.iterations;
    benchmark::DoNotOptimize(r.q);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["converged"] = benchmark::Counter(static_cast<double>(converged) / n);
  state.counters["iterations"] = benchmark::Counter(static_cast<double>(iterations) / n);
}
BENCHMARK(BM_Puma560DlsIk)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pbd
