"""dynswim core: robot description, hardware interface, pose control graph, PD, control loop."""
