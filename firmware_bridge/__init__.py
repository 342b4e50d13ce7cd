"""Dynamixel bridge (dynamixel-sdk) and virtual servo bus. Arrives with its own issue."""
