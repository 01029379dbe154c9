$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the uavmaneuver pipeline. Units are in key names (_m metres, _db decibels,
  _dbm dBm, _slots time slots). config/README.md explains every key and its source.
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
      beta_db: {type: number, description: "reference channel power gain at 1 m, dB"}
      alpha: {type: number, exclusiveMinimum: 0, description: "path-loss exponent"}
      shadowing_db: {type: number, minimum: 0, description: "spread of 10log10(xi): a variance in dB^2 or a std in dB (channel.shadowing_spread)"}
      rician_k_db: {type: ["number", "null"], default: null, description: "Rician K-factor in dB; null means Rayleigh fading"}
  expert:
    type: object
    additionalProperties: false
    required: [kind, beta_db, alpha]
    properties:
      kind: {type: string, enum: [probabilistic_los, los], description: "average-gain model (paper eq. 2) or pure LoS"}
      beta_db: {type: number, description: "average reference gain, dB"}
      alpha: {type: number, exclusiveMinimum: 0, description: "average path-loss exponent"}
      C: {type: number, minimum: 0, description: "LoS-probability parameter C"}
      D: {type: number, minimum: 0, description: "LoS-probability parameter D (per degree)"}
      eta: {type: number, minimum: 0, maximum: 1, description: "extra NLoS attenuation factor (linear, < 1)"}
  learning_override:
    type: object
    additionalProperties: false
    properties:
      alpha: {type: number, minimum: 0, maximum: 1}
      gamma: {type: number, minimum: 0, exclusiveMaximum: 1}
      epsilon: {type: number, minimum: 0, maximum: 1}
      epsilon_decay_per_slot: {type: number, minimum: 0}
      offgrid_penalty: {type: number, minimum: 0}
      epsilon_min: {type: number, minimum: 0, maximum: 1}
  policy:
    type: string
    description: "a policy name; the names are checked against uavmaneuver.names.POLICIES"
  plugin:
    type: object
    additionalProperties: false
    required: [name, entry]
    description: "a plug-in agent (README, Bring your own agent)"
    properties:
      name: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "the policy's name in every table and figure"}
      entry: {type: string, description: "module.path:ClassName, importable from the workflow's root folder or PYTHONPATH"}
      params: {type: object, description: "keyword arguments of the agent's constructor"}
