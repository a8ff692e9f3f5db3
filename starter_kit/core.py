"""The batched VBot navigation env: N independent worlds over one physics seam (`starter_kit.physics`:
MuJoCo's `mujoco.batch.Batch` or MotrixSim, the judges' engine).

One class serves every env id and both backends; what differs (terrain, task, limits, backend)
comes from `EnvConfig`.
The hot path is vectorised numpy over all worlds: PD control, observation, termination and
reward. Python loops run only over the few worlds that reset in a step.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from starter_kit import observation as obs_mod
from starter_kit import symmetry
from starter_kit.config import MAX_ACTION_DELAY, EnvConfig
from starter_kit.events import EventManager, Worlds, build_terms
from starter_kit.physics import make_physics
from starter_kit.rotations import quat_to_mat, world_to_body, yaw_of, yaw_quat
from starter_kit.scene import BODY_GEOMS, FOOT_GEOMS, JOINT_NAMES, build_spec, compile_model, default_joint_pose, torque_limits
from starter_kit.state import RewardFn, StepState
from starter_kit.tasks import TaskInputs, make_task
from starter_kit.terrain import LeveledCourse, make_arena
from starter_kit.terrain.levels import LevelCurriculum
from starter_kit.threads import owned_cpus

NUM_ACTIONS = 12
FOOT_CONTACT_NEWTONS = 1.0  # a foot with more net contact force than this is "in contact"
Q, V = slice(7, 19), slice(6, 18)  # the robot's joint positions / velocities (balls follow them)
# points on the body boxes, base frame: "any part of the body" for platform arrival
BODY_POINTS = np.array([[sx * 0.133, sy * 0.101, 0.074] for sx in (-1, 1) for sy in (-1, 1)]
                       + [[0.269, sy * 0.079, 0.166] for sy in (-1, 1)])


# what makes a step a fall: a fall box (head or middle) touches the world (the rules), the base tilts past
# termination.tilt_limit_deg, or it sinks below termination.min_base_height (both ours)
FALL_CAUSES = ("body_contact", "tilt", "low_base")


@dataclass
class EpisodeRecords:
    """Finished episodes of one step, captured before their worlds were reset."""

    env_ids: np.ndarray  # (K,)
    length: np.ndarray  # (K,) control steps
    returns: np.ndarray  # (K,) sum of rewards
    term_sums: dict[str, np.ndarray]  # term → (K,) episode sum
    event_steps: dict[str, np.ndarray]  # task event → (K,) step it first happened, -1 never
    fell: np.ndarray
    out_of_bounds: np.ndarray
    timed_out: np.ndarray
    diverged: np.ndarray
    final_distance: np.ndarray
    min_distance: np.ndarray
    spawn: np.ndarray  # (K, 3) x, y, yaw
    # (K,) bearing to the first target − yaw at spawn, wrapped: + = target to the left. Which way
    # the dog had to turn; a policy that falls on one side only is lopsided, not unlucky.
    spawn_heading_error: np.ndarray
    # (K,) base above the terrain at the end: a dog that timed out lying on a thigh (~0.15 m) is not
    # the one that stood still (~0.27 m), though neither touched the ground with its body
    final_base_height: np.ndarray
    # (K,) horizontal speed on first coming within the target's reach radius, NaN if never: how hard
    # the stop has to brake (the fast walker ran in at 1.44 m/s and braked entirely inside 0.3 m)
    arrival_speed: np.ndarray
    final_pos: np.ndarray  # (K, 3) base position at the end: where on the course a fall happened
    # (K,) int8 bit mask of what made the last step a fall (FALL_CAUSES: bit i is cause i), 0 if it did not fall:
    # a fall box on a step edge while upright is not a dog that tipped over
    fall_cause: np.ndarray

    def __len__(self) -> int:
        return len(self.env_ids)


@dataclass
class StepResult:
    obs: dict[str, np.ndarray]  # group → (N, D) float32, after auto-reset
    reward: np.ndarray  # (N,)
    terminated: np.ndarray  # (N,) fall / out of bounds / diverged
    truncated: np.ndarray  # (N,) time limit
    state: StepState  # the state the reward saw (before resets)
    reward_terms: dict[str, np.ndarray]
    episodes: EpisodeRecords | None  # episodes that ended this step


class VBotEnv:
    """N worlds of one env config. `step` auto-resets finished worlds unless auto_reset=False."""

    def __init__(
        self,
        cfg: EnvConfig,
        num_envs: int,
        seed: int = 0,
        reward_fn: RewardFn | None = None,
        auto_reset: bool = True,
    ):
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.cfg = cfg
        self.num_envs = num_envs
        self.auto_reset = auto_reset
        if reward_fn is None:
            from starter_kit.rewards import DefaultNavigationReward

            reward_fn = DefaultNavigationReward()
        self.reward_fn = reward_fn
        self.progress = 0.0
        self.dt = cfg.sim.control_dt
        self.max_episode_steps = cfg.episode_steps

        self.arena = make_arena(cfg)
        spec = build_spec(cfg, self.arena)
        self.model = compile_model(spec)
        self.arena.after_compile(self.model)
        self.events = EventManager(build_terms(cfg, self.arena))
        self.task = make_task(cfg.task, num_envs, self.arena, self.dt, cfg.curriculum)
        hold = cfg.termination.finish_hold_seconds  # only on routes (EnvConfig checks), whose task fires route_done
        self.finish_hold_steps = None if hold is None else max(1, round(hold / self.dt))
        self.physics = make_physics(cfg.sim.backend, spec, self.model, num_envs, cfg.sim.nthread or owned_cpus(),
                                    cfg.sim.motrix_share)
        self.levels = None if not isinstance(self.arena, LeveledCourse) else LevelCurriculum(
            self.arena, self.arena.level_models(self.model, lambda a: compile_model(build_spec(cfg, a))),
            self.physics, num_envs, seed)
        self._bind()
        self._init_constants()
        self._init_buffers()
        self.seed(seed)
        self.reset()

    # ---------------------------------------------------------------- set-up

    def _bind(self) -> None:
        p = self.physics
        self.qpos, self.qvel, self.ctrl = p.qpos, p.qvel, p.ctrl

    def _init_constants(self) -> None:
        m, cfg = self.model, self.cfg
        self.default_q = default_joint_pose(cfg)
        self.torque_limit = torque_limits(cfg)
        self.joint_limits = np.array([m.joint(j).range for j in JOINT_NAMES])
        self.foot_geom_ids = np.array([m.geom(g).id for g in FOOT_GEOMS])
        self.base_body = m.body("base").id
        self.base_mass0 = float(m.body_mass[self.base_body])
        assert all(m.body_rootid[m.geom(g).bodyid[0]] == self.base_body for g in BODY_GEOMS)
        self.cos_tilt_limit = float(np.cos(np.deg2rad(cfg.termination.tilt_limit_deg)))

    def _init_buffers(self) -> None:
        n = self.num_envs
        z = lambda *s: np.zeros((n, *s))  # noqa: E731
        self.filtered = z(NUM_ACTIONS)
        self.motor_strength = np.ones((n, 1))
        self.action_delay = np.zeros(n, np.int64)
        self.target_history = np.zeros((MAX_ACTION_DELAY + 1, n, NUM_ACTIONS))  # [k]: the target k steps ago
        self.prev_joint_vel = z(NUM_ACTIONS)
        self.prev_foot_pos = z(4, 3)
        self.feet_air_time = z(4)
        self.prev_contact = np.ones((n, 4), bool)
        self.fall_causes = (np.zeros(n, bool),) * 3  # the last step's FALL_CAUSES masks, packed only for ended episodes
        self.prev_distance = z()
        self.min_distance = z()
        self.steps_since_reached = np.zeros(n, np.int64)
        self.arrived = np.zeros(n, bool)
        self.arrival_speed = np.full(n, np.nan)
        self.episode_step = np.zeros(n, np.int64)
        self.shortened = np.zeros(n, bool)  # an episode begun part-way through its length (`stagger`)
        self.episode_return = z()
        self.term_sums: dict[str, np.ndarray] = {}
        self.event_steps = {name: np.full(n, -1, np.int64) for name in self.task.event_names}
        self.spawn_pose = z(3)
        self.spawn_heading_error = z()
        self.diverged_total = 0
        self._diverged_now = np.zeros(n, bool)
        self._all_worlds = np.arange(n)  # built once: the per-world queries name them every step
        self._foot_worlds = np.repeat(self._all_worlds, 4)
        self.obs = {name: np.zeros((n, dim), np.float32) for name, dim in self.observation_dims().items()}

    def seed(self, seed: int, env_ids: np.ndarray | None = None) -> None:
        """Give each world its own generator: world i's episodes depend only on (seed, i)."""
        ids = np.arange(self.num_envs) if env_ids is None else np.asarray(env_ids)
        if env_ids is None:
            self._base_seed = int(seed)
            self.rngs = [None] * self.num_envs
            self.batch_rng = np.random.default_rng([int(seed), 0xB47C])
        for i in ids:
            self.rngs[i] = np.random.default_rng([int(seed), int(i)])

    def observation_dims(self) -> dict[str, int]:
        o = self.cfg.observation
        dims = {"policy": obs_mod.POLICY_DIM}
        if o.privileged_critic:
            dims["critic"] = obs_mod.POLICY_DIM + obs_mod.PRIVILEGED_EXTRA_DIM
        if o.height_scan:
            dims["height_scan"] = obs_mod.height_scan_dim(o)
        if o.ball_obs:
            if not getattr(self.arena, "ball_count", 0):
                raise ValueError(f"{self.cfg.env_id}: observation.ball_obs needs rolling balls (section 3 with balls)")
            dims["balls"] = 6 * self.arena.ball_count
        return dims

    def mirror_maps(self) -> dict[str, symmetry.Map]:
        """Left-right mirror of every observation group (see `starter_kit.symmetry`)."""
        return symmetry.observation_maps(self.observation_dims(), self.cfg.observation)

    # ---------------------------------------------------------------- reset

    def reset(self) -> dict[str, np.ndarray]:
        """Reset every world; return the observation groups. Not an end of episodes: no world moves
        between terrain levels for it."""
        self.episode_step[:] = 0
        self.reset_worlds(np.arange(self.num_envs))
        return self.obs

    def stagger(self, steps: np.ndarray) -> None:
        """Count every world's running episode as `steps` old (rsl-rl's init_at_random_ep_len), so that
        the first time-outs spread over an episode length. Those shortened episodes move no world between
        terrain levels: cut short, their progress would demote worlds that did nothing wrong (course-10's
        mean level fell 7.8 -> 7.1 after each resume)."""
        self.episode_step[:] = steps
        self.shortened[:] = np.asarray(steps) > 0

    def reset_worlds(self, ids: np.ndarray, failed: np.ndarray | None = None) -> None:
        """New episodes in worlds ids: spawn pose from each world's generator, zero memory. `failed`
        (per id): the ending episode fell or left the course, which the terrain levels read."""
        ids = np.asarray(ids, dtype=np.int64)
        if ids.size == 0:
            return
        if self.levels is not None:  # before the physics resets: the world's next level's model
            ran = (self.episode_step[ids] > 0) & ~self._diverged_now[ids]  # a blown-up world's position means nothing
            ran &= ~self.task.practising[ids]  # an episode begun at the finish says nothing of the level
            ran &= ~self.shortened[ids]
            self.levels.episodes_end(ids, self.task.progress(ids, self.qpos[ids, :2], self.spawn_pose[ids, :2]), ran,
                                     None if failed is None else np.asarray(failed, bool))
        self.shortened[ids] = False
        self.physics.reset(ids)
        spawn = np.array([self.task.spawn(self.rngs[i], i) for i in ids])
        self.events.reset(self._worlds(), ids)  # randomisation, dynamic obstacles
        self.qpos[ids, 0:2] = spawn[:, :2]
        self.qpos[ids, 2] = self.arena.surface_height(spawn[:, :2], worlds=ids) + self.cfg.task.spawn_height
        self.qpos[ids, 3:7] = yaw_quat(spawn[:, 2])
        self.qpos[ids, Q] = self.default_q
        self.qvel[ids] = 0.0
        self.ctrl[ids] = 0.0
        self.physics.forward(ids)
        self.spawn_pose[ids] = spawn
        self.task.reset(ids, [self.rngs[i] for i in ids])
        for arr in (self.filtered, self.prev_joint_vel, self.feet_air_time, self.episode_return):
            arr[ids] = 0.0
        self.target_history[:, ids] = self.default_q  # a delayed world starts from the default pose
        self.prev_contact[ids] = True
        self.episode_step[ids] = 0
        self.steps_since_reached[ids] = 0
        self.arrived[ids] = False
        self.arrival_speed[ids] = np.nan
        for sums in self.term_sums.values():
            sums[ids] = 0.0
        for steps in self.event_steps.values():
            steps[ids] = -1
        self.prev_foot_pos[ids] = self.physics.foot_pos()[ids]
        kin = self._kinematics(ids)
        self.prev_distance[ids] = kin["distance"]
        self.min_distance[ids] = kin["distance"]
        self.spawn_heading_error[ids] = kin["heading_error"]
        self._write_obs(ids, kin, np.zeros(len(ids), bool))

    def _worlds(self) -> Worlds:
        """The view event terms act through."""
        return Worlds(self.qpos, self.qvel, self.episode_step, self.rngs, self.batch_rng, self.dt, self.physics,
                      self.motor_strength, self.action_delay, self.base_body, self.base_mass0)

    # ---------------------------------------------------------------- step

    def step(self, actions: np.ndarray) -> StepResult:
        raw = self._check_actions(actions)
        c = self.cfg.control
        actions = raw if c.action_clip is None else np.clip(raw, -c.action_clip, c.action_clip)
        prev_filtered = self.filtered.copy()
        self.filtered = c.action_filter_new * actions + (1.0 - c.action_filter_new) * self.filtered
        target_q = self._delayed(self.default_q + c.action_scale * self.filtered)
        self.events.interval(self._worlds())  # pushes, ball launches
        torques = self._physics(target_q)
        self.episode_step += 1
        diverged = self._diverged_now = self._diverged()
        state = self._state(raw, prev_filtered, torques, diverged)
        reward, terms = self.reward_fn(state)
        if diverged.any():  # a blown-up world's numbers must not reach the learner
            reward = np.where(diverged, 0.0, reward)
            terms = {k: np.where(diverged, 0.0, v) for k, v in terms.items()}
        self._accumulate(state, reward, terms)
        state.seal()  # resets below rewrite the physics its providers read
        done = state.terminated | state.timed_out
        episodes = self._capture_episodes(np.flatnonzero(done), state) if done.any() else None
        self._write_obs(slice(None), self._last_kin, state.stop_ready)
        if self.auto_reset and done.any():
            ended = np.flatnonzero(done)
            self.reset_worlds(ended, failed=(state.fell | state.out_of_bounds)[ended])
        return StepResult(
            obs=self.obs, reward=reward, terminated=state.terminated, truncated=state.timed_out & ~state.terminated,
            state=state, reward_terms=terms, episodes=episodes,
        )

    def _check_actions(self, actions: np.ndarray) -> np.ndarray:
        a = np.array(actions, dtype=float)  # a copy: the step's state must not alias the caller's buffer
        if a.shape != (self.num_envs, NUM_ACTIONS):
            raise ValueError(f"actions must have shape ({self.num_envs}, {NUM_ACTIONS}), got {a.shape}")
        finite = np.isfinite(a)
        if not finite.all():
            bad = np.flatnonzero(~finite.all(axis=1))
            raise ValueError(f"actions contain NaN/inf in worlds {bad[:10].tolist()} (of {len(bad)})")
        return a

    def _delayed(self, target_q: np.ndarray) -> np.ndarray:
        """The PD target each world acts on: this step's, or (action_delay_steps) an older one."""
        if self.cfg.randomization.action_delay_steps is None:
            return target_q
        self.target_history = np.roll(self.target_history, 1, axis=0)
        self.target_history[0] = target_q
        return self.target_history[self.action_delay, np.arange(self.num_envs)]

    def _pd(self, target_q: np.ndarray) -> np.ndarray:
        c = self.cfg.control
        tau = c.kp * (target_q - self.qpos[:, Q]) - c.kv * self.qvel[:, V]
        if self.cfg.randomization.motor_strength_scale is not None:
            tau *= self.motor_strength
        np.clip(tau, -self.torque_limit, self.torque_limit, out=tau)
        self.ctrl[:] = tau
        return tau

    def _physics(self, target_q: np.ndarray) -> np.ndarray:
        """Apply the control law and advance one control period; failed worlds are flagged."""
        sim = self.cfg.sim
        self._sim_failed = np.zeros(self.num_envs, bool)
        n = sim.steps_per_action
        calls = (1, n) if not sim.pd_every_substep else (n, 1)
        for _ in range(calls[0]):
            tau = self._pd(target_q)
            self._sim_failed |= self.physics.step(calls[1])  # those worlds are reset as diverged
        return tau

    def _diverged(self) -> np.ndarray:
        """Worlds whose physics blew up: MuJoCo errors or warnings, non-finite or absurd state."""
        limit = self.cfg.termination.divergence_speed
        bad = ~(np.abs(self.qvel).max(axis=1) <= limit) | ~np.isfinite(self.qpos[:, :3]).all(axis=1)
        bad |= self._sim_failed
        if bad.any():
            self.diverged_total += int(bad.sum())
            self.qpos[bad] = np.nan_to_num(self.qpos[bad])  # keep the batch's numbers finite
            self.qvel[bad] = 0.0
        return bad

    def _kinematics(self, ids) -> dict[str, np.ndarray]:
        """Base kinematics and navigation quantities for the worlds ids (slice or index array)."""
        qpos, qvel = np.array(self.qpos[ids]), np.array(self.qvel[ids])  # copies: resets rewrite the rows
        rot = quat_to_mat(qpos[:, 3:7])
        lin_w = qvel[:, 0:3]
        ang_b = qvel[:, 3:6]  # free-joint angular velocity is in the body frame
        nav = obs_mod.navigation(qpos[:, :2], yaw_of(rot), self.task.target()[ids], self.cfg.observation)
        kin = dict(
            rot=rot, qpos=qpos, qvel=qvel, lin_vel_body=world_to_body(rot, lin_w), ang_vel_body=ang_b,
            gravity=-rot[:, 2, :], yaw_rate=(rot @ ang_b[:, :, None])[:, 2, 0], **nav,
            worlds=self._all_worlds[ids],  # whose terrain a point is on (terrain levels)
        )
        return kin

    def _state(self, actions, prev_filtered, torques, diverged) -> StepState:
        kin = self._kinematics(slice(None))
        self._last_kin = kin
        cfg, qpos, qvel = self.cfg, kin["qpos"], kin["qvel"]
        joint_vel = qvel[:, V]
        foot_pos = self.physics.foot_pos().copy()
        touch = self.physics.contacts()
        foot_force = touch.foot_force
        contact = np.einsum("nfi,nfi->nf", foot_force, foot_force) > FOOT_CONTACT_NEWTONS**2
        # a one-step loss of contact is chatter, not a swing: filter over two steps (as legged_gym)
        contact_filt = contact | self.prev_contact
        self.prev_contact = contact
        first_contact = contact_filt & (self.feet_air_time > 0)
        self.feet_air_time += self.dt
        air_time = self.feet_air_time.copy()  # at a touchdown: the swing that just ended
        self.feet_air_time[contact_filt] = 0.0
        prev_foot_pos, self.prev_foot_pos = self.prev_foot_pos, foot_pos  # rebound; resets write it after the seal
        worlds = self._all_worlds
        ground = self.arena.surface_height(qpos[:, :2], qpos[:, 2], worlds=worlds)
        # over a void (off the course's edge) there is no surface: report 1 m, never ±inf into a reward
        ground = np.where(np.isfinite(ground), ground, qpos[:, 2] - 1.0)
        body_contact = touch.body
        base_height = qpos[:, 2] - ground
        term = cfg.termination
        upright = -kin["gravity"][:, 2]
        causes = (body_contact & term.body_contact_is_fall, upright < self.cos_tilt_limit,
                  base_height < term.min_base_height)  # in FALL_CAUSES' order
        self.fall_causes = causes
        fell = np.logical_or.reduce(causes) & ~diverged
        oob = self.arena.out_of_bounds(qpos[:, :3], worlds=worlds) & ~diverged & ~fell
        timed_out = self.episode_step >= self.max_episode_steps
        if self.finish_hold_steps is not None:  # the route done (by an earlier step) that long ago
            # a finish spawn begins with its route done: it holds as long as a dog that finished, not the episode
            done_at = np.where(self.task.practising, 0, self.event_steps["route_done"])
            timed_out |= (done_at >= 0) & (self.episode_step - done_at >= self.finish_hold_steps)
        reached = kin["reached"]
        self.steps_since_reached = np.where(reached, self.steps_since_reached + 1, 0)
        self.arrived |= reached
        first_arrival = reached & np.isnan(self.arrival_speed)
        self.arrival_speed[first_arrival] = np.hypot(qvel[first_arrival, 0], qvel[first_arrival, 1])
        stop_ready = reached & (np.abs(kin["yaw_rate"]) < cfg.observation.stop_yaw_rate)
        body_xy = (np.einsum("nij,kj->nki", kin["rot"], BODY_POINTS) + qpos[:, None, :3])[..., :2]
        ball_touch = touch.balls.any(axis=1)
        events, advanced = self.task.update(TaskInputs(qpos[:, :3], body_xy, kin["yaw"],
                                                       upright >= self.cos_tilt_limit, ball_touch))
        for name, first in events.items():
            self.event_steps[name][first] = self.episode_step[first]
        prev_joint_vel, self.prev_joint_vel = self.prev_joint_vel, joint_vel.copy()
        # computed only if a reward term reads them (their inputs are this step's, kept by reference)
        lazy = {
            "foot_vel": lambda: (foot_pos - prev_foot_pos) / self.dt,
            "joint_acc": lambda: (joint_vel - prev_joint_vel) / self.dt,
            "foot_height": lambda: self._foot_height(foot_pos),
        }
        state = StepState(
            lazy, dt=self.dt, episode_step=self.episode_step.copy(), progress=self.progress,
            base_pos=qpos[:, :3], base_quat=qpos[:, 3:7], base_height=base_height, yaw=kin["yaw"],
            lin_vel_world=qvel[:, :3], lin_vel_body=kin["lin_vel_body"], ang_vel_body=kin["ang_vel_body"],
            yaw_rate=kin["yaw_rate"], projected_gravity=kin["gravity"],
            joint_pos=qpos[:, Q], joint_vel=joint_vel, default_joint_pos=self.default_q,
            joint_limits=self.joint_limits, torques=torques, torque_limits=self.torque_limit,
            action=actions, filtered_action=self.filtered.copy(), prev_filtered_action=prev_filtered,
            foot_pos=foot_pos,
            foot_force=foot_force, foot_contact=contact, feet_air_time=air_time, feet_first_contact=first_contact,
            body_contact=body_contact, leg_contact=touch.legs,
            command=kin["command"], target=self.task.target().copy(), target_error=kin["target_error"],
            distance=kin["distance"], prev_distance=self.prev_distance.copy(), min_distance=self.min_distance.copy(),
            heading_error=kin["heading_error"], reached=reached, stop_ready=stop_ready,
            steps_since_reached=self.steps_since_reached.copy(), arrived=self.arrived.copy(), task_events=events,
            fell=fell, out_of_bounds=oob, diverged=diverged, timed_out=timed_out,
        )
        self.prev_distance = kin["distance"].copy()
        np.minimum(self.min_distance, kin["distance"], out=self.min_distance)
        if advanced.any():  # the route moved on: observe the new waypoint; distances restart from it
            self._retarget(np.flatnonzero(advanced))
        return state

    def _foot_height(self, foot_pos: np.ndarray) -> np.ndarray:
        """(N, 4) foot centres above the terrain under them (1 m over a void)."""
        ground = self.arena.surface_height(foot_pos[:, :, :2].reshape(-1, 2), foot_pos[:, :, 2].ravel(),
                                           worlds=self._foot_worlds).reshape(-1, 4)
        return foot_pos[:, :, 2] - np.where(np.isfinite(ground), ground, foot_pos[:, :, 2] - 1.0)

    def _retarget(self, ids: np.ndarray) -> None:
        kin = self._last_kin = dict(self._last_kin)
        nav = obs_mod.navigation(kin["qpos"][ids, :2], kin["yaw"][ids], self.task.target()[ids], self.cfg.observation)
        for key, value in nav.items():
            kin[key] = kin[key].copy()
            kin[key][ids] = value
        self.prev_distance[ids] = nav["distance"]
        self.min_distance[ids] = nav["distance"]
        self.arrived[ids] = False  # a new target: not yet arrived at it

    def _accumulate(self, state: StepState, reward: np.ndarray, terms: dict[str, np.ndarray]) -> None:
        self.episode_return += reward
        for name, value in terms.items():
            sums = self.term_sums.get(name)
            if sums is None:
                sums = self.term_sums[name] = np.zeros(self.num_envs)
            sums += value

    def _capture_episodes(self, ids: np.ndarray, state: StepState) -> EpisodeRecords:
        return EpisodeRecords(
            env_ids=ids, length=self.episode_step[ids].copy(), returns=self.episode_return[ids].copy(),
            term_sums={k: v[ids].copy() for k, v in self.term_sums.items()},
            event_steps={k: v[ids].copy() for k, v in self.event_steps.items()},
            fell=state.fell[ids], out_of_bounds=state.out_of_bounds[ids],
            timed_out=state.timed_out[ids] & ~state.terminated[ids], diverged=state.diverged[ids],
            final_distance=state.distance[ids], min_distance=self.min_distance[ids].copy(),
            spawn=self.spawn_pose[ids].copy(), spawn_heading_error=self.spawn_heading_error[ids].copy(),
            final_base_height=state.base_height[ids].copy(), arrival_speed=self.arrival_speed[ids].copy(),
            final_pos=state.base_pos[ids].copy(),
            fall_cause=np.where(state.fell[ids], sum(c[ids].astype(np.int8) << i for i, c in enumerate(self.fall_causes)),
                                0).astype(np.int8),
        )

    def _write_obs(self, ids, kin: dict[str, np.ndarray], stop_ready: np.ndarray) -> None:
        policy = obs_mod.policy_obs(kin, self.default_q, self.filtered[ids], stop_ready, self.cfg.observation)
        self.obs["policy"][ids] = policy
        if "critic" in self.obs:
            extra = obs_mod.privileged_extra(kin, self.arena)
            self.obs["critic"][ids] = np.concatenate([policy, extra], axis=1)
        if "height_scan" in self.obs:
            self.obs["height_scan"][ids] = obs_mod.height_scan(kin, self.arena, self.cfg.observation)
        if "balls" in self.obs:
            self.obs["balls"][ids] = obs_mod.ball_obs(kin, *self.arena.balls.state(self.qpos, self.qvel, ids))

    # ---------------------------------------------------------------- helpers

    def observe(self) -> dict[str, np.ndarray]:
        """The observation groups of the worlds' current state, e.g. after the caller wrote qpos and
        qvel and called `physics.forward()` (a teleport); the env's memory (filter, targets) is kept."""
        kin = self._kinematics(slice(None))
        stop_ready = kin["reached"] & (np.abs(kin["yaw_rate"]) < self.cfg.observation.stop_yaw_rate)
        self._write_obs(slice(None), kin, stop_ready)
        return self.obs

    def set_progress(self, fraction: float) -> None:
        """Training progress in [0, 1], passed to rewards through StepState (phased weights)."""
        self.progress = float(np.clip(fraction, 0.0, 1.0))

    def world(self, i: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """A forwarded copy of world i, to render or inspect."""
        model, data = self.physics.world(i)
        return model, data
