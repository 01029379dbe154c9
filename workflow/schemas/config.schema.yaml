$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the uavmaneuver pipeline. Units are in key names (_m metres, _db decibels,
  _dbm dBm, _slots time slots) and in the descriptions, which are the one reference of every key:
  its meaning, unit and source ("paper": stated in the paper; "ours": the paper leaves it open, and
  why we chose it). config/README.md's key reference is generated from them
  (python -m uavmaneuver.pipeline.config_reference update).
type: object
additionalProperties: false
$defs:
  number_list:
    type: array
    items: {type: number}
    minItems: 1
  link_state:
    type: object
    additionalProperties: false
    required: [beta_db, alpha, shadowing_db]
    properties:
      beta_db: {type: number, description: "reference channel power gain at 1 m, dB; paper (Section IV): -30 in LoS, -40 in NLoS"}
      alpha: {type: number, exclusiveMinimum: 0, description: "path-loss exponent; paper: 2 in LoS, 4 in NLoS"}
      shadowing_db: {type: number, minimum: 0, description: "shadowing spread of 10 log10(xi): a variance in dB^2 or a standard deviation in dB, as channel.shadowing_spread says; paper: N(0, 2) in LoS, N(0, 5) in NLoS"}
      rician_k_db: {type: ["number", "null"], default: null, description: "Rician K-factor, dB; null is Rayleigh fading. Ours: the paper says 'Rician fading' without a K-factor; 15 dB in LoS and Rayleigh in NLoS, as is usual for air-to-ground links. Shadowing and fading are drawn independently per slot and user"}
  expert:
    type: object
    additionalProperties: false
    required: [kind, beta_db, alpha]
    properties:
      kind: {type: string, enum: [probabilistic_los, los], description: "probabilistic_los (the average-gain model, paper eq. 2) or los (pure LoS, p_LoS = 1); the heuristic steers by the expert named plos"}
      beta_db: {type: number, description: "average reference gain at 1 m, dB; paper: -30"}
      alpha: {type: number, exclusiveMinimum: 0, description: "average path-loss exponent; paper: 2.3 (plos), 2 (los)"}
      C: {type: number, minimum: 0, description: "LoS-probability parameter C of 1 / (1 + C exp(-D (theta - C))), theta in degrees; paper: 10"}
      D: {type: number, minimum: 0, description: "LoS-probability parameter D, per degree; paper: 0.6"}
      eta: {type: number, minimum: 0, maximum: 1, description: "extra NLoS attenuation factor, linear, below 1; paper: 0.1"}
  learning_override:
    type: object
    additionalProperties: false
    properties:
      alpha: {type: number, minimum: 0, maximum: 1, description: "this set's learning rate (see learning.alpha)"}
      gamma: {type: number, minimum: 0, exclusiveMaximum: 1, description: "this set's discount factor (see learning.gamma)"}
      epsilon: {type: number, minimum: 0, maximum: 1, description: "this set's initial exploration probability (see learning.epsilon)"}
      epsilon_decay_per_slot: {type: number, minimum: 0, description: "this set's exploration decay, 1/slot (see learning.epsilon_decay_per_slot)"}
      offgrid_penalty: {type: number, minimum: 0, description: "this set's off-grid penalty, bps/Hz (see learning.offgrid_penalty)"}
      epsilon_min: {type: number, minimum: 0, maximum: 1, description: "this set's exploration floor (see learning.epsilon_min)"}
  policy:
    type: string
    description: "a policy name; the names are checked against uavmaneuver.names.POLICIES and NETWORK_LEARNERS"
  plugin:
    type: object
    additionalProperties: false
    required: [name, entry]
    description: "a plug-in agent (docs/agents.md)"
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "the plug-in's policy name in every table and figure: letters, digits and _, not a built-in's"}
      entry: {type: string, description: "module.path:ClassName of the agent class, importable from the workflow's root folder or PYTHONPATH; imported and its signature checked before any job (docs/agents.md)"}
      params: {type: object, description: "keyword arguments of the agent's constructor"}