required: [horizon_slots, seeds, scenario, channel, experts, learning, policies]
properties:
  run: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$", description: "name of this run's folders, results/<run>/, logs/<run>/, benchmarks/<run>/: one folder name (default: paper for config/config.yaml itself, which alone may use it, else derived from the config)"}
  root_seed: {type: integer, minimum: 0, default: 20210, description: "root entropy of every random stream"}
  horizon_slots: {type: integer, minimum: 10, description: "number of time slots N of the main scenario"}
  seeds: {type: integer, minimum: 2, description: "independent seeds per curve (channel draws and exploration)"}
  seeds_per_job: {type: integer, minimum: 1, default: 64, description: "seeds simulated together in one vectorised job"}
  chunk_slots: {type: integer, minimum: 1, default: 512, description: "slots per chunk of channel draws; bounds memory"}
  scenario:
    type: object
    additionalProperties: false
    required: [area_m, grid_cells, step_m, uav_height_m, uav_start_m, buildings, users]
    properties:
      area_m: {type: number, exclusiveMinimum: 0, description: "side of the square area centred at the origin, m"}
      grid_cells: {type: integer, minimum: 2, maximum: 50, description: "cells per side of the UAV grid"}
      step_m: {type: number, exclusiveMinimum: 0, description: "UAV displacement per slot, a multiple of the cell size, m"}
      uav_height_m: {type: number, exclusiveMinimum: 0, description: "fixed UAV altitude H, m"}
      uav_start_m: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "UAV start (a cell centre), m"}
      buildings:
        type: object
        additionalProperties: false
        required: [layout]
        properties:
          layout: {type: string, enum: [explicit, manhattan, file], description: "explicit boxes, a seeded Manhattan generator, or a CSV file"}
          boxes:
            type: [array, "null"]
            description: "explicit: [xmin, ymin, xmax, ymax, height_m] per building"
            items: {type: array, items: {type: number}, minItems: 5, maxItems: 5}
          path: {type: [string, "null"], description: "file: CSV with columns xmin,ymin,xmax,ymax,height_m"}
          block_m: {type: [number, "null"], exclusiveMinimum: 0, description: "manhattan: block side, m"}
          street_m: {type: [number, "null"], minimum: 0, description: "manhattan: street width, m"}
          height_m: {type: [number, "null"], minimum: 0, description: "manhattan: mean building height, m"}
          height_std_m: {type: [number, "null"], minimum: 0, description: "manhattan: height spread, m (default 0)"}
          fill_probability: {type: [number, "null"], minimum: 0, maximum: 1, description: "manhattan: share of blocks built (default 1)"}
          layout_seed: {type: [integer, "null"], minimum: 0, description: "manhattan: which seeded layout (default 0)"}
      users:
        type: object
        additionalProperties: false
        required: [mobility, speed_m_per_slot]
        properties:
          mobility: {type: string, enum: [waypoints, random_waypoint], description: "how users walk"}
          speed_m_per_slot: {type: number, minimum: 0, description: "walking speed, m per slot"}
          at_end: {enum: [reverse, stop, loop, null], description: "waypoints: what a walker does at its last waypoint (default reverse)"}
          waypoints:
            type: [array, "null"]
            description: "waypoints: one polyline of [x, y] points (m) per user"
            items: {type: array, minItems: 1, items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
          n_users: {type: [integer, "null"], minimum: 1, description: "random_waypoint: number of users K"}
          users_seed: {type: [integer, "null"], minimum: 0, description: "random_waypoint: which seeded walks (default 0)"}
  channel:
    type: object
    additionalProperties: false
    required: [tx_power_dbm, noise_dbm, los, nlos]
    properties:
      tx_power_dbm: {type: number, description: "user transmit power P, dBm"}
      noise_dbm: {type: number, description: "noise power sigma^2, dBm"}
      shadowing_spread: {type: string, enum: [variance_db2, std_db], default: variance_db2, description: "how shadowing_db is read"}
      los: {$ref: "#/$defs/link_state"}
      nlos: {$ref: "#/$defs/link_state"}
  experts:
    type: object
    required: [plos, los]
    additionalProperties: {anyOf: [{$ref: "#/$defs/expert"}, {type: "null"}]}
  learning:
    type: object
    additionalProperties: false
    required: [alpha, gamma, epsilon]
    properties:
      alpha: {type: number, minimum: 0, maximum: 1, description: "learning rate"}
      gamma: {type: number, minimum: 0, exclusiveMaximum: 1, description: "discount factor, < 1"}
      epsilon: {type: number, minimum: 0, maximum: 1, description: "initial exploration probability"}
      epsilon_decay_per_slot: {type: number, minimum: 0, default: 0.001, description: "epsilon_n = epsilon exp(-decay n) (above epsilon_min)"}
      offgrid_penalty: {type: number, minimum: 0, default: 10, description: "reward subtracted for a move off the grid, bps/Hz"}
      epsilon_min: {type: number, minimum: 0, maximum: 1, default: 0, description: "exploration floor: epsilon_n = max(epsilon exp(-decay n), epsilon_min); 0 is no floor"}
  learning_sweep:
    type: object
    default: {paper: {}}
    description: "named learning-parameter sets for Fig. 5; 'paper' is `learning` itself"
    propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9.]*$"}
    additionalProperties: {anyOf: [{$ref: "#/$defs/learning_override"}, {type: "null"}]}
  pretrain:
    type: object
    additionalProperties: false
    default: {method: q_learning, episode_slots: 400, tolerance: 1.0e-4, check_every: 20, max_episodes: 200000}
    properties:
      method: {type: string, enum: [q_learning, value_iteration], default: q_learning}
      episode_slots: {type: integer, minimum: 1, default: 400}
      tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-4}
      check_every: {type: integer, minimum: 1, default: 20}
      max_episodes: {type: integer, minimum: 1, default: 200000}
      budget_episodes: {type: ["null", integer], minimum: 1, description: "null: train as the method says; an integer: exactly that many Q-learning episodes of episode_slots, converged or not (the multiverse's finite pre-training)"}
  oracle:
    type: object
    additionalProperties: false
    default: {mc_samples: 32}
    properties:
      mc_samples: {type: integer, minimum: 2, default: 32, description: "Monte-Carlo draws per (slot, cell)"}
  policies:
    type: array
    items:
      anyOf:
        - {$ref: "#/$defs/policy"}
        - {$ref: "#/$defs/plugin"}
    minItems: 1
    uniqueItems: true
    description: "policies to run on the main scenario (replaces the base config's list)"
  plugins:
    type: [array, "null"]
    items: {$ref: "#/$defs/plugin"}
    description: "plug-in agents added after policies (a layered config adds them to the inherited built-ins)"
  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      moving_average_slots: {type: integer, minimum: 1, default: 200}
      convergence_stride_slots: {type: integer, minimum: 1, default: 10}
      durations: {type: array, items: {type: integer, minimum: 1}, minItems: 1, default: [100, 1000, 10000]}
      location_slots: {type: array, items: {type: integer, minimum: 0}, minItems: 1, default: [0]}
      representative_seed: {type: integer, minimum: 0, default: 0}
      los_region_slot: {type: integer, minimum: 0, default: 0}
      occupancy_from_slot: {type: integer, minimum: 0, default: 0}
  claims:
    type: object
    additionalProperties: false
    default: {}
    properties:
      convergence_tolerance: {type: number, exclusiveMinimum: 0, default: 0.05}
      final_window_slots: {type: integer, minimum: 1, default: 1000}
      rl_convergence_band_slots: {type: array, items: {type: integer, minimum: 0}, minItems: 2, maxItems: 2, default: [2000, 6000]}
      bootstrap_resamples: {type: integer, minimum: 10, default: 1000}
      fair_equal_share_below: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "fairness claim F1: the worst user's share of an equal split it must stay below"}
      fair_sum_rate_loss_below: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, description: "fairness claim F3: the largest relative sum-rate loss of a fair learner"}
  cities:
    type: object
    additionalProperties: false
    required: [families, headline, count, seeds]
    description: "the city ensemble: generated cities on which the paper's claims are decided"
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
                alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "share of land built"}
                beta_per_km2: {type: number, exclusiveMinimum: 0, description: "buildings per km^2"}
                height_m: {type: number, exclusiveMinimum: 0, description: "fixed building height, m"}
                gamma_m: {type: number, exclusiveMinimum: 0, description: "scale of Rayleigh heights, m"}
                jitter: {type: number, minimum: 0, maximum: 1, description: "building shift within its lattice cell (default 0.5)"}
                n_users: {type: integer, minimum: 1, description: "users K (default 3)"}
                speed_m_per_slot: {type: number, minimum: 0, description: "walking speed (default: the main scenario's)"}
      headline: {type: string, description: "the family the claims table is decided on"}
      count: {type: integer, minimum: 2, description: "cities of the headline family"}
      seeds: {type: integer, minimum: 2, description: "seeds per city"}
      cities_per_job: {type: integer, minimum: 1, default: 8, description: "cities one job runs one after the other"}
      mc_samples: {type: integer, minimum: 2, default: 16, description: "Monte-Carlo draws of each city's expected-rate table"}
      pretrain_method: {type: string, enum: [q_learning, value_iteration], default: value_iteration}
      block_slots: {type: integer, minimum: 1, default: 10, description: "resolution of the stored per-seed curves, slots"}
      map:
        type: object
        additionalProperties: false
        required: [built_share, count, seeds]
        description: "the regime map: the headline family at other built-up shares (beta and heights kept)"
        properties:
          built_share: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          count: {type: integer, minimum: 2}
          seeds: {type: integer, minimum: 2}
  studies:
    type: object
    additionalProperties: false
    default: {in_all: false, seeds: 8, horizon_slots: 2000, policies: [rl]}
    properties:
      in_all: {type: boolean, default: false, description: "build the study figures as part of `all`"}
      seeds: {type: integer, minimum: 2, default: 8}
      horizon_slots: {type: integer, minimum: 10, default: 2000}
      policies: {type: array, items: {$ref: "#/$defs/policy"}, minItems: 1, default: [rl]}
      mismatch:
        type: object
        additionalProperties: false
        required: [C, D]
        properties:
          C: {$ref: "#/$defs/number_list"}
          D: {$ref: "#/$defs/number_list"}
      user_speed_m_per_slot: {$ref: "#/$defs/number_list"}
      n_users: {type: array, items: {type: integer, minimum: 1}, minItems: 1}
      density:
        type: object
        additionalProperties: false
        required: [fill_probability, layouts, block_m, street_m, height_m]
        properties:
          fill_probability: {$ref: "#/$defs/number_list"}
          layouts: {type: integer, minimum: 1}
          block_m: {type: number, exclusiveMinimum: 0}
          street_m: {type: number, minimum: 0}
          height_m: {type: number, minimum: 0}
          height_std_m: {type: number, minimum: 0, default: 0}
  decline:
    type: object
    additionalProperties: false
    default: {}
    description: "the late decline's registered test (config/README.md, 'The late decline')"
    properties:
      cities: {type: integer, minimum: 1, default: 16, description: "test cities 0..cities-1 of the headline family, with its seeds; its other cities pick each design's slot"}
      policies: {type: array, items: {$ref: "#/$defs/policy"}, minItems: 1, uniqueItems: true, default: [rl, enhanced_plos, heuristic, oracle], description: "designs measured (with the oracle and rl, enhanced_plos)"}
      variants:
        type: object
        default: {users_still: {scenario.users.speed_m_per_slot: 0}, exploration_floor: {learning.epsilon_min: 0.05}}
        description: "variant name -> {config key path: reading} applied to the headline's settings"
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties: {type: object, minProperties: 1}
      vanishes_below_bps_hz: {type: number, exclusiveMinimum: 0, default: 0.1, description: "bound B of prediction W1, bps/Hz"}
  multiverse:
    type: object
    additionalProperties: false
    description: "pre-registered open choices of the paper and their readings (config/README.md, 'The multiverse')"
    properties:
      choices:
        type: object
        description: "simulation choices: config key path -> list of readings, the pre-registered reading first"
        additionalProperties: {type: [array, "null"], minItems: 2}
      analysis:
        type: object
        description: "analysis-only choices (recomputed from stored curves): key path -> readings, pre-registered first"
        additionalProperties: {type: [array, "null"], minItems: 2}
      joint:
        type: object
        additionalProperties: false
        properties:
          samples: {type: integer, minimum: 1, description: "joint specifications sampled (seeded) from all combinations"}
          first_city: {type: integer, minimum: 0, description: "first city index of the joint design (headline family)"}
          cities: {type: integer, minimum: 1}
          seeds: {type: integer, minimum: 2}
      favourable:
        type: object
        additionalProperties: false
        properties:
          first_city: {type: integer, minimum: 0, description: "first city index of the fresh confirmation run"}
          cities: {type: integer, minimum: 1}
          seeds: {type: integer, minimum: 2}
