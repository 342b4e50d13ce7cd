"""The lab's bus chores behind ``dynswim bus`` and ``dynswim poses record``: which port,
scan, check, setup of a new servo, the zero-offset calibration, teach mode. Each takes plain
arguments; none of them turns torque on."""

EXIT_INTERRUPTED = 130  # a stop request (SIGINT or SIGTERM) ended the chore: 128 + SIGINT
