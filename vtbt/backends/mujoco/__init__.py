"""MuJoCo backend: the embedded default. Lockstep: one tick advances simulated time by its period."""
