#include "core/glove_calibration.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace pbd {
namespace {

constexpr std::array<std::string_view, kNumGloveSensors> kSensorNames = {
    "thumb_rotation", "thumb_mpj", "thumb_ij", "thumb_abduction",
    "index_mpj", "index_pij",
    "middle_mpj", "middle_pij", "middle_index_abduction",
    "ring_mpj", "ring_pij", "ring_middle_abduction",
    "pinky_mpj", "pinky_pij", "pinky_ring_abduction",
    "palm_arch", "wrist_pitch", "wrist_yaw",
};

}  // namespace

std::string_view GloveSensorName(int sensor) {
  PBD_DEMAND(sensor >= 0 && sensor < kNumGloveSensors);
  return kSensorNames[static_cast<size_t>(sensor)];
}

int FindGloveSensor(std::string_view name) {
  for (int i = 0; i < kNumGloveSensors; ++i) {
    if (kSensorNames[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

void CheckGloveCalibration(const GloveCalibration& calibration) {
  for (int i = 0; i < kNumGloveSensors; ++i) {
    const GloveSensorCalibration& s = calibration.sensors[static_cast<size_t>(i)];
    const std::string where = "glove calibration: sensor '" + std::string(GloveSensorName(i)) + "'";
    if (!std::isfinite(s.gain) || s.gain == 0) {
      throw InputError(where + ": gain: expected a finite non-zero number, got " +
                       FormatNumber(s.gain));
    }
    if (!std::isfinite(s.offset)) {
      throw InputError(where + ": offset: expected a finite number, got " + FormatNumber(s.offset));
    }
  }
}

Eigen::Matrix<double, kNumGloveSensors, 1> CalcGloveSensorAngles(const GloveCalibration& calibration,
                                                                const GloveRawSensors& raw) {
  Eigen::Matrix<double, kNumGloveSensors, 1> angle;
  for (int i = 0; i < kNumGloveSensors; ++i) {
    const GloveSensorCalibration& s = calibration.sensors[static_cast<size_t>(i)];
    angle[i] = s.gain * (raw[i] - s.offset);
  }
  return angle;
}

GloveAngles CalcGloveAngles(const GloveCalibration& calibration, const GloveRawSensors& raw) {
  // Kang §3.1: 18 CyberGlove sensors; DIP estimated from PIP (ref. [21]).
  const Eigen::Matrix<double, kNumGloveSensors, 1> a = CalcGloveSensorAngles(calibration, raw);
  GloveAngles out;
  HandJoints& q = out.q;
  q[kThumbCmcFlex] = a[kGloveThumbRotation];
  q[kThumbCmcAbd] = a[kGloveThumbAbduction];
  q[kThumbMcp] = a[kGloveThumbMpj];
  q[kThumbIp] = a[kGloveThumbIj];

  q[kIndexMcp] = a[kGloveIndexMpj];
  q[kIndexPip] = a[kGloveIndexPij];
  q[kMiddleMcp] = a[kGloveMiddleMpj];
  q[kMiddlePip] = a[kGloveMiddlePij];
  q[kRingMcp] = a[kGloveRingMpj];
  q[kRingPip] = a[kGloveRingPij];
  q[kLittleMcp] = a[kGlovePinkyMpj];
  q[kLittlePip] = a[kGlovePinkyPij];
  CoupleDipsToPips(&q);

  // Relative abduction sensors → per-finger abduction, the middle finger the reference.
  q[kMiddleAbd] = 0;
  q[kIndexAbd] = a[kGloveMiddleIndexAbduction];
  q[kRingAbd] = a[kGloveRingMiddleAbduction];
  q[kLittleAbd] = a[kGloveRingMiddleAbduction] + a[kGlovePinkyRingAbduction];

  out.palm_arch = a[kGlovePalmArch];
  out.wrist_pitch = a[kGloveWristPitch];
  out.wrist_yaw = a[kGloveWristYaw];
  return out;
}

}  // namespace pbd
