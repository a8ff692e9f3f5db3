"""The physics seam: N worlds of one compiled scene, stepped by MuJoCo or by MotrixSim.

Everything above it (control law, observation, terminations, rewards, scoring) is one
implementation over this interface; a backend only holds state, steps it and reads contacts.
State is exchanged in MuJoCo's layout (free-joint quaternion w x y z, free-joint angular velocity
in the body frame); a backend with another convention converts at its edge.
"""

from __future__ import annotations

from starter_kit.physics.base import BACKENDS, ContactReadout, Physics, PhysicsError, make_physics

__all__ = ["BACKENDS", "ContactReadout", "Physics", "PhysicsError", "make_physics"]
