name: breaststroke
initial: glide
cycle_start: glide
states:
  glide:
    duration: 0.214
    ramp: 0.161
    next: outsweep
    angles: {shoulder_l_abd: 9.8, shoulder_r_abd: 9.8, shoulder_l_pitch: -2.8, shoulder_r_pitch: -2.8,
      shoulder_l_roll: -90.0, shoulder_r_roll: -90.0, elbow_l: 5.0, elbow_r: 5.0, wrist_l: 27.9, wrist_r: 27.9,
      hip_l_abd: 60.0, hip_r_abd: 60.0, hip_l_flex: 6.0, hip_r_flex: 6.0, hip_l_rot: -45.0, hip_r_rot: -45.0,
      knee_l: 0.0, knee_r: 0.0, ankle_l: 79.0, ankle_r: 79.0}
  outsweep:
    duration: 0.259
    ramp: 0.045
    next: insweep
    angles: {shoulder_l_abd: -8.0, shoulder_r_abd: -8.0, shoulder_l_pitch: -30.0, shoulder_r_pitch: -30.0,
      shoulder_l_roll: 88.0, shoulder_r_roll: 88.0, elbow_l: 0.0, elbow_r: 0.0, wrist_l: -32.9, wrist_r: -32.9,
      hip_l_abd: -0.1, hip_r_abd: -0.1, hip_l_flex: 12.9, hip_r_flex: 12.9, hip_l_rot: -45.0, hip_r_rot: -45.0,
      ankle_l: -9.3, ankle_r: -9.3}
  insweep:
    duration: 0.156
    ramp: 0.044
    next: arm_recovery
    angles: {shoulder_l_abd: -18.9, shoulder_r_abd: -18.9, shoulder_l_pitch: -8.8, shoulder_r_pitch: -8.8,
      shoulder_l_roll: -76.3, shoulder_r_roll: -76.3, elbow_l: 150.0, elbow_r: 150.0, wrist_l: -2.0, wrist_r: -2.0,
      hip_l_abd: 10.2, hip_r_abd: 10.2, hip_l_flex: -20.0, hip_r_flex: -20.0, hip_l_rot: -6.0, hip_r_rot: -6.0,
      knee_l: 0.0, knee_r: 0.0, ankle_l: 13.5, ankle_r: 13.5}
  arm_recovery:
    duration: 0.601
    ramp: 0.515
    next: leg_recovery
    angles: {shoulder_l_abd: -20.0, shoulder_r_abd: -20.0, shoulder_l_pitch: 5.9, shoulder_r_pitch: 5.9,
      shoulder_l_roll: -90.0, shoulder_r_roll: -90.0, elbow_l: 42.7, elbow_r: 42.7, wrist_l: 60.0, wrist_r: 60.0,
      hip_l_abd: 11.1, hip_r_abd: 11.1, hip_l_flex: 120.0, hip_r_flex: 120.0, hip_l_rot: 5.6, hip_r_rot: 5.6,
      knee_l: 150.0, knee_r: 150.0, ankle_l: 34.8, ankle_r: 34.8}
  leg_recovery:
    duration: 0.095
    ramp: 0.034
    next: kick
    angles: {shoulder_l_abd: 86.7, shoulder_r_abd: 86.7, shoulder_l_pitch: 173.0, shoulder_r_pitch: 173.0,
      shoulder_l_roll: -33.7, shoulder_r_roll: -33.7, elbow_l: 6.4, elbow_r: 6.4, wrist_l: 57.9, wrist_r: 57.9,
      hip_l_abd: 60.0, hip_r_abd: 60.0, hip_l_flex: 9.2, hip_r_flex: 9.2, hip_l_rot: 3.7, hip_r_rot: 3.7,
      knee_l: 150.0, knee_r: 150.0, ankle_l: 109.2, ankle_r: 109.2}
  kick:
    duration: 0.08
    ramp: 0.01
    next: glide
    angles: {shoulder_l_abd: -20.0, shoulder_r_abd: -20.0, shoulder_l_pitch: -17.2, shoulder_r_pitch: -17.2,
      shoulder_l_roll: -52.8, shoulder_r_roll: -52.8, elbow_l: 48.0, elbow_r: 48.0, wrist_l: 38.7, wrist_r: 38.7,
      hip_l_abd: 59.2, hip_r_abd: 59.2, hip_l_flex: -0.6, hip_r_flex: -0.6, hip_l_rot: 45.0, hip_r_rot: 45.0,
      knee_l: 0.0, knee_r: 0.0, ankle_l: 110.0, ankle_r: 110.0}
