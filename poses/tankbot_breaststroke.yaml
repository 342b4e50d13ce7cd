# Breaststroke for config/tankbot.yaml: the stroke's phases done with paddles: glide, arm
# catch (paddles turn broadside), arm pull, release (paddles feather), recovery, leg catch,
# kick, glide.
# Angles in deg (sign conventions in config/tankbot.yaml), durations and ramps in s. A joint
# not listed in a state keeps its `neutral` angle (0 = glide). `ramp`: the desired angles move
# linearly from the previous state's over this time.
# Re-tuned on the corrected twin (cross-flow pressure, skin friction and added mass in water):
# a (1+4) evolution strategy over angles, durations and ramps from the earlier hand-made
# stroke, 1124 runs of 8 s in water scoring the worse of host_pd and servo_pd (forward distance
# minus half the height change, heading kept), angles kept 10 deg inside the joint limits; the
# servo model bounds every motion by the XW servos' stall torque and no-load speed. Measured:
# 2.50 m in 8 s (host_pd), 2.49 m (servo_pd), within 0.2% at half the step or 3 panels; the
# old stroke made 0.59 m and pitched over under servo_pd in the same water.
name: tankbot_breaststroke
robot: tankbot
initial: glide
cycle_start: glide
states:
  glide:
    duration: 0.191
    ramp: 0.038
    next: arm_catch
    angles: {elbow_l: 0, elbow_r: 0, shoulder_l_roll: 3.6, shoulder_r_roll: 3.6, hip_l_sweep: 70.5, hip_r_sweep: 70.5,
      hip_l_roll: 90, hip_r_roll: 90, knee_l: 80, knee_r: 80, shoulder_l_sweep: 0, shoulder_r_sweep: 0}
  arm_catch:
    duration: 0.352
    ramp: 0.064
    next: arm_pull
    angles: {shoulder_l_roll: 90, shoulder_r_roll: 90, hip_l_sweep: 0, hip_r_sweep: 0, knee_l: 35.6, knee_r: 35.6,
      elbow_l: 32.5, elbow_r: 32.5, hip_l_roll: 33.1, hip_r_roll: 33.1}
  arm_pull:
    duration: 0.08
    ramp: 0.08
    next: arm_release
    angles: {shoulder_l_sweep: 14.9, shoulder_r_sweep: 14.9, shoulder_l_roll: 89.0, shoulder_r_roll: 89.0, hip_l_sweep: 22.4,
      hip_r_sweep: 22.4, hip_l_roll: 37.5, hip_r_roll: 37.5, elbow_l: 5.0, elbow_r: 5.0}
  arm_release:
    duration: 0.095
    ramp: 0.007
    next: recovery
    angles: {shoulder_l_sweep: 65.5, shoulder_r_sweep: 65.5, shoulder_l_roll: 0, shoulder_r_roll: 0, hip_l_sweep: 4.5,
      hip_r_sweep: 4.5, hip_l_roll: 0, hip_r_roll: 0, knee_l: 42.4, knee_r: 42.4}
  recovery:
    duration: 0.112
    ramp: 0.112
    next: leg_catch
    angles: {elbow_l: 62.9, elbow_r: 62.9, hip_l_sweep: 70, hip_r_sweep: 70, knee_l: 0, knee_r: 0, shoulder_l_sweep: 41.2,
      shoulder_r_sweep: 41.2, shoulder_l_roll: 18.2, shoulder_r_roll: 18.2}
  leg_catch:
    duration: 0.25
    ramp: 0.2
    next: kick
    angles: {hip_l_sweep: 70, hip_r_sweep: 70, hip_l_roll: 90, hip_r_roll: 90, shoulder_l_sweep: 9.0, shoulder_r_sweep: 9.0,
      elbow_l: 20.9, elbow_r: 20.9, shoulder_l_roll: 0, shoulder_r_roll: 0, knee_l: 0, knee_r: 0}
  kick:
    duration: 0.401
    ramp: 0.203
    next: glide
    angles: {hip_l_roll: 90, hip_r_roll: 90, knee_l: 9.9, knee_r: 9.9, elbow_l: 30.7, elbow_r: 30.7, shoulder_l_sweep: 5.4,
      shoulder_r_sweep: 5.4}
