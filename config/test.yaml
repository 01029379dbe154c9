# A tiny version of config/config.yaml for tests and CI: the same city and users, a short horizon,
# few seeds and small studies, so the whole DAG runs in about a minute. Keys: config/README.md.

root_seed: 7
horizon_slots: 600
seeds: 4
seeds_per_job: 2
chunk_slots: 128

scenario:
  area_m: 200
  grid_cells: 20
  step_m: 10
  uav_height_m: 100
  uav_start_m: [-95, -95]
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
    speed_m_per_slot: 0.2
    at_end: reverse
    waypoints:
      - [[-80, -50], [80, -50]]
      - [[0, -80], [0, 80]]
      - [[50, 80], [50, 0], [-80, 0]]

channel:
  tx_power_dbm: 23
  noise_dbm: -80
  shadowing_spread: variance_db2
  los: {beta_db: -30, alpha: 2, shadowing_db: 2, rician_k_db: 15}
  nlos: {beta_db: -40, alpha: 4, shadowing_db: 5, rician_k_db: null}

experts:
  plos: {kind: probabilistic_los, beta_db: -30, alpha: 2.3, C: 10, D: 0.6, eta: 0.1}
  los: {kind: los, beta_db: -30, alpha: 2}

learning:
  alpha: 0.3
  gamma: 0.9
  epsilon: 0.9
  epsilon_decay_per_slot: 0.01
  offgrid_penalty: 10

learning_sweep:
  paper: {}
  alpha0.1: {alpha: 0.1}

pretrain:
  method: q_learning
  episode_slots: 400
  tolerance: 1.0e-3
  check_every: 20
  max_episodes: 200000

oracle:
  mc_samples: 4

policies: [rl, enhanced_plos, enhanced_los, heuristic, oracle, static_best, random]

figures:
  moving_average_slots: 50
  convergence_stride_slots: 5
  durations: [50, 100, 300, 600]
  location_slots: [300, 599]
  representative_seed: 0
  los_region_slot: 0
  occupancy_from_slot: 300

claims:
  convergence_tolerance: 0.05
  final_window_slots: 100
  rl_convergence_band_slots: [100, 500]
  bootstrap_resamples: 50

studies:
  in_all: true
  seeds: 2
  horizon_slots: 300
  policies: [rl, enhanced_plos, heuristic, oracle]
  mismatch: {C: [5, 10], D: [0.6]}
  user_speed_m_per_slot: [0.0, 0.2]
  n_users: [1, 2]
  density: {fill_probability: [0.5, 1.0], layouts: 1, block_m: 40, street_m: 10, height_m: 40}
