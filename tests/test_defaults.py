"""A new robot file gets the twin settings that were validated (the humanoid's: within 1% of
a converged reference), not coarser ones; the shipped robots state theirs."""

from __future__ import annotations

from controller.config.schema import Config, load_config
from tests.bus_helpers import REPO


def test_a_new_robot_gets_the_validated_step_integrator_and_panels() -> None:
    """A robot file with no ``sim`` or ``fluid`` section: 0.5 ms, Euler, 2 panels (it got 2
    ms, implicitfast and 3 panels, none of them validated)."""
    config = Config.model_validate(
        {"robot": {"name": "new", "total_mass_kg": 1.0,
                   "bodies": [{"name": "b", "size": [0.1, 0.1, 0.1], "mass_share": 1.0}]}}
    )  # fmt: skip
    assert (config.sim.timestep, config.sim.integrator, config.fluid.panels) == (0.0005, "Euler", 2)


def test_the_defaults_are_the_humanoids_validated_settings() -> None:
    """The defaults are what the humanoid's convergence check (test_twin_accuracy) runs."""
    humanoid = load_config(REPO / "config" / "humanoid.yaml")
    default = Config.model_validate({"robot": humanoid.robot.model_dump()})
    assert humanoid.sim.timestep == default.sim.timestep
    assert humanoid.sim.integrator == default.sim.integrator
    assert humanoid.fluid.panels == default.fluid.panels
