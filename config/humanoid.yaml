# The paper's rigid-body humanoid (Table 1 mass shares, 200 lb total), built of 15 boxes.
#
# Reference pose (every hinge at 0): prone streamline glide, facing +x, z up, face down,
# arms stretched forward past the head, legs straight back, toes pointed (soles facing up).
# Body frames are aligned with the world at the reference pose. Units: m, kg, deg, N·m.
# Sign conventions (left side; the right side's axes are mirrored so the same angle means the
# mirrored motion): shoulder abd + = arm sweeps out, pitch + = arm pulls down toward the floor,
# roll + = palm turns outward; elbow/wrist/knee + = flexion; hip abd + = leg out,
# flex + = thigh drops forward-down, rot + = internal rotation; ankle + = dorsiflexion;
# neck/waist pitch + = head/torso lifts up.
# Shoulders and hips are three hinges at one point; at hinge pitch/flex +-90 deg two of their
# axes line up (gimbal lock) and the mass matrix turns singular. A small armature on those
# hinges (0.005 kg·m², under 1% of an arm's inertia about the shoulder) keeps it invertible;
# every other hinge has none, as a body has no motor rotors.
# Box sizes are anthropometric, adjusted so the swimmer is near neutrally buoyant in water
# (mean density ~1000 kg/m³), as a swimmer with half-full lungs is.
stroke: breaststroke  # the default pose file (poses/breaststroke.yaml)
robot:
  name: humanoid
  total_mass_kg: 90.7
  bodies:
    - name: pelvis  # root, free-floating
      size: [0.25, 0.34, 0.2]
      mass_share: 0.19
    - name: torso
      parent: pelvis
      anchor: [0.125, 0, 0]
      center: [0.26, 0, 0]
      size: [0.52, 0.36, 0.24]
      mass_share: 0.49
      joint:
        name: waist
        hinges:
          - {name: waist_pitch, axis: [0, -1, 0], range_deg: [-30, 30], kp: 1200, kd: 84, torque_limit: 300}
    - name: head
      parent: torso
      anchor: [0.52, 0, 0]
      center: [0.13, 0, 0]
      size: [0.22, 0.16, 0.2]
      mass_share: 0.08
      joint:
        name: neck
        hinges:
          - {name: neck_pitch, axis: [0, -1, 0], range_deg: [-30, 45], kp: 200, kd: 11.2, torque_limit: 40}
    - name: upper_arm_l
      parent: torso
      anchor: [0.48, 0.21, 0.04]
      center: [0.15, 0, 0]
      size: [0.3, 0.055, 0.055]
      mass_share: 0.01
      joint:
        name: shoulder_l
        hinges:
          - {name: shoulder_l_abd, axis: [0, 0, 1], range_deg: [-20, 100], kp: 300, kd: 21, torque_limit: 100, armature: 0.005}
          - {name: shoulder_l_pitch, axis: [0, 1, 0], range_deg: [-30, 180], kp: 300, kd: 21, torque_limit: 100, armature: 0.005}
          - {name: shoulder_l_roll, axis: [1, 0, 0], range_deg: [-90, 90], kp: 80, kd: 4.2, torque_limit: 40, armature: 0.005}
    - name: lower_arm_l
      parent: upper_arm_l
      anchor: [0.3, 0, 0]
      center: [0.13, 0, 0]
      size: [0.26, 0.045, 0.045]
      mass_share: 0.006
      joint:
        name: elbow_l
        hinges:
          - {name: elbow_l, axis: [0, 1, 0], range_deg: [0, 150], kp: 120, kd: 5.6, torque_limit: 50}
    - name: hand_l
      parent: lower_arm_l
      anchor: [0.26, 0, 0]
      center: [0.1, 0, 0]
      size: [0.2, 0.11, 0.055]
      mass_share: 0.014
      joint:
        name: wrist_l
        hinges:
          - {name: wrist_l, axis: [0, 1, 0], range_deg: [-60, 60], kp: 30, kd: 1.12, torque_limit: 15}
    - name: upper_arm_r
      parent: torso
      anchor: [0.48, -0.21, 0.04]
      center: [0.15, 0, 0]
      size: [0.3, 0.055, 0.055]
      mass_share: 0.01
      joint:
        name: shoulder_r
        hinges:
          - {name: shoulder_r_abd, axis: [0, 0, -1], range_deg: [-20, 100], kp: 300, kd: 21, torque_limit: 100, armature: 0.005}
          - {name: shoulder_r_pitch, axis: [0, 1, 0], range_deg: [-30, 180], kp: 300, kd: 21, torque_limit: 100, armature: 0.005}
          - {name: shoulder_r_roll, axis: [-1, 0, 0], range_deg: [-90, 90], kp: 80, kd: 4.2, torque_limit: 40, armature: 0.005}
    - name: lower_arm_r
      parent: upper_arm_r
      anchor: [0.3, 0, 0]
      center: [0.13, 0, 0]
      size: [0.26, 0.045, 0.045]
      mass_share: 0.006
      joint:
        name: elbow_r
        hinges:
          - {name: elbow_r, axis: [0, 1, 0], range_deg: [0, 150], kp: 120, kd: 5.6, torque_limit: 50}
    - name: hand_r
      parent: lower_arm_r
      anchor: [0.26, 0, 0]
      center: [0.1, 0, 0]
      size: [0.2, 0.11, 0.055]
      mass_share: 0.014
      joint:
        name: wrist_r
        hinges:
          - {name: wrist_r, axis: [0, 1, 0], range_deg: [-60, 60], kp: 30, kd: 1.12, torque_limit: 15}
    - name: thigh_l
      parent: pelvis
      anchor: [-0.125, 0.09, 0]
      center: [-0.21, 0, 0]
      size: [0.42, 0.11, 0.1]
      mass_share: 0.05
      joint:
        name: hip_l
        hinges:
          - {name: hip_l_abd, axis: [0, 0, -1], range_deg: [-15, 60], kp: 600, kd: 42, torque_limit: 250, armature: 0.005}
          - {name: hip_l_flex, axis: [0, -1, 0], range_deg: [-20, 120], kp: 600, kd: 42, torque_limit: 250, armature: 0.005}
          - {name: hip_l_rot, axis: [-1, 0, 0], range_deg: [-45, 45], kp: 200, kd: 11.2, torque_limit: 80, armature: 0.005}
    - name: shin_l
      parent: thigh_l
      anchor: [-0.42, 0, 0]
      center: [-0.21, 0, 0]
      size: [0.42, 0.08, 0.08]
      mass_share: 0.03
      joint:
        name: knee_l
        hinges:
          - {name: knee_l, axis: [0, 1, 0], range_deg: [0, 150], kp: 400, kd: 21, torque_limit: 200}
    - name: foot_l
      parent: shin_l
      anchor: [-0.42, 0, 0]
      center: [-0.125, 0, 0]
      size: [0.25, 0.09, 0.04]
      mass_share: 0.01
      joint:
        name: ankle_l
        hinges:
          - {name: ankle_l, axis: [0, -1, 0], range_deg: [-10, 110], kp: 40, kd: 1.4, torque_limit: 40}
    - name: thigh_r
      parent: pelvis
      anchor: [-0.125, -0.09, 0]
      center: [-0.21, 0, 0]
      size: [0.42, 0.11, 0.1]
      mass_share: 0.05
      joint:
        name: hip_r
        hinges:
          - {name: hip_r_abd, axis: [0, 0, 1], range_deg: [-15, 60], kp: 600, kd: 42, torque_limit: 250, armature: 0.005}
          - {name: hip_r_flex, axis: [0, -1, 0], range_deg: [-20, 120], kp: 600, kd: 42, torque_limit: 250, armature: 0.005}
          - {name: hip_r_rot, axis: [1, 0, 0], range_deg: [-45, 45], kp: 200, kd: 11.2, torque_limit: 80, armature: 0.005}
    - name: shin_r
      parent: thigh_r
      anchor: [-0.42, 0, 0]
      center: [-0.21, 0, 0]
      size: [0.42, 0.08, 0.08]
      mass_share: 0.03
      joint:
        name: knee_r
        hinges:
          - {name: knee_r, axis: [0, 1, 0], range_deg: [0, 150], kp: 400, kd: 21, torque_limit: 200}
    - name: foot_r
      parent: shin_r
      anchor: [-0.42, 0, 0]
      center: [-0.125, 0, 0]
      size: [0.25, 0.09, 0.04]
      mass_share: 0.01
      joint:
        name: ankle_r
        hinges:
          - {name: ankle_r, axis: [0, -1, 0], range_deg: [-10, 110], kp: 40, kd: 1.4, torque_limit: 40}

