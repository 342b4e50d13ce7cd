"""MuJoCo drag twin: model builder, per-face fluid drag, buoyancy, flow fields."""
