"""The tank robot's bus: the Dynamixel bridge (dynamixel-sdk) behind the hardware interface, the
bus tools, and (in ``sim``) virtual servos for tests and the mock backend."""
