# The paper's setup (Huang, Mo, Xu, Qiu, Zeng, Section IV) and the pipeline's default. Every key's
# meaning, unit and source (the paper's, or ours and why) is in config/README.md, generated from the
# schema's descriptions (workflow/schemas/config.schema.yaml): one pointer per section here.

# config/README.md, Top level
root_seed: 20210
horizon_slots: 10000
seeds: 32
seeds_per_job: 64
chunk_slots: 512

scenario:                   # config/README.md, `scenario`
  area_m: 200
  grid_cells: 20
  step_m: 10
  uav_height_m: 100
  uav_start_m: [-95, -95]
  maneuvers: four
  altitudes_m: null
  buildings:
    layout: explicit
    boxes:
      - [-95, -95, -55, -55, 40]
      - [-45, -95, -5, -55, 40]
      - [5, -95, 45, -55, 40]
      - [55, -95, 95, -55, 40]
      - [-95, -45, -55, -5, 40]
      - [-45, -45, -5, -5, 40]
      - [5, -45, 45, -5, 40]
      - [55, -45, 95, -5, 40]
      - [-95, 5, -55, 45, 40]
      - [-45, 5, -5, 45, 40]
      - [55, 5, 95, 45, 40]
      - [-95, 55, -55, 95, 40]
      - [-45, 55, -5, 95, 40]
      - [5, 55, 45, 95, 40]
      - [55, 55, 95, 95, 40]
  users:
    mobility: waypoints
    speed_m_per_slot: 0.02
    at_end: reverse
    waypoints:
      - [[-80, -50], [80, -50]]
      - [[0, -80], [0, 80]]
      - [[50, 80], [50, 0], [-80, 0]]

channel:                    # config/README.md, `channel`
  tx_power_dbm: 23
  noise_dbm: -80
  shadowing_spread: variance_db2
  los:
    beta_db: -30
    alpha: 2
    shadowing_db: 2
    rician_k_db: 15
  nlos:
    beta_db: -40
    alpha: 4
    shadowing_db: 5
    rician_k_db: null

experts:                    # config/README.md, `experts`
  plos:
    kind: probabilistic_los
    beta_db: -30
    alpha: 2.3
    C: 10
    D: 0.6
    eta: 0.1
  los:
    kind: los
    beta_db: -30
    alpha: 2

learning:                   # config/README.md, `learning`
  alpha: 0.3
  gamma: 0.9
  epsilon: 0.9
  epsilon_decay_per_slot: 0.001
  offgrid_penalty: 10
  epsilon_min: 0

learning_sweep:             # config/README.md, `learning_sweep`
  paper: {}
  alpha0.1: {alpha: 0.1}
  alpha0.6: {alpha: 0.6}
  gamma0.5: {gamma: 0.5}
  gamma0.99: {gamma: 0.99}
  epsilon0.5: {epsilon: 0.5}
  epsilon0.1: {epsilon: 0.1}

pretrain:                   # config/README.md, `pretrain`
  method: q_learning
  episode_slots: 400
  tolerance: 1.0e-4
  check_every: 20
  max_episodes: 200000

oracle:                     # config/README.md, `oracle`
  mc_samples: 64

policies: [rl, enhanced_plos, enhanced_los, heuristic, oracle, static_best, random]

figures:                    # config/README.md, `figures`
  moving_average_slots: 200
  convergence_stride_slots: 10
  durations: [100, 250, 500, 1000, 2000, 4000, 7000, 10000]
  location_slots: [5000, 7000, 8500, 9999]
  representative_seed: 0
  los_region_slot: 0
  occupancy_from_slot: 5000
  profile_points: 101

claims:                     # config/README.md, `claims`
  convergence_tolerance: 0.05
  final_window_slots: 1000
  rl_convergence_band_slots: [2000, 6000]
  bootstrap_resamples: 1000
  fair_equal_share_below: 0.5
  fair_sum_rate_loss_below: 0.1

cities:                     # config/README.md, `cities`
  families:
    dense_urban_40m: {alpha: 0.5, beta_per_km2: 300, height_m: 40}
  headline: dense_urban_40m
  count: 32
  seeds: 16
  cities_per_job: 8
  mc_samples: 16
  pretrain_method: value_iteration
  block_slots: 10
  map:
    built_share: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    count: 6
    seeds: 8

studies:                    # config/README.md, `studies`
  in_all: true
  seeds: 16
  horizon_slots: 4000
  policies: [rl, enhanced_plos, heuristic, oracle]
  mismatch:
    C: [5, 10, 15, 20]
    D: [0.2, 0.6, 1.0]
  user_speed_m_per_slot: [0.0, 0.02, 0.05, 0.1]
  n_users: [1, 2, 3, 4, 5, 6]
  density:
    fill_probability: [0.25, 0.5, 0.75, 1.0]
    layouts: 1
    block_m: 40
    street_m: 10
    height_m: 40
    height_std_m: 0

decline:                    # config/README.md, `decline`
  cities: 16
  policies: [rl, enhanced_plos, heuristic, oracle]
  variants:
    users_still: {scenario.users.speed_m_per_slot: 0}
    exploration_floor: {learning.epsilon_min: 0.05}
  vanishes_below_bps_hz: 0.1

multiverse:                 # config/README.md, `multiverse`
  choices:
    learning.epsilon_decay_per_slot: [0.001, 0.0005, 0.002, 0.005]
    learning.offgrid_penalty: [10, 1, 30]
    channel.los.rician_k_db: [15, 3, 9]
    channel.shadowing_spread: [variance_db2, std_db]
    scenario.users.speed_m_per_slot: [0.02, 0.005, 0.2, 1.0]
    pretrain.budget_episodes: [null, 20, 200]
  analysis:
    claims.convergence_tolerance: [0.05, 0.02, 0.1]
    figures.moving_average_slots: [200, 100, 500]
    claims.final_window_slots: [1000, 500, 2000]
  joint:
    samples: 64
    first_city: 100
    cities: 8
    seeds: 8
  favourable:
    first_city: 200
    cities: 32
    seeds: 16

maneuvers:                  # config/README.md, `maneuvers`
  altitudes_m: [100, 110, 120]
  cities: 16
  seeds: 8
  cities_per_job: 2
  networks: [dqn, enhanced_dqn]
