"""Command-line interface: one module per verb, wired in :mod:`controller.cli.main`."""
