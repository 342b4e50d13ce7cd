# A breaststroke robot for a lab water tank, built from 12 waterproof Dynamixel XW servos
# (RS-485, Protocol 2.0) on one bus: a buoyant hull, two arms and two legs with paddles.
#
# Reference pose (every hinge at 0): glide - prone, facing +x, z up, arms stretched forward,
# legs straight back, every paddle flat (horizontal, edge-on to a sideways sweep).
# Each limb: a sweep hinge (about z: + = limb swings out, away from the midline), a roll hinge
# (about the limb's long axis: + = paddle turns upright; 90 = broadside to the sweep, the
# power stroke; 0 = feathered, the recovery) and an elbow/knee (about z: + = bends inward).
# The right side's axes are mirrored so the same angle means the mirrored motion.
# Units: m, kg, deg, N·m. Mean density ~1000 kg/m³: trimmed to neutral buoyancy to swim submerged
# (the twin has no free surface), as tank robots are trimmed with ballast.
#
# Servos: shoulders and hips XW540-T260, elbows and knees XW430-T200. `servo_models` holds
# their datasheet figures at 12 V (ROBOTIS e-manual spec pages; check them against the
# e-manual for your units and firmware). Torque limits stay below the stall torque.
# kp/kd are the host PD gains (host_pd); `position_gains` are the servos' own raw Position
# P/I/D (servo_pd): P 900 is ~(900/128)/885 duty per tick, ~49 N·m/rad on an XW540-T260.
stroke: tankbot_breaststroke  # the default pose file (poses/tankbot_breaststroke.yaml)
robot:
  name: tankbot
  total_mass_kg: 9.46
  bodies:
    - name: hull  # root, free-floating: electronics, battery and foam
      size: [0.4, 0.18, 0.1]
      mass_share: 0.742
    - name: upper_arm_l
      parent: hull
      anchor: [0.2, 0.09, 0]
      center: [0.07, 0, 0]
      size: [0.14, 0.05, 0.05]
      mass_share: 0.0376
      joint:
        name: shoulder_l
        hinges:
          - {name: shoulder_l_sweep, axis: [0, 0, 1], range_deg: [-10, 100], kp: 20, kd: 0.6, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 1, model: XW540-T260, direction: 1}}
          - {name: shoulder_l_roll, axis: [1, 0, 0], range_deg: [-10, 100], kp: 8, kd: 0.2, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 2, model: XW540-T260, direction: 1}}
    - name: paddle_arm_l
      parent: upper_arm_l
      anchor: [0.14, 0, 0]
      center: [0.09, 0, 0]
      size: [0.18, 0.1, 0.012]
      mass_share: 0.0269
      joint:
        name: elbow_l
        hinges:
          - {name: elbow_l, axis: [0, 0, -1], range_deg: [-10, 90], kp: 8, kd: 0.2, torque_limit: 2,
             armature: 0.004, damping: 0.02, servo: {id: 3, model: XW430-T200, direction: 1}}
    - name: upper_arm_r
      parent: hull
      anchor: [0.2, -0.09, 0]
      center: [0.07, 0, 0]
      size: [0.14, 0.05, 0.05]
      mass_share: 0.0376
      joint:
        name: shoulder_r
        hinges:
          - {name: shoulder_r_sweep, axis: [0, 0, -1], range_deg: [-10, 100], kp: 20, kd: 0.6, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 4, model: XW540-T260, direction: -1}}
          - {name: shoulder_r_roll, axis: [-1, 0, 0], range_deg: [-10, 100], kp: 8, kd: 0.2, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 5, model: XW540-T260, direction: -1}}
    - name: paddle_arm_r
      parent: upper_arm_r
      anchor: [0.14, 0, 0]
      center: [0.09, 0, 0]
      size: [0.18, 0.1, 0.012]
      mass_share: 0.0269
      joint:
        name: elbow_r
        hinges:
          - {name: elbow_r, axis: [0, 0, 1], range_deg: [-10, 90], kp: 8, kd: 0.2, torque_limit: 2,
             armature: 0.004, damping: 0.02, servo: {id: 6, model: XW430-T200, direction: -1}}
    - name: thigh_l
      parent: hull
      anchor: [-0.2, 0.06, 0]
      center: [-0.07, 0, 0]
      size: [0.14, 0.05, 0.05]
      mass_share: 0.0376
      joint:
        name: hip_l
        hinges:
          - {name: hip_l_sweep, axis: [0, 0, -1], range_deg: [-10, 80], kp: 20, kd: 0.6, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 7, model: XW540-T260, direction: 1}}
          - {name: hip_l_roll, axis: [-1, 0, 0], range_deg: [-10, 100], kp: 8, kd: 0.2, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 8, model: XW540-T260, direction: 1}}
    - name: paddle_leg_l
      parent: thigh_l
      anchor: [-0.14, 0, 0]
      center: [-0.09, 0, 0]
      size: [0.18, 0.1, 0.012]
      mass_share: 0.0269
      joint:
        name: knee_l
        hinges:
          - {name: knee_l, axis: [0, 0, 1], range_deg: [-10, 90], kp: 8, kd: 0.2, torque_limit: 2,
             armature: 0.004, damping: 0.02, servo: {id: 9, model: XW430-T200, direction: 1}}
    - name: thigh_r
      parent: hull
      anchor: [-0.2, -0.06, 0]
      center: [-0.07, 0, 0]
      size: [0.14, 0.05, 0.05]
      mass_share: 0.0376
      joint:
        name: hip_r
        hinges:
          - {name: hip_r_sweep, axis: [0, 0, 1], range_deg: [-10, 80], kp: 20, kd: 0.6, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 10, model: XW540-T260, direction: -1}}
          - {name: hip_r_roll, axis: [1, 0, 0], range_deg: [-10, 100], kp: 8, kd: 0.2, torque_limit: 6,
             armature: 0.01, damping: 0.05, servo: {id: 11, model: XW540-T260, direction: -1}}
    - name: paddle_leg_r
      parent: thigh_r
      anchor: [-0.14, 0, 0]
      center: [-0.09, 0, 0]
      size: [0.18, 0.1, 0.012]
      mass_share: 0.0269
      joint:
        name: knee_r
        hinges:
          - {name: knee_r, axis: [0, 0, -1], range_deg: [-10, 90], kp: 8, kd: 0.2, torque_limit: 2,
             armature: 0.004, damping: 0.02, servo: {id: 12, model: XW430-T200, direction: -1}}
servo_models:
  XW540-T260: {stall_torque_nm: 9.5, stall_current_a: 4.9, no_load_speed_rpm: 40}
  XW430-T200: {stall_torque_nm: 2.3, stall_current_a: 1.3, no_load_speed_rpm: 53}
bus:
  port: /dev/ttyUSB0
  baudrate: 4000000
  control_mode: host_pd
  watchdog_ms: 100
  lead_in_s: 1.0  # s, from where the robot stands to the first pose
fluid:
  model: quadratic  # a tank of water: quadratic drag and buoyancy
  density: 1000
  drag_coefficient: 1.1
  panels: 2  # per face edge: the tank robot's stroke is within 0.02% of 3 panels here
control:
  rate_hz: 100
sim:
  # a 10 s stroke goes 3.1643 m at 2 ms against 3.1725 m at 0.125 ms (-0.26%; 0.5 ms:
  # -0.05%): converged by the twin's 1% rule at a quarter of the cost of 0.5 ms
  timestep: 0.002
  integrator: implicitfast
