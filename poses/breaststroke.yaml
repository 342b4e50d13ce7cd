# Symmetric breaststroke for config/humanoid.yaml: a pose control graph (paper, section 4.1).
# Angles in deg (sign conventions in config/humanoid.yaml), durations and ramps in s.
# A joint not listed in a state keeps its `neutral` angle (0 = streamline glide).
# `ramp`: the desired angles move linearly from the previous state's over this time.
name: breaststroke
initial: glide
cycle_start: glide
states:
  glide:
    duration: 0.30
    ramp: 0.15
    next: outsweep
    angles: {}
  outsweep:
    duration: 0.30
    ramp: 0.25
    next: insweep
    angles: {shoulder_l_abd: 45, shoulder_r_abd: 45, shoulder_l_roll: 45, shoulder_r_roll: 45,
             shoulder_l_pitch: 10, shoulder_r_pitch: 10}
  insweep:
    duration: 0.40
    ramp: 0.35
    next: arm_recovery
    angles: {shoulder_l_abd: 15, shoulder_r_abd: 15, shoulder_l_pitch: 40, shoulder_r_pitch: 40,
             elbow_l: 100, elbow_r: 100, shoulder_l_roll: -30, shoulder_r_roll: -30,
             wrist_l: 20, wrist_r: 20, knee_l: 40, knee_r: 40}
  arm_recovery:
    duration: 0.30
    ramp: 0.30
    next: leg_recovery
    angles: {shoulder_l_roll: -60, shoulder_r_roll: -60,
             knee_l: 120, knee_r: 120, hip_l_flex: 40, hip_r_flex: 40}
  leg_recovery:
    duration: 0.15
    ramp: 0.10
    next: kick
    angles: {knee_l: 120, knee_r: 120, hip_l_flex: 45, hip_r_flex: 45, hip_l_rot: 30,
             hip_r_rot: 30, hip_l_abd: 10, hip_r_abd: 10, ankle_l: 90, ankle_r: 90}
  kick:
    duration: 0.30
    ramp: 0.15
    next: glide
    angles: {hip_l_abd: 35, hip_r_abd: 35, hip_l_rot: 20, hip_r_rot: 20, ankle_l: 90, ankle_r: 90}
