"""Backends own the robot's clock and control loop: MuJoCo (embedded default), mock, hardware."""
