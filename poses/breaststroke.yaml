# Symmetric breaststroke for config/humanoid.yaml: a pose control graph (paper, section 4.1).
# Angles in deg (sign conventions in config/humanoid.yaml), durations and ramps in s.
# A joint not listed in a state keeps its `neutral` angle (0 = streamline glide).
# `ramp`: the desired angles move linearly from the previous state's over this time.
#
# Phases and order from the swimming literature: glide, arm outsweep, insweep (elbows flex,
# hands sweep in), arm recovery (legs start recovering), leg recovery (heels up, feet turned
# out), kick (out and back), glide. Both sides are mirrored.
# First hand-designed from those phases and tuned on the earlier twin, then re-tuned on the
# corrected twin (cross-flow pressure, skin friction and added mass in water): a (1+4)
# evolution strategy over every state's angles (waist and neck pitch included), durations and
# ramps, ~1300 runs of the 200-frame run in water, scoring forward distance minus half the
# height change (the last 150 runs by the worst of the default, half the step and 3 panels,
# so that the stroke does not hang on a numerical detail), keeping the Stokes-law run
# (viscosity 0.2) at 0.5 m or more; then every duration and ramp stretched by 1.11 to bring
# the stroke rate from 1.11 Hz to 1.0 Hz, a sprinter's. Measured: 6.68 m in water (1.00 m/s,
# 1.13 kW at the joints, diving 0.7 m: there is no pitch control yet), 0.51 m under Stokes.
# Treat the state names as phases of the cycle: the search moved some states away from the
# textbook poses.
name: breaststroke
robot: humanoid
initial: glide
cycle_start: glide
states:
  glide:
    duration: 0.138
    ramp: 0.138
    next: outsweep
    angles: {shoulder_l_abd: -6.7, shoulder_r_abd: -6.7, shoulder_l_pitch: -17.1, shoulder_r_pitch: -17.1,
      shoulder_l_roll: -84.2, shoulder_r_roll: -84.2, elbow_l: 13.2, elbow_r: 13.2, wrist_l: 27.2, wrist_r: 27.2,
      hip_l_abd: 60, hip_r_abd: 60, hip_l_flex: 21.1, hip_r_flex: 21.1, hip_l_rot: -33.8, hip_r_rot: -33.8,
      knee_l: 2.0, knee_r: 2.0, ankle_l: 110, ankle_r: 110, waist_pitch: -11.9, neck_pitch: -9.5}
  outsweep:
    duration: 0.03
    ramp: 0.0
    next: insweep
    angles: {shoulder_l_abd: -20, shoulder_r_abd: -20, shoulder_l_pitch: -30, shoulder_r_pitch: -30, shoulder_l_roll: 63.1,
      shoulder_r_roll: 63.1, elbow_l: 0, elbow_r: 0, wrist_l: -3.0, wrist_r: -3.0, hip_l_abd: -10.3, hip_r_abd: -10.3,
      hip_l_flex: -3.9, hip_r_flex: -3.9, hip_l_rot: -45, hip_r_rot: -45, knee_l: 0, knee_r: 0, ankle_l: -10,
      ankle_r: -10, waist_pitch: 9.6, neck_pitch: 37.5}
  insweep:
    duration: 0.155
    ramp: 0.003
    next: arm_recovery
    angles: {shoulder_l_abd: -20, shoulder_r_abd: -20, shoulder_l_pitch: -3.0, shoulder_r_pitch: -3.0,
      shoulder_l_roll: -90, shoulder_r_roll: -90, elbow_l: 150, elbow_r: 150, wrist_l: 32.1, wrist_r: 32.1,
      hip_l_abd: 3.7, hip_r_abd: 3.7, hip_l_flex: 4.1, hip_r_flex: 4.1, hip_l_rot: -45, hip_r_rot: -45,
      knee_l: 0, knee_r: 0, ankle_l: -1.0, ankle_r: -1.0, waist_pitch: -8.8, neck_pitch: -15.8}
  arm_recovery:
    duration: 0.554
    ramp: 0.554
    next: leg_recovery
    angles: {shoulder_l_abd: -15.8, shoulder_r_abd: -15.8, shoulder_l_pitch: 15.4, shoulder_r_pitch: 15.4,
      shoulder_l_roll: -90, shoulder_r_roll: -90, elbow_l: 112.2, elbow_r: 112.2, wrist_l: 60, wrist_r: 60,
      hip_l_abd: 21.7, hip_r_abd: 21.7, hip_l_flex: 120, hip_r_flex: 120, hip_l_rot: -4.3, hip_r_rot: -4.3,
      knee_l: 135.6, knee_r: 135.6, ankle_l: 48.4, ankle_r: 48.4, waist_pitch: -11.4, neck_pitch: -23.2}
  leg_recovery:
    duration: 0.101
    ramp: 0.099
    next: kick
    angles: {shoulder_l_abd: 78.3, shoulder_r_abd: 78.3, shoulder_l_pitch: 98.9, shoulder_r_pitch: 98.9,
      shoulder_l_roll: -69.0, shoulder_r_roll: -69.0, elbow_l: 0, elbow_r: 0, wrist_l: 46.1, wrist_r: 46.1,
      hip_l_abd: -4.6, hip_r_abd: -4.6, hip_l_flex: 120, hip_r_flex: 120, hip_l_rot: 44.9, hip_r_rot: 44.9,
      knee_l: 150, knee_r: 150, ankle_l: 110, ankle_r: 110, waist_pitch: 21.1, neck_pitch: -30}
  kick:
    duration: 0.022
    ramp: 0.022
    next: glide
    angles: {shoulder_l_abd: -16.8, shoulder_r_abd: -16.8, shoulder_l_pitch: -12.1, shoulder_r_pitch: -12.1,
      shoulder_l_roll: -90, shoulder_r_roll: -90, elbow_l: 26.9, elbow_r: 26.9, wrist_l: 30.2, wrist_r: 30.2,
      hip_l_abd: 60, hip_r_abd: 60, hip_l_flex: -20, hip_r_flex: -20, hip_l_rot: 32.0, hip_r_rot: 32.0,
      knee_l: 0, knee_r: 0, ankle_l: 110, ankle_r: 110, waist_pitch: -30, neck_pitch: 12.3}
