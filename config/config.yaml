# The paper's setup (Huang, Mo, Xu, Qiu, Zeng, Section IV). Every key is explained, with its unit
# and source, in config/README.md; "ours" marks what the paper leaves open and we chose.

root_seed: 20210            # ours: root of every random stream (SeedSequence entropy)
horizon_slots: 10000        # ours: long enough for the convergence figure (paper: N > 4000)
seeds: 32                   # ours: independent channel/exploration seeds per curve
seeds_per_job: 64           # ours: seeds simulated together in one (vectorised) job
chunk_slots: 512            # ours: slots per chunk of channel draws (bounds memory)

scenario:
  area_m: 200               # paper: 200 m x 200 m
  grid_cells: 20            # paper: 20 x 20 grid
  step_m: 10                # paper: lambda = 10 m
  uav_height_m: 100         # paper: H = 100 m
  uav_start_m: [-95, -95]   # paper: q_I = (-95 m, -95 m)
  buildings:                # ours: the paper shows a figure but gives no coordinates
    layout: explicit        # 4 x 4 blocks of 40 m, 10 m streets, one block left open as a plaza
    boxes:                  # [xmin, ymin, xmax, ymax, height_m]; paper: height 40 m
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
  users:                    # paper: K = 3 users on pre-set trajectories; the paths are ours
    mobility: waypoints
    speed_m_per_slot: 0.02  # ours: "slow" users, 500x slower than the UAV's 10 m per slot
    at_end: reverse
    waypoints:              # one polyline per user, metres, along street centre lines
      - [[-80, -50], [80, -50]]
      - [[0, -80], [0, 80]]
      - [[50, 80], [50, 0], [-80, 0]]

channel:
  tx_power_dbm: 23          # paper: P = 23 dBm
  noise_dbm: -80            # paper: sigma^2 = -80 dBm
  shadowing_spread: variance_db2   # ours: N(0, 5) read as variance 5 dB^2; 'std_db' reads it as 5 dB
  los:
    beta_db: -30            # paper
    alpha: 2                # paper
    shadowing_db: 2         # paper: N(0, 2)
    rician_k_db: 15         # ours: Rician K in LoS
  nlos:
    beta_db: -40            # paper
    alpha: 4                # paper
    shadowing_db: 5         # paper: N(0, 5)
    rician_k_db: null       # ours: Rayleigh in NLoS

experts:
  plos:                     # paper eq. (2), Section IV and Fig. 5
    kind: probabilistic_los
    beta_db: -30
    alpha: 2.3
    C: 10
    D: 0.6
    eta: 0.1
  los:                      # paper: pure LoS (p_LoS = 1)
    kind: los
    beta_db: -30
    alpha: 2

learning:                   # paper Section IV
  alpha: 0.3
  gamma: 0.9
  epsilon: 0.9
  epsilon_decay_per_slot: 0.001   # ours: epsilon < 0.01 after ~4,500 slots
  offgrid_penalty: 10             # ours: bps/Hz subtracted when a move would leave the grid
  epsilon_min: 0                  # ours: exploration floor, epsilon_n = max(decayed, floor); 0: none

learning_sweep:             # Fig. 5: named overrides of `learning` ("paper" is `learning` itself)
  paper: {}
  alpha0.1: {alpha: 0.1}
  alpha0.6: {alpha: 0.6}
  gamma0.5: {gamma: 0.5}
  gamma0.99: {gamma: 0.99}
  epsilon0.5: {epsilon: 0.5}
  epsilon0.1: {epsilon: 0.1}

pretrain:
  method: q_learning        # paper's additional training; 'value_iteration' gives the exact fixed point
  episode_slots: 400
  tolerance: 1.0e-4         # bps/Hz: largest Q change over `check_every` episodes at convergence
  check_every: 20
  max_episodes: 200000

oracle:
  mc_samples: 64            # Monte-Carlo draws per (slot, cell) for the expected rate

policies: [rl, enhanced_plos, enhanced_los, heuristic, oracle, static_best, random]

figures:
  moving_average_slots: 200
  convergence_stride_slots: 10
  durations: [100, 250, 500, 1000, 2000, 4000, 7000, 10000]
  location_slots: [5000, 7000, 8500, 9999]
  representative_seed: 0
  los_region_slot: 0
  occupancy_from_slot: 5000

claims:
  convergence_tolerance: 0.05
  final_window_slots: 1000
  rl_convergence_band_slots: [2000, 6000]   # "about 4,000": within a factor 1.5 either way
  bootstrap_resamples: 1000
  fair_equal_share_below: 0.5     # ours, pre-registered: fairness claim F1 (config/README.md)
  fair_sum_rate_loss_below: 0.1   # ours, pre-registered: fairness claim F3 (config/README.md)

cities:                     # ours: the paper's claims decided on a population of cities (config/README.md)
  families:
    dense_urban_40m: {alpha: 0.5, beta_per_km2: 300, height_m: 40}   # the paper's kind of city
  headline: dense_urban_40m # the family the claims table is decided on
  count: 32                 # cities of the headline family
  seeds: 16                 # seeds per city
  cities_per_job: 8         # cities simulated one after the other in one job
  mc_samples: 16            # Monte-Carlo draws of the expected-rate table per city
  pretrain_method: value_iteration   # the exact limit of the pre-training, 20x cheaper per city
  block_slots: 10           # resolution of the stored per-seed curves
  map:                      # the regime map: the headline family with other built-up shares
    built_share: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    count: 6
    seeds: 8

studies:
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
    layouts: 1               # ours: one seeded layout per density (the regime map pools cities properly)
    block_m: 40
    street_m: 10
    height_m: 40
    height_std_m: 0

decline:                    # ours: the late decline's test, registered before its first run (config/README.md, "The late decline")
  cities: 16                # the headline's cities 0..15 with its seeds; its other cities pick each design's slot
  policies: [rl, enhanced_plos, heuristic, oracle]
  variants:                 # name -> readings of the headline's config keys by key path (besides the preregistered)
    users_still: {scenario.users.speed_m_per_slot: 0}
    exploration_floor: {learning.epsilon_min: 0.05}
  vanishes_below_bps_hz: 0.1  # prediction W1's bound B

multiverse:                 # ours, pre-registered before any multiverse run (config/README.md, "The multiverse")
  choices:                  # simulation choices: key path -> readings, the pre-registered one first
    learning.epsilon_decay_per_slot: [0.001, 0.0005, 0.002, 0.005]
    learning.offgrid_penalty: [10, 1, 30]
    channel.los.rician_k_db: [15, 3, 9]
    channel.shadowing_spread: [variance_db2, std_db]
    scenario.users.speed_m_per_slot: [0.02, 0.005, 0.2, 1.0]
    pretrain.budget_episodes: [null, 20, 200]
  analysis:                 # analysis-only choices: recomputed from the stored per-seed curves
    claims.convergence_tolerance: [0.05, 0.02, 0.1]
    figures.moving_average_slots: [200, 100, 500]
    claims.final_window_slots: [1000, 500, 2000]
  joint:                    # the specification curve: a seeded sample of full combinations
    samples: 64
    first_city: 100         # headline family, cities 100..107: disjoint from the headline's 0..31
    cities: 8
    seeds: 8
  favourable:               # the joint specification under which most paper claims hold, rerun
    first_city: 200         # cities 200..231: disjoint from the headline's and the joint design's
    cities: 32
    seeds: 16
