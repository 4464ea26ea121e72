// Speed of the hand kinematics the contact simulator calls thousands of times per grasp.
#include <benchmark/benchmark.h>

#include <primgrasp/hands/hand_model.hpp>
#include <primgrasp/hands/hand_state.hpp>

namespace {

const primgrasp::HandModel& barrett() {
  static const primgrasp::HandModel hand = primgrasp::HandModel::barrett();
  return hand;
}

Eigen::VectorXd half_closed() {
  Eigen::VectorXd dofs(4);
  dofs << 1.0, 0.8, 0.9, 1.1;
  return dofs;
}

// The simulator's inner loop: poses into a reused buffer.
void BM_BarrettLinkPosesIntoBuffer(benchmark::State& state) {
  const auto& hand = barrett();
  const Eigen::VectorXd joints = hand.joint_values(half_closed());
  std::vector<Eigen::Isometry3d> poses;
  for (auto _ : state) {
    hand.link_poses(joints, poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BarrettLinkPosesIntoBuffer);

// The convenience form that returns a new vector.
void BM_BarrettLinkPosesReturned(benchmark::State& state) {
  const auto& hand = barrett();
  const Eigen::VectorXd joints = hand.joint_values(half_closed());
  for (auto _ : state) benchmark::DoNotOptimize(hand.link_poses(joints));
}
BENCHMARK(BM_BarrettLinkPosesReturned);

// A closing step: finger 2 moves (both its joints through the coupling), the rest stays.
// The full pass poses every link again...
void BM_BarrettLinkPosesOneFingerStep(benchmark::State& state) {
  const auto& hand = barrett();
  primgrasp::HandState hand_state = hand.state_at(half_closed());
  std::vector<Eigen::Isometry3d> poses;
  double value = 0.0;
  for (auto _ : state) {
    value = value > 2.4 ? 0.0 : value + 0.01;
    hand_state.set_dof(hand, 2, value);
    hand.link_poses(hand_state.joints(), poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BarrettLinkPosesOneFingerStep);

// ... the incremental one only the links below the joints that changed (what ContactWorld does).
void BM_BarrettUpdateLinkPosesOneFingerStep(benchmark::State& state) {
  const auto& hand = barrett();
  primgrasp::HandState hand_state = hand.state_at(half_closed());
  Eigen::VectorXd posed;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<unsigned char> moved;
  double value = 0.0;
  for (auto _ : state) {
    value = value > 2.4 ? 0.0 : value + 0.01;
    hand_state.set_dof(hand, 2, value);
    benchmark::DoNotOptimize(hand.update_link_poses(hand_state.joints(), posed, poses, moved));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BarrettUpdateLinkPosesOneFingerStep);

void BM_BarrettJointValues(benchmark::State& state) {
  const auto& hand = barrett();
  const Eigen::VectorXd dofs = half_closed();
  for (auto _ : state) benchmark::DoNotOptimize(hand.joint_values(dofs));
}
BENCHMARK(BM_BarrettJointValues);

// One closing step of one finger: set_dof on a state (coupling, latches).
void BM_BarrettSetDof(benchmark::State& state) {
  const auto& hand = barrett();
  primgrasp::HandState hand_state = hand.state_at(half_closed());
  double value = 0.0;
  for (auto _ : state) {
    value = value > 2.4 ? 0.0 : value + 0.01;
    hand_state.set_dof(hand, 2, value);
    benchmark::DoNotOptimize(hand_state.joints().data());
  }
}
BENCHMARK(BM_BarrettSetDof);

void BM_BarrettLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(primgrasp::HandModel::barrett());
}
BENCHMARK(BM_BarrettLoad)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
