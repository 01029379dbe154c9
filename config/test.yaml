# A tiny run for tests and CI, layered over config/config.yaml (which it inherits wherever it is
# silent): the same city, faster users, a short horizon, few seeds and small studies, so the whole
# DAG runs in about two minutes. Its results go to results/test/. Keys: config/README.md.

run: test
root_seed: 7
horizon_slots: 600
seeds: 4
seeds_per_job: 4             # one job per run: tests/test_streams.py checks that batching changes no seed's numbers
chunk_slots: 128

scenario:
  users:
    speed_m_per_slot: 0.2

learning:
  epsilon_decay_per_slot: 0.01

learning_sweep:             # null drops a set inherited from config/config.yaml
  alpha0.6: null
  gamma0.5: null
  gamma0.99: null
  epsilon0.5: null
  epsilon0.1: null

pretrain:
  tolerance: 1.0e-3

policies:                   # the built-in ones, and examples/sarsa.py as a plug-in (README: Bring your own agent)
  - rl
  - enhanced_plos
  - enhanced_los
  - heuristic
  - oracle
  - static_best
  - random
  - name: sarsa
    entry: "examples.sarsa:Sarsa"
    params: {alpha: 0.3, gamma: 0.9, epsilon: 0.9, epsilon_decay_per_slot: 0.01}

oracle:
  mc_samples: 4

figures:
  moving_average_slots: 50
  convergence_stride_slots: 5
  durations: [50, 100, 300, 600]
  location_slots: [300, 599]
  occupancy_from_slot: 300

claims:
  final_window_slots: 100
  rl_convergence_band_slots: [100, 500]
  bootstrap_resamples: 50

cities:
  count: 3
  seeds: 3
  cities_per_job: 2
  mc_samples: 4
  map: {built_share: [0.3, 0.5], count: 2, seeds: 2}

studies:
  seeds: 2
  horizon_slots: 300
  mismatch: {C: [5, 10], D: [0.6]}
  user_speed_m_per_slot: [0.0, 0.2]
  n_users: [1, 2]
  density: {fill_probability: [0.5, 1.0], layouts: 1}

decline: {cities: 2}        # the late decline's test on cities 0..1; city 2 picks the slots

multiverse:                 # a tiny multiverse: two readings of a few choices, 2 cities x 2 seeds
  choices:
    learning.epsilon_decay_per_slot: [0.01, 0.02]
    learning.offgrid_penalty: null
    channel.los.rician_k_db: [15, 3]
    channel.shadowing_spread: null
    scenario.users.speed_m_per_slot: [0.2, 0.05]
    pretrain.budget_episodes: [null, 20]
  analysis:
    claims.convergence_tolerance: [0.05, 0.1]
    figures.moving_average_slots: [50, 100]
    claims.final_window_slots: null
  joint: {samples: 3, first_city: 100, cities: 2, seeds: 2}
  favourable: {first_city: 200, cities: 2, seeds: 2}

maneuvers:                  # the extension's study on 2 cities x 2 seeds, two levels; the Q-network without its pre-training
  altitudes_m: [100, 110]
  cities: 2
  seeds: 2
  networks: [dqn]