required: [horizon_slots, seeds, scenario, channel, experts, learning, policies]
properties:
  run: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$", description: "name of this run's folders results/<run>/, logs/<run>/, benchmarks/<run>/: one folder name (letters, digits, ., _, -, starting with a letter or a digit). Ours. config/config.yaml alone runs as paper, a name reserved for it; a layered config without run gets custom-<hash of the config>, so it never overwrites the paper's results"}
  root_seed: {type: integer, minimum: 0, default: 20210, description: "root entropy of every random stream. Ours: each stream is an SFC64 generator seeded from it and names (scenario, 'channel' or the policy, seed) with numpy.random.SeedSequence, so results do not depend on job order, -j or batching"}
  horizon_slots: {type: integer, minimum: 10, description: "number of time slots N of the main scenario, slots. Ours: the paper's learners converge after about 4,000 slots, so 10,000 shows the converged regime; a shorter horizon drops the figure durations and slots beyond it"}
  seeds: {type: integer, minimum: 2, description: "independent seeds per curve (channel draws and exploration). Ours: the paper shows single runs"}
  seeds_per_job: {type: integer, minimum: 1, default: 64, description: "seeds one job simulates together (vectorised); more seeds are split into several jobs. Does not change results"}
  chunk_slots: {type: integer, minimum: 1, default: 512, description: "slots of channel draws held in memory at once, slots. Does not change results"}
  scenario:
    description: "the illustrative city of the paper's figures: area, grid, UAV, buildings and users (docs/cities.md)"
    type: object
    additionalProperties: false
    required: [area_m, grid_cells, step_m, uav_height_m, uav_start_m, buildings, users]
    properties:
      area_m: {type: number, exclusiveMinimum: 0, description: "side of the square area, centred at the origin, m; paper: 200 m x 200 m"}
      grid_cells: {type: integer, minimum: 2, maximum: 50, description: "cells per side of the UAV's grid (at most 50); the UAV hovers over cell centres; paper: 20 x 20"}
      step_m: {type: number, exclusiveMinimum: 0, description: "UAV displacement per slot, a whole number of cells, m; paper: lambda = 10 m"}
      uav_height_m: {type: number, exclusiveMinimum: 0, description: "fixed UAV altitude H, m; paper: 100 m"}
      uav_start_m: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "UAV start [x, y], a cell centre, m; paper: (-95 m, -95 m)"}
      maneuvers: {type: string, enum: [four, eight, vertical, full], default: four, description: "the UAV's moves per slot: four (the paper's hover, left, right, forward, backward, in that order), eight (those and the four diagonals, each one step in x and in y), vertical (the paper's five and up and down one altitude level) or full (the nine horizontal moves of eight, hover included, at the same level, one level up and one down: 27). A move off the grid or the levels is not flown and gets learning.offgrid_penalty. Ours beyond four: the paper's closing extension (any direction in 3D)"}
      altitudes_m: {type: [array, "null"], items: {type: number, exclusiveMinimum: 0}, minItems: 1, default: null, description: "the UAV's altitude levels, m, strictly increasing from uav_height_m (the paper's H, the regulatory minimum and where the UAV starts); null (the default): that one level, the paper's. Several levels need maneuvers vertical or full. Ours: the extension's levels are chosen, with their reasons, before the first run that uses them"}
      buildings:
        type: object
        additionalProperties: false
        required: [layout]
        properties:
          layout: {type: string, enum: [explicit, manhattan, file], description: "explicit (a list of boxes), manhattan (a seeded generator) or file (a CSV at buildings.path); a layered config switching layout sets the other layout's keys to null"}
          boxes:
            type: [array, "null"]
            description: "explicit: one [xmin, ymin, xmax, ymax, height_m] per building, m. Ours: the paper's Fig. 1 gives no coordinates; 4 x 4 blocks of 40 m x 40 m, 40 m tall (the paper's height), 10 m streets, one block left open as a plaza (docs/cities.md)"
            items: {type: array, items: {type: number}, minItems: 5, maxItems: 5}
          path: {type: [string, "null"], description: "file: CSV with columns xmin,ymin,xmax,ymax,height_m (m)"}
          block_m: {type: [number, "null"], exclusiveMinimum: 0, description: "manhattan: side of a square block, m"}
          street_m: {type: [number, "null"], minimum: 0, description: "manhattan: street width between blocks, m"}
          height_m: {type: [number, "null"], minimum: 0, description: "manhattan: mean building height, m"}
          height_std_m: {type: [number, "null"], minimum: 0, description: "manhattan: standard deviation of the normal building heights, m (default 0)"}
          fill_probability: {type: [number, "null"], minimum: 0, maximum: 1, description: "manhattan: probability that a block is built (default 1)"}
          layout_seed: {type: [integer, "null"], minimum: 0, description: "manhattan: which seeded layout (default 0)"}
      users:
        type: object
        additionalProperties: false
        required: [mobility, speed_m_per_slot]
        properties:
          mobility: {type: string, enum: [waypoints, random_waypoint], description: "waypoints (given polylines) or random_waypoint (seeded walks whose legs avoid buildings)"}
          speed_m_per_slot: {type: number, minimum: 0, description: "walking speed, m/slot. Ours: the paper says the users move slowly next to the UAV; 0.02 m per slot is 1/500 of the UAV's step, so a user walks 200 m over the horizon"}
          at_end: {enum: [reverse, stop, loop, null], description: "waypoints: at the last waypoint walk back (reverse, the default), stay (stop) or restart (loop)"}
          waypoints:
            type: [array, "null"]
            description: "waypoints: one polyline of [x, y] points per user, m; K is their number. Ours: three users along street centre lines (east-west along y = -50, north-south along x = 0, down x = 50 then west along y = 0)"
            items: {type: array, minItems: 1, items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
          n_users: {type: [integer, "null"], minimum: 1, description: "random_waypoint: number of users K"}
          users_seed: {type: [integer, "null"], minimum: 0, description: "random_waypoint: which seeded walks (default 0)"}
  channel:
    description: "the true channel the users' links follow (paper Section II): segmented path loss with LoS from the buildings' geometry, shadowing and fading"
    type: object
    additionalProperties: false
    required: [tx_power_dbm, noise_dbm, los, nlos]
    properties:
      tx_power_dbm: {type: number, description: "user transmit power P, dBm; paper: 23"}
      noise_dbm: {type: number, description: "noise power sigma^2, dBm; paper: -80"}
      shadowing_spread: {type: string, enum: [variance_db2, std_db], default: variance_db2, description: "how shadowing_db is read: variance_db2 (N(0, 5) as a variance in dB^2, std 2.24 dB; ours, the usual N(mu, sigma^2) notation) or std_db (a standard deviation in dB); one of the multiverse's choices"}
      los: {$ref: "#/$defs/link_state"}
      nlos: {$ref: "#/$defs/link_state"}
  experts:
    description: "the channel models the enhanced learners are pre-trained on (paper eq. 2) and the heuristic steers by (plos), by name; plos and los are required (paper Section IV and Fig. 5)"
    type: object
    required: [plos, los]
    additionalProperties: {anyOf: [{$ref: "#/$defs/expert"}, {type: "null"}]}
  learning:
    description: "the online Q-learner's parameters (paper Section IV)"
    type: object
    additionalProperties: false
    required: [alpha, gamma, epsilon]
    properties:
      alpha: {type: number, minimum: 0, maximum: 1, description: "Q-learning rate; paper: 0.3"}
      gamma: {type: number, minimum: 0, exclusiveMaximum: 1, description: "discount factor, in [0, 1); paper: 0.9"}
      epsilon: {type: number, minimum: 0, maximum: 1, description: "initial exploration probability; paper: 0.9"}
      epsilon_decay_per_slot: {type: number, minimum: 0, default: 0.001, description: "exploration decay, 1/slot: epsilon_n = epsilon exp(-decay n), above epsilon_min. Ours: the paper says only that epsilon decreases from 0.9; 0.001 brings it below 0.01 after about 4,500 slots, the paper's convergence time scale. Per slot, not relative to N, so a run of N slots is a prefix of a longer run"}
      offgrid_penalty: {type: number, minimum: 0, default: 10, description: "reward subtracted for a move that would leave the grid, bps/Hz; the UAV stays in place. Ours: the paper adds 'an additional negative reward' without a size; 10 bps/Hz is about one good slot's rate"}
      epsilon_min: {type: number, minimum: 0, maximum: 1, default: 0, description: "exploration floor: epsilon_n = max(epsilon exp(-decay n), epsilon_min); 0 is no floor (the paper's schedule). Ours: the late decline's test sets 0.05"}
  learning_sweep:
    type: object
    default: {paper: {}}
    description: "the learning-parameter sets of Fig. 5, by name, as overrides of learning; paper (required) is learning itself. A set's name is a folder name of the runs (letters, digits and ., starting with a letter or a digit). Ours: the paper does not list its swept values"
    propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9.]*$"}
    additionalProperties: {anyOf: [{$ref: "#/$defs/learning_override"}, {type: "null"}]}
  pretrain:
    description: "the enhanced learners' pre-training on an expert (the paper's additional training)"
    type: object
    additionalProperties: false
    default: {method: q_learning, episode_slots: 400, tolerance: 1.0e-4, check_every: 20, max_episodes: 200000}
    properties:
      method: {type: string, enum: [q_learning, value_iteration], default: q_learning, description: "q_learning: the paper's additional training, episodes of Q-learning on the expert's rates at the users' initial positions, from the UAV's start cell, with uniformly random actions; value_iteration: its exact fixed point (the tests check the two agree)"}
      episode_slots: {type: integer, minimum: 1, default: 400, description: "length of one pre-training episode, slots"}
      tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-4, description: "convergence: no Q entry changed by more than this over check_every episodes, bps/Hz"}
      check_every: {type: integer, minimum: 1, default: 20, description: "episodes between convergence checks"}
      max_episodes: {type: integer, minimum: 1, default: 200000, description: "episodes after which an unconverged pre-training stops the run with an error"}
      budget_episodes: {type: ["null", integer], minimum: 1, description: "null: train as method says (to convergence); an integer: exactly that many Q-learning episodes of episode_slots, converged or not (a finite pre-training, one of the multiverse's readings)"}
  oracle:
    description: "the clairvoyant references' planning (ours)"
    type: object
    additionalProperties: false
    default: {mc_samples: 32}
    properties:
      mc_samples: {type: integer, minimum: 2, default: 32, description: "Monte-Carlo draws of shadowing and fading per (slot, cell) for the expected sum rate the clairvoyant references plan on; the scenario's log states the estimate's standard error. Their reported throughput is measured on the true draws"}
  policies:
    type: array
    items:
      anyOf:
        - {$ref: "#/$defs/policy"}
        - {$ref: "#/$defs/plugin"}
    minItems: 1
    uniqueItems: true
    description: "the policies run on the main scenario: rl, enhanced_plos, enhanced_los, heuristic (the paper's), oracle (clairvoyant finite-horizon DP on expected rates), static_best (the best single cell in hindsight), random (a random walk), or plug-in entries; the first six are needed by the figures and claims; dqn and enhanced_dqn (ours: the Q-network learners of the paper's extension, docs/agents.md) run only where named, here and in the city ensemble. A list replaces the inherited one"
  plugins:
    type: [array, "null"]
    items: {$ref: "#/$defs/plugin"}
    description: "plug-in agents run after the policies, so that a layered config adds them to the inherited built-ins without restating them (docs/agents.md)"
  figures:
    description: "what the figures show"
    type: object
    additionalProperties: false
    default: {}
    properties:
      moving_average_slots: {type: integer, minimum: 1, default: 200, description: "window of the trailing moving average of Fig. 2 and of the convergence claims, slots. Ours: the paper plots instantaneous throughput"}
      convergence_stride_slots: {type: integer, minimum: 1, default: 10, description: "Fig. 2 plots every this many slots"}
      durations: {type: array, items: {type: integer, minimum: 1}, minItems: 1, default: [100, 1000, 10000], description: "flight durations N of Fig. 4 (prefixes of the runs), slots"}
      location_slots: {type: array, items: {type: integer, minimum: 0}, minItems: 1, default: [0], description: "slots whose UAV positions Fig. 3 shows"}
      representative_seed: {type: integer, minimum: 0, default: 0, description: "the seed Fig. 3 shows"}
      los_region_slot: {type: integer, minimum: 0, default: 0, description: "the slot whose LoS regions Fig. 1 shades"}
      occupancy_from_slot: {type: integer, minimum: 0, default: 0, description: "Fig. 3's occupancy map counts the slots from this one on"}
      profile_points: {type: integer, minimum: 2, default: 101, description: "the performance profiles of fig9_profiles (and aggregates/performance_profile.csv) are drawn at this many thresholds tau, evenly spaced from the smallest to the largest score of any design for the reference, each with its pointwise 95% band. Ours, pre-registered (docs/preregistration.md)"}
  claims:
    description: "how the claims are decided (docs/claims.md)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      convergence_tolerance: {type: number, exclusiveMinimum: 0, default: 0.05, description: "a learner has converged at the first slot after which its moving average divided by the oracle's stays within this share of its final level (the mean of the last final_window_slots); dividing by the oracle removes the level changes of the users' walk. Ours: the paper gives no criterion"}
      final_window_slots: {type: integer, minimum: 1, default: 1000, description: "the final window a converged curve is compared with, slots; a curve not within the tolerance for a whole window before the horizon is censored"}
      rl_convergence_band_slots: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2, default: [2000, 6000], description: "claim 1 ('about 4,000 slots') holds if the interval of rl's convergence slot lies in this band, slots. Ours: within a factor 1.5 either way"}
      bootstrap_resamples: {type: integer, minimum: 10, default: 1000, description: "bootstrap resamples of every interval"}
      fair_equal_share_below: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "fairness claim F1's threshold: the worst user's share of an equal split it must stay below. Ours, pre-registered (docs/preregistration.md)"}
      fair_sum_rate_loss_below: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, description: "fairness claim F3's threshold: the largest relative sum-rate loss of a fair learner. Ours, pre-registered (docs/preregistration.md)"}
  cities:
    type: object
    additionalProperties: false
    required: [families, headline, count, seeds]
    description: "the city ensemble the claims are decided on (docs/cities.md); ours"
    properties:
      families:
        type: object
        description: "named ITU-R P.1410 families (each name a folder name of results/<run>/cities/): alpha, beta_per_km2 and height_m (fixed) or gamma_m (Rayleigh)"
        propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"}
        additionalProperties:
          anyOf:
            - type: "null"
            - type: object
              additionalProperties: false
              required: [alpha, beta_per_km2]
              properties:
                alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "ITU-R P.1410's alpha: the share of the land covered by buildings, in (0, 1)"}
                beta_per_km2: {type: number, exclusiveMinimum: 0, description: "ITU-R P.1410's beta: buildings per km^2, 1/km^2"}
                height_m: {type: number, exclusiveMinimum: 0, description: "fixed building height, m (the paper's 40 m); give this or gamma_m"}
                gamma_m: {type: number, exclusiveMinimum: 0, description: "scale of Rayleigh-distributed heights (ITU-R P.1410's gamma), m, instead of height_m"}
                jitter: {type: number, minimum: 0, maximum: 1, description: "each building's shift within its lattice cell, as a share of half the street (default 0.5; docs/cities.md)"}
                n_users: {type: integer, minimum: 1, description: "users K on street walks (default 3)"}
                speed_m_per_slot: {type: number, minimum: 0, description: "walking speed, m/slot (default: the main scenario's)"}
      headline: {type: string, description: "the family the claims table is decided on. Ours: dense urban at the paper's 40 m (docs/preregistration.md)"}
      count: {type: integer, minimum: 2, description: "cities of the headline family (cities 0..count-1)"}
      seeds: {type: integer, minimum: 2, description: "seeds per city"}
      cities_per_job: {type: integer, minimum: 1, default: 8, description: "cities one job runs one after the other (fewer job starts). Does not change results"}
      mc_samples: {type: integer, minimum: 2, default: 16, description: "Monte-Carlo draws of each city's expected-rate table (for the oracle and the best static cell)"}
      pretrain_method: {type: string, enum: [q_learning, value_iteration], default: value_iteration, description: "how the enhanced learners' tables are pre-trained per city: value_iteration is the exact limit of the main scenario's q_learning, 20 times cheaper"}
      block_slots: {type: integer, minimum: 1, default: 10, description: "resolution of the stored per-seed curves the convergence claims are read from, slots"}
      map:
        type: object
        additionalProperties: false
        required: [built_share, count, seeds]
        description: "the regime map: the headline family at other built-up shares, beta and heights kept"
        properties:
          built_share: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1, description: "the regime map's built-up shares alpha; the level equal to the headline's reuses the headline's cities and seeds"}
          count: {type: integer, minimum: 2, description: "cities per level of the regime map"}
          seeds: {type: integer, minimum: 2, description: "seeds per city of the regime map's other levels"}
  studies:
    description: "sensitivity studies beyond the paper (ours; docs/studies.md says what each changes beside its own parameter)"
    type: object
    additionalProperties: false
    default: {in_all: false, seeds: 8, horizon_slots: 2000, policies: [rl]}
    properties:
      in_all: {type: boolean, default: false, description: "build the study figures as part of all (otherwise snakemake -j2 studies)"}
      seeds: {type: integer, minimum: 2, default: 8, description: "seeds of every study"}
      horizon_slots: {type: integer, minimum: 10, default: 2000, description: "horizon of the study scenarios (speed, users, density), slots; the mismatch study runs on the main scenario over its horizon"}
      policies: {type: array, items: {$ref: "#/$defs/policy"}, minItems: 1, default: [rl], description: "the policies each study compares; every policy of a seed faces the same channel draws"}
      mismatch:
        type: object
        additionalProperties: false
        required: [C, D]
        properties:
          C: {$ref: "#/$defs/number_list", description: "grid of the plos expert's C the enhanced learner is pre-trained on"}
          D: {$ref: "#/$defs/number_list", description: "grid of the plos expert's D, per degree"}
      user_speed_m_per_slot: {$ref: "#/$defs/number_list", description: "walking speeds of the speed study, m/slot"}
      n_users: {type: array, items: {type: integer, minimum: 1}, minItems: 1, description: "numbers of users K of the users study"}
      density:
        type: object
        additionalProperties: false
        required: [fill_probability, layouts, block_m, street_m, height_m]
        properties:
          fill_probability: {$ref: "#/$defs/number_list", description: "shares of a Manhattan grid's blocks built, one setting each"}
          layouts: {type: integer, minimum: 1, description: "seeded layouts per setting"}
          block_m: {type: number, exclusiveMinimum: 0, description: "block side of the density study's Manhattan grid, m"}
          street_m: {type: number, minimum: 0, description: "street width of the density study's Manhattan grid, m"}
          height_m: {type: number, minimum: 0, description: "building height of the density study's Manhattan grid, m"}
          height_std_m: {type: number, minimum: 0, default: 0, description: "standard deviation of its building heights, m"}
  decline:
    type: object
    additionalProperties: false
    default: {}
    description: "the late decline's registered test (docs/preregistration.md, 'The late decline'); aggregates/decline.csv needs none of these keys"
    properties:
      cities: {type: integer, minimum: 1, default: 16, description: "the test cities 0..cities-1 of the headline family, with the headline's seeds; the headline's other cities pick each design's slot. Less than cities.count"}
      policies: {type: array, items: {$ref: "#/$defs/policy"}, minItems: 1, uniqueItems: true, default: [rl, enhanced_plos, heuristic, oracle], description: "the designs measured; the oracle, rl and enhanced_plos are needed"}
      variants:
        type: object
        default: {users_still: {scenario.users.speed_m_per_slot: 0}, exploration_floor: {learning.epsilon_min: 0.05}}
        description: "variant name -> {config key path: reading} applied to the headline's settings; the preregistered variant is the headline's own runs. The variants run without the learning sweep"
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties: {type: object, minProperties: 1}
      vanishes_below_bps_hz: {type: number, exclusiveMinimum: 0, default: 0.1, description: "bound B of prediction W1, bps/Hz"}
  multiverse:
    type: object
    additionalProperties: false
    description: "the paper's open choices and their readings, pre-registered (docs/preregistration.md, 'The multiverse'; docs/multiverse.md). Checked on every run: an unknown key path, a choice with fewer than two readings or a reading written twice stops the run"
    properties:
      choices:
        type: object
        description: "simulation choices: config key path -> readings, the pre-registered reading (the config's own value) first"
        additionalProperties: {type: [array, "null"], minItems: 2}
      analysis:
        type: object
        description: "analysis-only choices, recomputed from the stored per-seed curves: only claims.convergence_tolerance, figures.moving_average_slots and claims.final_window_slots (the two windows whole multiples of cities.block_slots)"
        additionalProperties: {type: [array, "null"], minItems: 2}
      joint:
        type: object
        additionalProperties: false
        properties:
          samples: {type: integer, minimum: 1, description: "joint specifications drawn without replacement from all combinations of the simulation choices (seeded)"}
          first_city: {type: integer, minimum: 0, description: "first city index of the joint design, headline family"}
          cities: {type: integer, minimum: 1, description: "cities of the joint design (the same for every joint specification, so that they are paired)"}
          seeds: {type: integer, minimum: 2, description: "seeds per city of the joint design"}
      favourable:
        type: object
        additionalProperties: false
        properties:
          first_city: {type: integer, minimum: 0, description: "first city index of the fresh cities the favourable reading is rerun on"}
          cities: {type: integer, minimum: 1, description: "fresh cities of the favourable reading's rerun"}
          seeds: {type: integer, minimum: 2, description: "seeds per fresh city"}
  maneuvers:
    type: object
    additionalProperties: false
    description: "the paper's extension as a study (snakemake maneuvers; docs/preregistration.md, 'The paper's extension'; docs/maneuvers.md): the headline family's first cities flown with four at the one level scenario.uav_height_m and with full at these levels; claims M1-M5. The paper's own run reads none of these keys"
    properties:
      altitudes_m:
        type: array
        items: {type: number}
        minItems: 2
        default: [100, 110, 120]
        description: "the altitude levels full flies, m, ascending, the first scenario.uav_height_m (where every flight starts); pre-registered"
      cities: {type: integer, minimum: 2, default: 16, description: "the headline family's cities 0..cities-1 (generated by index, so they need not be among the headline's cities.count); pre-registered"}
      seeds: {type: integer, minimum: 2, default: 8, description: "seeds per city, the headline's first (a seed's numbers do not depend on the others); pre-registered"}
      cities_per_job: {type: integer, minimum: 1, default: 2, description: "cities per job (both sets of a city run in one job, sharing its build)"}
      networks:
        type: array
        items: {enum: [dqn, enhanced_dqn]}
        default: [dqn, enhanced_dqn]
        description: "the Q-network designs flown beside the city ensemble's; dqn is needed (claims M3 and M4). enhanced_dqn's registered pre-training is most of the study's cost"
