# The recipe of the shipped flat-ground walker (README, "Pretrained flat-ground walker").
# Training spawns anywhere from 1 m to the official outer ring, so that reaching the centre is
# experienced from the first iterations (a distance curriculum in one distribution); episodes are
# 20 s: enough to walk 11.5 m and then practise standing still. Evaluation uses the official env.
# The height scan (flat here) is on so that the walker can warm-start the course stages of a campaign.
env_id: vbot_navigation_section001
reward: flat_nav_v4
num_envs: 512
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
