"""Hand-built StepStates for reward-term tests: zeros everywhere unless a test says otherwise."""

import numpy as np

from starter_kit.state import StepState


def state(n: int = 2, **fields) -> StepState:
    z = lambda *shape: np.zeros((n, *shape))  # noqa: E731
    f = lambda *shape: np.zeros((n, *shape), bool)  # noqa: E731
    base = dict(
        dt=0.01, episode_step=np.ones(n, int), progress=0.0,
        base_pos=z(3), base_quat=np.tile([1.0, 0, 0, 0], (n, 1)), base_height=np.full(n, 0.26), yaw=z(),
        lin_vel_world=z(3), lin_vel_body=z(3), ang_vel_body=z(3), yaw_rate=z(),
        projected_gravity=np.tile([0.0, 0, -1], (n, 1)),
        joint_pos=np.tile([0.0, 0.9, -1.8] * 4, (n, 1)), joint_vel=z(12), joint_acc=z(12),
        default_joint_pos=np.array([0.0, 0.9, -1.8] * 4),
        joint_limits=np.array([[-0.733, 0.733], [-1.559, 3.13], [-2.639, -0.785]] * 4),
        torques=z(12), torque_limits=np.array([17.0, 17, 34] * 4), action=z(12), filtered_action=z(12),
        prev_filtered_action=z(12), foot_pos=z(4, 3), foot_vel=z(4, 3), foot_height=z(4), foot_force=z(4, 3),
        foot_contact=np.ones((n, 4), bool), feet_air_time=z(4), feet_first_contact=f(4), body_contact=f(),
        leg_contact=f(8), command=z(3), target=z(2), target_error=np.tile([5.0, 0.0], (n, 1)),
        distance=np.full(n, 5.0), prev_distance=np.full(n, 5.0), min_distance=np.full(n, 5.0), heading_error=z(),
        reached=f(), stop_ready=f(), steps_since_reached=np.zeros(n, int), arrived=f(), task_events={},
        fell=f(), out_of_bounds=f(), diverged=f(), timed_out=f(),
    )
    base.update(fields)
    return StepState(**base)