fluid:
  model: stokes          # stokes | quadratic | mujoco | none
  viscosity: 0.2         # kN·s/m³: the paper's eta; Stokes force = 1000 * eta * A * V newtons
  density: 1000.0        # kg/m³: buoyancy, quadratic drag, mujoco model
  drag_coefficient: 1.1  # quadratic law: pressure Cd of a flat face, F_n = -1/2 rho Cd A V_n² n
  # The head and torso are rounded, and in the streamline they sit in the lee of the stretched
  # arms: far from flat plates. These two pressure Cds are calibrated so that the rigid
  # streamline glide feels the passive drag measured on gliding humans, ~23.5 v² N over
  # 0.9-1.5 m/s (Narita et al., J. Biomech. 2017): the twin gives 22.7 v² N.
  body_drag_coefficients: {torso: 0.2, head: 0.3}
  skin_friction: 0.004   # quadratic law: Cf of every wetted face, F_t = -1/2 rho Cf A |V_t| V_t
  panels: 2              # each face split into panels x panels, each with 2 x 2 Gauss points
  buoyancy: true
  shield_joined_faces: true  # faces glued together at a joint (torso/pelvis, hip) feel no fluid
  flow:
    kind: still          # still | uniform | shear | vortex | function

sim:
  timestep: 0.0005       # s: forward distance within 1% of a converged reference (docs/twin.md)
  integrator: Euler      # more accurate than implicitfast here at the same cost (docs/performance.md)

control:
  rate_hz: 250           # Hz, PD torque held between ticks
variation:  # experiment knobs (see docs/experiments.md, "Figures"); zero deltas and unit scales = this robot
  hand_bodies: [hand_l, hand_r]
