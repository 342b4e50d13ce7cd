"""Virtual Dynamixel servos for tests, the ``mock`` backend and ``dynswim mockbus``: the
servos' firmware, the bus that serves Protocol 2.0 with fault injection, the transports that
reach it (a pty, an in-process port) and ideal plants. Production code never imports this
package; only the mock backend's composition (``controller.app.hil``, ``controller.app.faults``,
``controller.app.mockbus``) and the tests do."""
